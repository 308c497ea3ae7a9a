//! A property-based fuzzer of the script API (issue 16 §6), shared by the test suite (a
//! small fixed budget, `tests/fuzz.rs`) and the bench command (`cargo bench --bench fuzz --
//! CALLS [SEED]`).
//!
//! Every registered function is called, by its signature as the engine reports it, with
//! arguments drawn from a seeded generator: NaN, infinities, huge, negative and zero
//! numbers, texts that name folders or leave the output folder, empty and nested arrays,
//! maps of known option keys (read from the function reference) with such values and of
//! unknown keys, values of the wrong type, and the objects a small script makes (a model
//! with beams and a cable, its statics, modes, a history, a train, a passage, a track, ...).
//! The property: each call gives a value or a clean script error, never a panic, and no
//! file it writes holds a NaN.

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rhai::{Engine, Scope};
use stayrail::script::{create_engine, ScriptEnv};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The objects every call may use, one per script type (the variable's name after `=>`).
const PRELUDE: &str = r#"
import "vehicles" as lib;
let m = model();
let mat = material(#{ e: 3.4e10, rho: 2500 });
let sec = section(#{ a: 4.0, iy: 2.0, iz: 8.0, j: 3.0 });
let n = [];
for i in 0..=10 { n.push(m.node(i * 2.0, 0, 0)); }
for i in 0..10 { m.beam(n[i], n[i + 1], mat, sec); }
m.fix(n[0], "x y z rx");
m.fix(n[10], "y z");
let top = m.node(10.0, 0.0, 8.0);
m.fix(top, "all");
let cb = m.cable(top, n[5], #{ e: 1.95e11, area: 0.001, tension: 1.0e5, segments: 4 });
m.gravity(9.81);
let st = m.statics();
let md = m.modes(2);
let tl = axle_loads(#{ loads: [1.0e5, 1.0e5], offsets: [0.0, 2.5] });
let h = m.transient(#{ dt: 0.01, duration: 0.05, moving: #{ loads: tl, path: n, speed: 20.0 },
                       record: #{ nodes: [n[5]], cables: [cb] } });
let veh = lib::hs_car();
let tr = train([veh]);
let irr = irregularity(#{ spectrum: "fra5", seed: 1, length: 200.0 });
let wp = wheel_profile("lm");
let rp = rail_profile("chn60");
let rr = tr.run(#{ speed: 20.0, distance: 1.0, dt: 0.002 });
let p = m.passage(tr, #{ rails: [n, n], speed: 30.0, dt: 0.002, duration: 0.02,
                         record: #{ nodes: [n[5]] } });
let tb = sweep([1, 2], |x| x * 2);
let m2 = model();
let d = [];
for i in 0..=4 { d.push(m2.node(i * 6.0, 0, 0)); }
for i in 0..4 { m2.beam(d[i], d[i + 1], mat, sec); }
m2.fix(d[0], "x y z rx");
m2.fix(d[4], "y z rx");
let trk = m2.track(#{ deck: d, approach: 3.0 });
"#;

/// Script type → the prelude's variable of that type.
const OBJECTS: &[(&str, &str)] = &[
    ("Model", "m"),
    ("Material", "mat"),
    ("Section", "sec"),
    ("Statics", "st"),
    ("Modes", "md"),
    ("AxleLoads", "tl"),
    ("History", "h"),
    ("Vehicle", "veh"),
    ("Train", "tr"),
    ("Irregularity", "irr"),
    ("WheelProfile", "wp"),
    ("RailProfile", "rp"),
    ("RunResults", "rr"),
    ("Passage", "p"),
    ("Table", "tb"),
    ("Track", "trk"),
];

/// Functions left out: `arg` reads the command line, and is covered by its own tests.
const SKIP: &[&str] = &["arg"];

/// One registered function: its name and its parameters' types, the first taken by
/// reference (`&mut T`) when it is a method.
#[derive(Debug, Clone)]
struct Signature {
    name: String,
    params: Vec<String>,
    method: bool,
}

fn signatures(engine: &Engine) -> Vec<Signature> {
    let mut out = Vec::new();
    for s in engine.gen_fn_signatures(false) {
        let Some((name, rest)) = s.split_once('(') else {
            continue;
        };
        let Some((params, _)) = rest.split_once(") -> ") else {
            continue;
        };
        if SKIP.contains(&name) {
            continue;
        }
        let params: Vec<String> = if params.is_empty() {
            Vec::new()
        } else {
            params
                .split(", ")
                .map(|p| p.trim_start_matches("_: ").to_string())
                .collect()
        };
        let method = params.first().is_some_and(|p| p.starts_with("&mut "));
        let params = params
            .into_iter()
            .map(|p| p.trim_start_matches("&mut ").to_string())
            .collect();
        out.push(Signature {
            name: name.to_string(),
            params,
            method,
        });
    }
    out.sort_by(|a, b| (&a.name, &a.params).cmp(&(&b.name, &b.params)));
    out
}

/// Option keys the reference names (`#{ a, b, c }` in the signatures).
fn option_keys() -> Vec<String> {
    let (_, docs) = create_engine(ScriptEnv::new(std::env::temp_dir(), None));
    let mut keys = BTreeSet::new();
    for d in docs.iter() {
        let mut s = d.signature;
        while let Some(i) = s.find("#{") {
            let rest = &s[i + 2..];
            let end = rest.find('}').unwrap_or(rest.len());
            for k in rest[..end].split(',') {
                let k = k.trim().trim_start_matches("...");
                if !k.is_empty() && k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                    keys.insert(k.to_string());
                }
            }
            s = &rest[end..];
        }
    }
    keys.into_iter().collect()
}

/// The generator of argument texts.
struct Gen {
    rng: ChaCha8Rng,
    keys: Vec<String>,
}

impl Gen {
    fn below(&mut self, n: usize) -> usize {
        (self.rng.next_u64() % n as u64) as usize
    }

    fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
        xs[self.below(xs.len())]
    }

    fn number(&mut self) -> String {
        self.pick(&[
            "0",
            "1",
            "-1",
            "2",
            "5",
            "0.0",
            "1.0",
            "-1.0",
            "0.5",
            "1e-12",
            "1e12",
            "1e300",
            "-1e300",
            "9223372036854775807",
            "-9223372036854775807",
            "parse_float(\"NaN\")",
            "parse_float(\"inf\")",
            "parse_float(\"-inf\")",
            "n[5]",
            "cb",
            "1000000",
        ])
        .to_string()
    }

    fn text(&mut self) -> String {
        self.pick(&[
            "\"\"",
            "\".\"",
            "\"..\"",
            "\"../escape.csv\"",
            "\"/abs.csv\"",
            "\"dir/\"",
            "\"a.csv\"",
            "\"a.png\"",
            "\"uz\"",
            "\"ux\"",
            "\"all\"",
            "\"x y z\"",
            "\"vertical\"",
            "\"lateral\"",
            "\"left\"",
            "\"global\"",
            "\"fra5\"",
            "\"mecs\"",
            "\"lm\"",
            "\"points\"",
            "\"Q/P\"",
            "\"nonsense\"",
            "\"x\".pad(5000, \"x\")",
        ])
        .to_string()
    }

    fn array(&mut self, depth: usize) -> String {
        match self.below(6) {
            0 => "[]".into(),
            1 => "n".into(),
            2 => "[n, n]".into(),
            3 => "[0.0, 1.0, 2.0]".into(),
            4 => "[veh, veh]".into(),
            _ => {
                let k = self.below(4);
                let items: Vec<String> = (0..k).map(|_| self.value(depth + 1)).collect();
                format!("[{}]", items.join(", "))
            }
        }
    }

    fn map(&mut self, depth: usize) -> String {
        let k = self.below(5);
        let mut items = Vec::new();
        for _ in 0..k {
            let key = if self.below(8) == 0 {
                "not_a_key".to_string()
            } else {
                let k = self.below(self.keys.len());
                self.keys[k].clone()
            };
            items.push(format!("{key}: {}", self.value(depth + 1)));
        }
        format!("#{{ {} }}", items.join(", "))
    }

    fn object(&mut self) -> String {
        OBJECTS[self.below(OBJECTS.len())].1.to_string()
    }

    /// Any value.
    fn value(&mut self, depth: usize) -> String {
        let kinds = if depth > 2 { 4 } else { 7 };
        match self.below(kinds) {
            0 => self.number(),
            1 => self.text(),
            2 => self.pick(&["true", "false", "()"]).to_string(),
            3 => self.object(),
            4 => self.array(depth),
            5 => self.map(depth),
            _ => "|x| x".to_string(),
        }
    }

    /// A value for a parameter of type `ty`: mostly of that type, sometimes any value.
    fn arg(&mut self, ty: &str) -> String {
        if self.below(10) == 0 {
            return self.value(0);
        }
        match ty {
            "map" => self.map(0),
            "string" | "&str" | "ImmutableString" => self.text(),
            "array" => self.array(0),
            "i64" | "f64" | "INT" | "FLOAT" => self.number(),
            "bool" => self.pick(&["true", "false"]).to_string(),
            "Fn" => self
                .pick(&["|x| x", "|x| #{ v: x }", "|x| throw \"no\""])
                .to_string(),
            t => match OBJECTS.iter().find(|(n, _)| *n == t) {
                Some((_, v)) => v.to_string(),
                None => self.value(0),
            },
        }
    }

    /// A call of `s`, as script text.
    fn call(&mut self, s: &Signature) -> String {
        let mut args: Vec<String> = s.params.iter().map(|t| self.arg(t)).collect();
        if s.method {
            let this = args.remove(0);
            let this = if this.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                this
            } else {
                format!("({this})")
            };
            format!("{this}.{}({});", s.name, args.join(", "))
        } else {
            format!("{}({});", s.name, args.join(", "))
        }
    }
}

/// A call that broke the property.
#[derive(Debug)]
pub struct Finding {
    /// The script text of the call.
    pub call: String,
    /// What went wrong: the panic's message, or the file with a NaN.
    pub what: String,
}

/// What a fuzzing run did.
#[derive(Debug, Default)]
pub struct Report {
    /// Calls made.
    pub calls: usize,
    /// Calls that returned a value.
    pub values: usize,
    /// Calls that gave a script error.
    pub errors: usize,
    /// Distinct functions (name and parameter types) called.
    pub functions: usize,
    /// Calls that panicked or wrote a NaN.
    pub findings: Vec<Finding>,
    /// The slowest call and its time.
    pub slowest: (String, Duration),
}

/// The documented examples (one complete script each), to mutate.
fn examples() -> Vec<String> {
    let (_, docs) = create_engine(ScriptEnv::new(std::env::temp_dir(), None));
    docs.iter().map(|d| d.example.to_string()).collect()
}

/// `src` with one to three of its number and text literals replaced by drawn values, or a
/// drawn key added to one of its maps.
fn mutate(src: &str, gen: &mut Gen) -> String {
    // the literals: (start, end) of each number and each "text"
    let b = src.as_bytes();
    let mut spots = Vec::new();
    let mut maps = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c == b'"' {
            let mut j = i + 1;
            while j < b.len() && b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            spots.push((i, (j + 1).min(b.len()), false));
            i = j + 1;
        } else if c == b'#' && b.get(i + 1) == Some(&b'{') {
            maps.push(i + 2);
            i += 2;
        } else if c.is_ascii_digit()
            && (i == 0
                || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b'.'))
        {
            let mut j = i;
            while j < b.len()
                && (b[j].is_ascii_digit()
                    || b[j] == b'.'
                    || b[j] == b'e'
                    || ((b[j] == b'-' || b[j] == b'+') && b[j - 1] == b'e'))
            {
                j += 1;
            }
            // a range `0..10` is two numbers
            let lit = &src[i..j];
            let j = match lit.find("..") {
                Some(k) => i + k,
                None => j,
            };
            spots.push((i, j, true));
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    let mut edits: Vec<(usize, usize, String)> = Vec::new();
    if !maps.is_empty() && (spots.is_empty() || gen.below(4) == 0) {
        let at = maps[gen.below(maps.len())];
        let k = gen.below(gen.keys.len());
        let key = gen.keys[k].clone();
        edits.push((at, at, format!(" {key}: {},", gen.value(1))));
    } else if !spots.is_empty() {
        for _ in 0..1 + gen.below(3) {
            let (a, z, num) = spots[gen.below(spots.len())];
            if edits.iter().any(|e| e.0 == a) {
                continue;
            }
            let v = match gen.below(4) {
                0 => gen.value(1),
                _ if num => gen.number(),
                _ => gen.text(),
            };
            edits.push((a, z, v));
        }
    }
    edits.sort_by_key(|e| std::cmp::Reverse(e.0));
    let mut out = src.to_string();
    for (a, z, v) in edits {
        out.replace_range(a..z, &v);
    }
    out
}

/// Run `count` mutated documented examples drawn with `seed`, each in a fresh engine,
/// writing into `out` (emptied first).
pub fn run_examples(count: usize, seed: u64, out: &Path) -> Report {
    let engine = quiet_engine(out);
    let ex = examples();
    let mut gen = Gen {
        rng: ChaCha8Rng::seed_from_u64(seed),
        keys: option_keys(),
    };
    let mut report = Report::default();
    let mut used = BTreeSet::new();
    let guard = Guard::new();
    for _ in 0..count {
        let k = gen.below(ex.len());
        used.insert(k);
        let src = mutate(&ex[k], &mut gen);
        report.case(&guard, &src, || engine.run(&src));
        report.nan_files(out, &src, "");
    }
    report.functions = used.len();
    report
}

impl Report {
    /// One line of what was run, `cases` naming them ("calls of 138 functions").
    pub fn summary(&self, cases: &str) -> String {
        format!(
            "{} {cases}: {} values, {} errors, {} findings; slowest {:.2} s: {}",
            self.calls,
            self.values,
            self.errors,
            self.findings.len(),
            self.slowest.1.as_secs_f64(),
            self.slowest.0
        )
    }

    /// The findings, each its case and on the next line what went wrong.
    pub fn listed(&self) -> String {
        self.findings
            .iter()
            .map(|f| format!("{}\n    {}\n", f.call, f.what))
            .collect()
    }

    /// Run one case, `code`, as `run` under `guard`'s watchdog, and count its outcome.
    fn case(
        &mut self,
        guard: &Guard,
        code: &str,
        run: impl FnOnce() -> Result<(), Box<rhai::EvalAltResult>>,
    ) {
        log(code);
        let t0 = Instant::now();
        guard.watchdog.start();
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(run));
        guard.watchdog.stop();
        let took = t0.elapsed();
        if took > self.slowest.1 {
            self.slowest = (code.to_string(), took);
        }
        self.tally(code, result);
    }

    /// A finding for each file under `out` that holds a NaN, blamed on `code` (`by` says
    /// what else may have written it); the file is removed.
    fn nan_files(&mut self, out: &Path, code: &str, by: &str) {
        for f in files_with_nan(out) {
            self.findings.push(Finding {
                call: code.to_string(),
                what: format!("{} holds a NaN{by}", f.display()),
            });
            let _ = std::fs::remove_file(f);
        }
    }

    /// Count one outcome; a panic is a finding.
    fn tally(
        &mut self,
        code: &str,
        result: std::thread::Result<Result<(), Box<rhai::EvalAltResult>>>,
    ) {
        self.calls += 1;
        match result {
            Ok(Ok(())) => self.values += 1,
            Ok(Err(_)) => self.errors += 1,
            Err(payload) => {
                let what = payload
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "a panic".into());
                self.findings.push(Finding {
                    call: code.to_string(),
                    what: format!("panic: {what}"),
                });
            }
        }
    }
}

/// One fuzz run at a time in a process: the panic hook and the interrupt flag the watchdog
/// sets are the process's, so a second run's watchdog would stop (or clear) the first run's cases.
static ONE_RUN: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Longest a case may run: a valid but long analysis (a million metres of track) is stopped
/// by the interrupt flag, as Ctrl-C would, and counts as an error, not a hang.
const CASE_SECONDS: u64 = 5;

/// A watchdog that requests an interrupt when the case under way has run longer than
/// [`CASE_SECONDS`]; [`Watchdog::start`] marks a case's start.
struct Watchdog {
    started: std::sync::Arc<std::sync::atomic::AtomicU64>,
    epoch: Instant,
}

impl Watchdog {
    fn new() -> Self {
        use std::sync::atomic::Ordering;
        let started = std::sync::Arc::new(std::sync::atomic::AtomicU64::new(u64::MAX));
        let epoch = Instant::now();
        // the thread holds a weak handle and ends with the watchdog
        let s = std::sync::Arc::downgrade(&started);
        std::thread::spawn(move || loop {
            std::thread::sleep(Duration::from_millis(200));
            let Some(s) = s.upgrade() else { return };
            let at = s.load(Ordering::SeqCst);
            if at != u64::MAX && epoch.elapsed().as_millis() as u64 > at + 1000 * CASE_SECONDS {
                stayrail::interrupt::request();
            }
        });
        Watchdog { started, epoch }
    }

    /// A case starts now.
    fn start(&self) {
        stayrail::interrupt::clear();
        self.started.store(
            self.epoch.elapsed().as_millis() as u64,
            std::sync::atomic::Ordering::SeqCst,
        );
    }

    /// No case is under way.
    fn stop(&self) {
        self.started
            .store(u64::MAX, std::sync::atomic::Ordering::SeqCst);
        stayrail::interrupt::clear();
    }
}

/// Write `case` to the file `STAYRAIL_FUZZ_LOG` names, if any, before it runs: the case
/// that kills the process (an abort, the out-of-memory killer) is the file's text then.
fn log(case: &str) {
    if let Some(f) = std::env::var_os("STAYRAIL_FUZZ_LOG") {
        let _ = std::fs::write(f, case);
    }
}

/// Files under `dir` whose text holds a NaN (CSV, JSON, Markdown, text).
fn files_with_nan(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return out;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(files_with_nan(&p));
        } else if p
            .extension()
            .is_some_and(|x| ["csv", "json", "md", "txt"].contains(&x.to_string_lossy().as_ref()))
        {
            if let Ok(t) = std::fs::read_to_string(&p) {
                if t.contains("NaN") || t.contains("nan,") || t.contains("inf,") {
                    out.push(p);
                }
            }
        }
    }
    out
}

/// Make `calls` calls drawn with `seed`, writing into `out` (emptied first).
pub fn run(calls: usize, seed: u64, out: &Path) -> Report {
    let engine = quiet_engine(out);
    let ast = engine.compile(PRELUDE).expect("the prelude compiles");
    let mut base = Scope::new();
    engine
        .run_ast_with_scope(&mut base, &ast)
        .expect("the prelude runs");
    let sigs = signatures(&engine);
    let mut gen = Gen {
        rng: ChaCha8Rng::seed_from_u64(seed),
        keys: option_keys(),
    };
    let mut report = Report::default();
    let mut called = BTreeSet::new();
    let guard = Guard::new();
    for i in 0..calls {
        let s = &sigs[gen.below(sigs.len())];
        called.insert(format!("{}{:?}", s.name, s.params));
        let code = gen.call(s);
        log(&code);
        // every call starts from the prelude's objects (the model handles are shared, so a
        // call that adds to the model adds for the calls after it, as in a session)
        let mut scope = base.clone();
        report.case(&guard, &code, || engine.run_with_scope(&mut scope, &code));
        if i % 50 == 49 || i + 1 == calls {
            report.nan_files(
                out,
                &code,
                " (written by this or one of the 50 calls before)",
            );
        }
    }
    report.functions = called.len();
    report
}

/// An engine writing into `out` (emptied first) that prints nothing, with a limit on
/// operations, so that a runaway call is stopped by the script limits, not left to run.
fn quiet_engine(out: &Path) -> Engine {
    let _ = std::fs::remove_dir_all(out);
    std::fs::create_dir_all(out).unwrap();
    let mut env = ScriptEnv::new(out, None);
    env.limits.operations = 2_000_000;
    let (mut engine, _) = create_engine(env);
    engine.on_print(|_| {});
    engine.on_debug(|_, _, _| {});
    engine
}

/// A panic hook, as `std::panic::take_hook` gives it.
type PanicHook = Box<dyn Fn(&std::panic::PanicHookInfo<'_>) + Sync + Send + 'static>;

/// What a fuzz run holds while it runs: the process's one-run lock, a silent panic hook
/// (the previous one is put back when the run ends) and the watchdog.
struct Guard {
    _one_at_a_time: std::sync::MutexGuard<'static, ()>,
    hook: Option<PanicHook>,
    watchdog: Watchdog,
}

impl Guard {
    fn new() -> Self {
        let one = ONE_RUN.lock().unwrap_or_else(|e| e.into_inner());
        let hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        Guard {
            _one_at_a_time: one,
            hook: Some(hook),
            watchdog: Watchdog::new(),
        }
    }
}

impl Drop for Guard {
    fn drop(&mut self) {
        if let Some(h) = self.hook.take() {
            std::panic::set_hook(h);
        }
    }
}
