//! The `stayrail` binary as a user meets it: `run` with good and bad scripts, `doc`, and the
//! REPL fed from a pipe.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};

/// A fresh, empty folder for one test.
fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stayrail-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Run `stayrail ARGS` in `dir`, with `stdin` piped in.
fn stayrail(dir: &Path, args: &[&str], stdin: &str) -> Output {
    stayrail_env(dir, args, stdin, &[])
}

/// As [`stayrail`], with the environment variables `env` set.
fn stayrail_env(dir: &Path, args: &[&str], stdin: &str, env: &[(&str, &str)]) -> Output {
    stayrail_bytes(dir, args, stdin.as_bytes(), env)
}

/// As [`stayrail_env`], with any bytes piped in.
fn stayrail_bytes(dir: &Path, args: &[&str], stdin: &[u8], env: &[(&str, &str)]) -> Output {
    let mut child = spawn(dir, args, env);
    child.stdin.take().unwrap().write_all(stdin).unwrap();
    child.wait_with_output().unwrap()
}

/// Start `stayrail ARGS` in `dir` with the environment variables `env` set and its
/// stdin, stdout and stderr piped.
fn spawn(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_stayrail"))
        .args(args)
        .envs(env.iter().copied())
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Send `signal` (`-TERM`, `-INT`, `-KILL`) to `child`.
fn kill(signal: &str, child: &Child) {
    let pid = child.id().to_string();
    assert!(Command::new("kill")
        .args([signal, &pid])
        .status()
        .unwrap()
        .success());
}

fn text(b: &[u8]) -> String {
    String::from_utf8(b.to_vec()).unwrap()
}

#[test]
fn a_failing_script_reports_file_line_and_column() {
    let dir = scratch("bad");
    std::fs::write(dir.join("bad.rhai"), "let a = 1;\nlet v = kmh(\"fast\");\n").unwrap();
    let out = stayrail(&dir, &["run", "bad.rhai"], "");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "bad.rhai:2:9: kmh: speed must be a number, got string\n"
    );
    std::fs::write(dir.join("syntax.rhai"), "let x = 1;\n  let = 2;\n").unwrap();
    let out = stayrail(&dir, &["run", "syntax.rhai"], "");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "syntax.rhai:2:7: Syntax error: Expecting name of a variable\n"
    );
    let out = stayrail(&dir, &["run", "missing.rhai"], "");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "missing.rhai: No such file or directory (os error 2)\n"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_error_inside_an_imported_module_is_located_in_the_module_file() {
    let dir = scratch("module");
    std::fs::write(dir.join("units.rhai"), "fn speed(v) {\n    kmh(v)\n}\n").unwrap();
    std::fs::write(dir.join("broken.rhai"), "let x = 1;\nlet = 2;\n").unwrap();
    std::fs::write(
        dir.join("main.rhai"),
        "import \"units\" as u;\nlet v = u::speed(\"fast\");\n",
    )
    .unwrap();
    std::fs::write(dir.join("main2.rhai"), "import \"broken\" as b;\n").unwrap();
    let out = stayrail(&dir, &["run", "main.rhai"], "");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "units.rhai:2:5: kmh: speed must be a number, got string\n"
    );
    let out = stayrail(&dir, &["run", "main2.rhai"], "");
    assert_eq!(
        text(&out.stderr),
        "broken.rhai:2:5: Syntax error: Expecting name of a variable\n"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_good_script_writes_its_plot_into_the_out_folder() {
    let dir = scratch("good");
    std::fs::write(
        dir.join("good.rhai"),
        r##"let v = [];
for k in [0, 60, 120, 180] { v.push(kmh(k)); }
print(`v = ${v[2]}`);
plot(#{ file: "plots/speed.png", title: "Speed", x_label: "km/h", y_label: "m/s",
        series: [#{ name: "v", x: [0, 60, 120, 180], y: v }] });
save_text("report.md", "# Speeds\n\n| km/h | m/s |\n|---|---|\n| 120 | " + v[2] + " |\n");
"##,
    )
    .unwrap();
    let out = stayrail(&dir, &["run", "good.rhai", "--out", "results"], "");
    assert_eq!(text(&out.stderr), "");
    assert!(out.status.success());
    assert_eq!(text(&out.stdout), "v = 33.333333333333336\n");
    assert_eq!(
        std::fs::read_to_string(dir.join("results/report.md")).unwrap(),
        "# Speeds\n\n| km/h | m/s |\n|---|---|\n| 120 | 33.333333333333336 |\n"
    );
    let png = std::fs::read(dir.join("results/plots/speed.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // Default size 1200 x 800, from the IHDR chunk.
    assert_eq!(&png[16..24], &[0, 0, 4, 176, 0, 0, 3, 32]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn doc_prints_every_function_with_its_example() {
    let dir = scratch("doc");
    let out = stayrail(&dir, &["doc"], "");
    assert!(out.status.success());
    let doc = text(&out.stdout);
    assert!(doc.contains("## kmh(v) -> m/s\n\nConvert a speed in km/h to m/s"));
    assert!(doc.contains("```rhai\nlet v = kmh(120);"));
    // and the stdlib's functions with their options
    assert!(doc.contains("## bridges::drcb(o)\n\n```text\ndrcb(#{ cables, track, approach, element }): the Dongting Lake"), "{doc}");
    assert!(doc.contains("## vehicles::c80()"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_repl_keeps_its_scope_and_reports_errors_with_a_caret() {
    let dir = scratch("repl");
    let input = "let a = 2;\na * 3\nfn f(x) {\n  let s = \"}\";\n  x + 1\n}\nf(a)\nlet b = f(nope);\nhelp(\"kmh\")\n";
    let out = stayrail(&dir, &[], input);
    assert!(out.status.success());
    let stdout = text(&out.stdout);
    assert!(stdout.starts_with("6\n3\nkmh(v) -> m/s\n"), "{stdout}");
    assert_eq!(
        text(&out.stderr),
        "error: Variable not found: nope\n 1 | let b = f(nope);\n   |           ^\n"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Requirement: an input still open when the input ends is evaluated, so that Rhai says
/// what is missing, and the REPL ends instead of waiting.
#[test]
fn the_repl_reports_an_input_left_open_at_the_end() {
    let dir = scratch("repl-open");
    let out = stayrail(&dir, &[], "let a = 1;\nprint(a);\nlet b = [1,\n2,\n");
    let stderr = text(&out.stderr);
    assert_eq!(text(&out.stdout), "1\n");
    assert_eq!(
        stderr,
        "error: Syntax error: Expecting ']' to end this array literal\n"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Requirement: off a terminal (a batch job's log) a long run still shows how far it is:
/// a progress line at the interval `STAYRAIL_PROGRESS_SECONDS` asks for (0: every step).
#[test]
fn a_batch_run_logs_its_progress() {
    let dir = scratch("progress");
    std::fs::write(
        dir.join("sdof.rhai"),
        r#"let m = model();
let a = m.node(0, 0, 0);
let b = m.node(0, 0, 1);
m.fix(a, "all");
m.mass(b, 1000.0);
m.spring(a, b, #{ kx: 4e5, ky: 4e5, kz: 4e5 });
m.fix(b, "x y");
let h = m.transient(#{ dt: 0.01, duration: 0.05 });
"#,
    )
    .unwrap();
    let out = stayrail_env(
        &dir,
        &["run", "sdof.rhai"],
        "",
        &[("STAYRAIL_PROGRESS_SECONDS", "0")],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("t = ")).collect();
    assert_eq!(lines.len(), 5, "{err}");
    assert!(lines[4].starts_with("t = 0.050 / 0.050 s"), "{err}");
    assert!(!err.contains('\r'), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Requirement: `--set key=value` reaches the script's `arg(key, default)` with the
/// default's type; a value of the wrong type and a missing required argument are errors
/// naming the key; a `--set` the script never reads is warned about.
#[test]
fn script_arguments_reach_the_script() {
    let dir = scratch("args");
    std::fs::write(
        dir.join("a.rhai"),
        "let v = arg(\"speed\", 80.0);\nlet k = arg(\"cables\", \"mecs\");\nprint(`${v + 1.0} ${k}`);\n",
    )
    .unwrap();
    let out = stayrail(
        &dir,
        &[
            "run",
            "a.rhai",
            "--set",
            "speed=120",
            "--set",
            "cables=oecs",
        ],
        "",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout), "121.0 oecs\n");
    assert_eq!(text(&out.stderr), "");
    let out = stayrail(&dir, &["run", "a.rhai"], "");
    assert_eq!(text(&out.stdout), "81.0 mecs\n");
    let out = stayrail(&dir, &["run", "a.rhai", "--set", "sped=120"], "");
    assert!(out.status.success());
    assert_eq!(
        text(&out.stderr),
        "warning: the script never read --set sped (arg(\"key\", default) reads one)\n"
    );
    let out = stayrail(&dir, &["run", "a.rhai", "--set", "speed=fast"], "");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "a.rhai:1:9: arg: --set speed=fast is not a number (the script's default for 'speed' is 80.0)\n"
    );
    std::fs::write(dir.join("b.rhai"), "let n = arg(\"case\");\n").unwrap();
    let out = stayrail(&dir, &["run", "b.rhai"], "");
    assert_eq!(
        text(&out.stderr),
        "b.rhai:1:9: arg: the script needs --set case=VALUE\n"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_second_run_keeps_the_first_runs_default_named_records() {
    // Requirement: default record names never overwrite an earlier run's results
    // silently: a script run twice into one output folder leaves the first run's
    // transient_1.csv as it was and writes its records under the next free number.
    let dir = scratch("numbering");
    let src = r#"let m = model();
        let a = m.node(0, 0, 0); let b = m.node(1, 0, 0);
        m.spring(a, b, #{ kx: 1e6, ky: 1e6, kz: 1e6 });
        m.mass(b, 10.0); m.fix(a, "all");
        m.load(b, [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]);
        let h = m.transient(#{ dt: 0.01, duration: 0.05, record: #{ nodes: [b] } });
        print(h.time().len());"#;
    std::fs::write(dir.join("run.rhai"), src).unwrap();
    let first = stayrail(&dir, &["run", "run.rhai"], "");
    assert_eq!(first.status.code(), Some(0), "{}", text(&first.stderr));
    let kept = std::fs::read(dir.join("out/transient_1.csv")).unwrap();
    std::fs::write(dir.join("out/transient_1.csv"), b"the first run's records").unwrap();
    let second = stayrail(&dir, &["run", "run.rhai"], "");
    assert_eq!(second.status.code(), Some(0), "{}", text(&second.stderr));
    let read = |f: &str| String::from_utf8(std::fs::read(dir.join("out").join(f)).unwrap());
    assert_eq!(read("transient_1.csv").unwrap(), "the first run's records");
    assert_eq!(
        read("transient_2.csv").unwrap(),
        String::from_utf8(kept).unwrap()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn unfinished_files_of_ended_runs_are_reported() {
    // Requirement: a run reports the temporary files that runs killed before they finished
    // left in its output folder (their results are incomplete), and leaves them there; a
    // finished file is not reported.
    let dir = scratch("stale");
    std::fs::create_dir_all(dir.join("out")).unwrap();
    // process ids beyond any system's limit, so never a running process
    std::fs::write(dir.join("out/.passage_3.csv.999999999.partial"), "t,n1\n0,").unwrap();
    std::fs::write(dir.join("out/.old.csv.partial"), "t\n").unwrap();
    std::fs::write(dir.join("out/done.csv"), "t\n0\n").unwrap();
    std::fs::write(dir.join("ok.rhai"), "print(1);").unwrap();
    let out = stayrail(&dir, &["run", "ok.rhai"], "");
    assert_eq!(out.status.code(), Some(0));
    let expect = if Path::new("/proc/self").exists() {
        "warning: out/.old.csv.partial: unfinished output of an earlier run, which ended before \
         writing it whole; its results are incomplete (delete the file)\n\
         warning: out/.passage_3.csv.999999999.partial: unfinished output of process 999999999, \
         which ended before writing it whole; its results are incomplete (delete the file)\n"
    } else {
        "warning: out/.old.csv.partial: unfinished output of an earlier run, which ended before \
         writing it whole; its results are incomplete (delete the file)\n"
    };
    assert_eq!(text(&out.stderr), expect);
    assert!(dir.join("out/.old.csv.partial").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_second_run_into_a_folder_in_use_is_refused() {
    // Requirement: two runs never stream into one output folder: while one run (here a
    // REPL session, which holds out/ for as long as it is open) uses the folder, a script
    // run into it is refused with a message naming the holder and the remedy, and once
    // the holder has ended the same run goes through.
    let dir = scratch("lock");
    std::fs::write(dir.join("ok.rhai"), "print(1);").unwrap();
    let mut holder = spawn(&dir, &[], &[]);
    let pid = holder.id().to_string();
    // the lock file names its holder once the lock is taken
    let lock = dir.join("out/.stayrail.lock");
    for _ in 0..200 {
        if std::fs::read_to_string(&lock).is_ok_and(|s| s == pid) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(25));
    }
    let refused = stayrail(&dir, &["run", "ok.rhai"], "");
    assert_eq!(refused.status.code(), Some(1));
    assert_eq!(
        text(&refused.stderr),
        format!(
            "ok.rhai: output folder out is in use by another stayrail run (process {pid}); \
             give this run a folder of its own with --out DIR, or wait for that run to end\n"
        )
    );
    assert_eq!(text(&refused.stdout), "");
    drop(holder.stdin.take());
    assert!(holder.wait().unwrap().success());
    let after = stayrail(&dir, &["run", "ok.rhai"], "");
    assert_eq!(after.status.code(), Some(0), "{}", text(&after.stderr));
    assert_eq!(text(&after.stdout), "1\n");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_runaway_script_stops_at_its_limits_with_the_flag_to_raise() {
    // Requirement: a script that loops for ever, builds a huge array or string, or
    // recurses without end stops with an error at its position that names the limit and
    // the flag that raises it; nothing runs until killed or aborts on an allocation.
    let dir = scratch("limits");
    let cases = [
        (
            "let i = 0; loop { i += 1; }",
            &["--max-operations", "100000"][..],
            "loop.rhai:1:24: Too many operations (the limit is 100000 script operations; \
             raise it with --max-operations N (0 for none))\n",
        ),
        (
            "let a = []; a.pad(10000000000, 0);",
            &[][..],
            "loop.rhai:1:15: Size of array/BLOB too large (the limit is 16777216; raise it \
             with --max-array N (0 for none))\n",
        ),
        (
            "let s = \"a\"; s.pad(1000000000, \"b\");",
            &[][..],
            "loop.rhai:1:16: Length of string too large (the limit is 67108864; raise it \
             with --max-string N (0 for none))\n",
        ),
        (
            "fn f(n) { f(n + 1) } f(0);",
            &["--max-call-depth", "20"][..],
            "loop.rhai:1:22: Stack overflow (the limit is 20 nested calls; raise it with \
             --max-call-depth N (at most 256))\n",
        ),
    ];
    for (src, flags, expect) in cases {
        std::fs::write(dir.join("loop.rhai"), src).unwrap();
        let mut args = vec!["run", "loop.rhai"];
        args.extend_from_slice(flags);
        let out = stayrail(&dir, &args, "");
        assert_eq!(out.status.code(), Some(1), "{src}");
        assert_eq!(text(&out.stderr), expect, "{src}");
    }
    // the default operations limit leaves room for real work
    std::fs::write(
        dir.join("loop.rhai"),
        "let i = 0; while i < 1000000 { i += 1; } print(i);",
    )
    .unwrap();
    let out = stayrail(&dir, &["run", "loop.rhai"], "");
    assert_eq!(text(&out.stdout), "1000000\n", "{}", text(&out.stderr));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn import_loads_only_from_the_scripts_folder_the_stdlib_and_allowed_folders() {
    // Requirement: `import` resolves in the script's folder and the stdlib only; a path
    // that leads out of them (`../`, an absolute path) is refused with a message naming
    // the module and `--allow-import`, and `--allow-import DIR` lets that folder in.
    let dir = scratch("import");
    let lib = dir.join("lib");
    let work = dir.join("work");
    std::fs::create_dir_all(&lib).unwrap();
    std::fs::create_dir_all(&work).unwrap();
    std::fs::write(lib.join("helpers.rhai"), "fn two() { 2 }").unwrap();
    std::fs::write(work.join("near.rhai"), "fn one() { 1 }").unwrap();
    std::fs::write(
        work.join("up.rhai"),
        "import \"near\" as n; print(n::one());\nimport \"../lib/helpers\" as h; print(h::two());",
    )
    .unwrap();
    let real_lib = lib.canonicalize().unwrap();
    let refused = stayrail(&work, &["run", "up.rhai"], "");
    assert_eq!(refused.status.code(), Some(1));
    assert_eq!(text(&refused.stdout), "1\n");
    let stdlib = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/stdlib"))
        .canonicalize()
        .unwrap();
    let stdlib = stdlib.display();
    assert_eq!(
        text(&refused.stderr),
        format!(
            "up.rhai:2:8: import \"../lib/helpers\": the module {}/helpers.rhai is outside \
             the folders modules load from ({}, {stdlib}); allow its folder with \
             --allow-import DIR\n",
            real_lib.display(),
            work.canonicalize().unwrap().display()
        )
    );
    let absolute = format!(
        "import \"{}/helpers\" as h; print(h::two());",
        lib.display()
    );
    std::fs::write(work.join("abs.rhai"), absolute).unwrap();
    let refused = stayrail(&work, &["run", "abs.rhai"], "");
    assert_eq!(refused.status.code(), Some(1), "{}", text(&refused.stderr));
    let lib_arg = lib.display().to_string();
    for script in ["up.rhai", "abs.rhai"] {
        let allowed = stayrail(&work, &["run", script, "--allow-import", &lib_arg], "");
        assert_eq!(allowed.status.code(), Some(0), "{}", text(&allowed.stderr));
        assert!(text(&allowed.stdout).ends_with("2\n"));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A script with two sweeps: script cases of unequal length, and passages over speeds and
/// irregularity seeds.
const SWEEPS: &str = r#"import "vehicles" as lib;
let t = sweep([#{ k: 1 }, #{ k: 2, cables: "oecs, sagged" }, #{ k: 3 }, #{ k: 4 }, #{ k: 5 }],
              |c| #{ root: c.k.to_float().sqrt() });
t.save_csv("roots.csv");
let m = model();
let c = material(#{ e: 3.4e10, rho: 2500 });
let s = section(#{ a: 4.0, iy: 2.0, iz: 8.0, j: 3.0 });
let n = [];
for i in 0..=10 { n.push(m.node(i * 2.0, 0, 0)); }
for i in 0..10 { m.beam(n[i], n[i + 1], c, s); }
m.fix(n[0], "x y z rx");
m.fix(n[10], "y z");
m.gravity(9.81);
m.statics();
let p = m.passage_sweep(train([lib::hs_car()]), #{ rails: [n, n], speeds: [20.0, 25.0, 30.0], seeds: [1, 2, 3],
    irregularity: #{ spectrum: "fra5", length: 200.0 }, dt: 0.002, duration: 0.2, record: #{ nodes: [n[5]] } });
p.save_csv("speeds.csv");
"#;

/// Requirement: four shards of a script's sweeps, run as separate processes (one of them
/// told its share by Slurm's array variables), merge into exactly (byte for byte) the
/// tables a single run writes; a missing shard and a share that is no share are refused.
#[test]
fn four_shards_merge_into_the_single_runs_tables() {
    let dir = scratch("shards");
    std::fs::write(dir.join("s.rhai"), SWEEPS).unwrap();
    let out = stayrail(&dir, &["run", "s.rhai", "--out", "single"], "");
    assert!(out.status.success(), "{}", text(&out.stderr));
    for i in 0..4 {
        let folder = format!("shard{i}");
        let out = if i == 2 {
            stayrail_env(
                &dir,
                &["run", "s.rhai", "--out", &folder, "--shard", "auto"],
                "",
                &[
                    ("SLURM_ARRAY_TASK_ID", "3"),
                    ("SLURM_ARRAY_TASK_MIN", "1"),
                    ("SLURM_ARRAY_TASK_COUNT", "4"),
                ],
            )
        } else {
            let share = format!("{i}/4");
            stayrail(
                &dir,
                &["run", "s.rhai", "--out", &folder, "--shard", &share],
                "",
            )
        };
        assert!(out.status.success(), "{}", text(&out.stderr));
        let first =
            std::fs::read_to_string(dir.join(&folder).join(format!("roots.shard-{i}-of-4.csv")))
                .unwrap();
        assert!(
            first.starts_with(&format!("# stayrail shard {i} of 4 (5 cases)\n")),
            "{first}"
        );
    }
    let out = stayrail(
        &dir,
        &["merge", "shard0", "shard1", "shard2", "--out", "merged"],
        "",
    );
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "merge: roots.csv: shard 3 of 4 missing (run them, or give their folders)\n"
    );
    let out = stayrail(
        &dir,
        &[
            "merge", "shard0", "shard1", "shard2", "shard3", "--out", "merged",
        ],
        "",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout), "merged/roots.csv\nmerged/speeds.csv\n");
    for name in ["roots.csv", "speeds.csv"] {
        let one = std::fs::read_to_string(dir.join("single").join(name)).unwrap();
        let merged = std::fs::read_to_string(dir.join("merged").join(name)).unwrap();
        assert_eq!(merged, one, "{name}");
    }
    let one = std::fs::read_to_string(dir.join("single/speeds.csv")).unwrap();
    assert_eq!(one.lines().count(), 10, "{one}");
    let out = stayrail(&dir, &["run", "s.rhai", "--shard", "4/4"], "");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "--shard '4/4': give i/n with 0 <= i < n (0/4 is the first of four shards) or auto\n"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Requirement: SIGTERM (a scheduler's cancel) or SIGINT during a batch run stops the
/// script at its next check, says so, and ends the run with 130, not silently.
#[test]
fn a_signal_stops_a_batch_run_with_a_message_and_130() {
    use std::io::{BufRead, BufReader};
    let dir = scratch("signal");
    std::fs::write(
        dir.join("long.rhai"),
        "print(\"started\");\nlet i = 0;\nloop { i += 1; }\n",
    )
    .unwrap();
    for signal in ["-TERM", "-INT"] {
        let mut child = spawn(&dir, &["run", "long.rhai"], &[]);
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        assert_eq!(line, "started\n");
        kill(signal, &child);
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(130), "{signal}");
        // the line and column are wherever the script was (the loop, or its set-up)
        let err = text(&out.stderr);
        let (said, located) = err.split_once('\n').unwrap();
        assert_eq!(
            said,
            "stayrail: signal received, stopping at the next check (a second one ends the run at once)",
        );
        assert!(
            ["long.rhai:2:", "long.rhai:3:"]
                .iter()
                .any(|l| located.starts_with(l)),
            "{err}"
        );
        assert!(located.ends_with(": interrupted by the user\n"), "{err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A script with a long transient (30000 steps, an HHT integrator and a MECS cable) and then
/// a passage of two cars over an irregular track, printing results of both.
const CHECKPOINTED: &str = r#"import "vehicles" as lib;
let m = model();
let c = material(#{ e: 3.4e10, rho: 2500 });
let s = section(#{ a: 4.0, iy: 2.0, iz: 8.0, j: 3.0 });
let n = [];
for i in 0..=20 { n.push(m.node(i * 2.0, 0, 0)); }
for i in 0..20 { m.beam(n[i], n[i + 1], c, s); }
m.fix(n[0], "x y z rx");
m.fix(n[20], "y z");
let top = m.node(20.0, 0.0, 15.0);
m.fix(top, "all");
let cb = m.cable(top, n[10], #{ e: 1.95e11, area: 0.002, tension: 2.0e5, segments: 6 });
m.gravity(9.81);
m.statics();
let h = m.transient(#{ dt: 0.0001, duration: 3.0, alpha: -0.05, record: #{ cables: [cb] },
    loads: [#{ node: n[5], dof: "uz", times: [0.0, 0.1, 0.5], values: [0.0, -1e5, -1e5] }] });
print(h.peak(n[5], "uz"));
let p = m.passage(train([lib::hs_car(), lib::hs_car()]), #{ rails: [n, n], speed: 30.0, dt: 0.001,
    alpha: -0.05, irregularity: irregularity(#{ spectrum: "fra5", seed: 3, length: 300.0 }),
    record: #{ nodes: [n[10]], cables: [cb] } });
let s = p.stats();
s.remove("wall_time");
print(s);
print(p.bridge().peak(n[10], "uz"));
let r = p.train();
print(r.max("Q/P"));
print(r.sperling(1, "vertical"));
r.save_csv("train.csv");
"#;

/// Wait until `file` exists (a run's first checkpoint), at most a minute.
fn wait_for(file: &Path) {
    for _ in 0..3000 {
        if file.exists() {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    panic!("{} never appeared", file.display());
}

/// The files of `dir` with their contents, sorted by name (the lock, which holds the
/// process id, left out).
fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_name() != ".stayrail.lock")
        .map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            (name, std::fs::read(e.path()).unwrap())
        })
        .collect();
    v.sort();
    v
}

/// Requirement (issue 16 §3): a batch run stopped part-way — by SIGTERM in its passage,
/// which then writes a checkpoint and says where, or by SIGKILL in its transient, after a
/// periodic checkpoint — goes on with `--resume CKPT` and ends with exactly (byte for byte)
/// the files and printed results of the run that was never stopped; the checkpoint and
/// the stopped run's unfinished records are gone afterwards.
#[test]
fn a_run_stopped_part_way_resumes_to_the_uninterrupted_runs_results() {
    let dir = scratch("resume");
    std::fs::write(dir.join("s.rhai"), CHECKPOINTED).unwrap();
    let full = stayrail(&dir, &["run", "s.rhai", "--out", "full"], "");
    assert!(full.status.success(), "{}", text(&full.stderr));
    let expect = contents(&dir.join("full"));
    let names: Vec<&str> = expect.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["passage_2.csv", "train.csv", "transient_1.csv"]);
    for (signal, ckpt) in [
        ("-TERM", "passage_2.checkpoint"),
        ("-KILL", "transient_1.checkpoint"),
    ] {
        let out = format!("cut{signal}");
        let child = spawn(
            &dir,
            &[
                "run",
                "s.rhai",
                "--out",
                &out,
                "--checkpoint-every",
                "0.005",
            ],
            &[],
        );
        let ckpt_path = dir.join(&out).join(ckpt);
        wait_for(&ckpt_path);
        kill(signal, &child);
        let cut = child.wait_with_output().unwrap();
        let err = text(&cut.stderr);
        if signal == "-TERM" {
            assert_eq!(cut.status.code(), Some(130), "{err}");
            let said = err
                .lines()
                .find(|l| l.starts_with("stayrail: passage checkpoint at t = "))
                .unwrap_or_else(|| panic!("{err}"));
            assert!(
                said.ends_with(&format!(
                    " written to {out}/{ckpt}; go on with: stayrail run s.rhai --out {out} --checkpoint-every 0.005 --resume {out}/{ckpt}"
                )),
                "{said}"
            );
        } else {
            assert_eq!(cut.status.code(), None, "{err}");
        }
        let ckpt_arg = format!("{out}/{ckpt}");
        if signal == "-TERM" {
            std::fs::copy(&ckpt_path, dir.join("spare.checkpoint")).unwrap();
        }
        let resumed = stayrail(
            &dir,
            &["run", "s.rhai", "--out", &out, "--resume", &ckpt_arg],
            "",
        );
        let err = text(&resumed.stderr);
        assert!(resumed.status.success(), "{err}");
        assert!(
            err.contains(": going on from the checkpoint at t = "),
            "{err}"
        );
        assert!(!err.contains("unfinished output"), "{err}");
        assert_eq!(text(&resumed.stdout), text(&full.stdout), "{signal}");
        assert!(
            contents(&dir.join(&out)) == expect,
            "{signal}: the files differ"
        );
    }
    // Requirement: a checkpoint is refused, naming why, where the script's run differs
    // from the saved one, where the file is no checkpoint, and where the script never
    // reaches the saved run.
    let changed = CHECKPOINTED.replace("area: 0.002", "area: 0.003");
    std::fs::write(dir.join("changed.rhai"), changed).unwrap();
    let args = [
        "run",
        "changed.rhai",
        "--out",
        "x",
        "--resume",
        "spare.checkpoint",
    ];
    let out = stayrail(&dir, &args, "");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr).lines().last().unwrap(),
        "changed.rhai:18:11: checkpoint spare.checkpoint: it is of the script's 2nd passage (2847 steps), but the script's run there is a passage of 2847 steps with another model, train or options: the script, its arguments or its data changed since; run without --resume"
    );
    std::fs::write(dir.join("none.rhai"), "print(1);").unwrap();
    let out = stayrail(
        &dir,
        &["run", "none.rhai", "--resume", "spare.checkpoint"],
        "",
    );
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "checkpoint spare.checkpoint: the script ended without reaching the run it saved; nothing went on from it\n"
    );
    let out = stayrail(&dir, &["run", "none.rhai", "--resume", "s.rhai"], "");
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).starts_with("checkpoint s.rhai: not a checkpoint ("),
        "{}",
        text(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    std::fs::remove_dir_all(&dir).ok();
}

/// Requirement (issue 15 §5): a line of input that is not valid UTF-8 is reported and
/// skipped; the REPL reads on.
#[test]
fn the_repl_skips_a_line_that_is_not_utf8() {
    let dir = scratch("utf8");
    let input = b"print(1 + 1);\nprint(\"\xff\xfe\");\nprint(40 + 2);\n";
    let out = stayrail_bytes(&dir, &[], input, &[]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout), "2\n42\n");
    assert!(
        text(&out.stderr)
            .starts_with("stayrail: a line of input is not valid UTF-8; it was skipped"),
        "{}",
        text(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Requirement (issue 15 §5): the shape-finding and the modal solver show how far they are,
/// as a transient does: a line at the interval `STAYRAIL_PROGRESS_SECONDS` asks for.
#[test]
fn shape_and_modes_log_their_progress() {
    let dir = scratch("stages");
    std::fs::write(
        dir.join("s.rhai"),
        r#"import "bridges" as bridges;
let b = bridges::cable_stayed(#{});
let m = b.model;
m.shape(#{ nodes: b.anchors, cables: b.stays, tol: 1e-4 });
let md = m.modes(#{ count: 30, method: "lanczos" });
print(md.count());
"#,
    )
    .unwrap();
    let out = stayrail_env(
        &dir,
        &["run", "s.rhai"],
        "",
        &[("STAYRAIL_PROGRESS_SECONDS", "0")],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(
        err.lines().any(|l| l.starts_with("shape: iteration 1: ")),
        "{err}"
    );
    assert!(
        err.lines()
            .any(|l| l.starts_with("modes: 0 of 30 found, complete up to ")),
        "{err}"
    );
    assert!(!err.contains('\r'), "{err}");
    assert_eq!(text(&out.stdout), "30\n");
    // without the variable a short run prints none of them
    let out = stayrail(&dir, &["run", "s.rhai"], "");
    assert!(
        !text(&out.stderr).contains("shape: iteration"),
        "{}",
        text(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Requirement (issue 15 §5): Ctrl-C in the REPL stops a running transient, which returns
/// its history up to there, marked stopped, and the input goes on.
#[test]
fn ctrl_c_in_the_repl_keeps_a_transients_partial_history() {
    use std::io::{BufRead, BufReader};
    let dir = scratch("partial");
    let mut child = spawn(&dir, &[], &[]);
    let input = r#"let m = model(); let a = m.node(0, 0, 0); let b = m.node(0, 0, 1);
m.fix(a, "all"); m.mass(b, 1000.0); m.spring(a, b, #{ kx: 4e5, ky: 4e5, kz: 4e5 }); m.fix(b, "x y");
print("started");
let h = m.transient(#{ dt: 1e-4, duration: 5000.0 });
let s = h.stopped();
print(s.reason);
print(s.step > 0 && s.step < s.steps);
print(h.time().len() == s.step + 1);
"#;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    stdout.read_line(&mut line).unwrap();
    assert_eq!(line, "started\n");
    std::thread::sleep(std::time::Duration::from_millis(300));
    kill("-INT", &child);
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut stdout, &mut rest).unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(
        rest,
        "transient: stopped by Ctrl-C\ntrue\ntrue\n",
        "{}",
        text(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).ok();
}
