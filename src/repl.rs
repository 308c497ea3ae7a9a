//! The interactive REPL (rustyline): one scope kept across lines, history, completion,
//! multi-line input, help, and Ctrl-C to stop a running analysis.
//!
//! The parts that decide something are plain functions and a [`Session`] type, tested
//! without a terminal: [`is_incomplete`] (does the input need more lines?), [`complete_word`]
//! (Tab candidates) and [`Session::eval`] / [`Session::describe`] / [`Session::show`]
//! (evaluate with a kept scope; format an error with the source line and a caret; format a
//! value). [`run`] wires them to the terminal.

use rhai::{Dynamic, Engine, EvalAltResult, Position, Scope, AST};
use rustyline::completion::Completer;
use rustyline::error::ReadlineError;
use rustyline::highlight::Highlighter;
use rustyline::hint::Hinter;
use rustyline::history::DefaultHistory;
use rustyline::validate::Validator;
use rustyline::{CompletionType, Config, Context, Editor};
use stayrail::interrupt;
use stayrail::script::run::{innermost, module_file, module_of};
use stayrail::script::{create_engine, ScriptEnv};
use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

/// Rhai keywords and built-in statements offered by Tab completion.
#[rustfmt::skip]
const KEYWORDS: &[&str] = &[
    "let", "const", "fn", "private", "if", "else", "switch", "while", "loop", "do", "until",
    "for", "in", "break", "continue", "return", "throw", "try", "catch", "import", "export",
    "as", "true", "false", "this", "global", "Fn", "call", "curry", "print", "debug",
    "type_of", "is_def_var", "is_def_fn", "eval",
];

/// A REPL session: the engine, the scope kept across inputs and the functions defined so far.
pub struct Session {
    engine: Engine,
    scope: Scope<'static>,
    /// Script functions of every earlier input (its statements are cleared after each run).
    lib: AST,
    /// The input text that defined each script function, to show the line of an error
    /// raised inside a function defined earlier.
    fn_text: HashMap<String, String>,
    /// Registered function names (documented ones and the standard library), sorted.
    registered: Vec<String>,
    /// The methods of each script type (`Model`, `History`, `map`, ...), by the type of
    /// their first argument, sorted.
    methods: HashMap<String, Vec<String>>,
    /// Where scripts write and import from (to find a module's file for an error).
    env: ScriptEnv,
}

impl Session {
    /// A session whose scripts write under `env.out_dir`.
    pub fn new(env: ScriptEnv) -> Self {
        let (engine, docs) = create_engine(env.clone());
        let mut registered: Vec<String> = docs.iter().map(|d| d.name.to_string()).collect();
        // Every registered function (also undocumented ones and Rhai's standard library):
        // signatures read `name(a: T, ...) -> R`; keep plain identifiers only (no operators,
        // no `get$field` property accessors).
        registered.extend(
            engine
                .gen_fn_signatures(true)
                .iter()
                .filter_map(|s| s.split('(').next())
                .filter(|n| is_identifier(n))
                .map(str::to_string),
        );
        registered.sort();
        registered.dedup();
        // (with Rhai's standard library: a map's, an array's and a string's methods)
        let methods = methods_by_type(&engine.gen_fn_signatures(true));
        Session {
            engine,
            scope: Scope::new(),
            lib: AST::empty(),
            fn_text: HashMap::new(),
            registered,
            methods,
            env,
        }
    }

    /// Evaluate one input (possibly many lines) in the kept scope: variables and functions
    /// of earlier inputs are visible, and those defined here stay for later ones.
    pub fn eval(&mut self, src: &str) -> Result<Dynamic, Box<EvalAltResult>> {
        let ast = self.engine.compile_with_scope(&self.scope, src)?;
        for f in ast.iter_functions() {
            self.fn_text.insert(f.name.to_string(), src.to_string());
        }
        // Earlier functions + this input's functions (which replace same-named ones) and
        // statements; the statements are dropped again so that they run only once.
        self.lib = self.lib.merge(&ast);
        let result = self
            .engine
            .eval_ast_with_scope::<Dynamic>(&mut self.scope, &self.lib);
        self.lib.clear_statements();
        // A module imported at top level stays available to later inputs (an `import` is
        // otherwise forgotten when its input ends). The resolver caches modules, so this
        // does not run the module again.
        for (path, name) in imports(src) {
            let resolver = self.engine.module_resolver();
            if let Ok(m) = resolver.resolve(&self.engine, None, &path, Position::NONE) {
                self.engine.register_static_module(name, m);
            }
        }
        result
    }

    /// An error of [`Session::eval`] on input `src` as the user sees it: the message, then
    /// the failing source line with a caret under the failing position.
    pub fn describe(&self, src: &str, err: &EvalAltResult) -> String {
        if matches!(err, EvalAltResult::ErrorTerminated(..)) {
            return "interrupted by the user".into();
        }
        let (pos, msg) = innermost(err);
        let (text, note) = match module_of(err) {
            Some(m) => {
                let file = module_file(&self.env, &m);
                let note = format!(
                    "in module {}:",
                    file.as_ref().map_or(m, |f| f.display().to_string())
                );
                (
                    file.and_then(|f| std::fs::read_to_string(f).ok()),
                    Some(note),
                )
            }
            None => {
                let (text, in_fn) = self.source_of(err, src, None);
                // Closures are script functions named `anon$<hash>`.
                let note = in_fn.map(|f| {
                    if f.starts_with("anon$") {
                        "in a closure defined by an earlier input:".to_string()
                    } else {
                        format!("in fn {f}, defined by an earlier input:")
                    }
                });
                (Some(text.to_string()), note)
            }
        };
        let mut out = format!("error: {msg}");
        if let Some(note) = note {
            out.push_str(&format!("\n  {note}"));
        }
        let (Some(text), Some(line)) = (text, pos.line()) else {
            return out;
        };
        let Some(code) = text.lines().nth(line - 1) else {
            return out;
        };
        let num = line.to_string();
        let pad = " ".repeat(num.len());
        out.push_str(&format!("\n {num} | {code}"));
        if let Some(col) = pos.position() {
            // Keep tabs so that the caret lines up with the character above it.
            let lead: String = code
                .chars()
                .take(col.saturating_sub(1))
                .map(|c| if c == '\t' { '\t' } else { ' ' })
                .collect();
            out.push_str(&format!("\n {pad} | {lead}^"));
        }
        out
    }

    /// The text that the innermost position of `err` (not in a module) refers to, following
    /// the same path as [`innermost`]: this input, or the earlier input that defined the
    /// function in which the error happened (named in the second value when it is not this
    /// input).
    fn source_of<'s>(
        &'s self,
        err: &EvalAltResult,
        text: &'s str,
        in_fn: Option<&'s str>,
    ) -> (&'s str, Option<&'s str>) {
        match err {
            EvalAltResult::ErrorInFunctionCall(name, _, inner, _)
                if !innermost(inner).0.is_none() =>
            {
                match self.fn_text.get_key_value(name.as_str()) {
                    Some((name, def)) => {
                        let in_fn = (def != text || in_fn.is_some()).then_some(name.as_str());
                        self.source_of(inner, def, in_fn)
                    }
                    // A native function (e.g. `map`) calling back into script code.
                    None => self.source_of(inner, text, in_fn),
                }
            }
            _ => (text, in_fn),
        }
    }

    /// The text printed for a value: nothing for `()`, otherwise what `print` would show
    /// (the registered `to_string`, so that handles read as their types define; strings as
    /// they are, so that `help()` reads well).
    pub fn show(&self, v: &Dynamic) -> Option<String> {
        if v.is_unit() {
            return None;
        }
        let mut scope = Scope::new();
        scope.push("value", v.clone());
        let text = self
            .engine
            .eval_expression_with_scope::<String>(&mut scope, "to_string(value)");
        Some(text.unwrap_or_else(|_| v.to_string()))
    }

    /// Tab-completion names: registered functions, Rhai keywords, script functions defined
    /// so far and the variables in scope; sorted, without duplicates.
    pub fn names(&self) -> Vec<String> {
        let mut v = self.registered.clone();
        v.extend(KEYWORDS.iter().map(|k| k.to_string()));
        v.extend(self.lib.iter_functions().map(|f| f.name.to_string()));
        v.extend(self.scope.iter().map(|(n, ..)| n.to_string()));
        v.sort();
        v.dedup();
        v
    }
}

impl Session {
    /// The methods that can follow `var.` for each variable of the scope, by the type of
    /// its value.
    pub fn methods_of_variables(&self) -> HashMap<String, Vec<String>> {
        self.scope
            .iter()
            .filter_map(|(name, _, value)| {
                let ty = self.engine.map_type_name(value.type_name());
                let m = self.methods.get(ty)?;
                Some((name.to_string(), m.clone()))
            })
            .collect()
    }
}

/// The method names of each type from function signatures `name(_: &mut T, ...) -> R`:
/// a function is a method of the type of its first argument.
fn methods_by_type(signatures: &[String]) -> HashMap<String, Vec<String>> {
    let mut by: HashMap<String, Vec<String>> = HashMap::new();
    for sig in signatures {
        let Some((name, rest)) = sig.split_once('(') else {
            continue;
        };
        let first = rest.split([',', ')']).next().unwrap_or("");
        let ty = first.split_once(':').map_or("", |(_, t)| t.trim());
        let ty = ty.strip_prefix("&mut ").unwrap_or(ty).trim();
        if is_identifier(name) && !ty.is_empty() {
            by.entry(ty.to_string()).or_default().push(name.to_string());
        }
    }
    for v in by.values_mut() {
        v.sort();
        v.dedup();
    }
    by
}

/// The `import "path" as name` statements that begin a line of `src`, as (path, name).
fn imports(src: &str) -> Vec<(String, String)> {
    src.lines()
        .filter_map(|line| {
            let rest = line.trim_start().strip_prefix("import")?.trim_start();
            let (path, rest) = rest.strip_prefix('"')?.split_once('"')?;
            let rest = rest.trim_start().strip_prefix("as")?;
            let name: String = rest
                .trim_start()
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            (rest.starts_with(char::is_whitespace) && is_identifier(&name))
                .then(|| (path.to_string(), name))
        })
        .collect()
}

/// Is `s` a plain identifier (letters, digits, `_`, not starting with a digit)?
fn is_identifier(s: &str) -> bool {
    s.chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_')
        && s.chars().all(|c| c.is_alphanumeric() || c == '_')
}

/// Does `src` need more lines before it can be evaluated: a bracket, a block comment or a
/// back-tick string still open, or a string continued with a trailing `\`?
///
/// Brackets inside strings, character literals and comments do not count. A closing bracket
/// that matches nothing makes the input complete, so that Rhai reports the error instead of
/// the prompt waiting for ever.
pub fn is_incomplete(src: &str) -> bool {
    /// What is open at a point of the scan.
    enum Open {
        /// `(`, `[` or `{` (and `#{`, whose `{` is the bracket).
        Bracket(char),
        /// A back-tick string.
        Backtick,
        /// A `${ ... }` interpolation inside a back-tick string.
        Interp,
    }
    let mut stack: Vec<Open> = Vec::new();
    let mut it = src.chars().peekable();
    while let Some(c) = it.next() {
        if matches!(stack.last(), Some(Open::Backtick)) {
            match c {
                '`' => {
                    stack.pop();
                }
                '$' if it.peek() == Some(&'{') => {
                    it.next();
                    stack.push(Open::Interp);
                }
                _ => {}
            }
            continue;
        }
        match c {
            '"' | '\'' => {
                // A string or character literal ends at its quote or at a line end; a `\`
                // escapes the next character (a `\` before the line end continues it).
                let mut continued = false;
                loop {
                    match it.next() {
                        None => return continued,
                        Some('\\') => {
                            continued = it.next().is_none_or(|n| n == '\n');
                        }
                        Some(q) if q == c => break,
                        Some('\n') => break,
                        Some(_) => continued = false,
                    }
                }
            }
            '`' => stack.push(Open::Backtick),
            '/' if it.peek() == Some(&'/') => {
                for n in it.by_ref() {
                    if n == '\n' {
                        break;
                    }
                }
            }
            '/' if it.peek() == Some(&'*') => {
                // Block comments nest in Rhai.
                it.next();
                let mut depth = 1;
                while depth > 0 {
                    match it.next() {
                        None => return true,
                        Some('*') if it.peek() == Some(&'/') => {
                            it.next();
                            depth -= 1;
                        }
                        Some('/') if it.peek() == Some(&'*') => {
                            it.next();
                            depth += 1;
                        }
                        Some(_) => {}
                    }
                }
            }
            '(' | '[' | '{' => stack.push(Open::Bracket(c)),
            ')' | ']' | '}' => {
                let opener = match c {
                    ')' => '(',
                    ']' => '[',
                    _ => '{',
                };
                match stack.last() {
                    Some(Open::Bracket(o)) if *o == opener => {}
                    Some(Open::Interp) if c == '}' => {}
                    _ => return false,
                }
                stack.pop();
            }
            _ => {}
        }
    }
    !stack.is_empty()
}

/// Tab completion: the start of the word before `pos` in `line` and the `names` it can
/// become. After `var.` the methods of `var`'s type are offered (`methods`: by variable),
/// all of them for an empty word; after another `.` only function names, not keywords.
/// An empty word elsewhere offers nothing, so that Tab on a blank line does not list
/// everything.
pub fn complete_word(
    names: &[String],
    methods: &HashMap<String, Vec<String>>,
    line: &str,
    pos: usize,
) -> (usize, Vec<String>) {
    let before = &line[..pos];
    let start = word_start(before);
    let word = &before[start..];
    if let Some(receiver) = before[..start].strip_suffix('.') {
        let var = &receiver[word_start(receiver)..];
        if let Some(m) = methods.get(var) {
            let hits = m.iter().filter(|n| n.starts_with(word)).cloned().collect();
            return (start, hits);
        }
    }
    if word.is_empty() {
        return (pos, Vec::new());
    }
    let method = before[..start].ends_with('.');
    let hits = names
        .iter()
        .filter(|n| n.starts_with(word))
        .filter(|n| !(method && KEYWORDS.contains(&n.as_str())))
        .cloned()
        .collect();
    (start, hits)
}

/// Where the identifier that ends `text` begins.
fn word_start(text: &str) -> usize {
    text.char_indices()
        .rev()
        .take_while(|(_, c)| c.is_alphanumeric() || *c == '_')
        .last()
        .map_or(text.len(), |(i, _)| i)
}

/// The rustyline helper: completion from the session's names and its variables' methods.
struct Helper {
    names: Vec<String>,
    methods: HashMap<String, Vec<String>>,
}

impl Completer for Helper {
    type Candidate = String;

    fn complete(
        &self,
        line: &str,
        pos: usize,
        _ctx: &Context<'_>,
    ) -> rustyline::Result<(usize, Vec<String>)> {
        Ok(complete_word(&self.names, &self.methods, line, pos))
    }
}

// Lines are gathered by the loop (with a continuation prompt), not by the editor.
impl Validator for Helper {}

impl Hinter for Helper {
    type Hint = String;
}

impl Highlighter for Helper {}

impl rustyline::Helper for Helper {}

/// The history file: `$STAYRAIL_HISTORY`, else `~/.stayrail_history` (none without a home).
fn history_path() -> Option<PathBuf> {
    std::env::var_os("STAYRAIL_HISTORY")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".stayrail_history")))
}

/// SIGINT outside the line editor (while an input runs): ask the analysis to stop; a second
/// Ctrl-C before it has stopped quits, for code that never checks the flag.
/// Is an input being evaluated (so that a signal stops it rather than the session)?
static EVALUATING: AtomicBool = AtomicBool::new(false);

fn on_ctrl_c() {
    // while the editor waits for a line it takes Ctrl-C itself, so a signal that reaches
    // here then is a SIGTERM or SIGHUP: end the session
    if !EVALUATING.load(Ordering::SeqCst) {
        std::process::exit(130);
    }
    if interrupt::requested() {
        eprintln!("\nstayrail: second Ctrl-C, quitting");
        std::process::exit(130);
    }
    interrupt::request();
    eprintln!(
        "\nstopping at the next check; a transient or passage keeps what it computed (Ctrl-C again quits)"
    );
}

/// Run the REPL until the user leaves it (Ctrl-D). Files are written under `out/`.
pub fn run() -> ExitCode {
    let mut session = Session::new(ScriptEnv::new("out", Some(PathBuf::from("."))));
    // Ctrl-C in a transient or passage keeps what it computed
    interrupt::keep_partial_results(true);
    // A session holds out/ as a script run does; a second session there is warned
    // rather than refused, since it may only be used to look at results.
    let _lock = match stayrail::output::lock_folder(Path::new("out")) {
        Ok(lock) => Some(lock),
        Err(e) => {
            eprintln!("warning: {e}; files this session writes may mix with that run's");
            None
        }
    };
    // While the editor reads a line, rustyline installs its own SIGINT handler (Ctrl-C then
    // clears the line) and restores this one afterwards, so this one fires only while an
    // input is being evaluated.
    if let Err(e) = ctrlc::set_handler(on_ctrl_c) {
        eprintln!("warning: Ctrl-C will not stop a running analysis: {e}");
    }
    let config = Config::builder()
        .auto_add_history(false)
        .history_ignore_space(true)
        .completion_type(CompletionType::List)
        .build();
    let mut ed: Editor<Helper, DefaultHistory> = match Editor::with_config(config) {
        Ok(ed) => ed,
        Err(e) => {
            eprintln!("stayrail: cannot start the line editor: {e}");
            return ExitCode::FAILURE;
        }
    };
    ed.set_helper(Some(Helper {
        names: session.names(),
        methods: session.methods_of_variables(),
    }));
    // Piped input (a script fed to the REPL) does not go into the user's history.
    let interactive = std::io::stdin().is_terminal();
    let history = history_path().filter(|_| interactive);
    if let Some(h) = &history {
        // A missing history file is normal on first use.
        let _ = ed.load_history(h);
    }
    let mut history_warned = false;
    // lines in a row that were not valid UTF-8
    let mut undecodable = 0;
    if interactive {
        println!(
            "stayrail {} - files go to out/; help() lists the functions, help(\"name\") shows \
             one; Ctrl-C stops a running input; Ctrl-D quits",
            env!("CARGO_PKG_VERSION")
        );
    }
    // the lines of an input still open (a bracket, a block comment, a string)
    let mut pending = String::new();
    loop {
        let (line, at_end) = match ed.readline(prompt(&pending)) {
            Ok(line) => (line, false),
            Err(ReadlineError::Interrupted) => {
                pending.clear();
                continue;
            }
            // an input left open at the end is evaluated, for Rhai to say what is missing
            Err(ReadlineError::Eof) if pending.is_empty() => break,
            Err(ReadlineError::Eof) => (String::new(), true),
            // (the line's bytes are consumed, so reading on reads the next line)
            Err(ReadlineError::Io(e)) if e.kind() == std::io::ErrorKind::InvalidData => {
                undecodable += 1;
                eprintln!("stayrail: a line of input is not valid UTF-8; it was skipped ({e})");
                if undecodable >= MAX_UNDECODABLE {
                    eprintln!(
                        "stayrail: {MAX_UNDECODABLE} lines in a row were not valid UTF-8; is the input text?"
                    );
                    return ExitCode::FAILURE;
                }
                continue;
            }
            Err(e) => {
                eprintln!("stayrail: {e}");
                return ExitCode::FAILURE;
            }
        };
        undecodable = 0;
        let src = if pending.is_empty() {
            line
        } else {
            format!("{pending}\n{line}")
        };
        if !at_end && is_incomplete(&src) {
            pending = src;
            continue;
        }
        pending.clear();
        if src.trim().is_empty() {
            continue;
        }
        let _ = ed.add_history_entry(src.as_str());
        if let Some(h) = &history {
            if let Err(e) = ed.save_history(h) {
                if !history_warned {
                    eprintln!("warning: cannot save the history to {}: {e}", h.display());
                    history_warned = true;
                }
            }
        }
        interrupt::clear();
        EVALUATING.store(true, Ordering::SeqCst);
        let result = session.eval(&src);
        EVALUATING.store(false, Ordering::SeqCst);
        match result {
            Ok(v) => {
                if let Some(s) = session.show(&v) {
                    println!("{s}");
                }
            }
            Err(e) => eprintln!("{}", session.describe(&src, &e)),
        }
        interrupt::clear();
        if let Some(h) = ed.helper_mut() {
            h.names = session.names();
            h.methods = session.methods_of_variables();
        }
        if at_end {
            break;
        }
    }
    ExitCode::SUCCESS
}

/// The prompt: the REPL's own, or the continuation prompt while an input is open.
fn prompt(pending: &str) -> &'static str {
    if pending.is_empty() {
        "stayrail> "
    } else {
        "      ... "
    }
}

/// Lines in a row that are not valid UTF-8 after which the REPL gives up: the input is not
/// text (a binary file piped in), or the terminal sends another encoding.
const MAX_UNDECODABLE: usize = 20;

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{RwLock, RwLockReadGuard, RwLockWriteGuard};
    use std::time::Duration;

    /// Requirement: while an input is open the REPL shows a continuation prompt.
    #[test]
    fn an_open_input_gets_the_continuation_prompt() {
        assert_eq!(prompt(""), "stayrail> ");
        assert_eq!(prompt("fn f(x) {"), "      ... ");
    }

    /// The interrupt flag is process-wide: the test that raises it runs alone, the others
    /// together.
    static SERIAL: RwLock<()> = RwLock::new(());

    fn shared() -> RwLockReadGuard<'static, ()> {
        SERIAL.read().unwrap_or_else(|e| e.into_inner())
    }

    fn exclusive() -> RwLockWriteGuard<'static, ()> {
        SERIAL.write().unwrap_or_else(|e| e.into_inner())
    }

    /// Requirement: Ctrl-C during an evaluation (the handler sets the process-wide
    /// interrupt flag) stops the running input, and the session stays usable.
    #[test]
    fn an_interrupt_stops_a_running_input_and_keeps_the_scope() {
        let _alone = exclusive();
        let out = std::env::temp_dir().join(format!("stayrail-interrupt-{}", std::process::id()));
        let mut s = Session::new(ScriptEnv::new(out, None));
        assert!(s.eval("let i = 0;").unwrap().is_unit());
        let stopper = std::thread::spawn(|| {
            std::thread::sleep(Duration::from_millis(200));
            interrupt::request();
        });
        let src = "loop { i += 1; }";
        let err = s.eval(src).unwrap_err();
        stopper.join().unwrap();
        assert_eq!(s.describe(src, &err), "interrupted by the user");
        interrupt::clear();
        assert!(s.eval("i > 0").unwrap().as_bool().unwrap());
    }

    /// Requirement (issue 15 §5): after `var.` Tab offers the methods of the variable's
    /// type, all of them for an empty word, and only those.
    #[test]
    fn completion_knows_the_type_of_a_variable() {
        let _serial = shared();
        let mut s = session();
        assert!(ok(&mut s, "let m = model(); let o = #{ a: 1 }; let x = 2.5;").is_unit());
        let names = s.names();
        let methods = s.methods_of_variables();
        let complete = |line: &str| complete_word(&names, &methods, line, line.len());
        assert_eq!(
            complete("let h = m.trans"),
            (10, vec!["transient".to_string()])
        );
        let all = complete("m.").1;
        for m in ["node", "beam", "cable", "statics", "modes", "passage"] {
            assert!(all.iter().any(|n| n == m), "m. lacks {m}: {all:?}");
        }
        // a model's methods, not a map's or a history's
        assert!(!all.iter().any(|n| n == "keys" || n == "peak"), "{all:?}");
        assert!(complete("o.").1.iter().any(|n| n == "keys"));
        // an unknown receiver falls back to every function name
        assert_eq!(complete("y.kmh").1, vec!["kmh".to_string()]);
    }

    fn session() -> Session {
        let out = std::env::temp_dir().join(format!("stayrail-repl-{}", std::process::id()));
        Session::new(ScriptEnv::new(out, None))
    }

    fn ok(s: &mut Session, src: &str) -> Dynamic {
        s.eval(src)
            .unwrap_or_else(|e| panic!("{src}: {}", s.describe(src, &e)))
    }

    /// Evaluate an input that must succeed and whose value does not matter.
    fn exec(s: &mut Session, src: &str) {
        let _ = ok(s, src);
    }

    fn err(s: &mut Session, src: &str) -> String {
        match s.eval(src) {
            Ok(v) => panic!("{src} gave {v} instead of an error"),
            Err(e) => s.describe(src, &e),
        }
    }

    #[test]
    fn the_scope_is_kept_across_inputs() {
        let _serial = shared();
        let mut s = session();
        assert!(ok(&mut s, "let a = 2;").is_unit());
        assert_eq!(ok(&mut s, "a * 3").as_int().unwrap(), 6);
        exec(&mut s, "a += 1;");
        assert_eq!(ok(&mut s, "a").as_int().unwrap(), 3);
        exec(&mut s, "fn f(x) { x + 1 }");
        assert_eq!(ok(&mut s, "f(2)").as_int().unwrap(), 3);
        // Redefining a function replaces it; earlier ones stay.
        exec(&mut s, "fn g() { 10 } fn f(x) { x + 2 }");
        assert_eq!(ok(&mut s, "f(2) + g()").as_int().unwrap(), 14);
        // A statement runs once: it is not repeated by later inputs.
        exec(&mut s, "let n = 0;");
        exec(&mut s, "n += 1;");
        exec(&mut s, "let z = 0;");
        assert_eq!(ok(&mut s, "n").as_int().unwrap(), 1);
        // A failing input keeps the scope usable.
        assert_eq!(
            err(&mut s, "let q = nope();"),
            "error: Function not found: nope ()\n 1 | let q = nope();\n   |         ^"
        );
        assert_eq!(ok(&mut s, "a").as_int().unwrap(), 3);
        let names = s.names();
        for n in ["a", "f", "g", "help", "plot", "kmh", "let", "len"] {
            assert!(
                names.iter().any(|x| x == n),
                "{n} missing from completion names"
            );
        }
    }

    #[test]
    fn errors_show_the_line_and_a_caret() {
        let _serial = shared();
        let mut s = session();
        assert_eq!(
            err(&mut s, "let x = 1;\nlet y = x + nope(2);"),
            "error: Function not found: nope (i64)\n 2 | let y = x + nope(2);\n   |             ^"
        );
        assert_eq!(
            err(&mut s, "kmh(\"a\")"),
            "error: kmh: speed must be a number, got string\n 1 | kmh(\"a\")\n   | ^"
        );
        assert_eq!(
            err(&mut s, "let = 3;"),
            "error: Syntax error: Expecting name of a variable\n 1 | let = 3;\n   |     ^"
        );
        // Inside a function defined by an earlier input: that input's line is shown.
        exec(&mut s, "fn speed(v) {\n  kmh(v)\n}");
        assert_eq!(
            err(&mut s, "speed(\"fast\")"),
            "error: kmh: speed must be a number, got string\n  in fn speed, defined by an earlier input:\n 2 |   kmh(v)\n   |   ^"
        );
        // Through a native function calling back: a closure, here or defined earlier.
        assert_eq!(
            err(&mut s, "[1, \"a\"].map(|v| kmh(v))"),
            "error: kmh: speed must be a number, got string\n 1 | [1, \"a\"].map(|v| kmh(v))\n   |                  ^"
        );
        exec(&mut s, "let to_ms = |v| kmh(v);");
        assert_eq!(
            err(&mut s, "[1, \"a\"].map(to_ms)"),
            "error: kmh: speed must be a number, got string\n  in a closure defined by an earlier input:\n 1 | let to_ms = |v| kmh(v);\n   |                 ^"
        );
    }

    #[test]
    fn modules_stay_imported_and_their_errors_show_the_module_line() {
        let dir = std::env::temp_dir().join(format!("stayrail-repl-mod-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("units.rhai"), "fn speed(v) {\n    kmh(v)\n}\n").unwrap();
        let _serial = shared();
        let mut s = Session::new(ScriptEnv::new(dir.join("out"), Some(dir.clone())));
        let e = err(&mut s, "import \"units\" as u; u::speed(\"x\")");
        assert_eq!(
            e,
            format!(
                "error: kmh: speed must be a number, got string\n  in module {}:\n 2 |     kmh(v)\n   |     ^",
                dir.join("units.rhai").display()
            )
        );
        exec(&mut s, "import \"units\" as w;");
        assert_eq!(ok(&mut s, "w::speed(36)").as_float().unwrap(), 10.0);
        assert_eq!(
            imports("import \"a/b\" as ab; 1\n  import \"c\" as c1\nimport \"d\" asx;\nlet i = 1;"),
            vec![
                ("a/b".to_string(), "ab".to_string()),
                ("c".to_string(), "c1".to_string())
            ]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_validator_ignores_brackets_in_strings_and_comments() {
        for complete in [
            "let a = 1;",
            "let s = \"(\";",
            "let s = \"a\\\"(\";",
            "let c = '(';",
            "let c = '\\'';",
            "1 // (",
            "/* { */ 1",
            "/* /* { */ */ 1",
            "fn f(x) {\n  x + 1\n}",
            "let m = #{ a: [1, 2], b: \"}\" };",
            "`a ${ #{a: 1}.a } b`",
            ")",
            "(]",
            "",
        ] {
            assert!(!is_incomplete(complete), "{complete:?} taken as incomplete");
        }
        for incomplete in [
            "fn f(x) {",
            "[1, 2",
            "plot(#{ file: \"a.png\",",
            "let s = \")\"; (",
            "/* {",
            "/* /* */",
            "`a ${ [1, 2",
            "`open back-tick string",
            "let s = \"continued \\",
        ] {
            assert!(
                is_incomplete(incomplete),
                "{incomplete:?} taken as complete"
            );
        }
    }

    #[test]
    fn completion_offers_functions_keywords_and_methods() {
        let _serial = shared();
        let s = session();
        let names = s.names();
        assert_eq!(
            complete_word(&names, &HashMap::new(), "hel", 3),
            (0, vec!["help".to_string()])
        );
        assert_eq!(
            complete_word(&names, &HashMap::new(), "let v = 36.km", 13),
            (11, vec!["kmh".to_string()])
        );
        assert_eq!(
            complete_word(&names, &HashMap::new(), "whi", 3).1,
            vec!["while".to_string()]
        );
        // After a dot, keywords are not methods.
        assert!(complete_word(&names, &HashMap::new(), "x.whi", 5)
            .1
            .is_empty());
        assert!(complete_word(&names, &HashMap::new(), "let a = ", 8)
            .1
            .is_empty());
        // The cursor may be inside the line.
        assert_eq!(
            complete_word(&names, &HashMap::new(), "km(1)", 2),
            (0, vec!["kmh".to_string()])
        );
    }

    #[test]
    fn values_are_shown_as_print_shows_them() {
        let _serial = shared();
        let mut s = session();
        let show = |s: &mut Session, src: &str| {
            let v = ok(s, src);
            s.show(&v)
        };
        assert_eq!(show(&mut s, "let a = 1;"), None);
        assert_eq!(show(&mut s, "\"a\\nb\""), Some("a\nb".into()));
        assert_eq!(show(&mut s, "3"), Some("3".into()));
        assert_eq!(show(&mut s, "kmh(36)"), Some("10.0".into()));
        assert_eq!(show(&mut s, "[1, \"x\"]"), Some("[1, \"x\"]".into()));
    }
}
