//! Running a `.rhai` file: compile, evaluate, and report an error as `FILE:LINE:COL: message`.

use super::{create_engine, ScriptEnv};
use rhai::{EvalAltResult, Position};
use std::path::Path;

/// A script failure located in its file.
#[derive(Debug)]
pub struct ScriptError {
    /// `FILE:LINE:COL: message` (or `FILE: message` where Rhai knows no position).
    pub message: String,
}

impl std::fmt::Display for ScriptError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// Format a Rhai error as `file:line:col: message`, unwrapping nested function-call errors
/// down to the innermost position so the caret points at the failing call.
pub fn locate(file: &str, err: &EvalAltResult) -> String {
    let (pos, msg) = innermost(err);
    match (pos.line(), pos.position()) {
        (Some(l), Some(c)) => format!("{file}:{l}:{c}: {msg}"),
        (Some(l), None) => format!("{file}:{l}: {msg}"),
        _ => format!("{file}: {msg}"),
    }
}

/// The innermost position and a plain message of a (possibly nested) Rhai error.
pub fn innermost(err: &EvalAltResult) -> (Position, String) {
    match err {
        EvalAltResult::ErrorInFunctionCall(name, _, inner, pos) => {
            let (p, m) = innermost(inner);
            if p.is_none() {
                (*pos, format!("in {name}: {m}"))
            } else {
                (p, m)
            }
        }
        EvalAltResult::ErrorInModule(name, inner, pos) => {
            let (p, m) = innermost(inner);
            if p.is_none() {
                (*pos, format!("in module {name}: {m}"))
            } else {
                (p, m)
            }
        }
        EvalAltResult::ErrorRuntime(v, pos) => (*pos, v.to_string()),
        other => {
            let pos = other.position();
            let mut m = other.to_string();
            // Rhai appends " (line L, position C)"; the location is printed in front instead.
            if let Some(i) = m.rfind(" (line ") {
                m.truncate(i);
            }
            (pos, m)
        }
    }
}

/// Run the script at `path` with output under `out_dir`.
pub fn run_file(path: &Path, out_dir: &Path) -> Result<(), ScriptError> {
    let name = path.display().to_string();
    let src = std::fs::read_to_string(path).map_err(|e| ScriptError {
        message: format!("{name}: {e}"),
    })?;
    let env = ScriptEnv::new(out_dir, path.parent().map(Path::to_path_buf));
    run_source(&name, &src, env)
}

/// Run the script at `path` with output under `out_dir`, collecting what it prints
/// (for tests and verification runs).
pub fn run_file_captured(path: &Path, out_dir: &Path) -> Result<String, ScriptError> {
    let name = path.display().to_string();
    let src = std::fs::read_to_string(path).map_err(|e| ScriptError {
        message: format!("{name}: {e}"),
    })?;
    let env = ScriptEnv::new(out_dir, path.parent().map(Path::to_path_buf));
    let (mut engine, _) = create_engine(env);
    let out = std::sync::Arc::new(std::sync::Mutex::new(String::new()));
    let sink = out.clone();
    engine.on_print(move |s| {
        let mut o = sink.lock().unwrap_or_else(|e| e.into_inner());
        o.push_str(s);
        o.push('\n');
    });
    engine.run(&src).map_err(|e| ScriptError {
        message: locate(&name, &e),
    })?;
    let text = out.lock().unwrap_or_else(|e| e.into_inner()).clone();
    Ok(text)
}

/// Run script text `src` (named `name` in errors) in `env`.
pub fn run_source(name: &str, src: &str, env: ScriptEnv) -> Result<(), ScriptError> {
    let (engine, _) = create_engine(env);
    engine.run(src).map_err(|e| ScriptError {
        message: locate(name, &e),
    })
}
