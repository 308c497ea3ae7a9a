//! Requirement: bad input gives a clear error naming the offending thing, located at its
//! script position (`FILE:LINE:COL: message`); messages are asserted exactly.

use stayrail::script::run::run_source;
use stayrail::script::ScriptEnv;

fn error_of(src: &str) -> String {
    let out = std::env::temp_dir().join(format!("stayrail-bad-{}", std::process::id()));
    run_source("bad.rhai", src, ScriptEnv::new(out, None))
        .expect_err("the script should fail")
        .message
}

const PRELUDE: &str = "let m = model();
let steel = material(#{ e: 2.0e11, rho: 7850 });
let s = section(#{ a: 0.01, iy: 1e-4, iz: 1e-4, j: 2e-4 });
let a = m.node(0, 0, 0);
let b = m.node(5, 0, 0);
";

#[test]
fn unknown_node_id() {
    let e = error_of(&format!("{PRELUDE}m.beam(a, 7, steel, s);"));
    assert_eq!(
        e,
        "bad.rhai:6:3: beam: unknown node id 7 (the model has 2 nodes: 0..1)"
    );
}

#[test]
fn zero_length_element() {
    let e = error_of(&format!(
        "{PRELUDE}let c = m.node(0, 0, 0);\nm.beam(a, c, steel, s);"
    ));
    assert_eq!(
        e,
        "bad.rhai:7:3: beam: nodes 0 and 2 are at the same position (zero length)"
    );
}

#[test]
fn negative_or_zero_area() {
    let e = error_of("let s = section(#{ a: -0.01, iy: 1e-4, iz: 1e-4, j: 2e-4 });");
    assert_eq!(e, "bad.rhai:1:9: section: 'a' must be > 0, got -0.01");
    let e = error_of(&format!(
        "{PRELUDE}m.cable(a, b, #{{ e: 1.95e11, area: 0, tension: 1e6 }});"
    ));
    assert_eq!(e, "bad.rhai:6:3: cable: 'area' must be > 0, got 0");
}

#[test]
fn missing_required_key_lists_the_accepted_keys() {
    let e = error_of(&format!(
        "{PRELUDE}m.cable(a, b, #{{ e: 1.95e11, area: 0.01 }});"
    ));
    assert_eq!(
        e,
        "bad.rhai:6:3: cable: missing key 'tension'; accepted keys: e, area, tension, rho, segments, slack, name"
    );
}

#[test]
fn unknown_key_lists_the_accepted_keys() {
    let e = error_of("let steel = material(#{ e: 2.0e11, density: 7850 });");
    assert_eq!(
        e,
        "bad.rhai:1:13: material: unknown key 'density'; accepted keys: e, nu, rho"
    );
}

#[test]
fn unsupported_model_names_node_and_direction() {
    // A beam with no support at all: a rigid-body motion is left free.
    let e = error_of(&format!(
        "{PRELUDE}m.beam(a, b, steel, s);\nm.load(b, [0, 0, -1000, 0, 0, 0]);\nlet st = m.statics();"
    ));
    assert!(
        e.starts_with("bad.rhai:8:12: singular system: node ")
            && e.ends_with("(no stiffness holds it); fix it or connect it"),
        "{e}"
    );
}

#[test]
fn node_attached_to_nothing_is_named() {
    let e = error_of(&format!(
        "{PRELUDE}m.fix(a, \"all\");\nm.beam(a, b, steel, s);\nlet lone = m.node(9, 9, 9);\nm.statics();"
    ));
    assert_eq!(
        e,
        "bad.rhai:9:3: singular system: node 2 is free in direction ux (no stiffness holds it); fix it or connect it"
    );
}

/// Requirement: a run whose records would fill the disk or the memory fails before it
/// starts (no record file is begun), with the estimate and what to change; a duration of
/// 10⁷ s no longer aborts on a failed allocation.
#[test]
fn runs_too_large_to_record_fail_before_they_start() {
    let e = error_of(&format!(
        "{PRELUDE}m.fix(a, \"all\");\nm.beam(a, b, steel, s);\nm.transient(#{{ dt: 0.001, duration: 5e4, record: #{{ nodes: [a, b, a, b] }} }});"
    ));
    // 5·10⁷ steps and the start, each a record of time and 4 × 18 node values
    let gb = (5e7 + 1.0) * 73.0 * 22.0 / 1e9;
    assert_eq!(
        e,
        format!("bad.rhai:8:3: transient: this run would write about {gb:.0} GB of records (50000001 records of 73 values) to its CSV file, more than 64 GB: record fewer nodes or cables, less often, or a shorter run")
    );
    // 10⁶ m at 20 m/s recorded every 1 ms: 5·10⁷ records of time, front, P and Q of 16
    // wheels and 4 body accelerations, 8 bytes each
    let e = error_of(
        r#"import "vehicles" as lib;
train([lib::c80(), lib::c80()]).run(#{ speed: 20.0, distance: 1e6, dt: 0.001, record_dt: 0.001 })"#,
    );
    let gb = (5e7 + 1.0) * 38.0 * 8.0 / 1e9;
    assert_eq!(
        e,
        format!("bad.rhai:2:33: run: this run would hold about {gb:.0} GB of train records in memory (50000001 records of 38 values), more than 8 GB: record less often (record_dt) or a shorter run")
    );
}

/// Requirement: a run of absurdly many steps (a mistyped dt) fails before it starts, with
/// the step count; found by the fuzzer, where `dt: 1e-12` ran on for good.
#[test]
fn runs_of_too_many_steps_fail_before_they_start() {
    let e = error_of(
        r#"import "vehicles" as lib;
train([lib::hs_car()]).run(#{ speed: 30.0, distance: 3.0, dt: 1e-12 })"#,
    );
    let steps = 3.0 / 30.0 / 1e-12;
    assert_eq!(
        e,
        format!("bad.rhai:2:24: run: this run would take {steps:.3e} steps of 0.000000000001 s (0.1 s), more than the 1e8 a run may take: use a larger dt or a shorter run")
    );
    let e = error_of(&format!(
        "{PRELUDE}m.fix(a, \"all\");\nm.beam(a, b, steel, s);\nm.transient(#{{ dt: 0.001, duration: 1e7 }});"
    ));
    assert_eq!(
        e,
        "bad.rhai:8:3: transient: this run would take 1.000e10 steps of 0.001 s (10000000 s), more than the 1e8 a run may take: use a larger dt or a shorter run"
    );
}

/// Found by the fuzzer: an absurd approach length laid sleepers until the memory ran out.
#[test]
fn a_track_too_long_for_any_model_is_refused_before_it_is_laid() {
    let e = error_of(&format!(
        "{PRELUDE}m.beam(a, b, steel, s);\nlet t = m.track(#{{ deck: [a, b], approach: 1e300 }});"
    ));
    assert_eq!(
        e,
        "bad.rhai:7:11: track: 2.000e300 m of deck and approaches at a spacing of 0.6 m would lay 3.333e300 sleepers a rail, more than the 1000000 a model may hold; check 'approach' and 'spacing'"
    );
}
