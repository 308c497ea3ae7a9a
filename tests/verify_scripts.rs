//! Requirement: every verification script in scripts/verify/ runs and prints `PASS name`
//! (each script states its problem, reference and tolerance in its header), and every
//! example script in scripts/ runs without error.

use std::path::{Path, PathBuf};

fn scripts_in(dir: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut v: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap_or_else(|e| panic!("{}: {e}", root.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "rhai"))
        .collect();
    v.sort();
    v
}

fn out_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stayrail-test-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn every_verification_script_passes() {
    let scripts = scripts_in("scripts/verify");
    assert!(scripts.len() >= 3, "verification scripts missing");
    let mut failures = Vec::new();
    for s in &scripts {
        let name = s.file_stem().unwrap().to_string_lossy().to_string();
        let out = out_dir(&name);
        match stayrail::script::run::run_file_captured(s, &out) {
            Ok(text) => {
                print!("{text}");
                let pass = text.lines().any(|l| l.starts_with("PASS "));
                let fail = text.lines().any(|l| l.starts_with("FAIL "));
                if !pass || fail {
                    failures.push(format!("{name}: no PASS line or a FAIL line:\n{text}"));
                }
            }
            Err(e) => failures.push(format!("{name}: {e}")),
        }
        let _ = std::fs::remove_dir_all(&out);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_example_script_runs() {
    let scripts = scripts_in("scripts");
    assert!(!scripts.is_empty(), "no example scripts");
    for s in &scripts {
        let out = out_dir("example");
        if let Err(e) = stayrail::script::run::run_file_captured(s, &out) {
            panic!("{e}");
        }
        let _ = std::fs::remove_dir_all(&out);
    }
}

/// Requirement: the long scripts (scripts/long/, scripts/case_study/), which the suite does
/// not run for their length, at least parse.
#[test]
fn long_scripts_parse() {
    let (engine, _) = stayrail::script::create_engine(stayrail::script::ScriptEnv::new(
        std::env::temp_dir(),
        None,
    ));
    let mut scripts = scripts_in("scripts/long");
    scripts.extend(scripts_in("scripts/case_study"));
    assert!(scripts.len() >= 5, "{scripts:?}");
    for s in &scripts {
        let src = std::fs::read_to_string(s).unwrap();
        if let Err(e) = engine.compile(&src) {
            panic!("{}: {e}", s.display());
        }
    }
}
