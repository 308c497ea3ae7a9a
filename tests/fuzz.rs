//! Requirement (issue 16 §6): every registered script function, called with random values
//! and maps (NaN, huge, negative, wrong types, unknown keys, empty arrays), gives a value or
//! a clean error: no panic, no abort, no NaN in an output file. A fixed budget here;
//! `cargo bench --bench fuzz -- CALLS SEED` runs longer.

mod fuzzer;

#[test]
fn random_calls_of_every_script_function_give_values_or_clean_errors() {
    let out = std::env::temp_dir().join(format!("stayrail-fuzz-{}", std::process::id()));
    let r = fuzzer::run(3000, 1, &out);
    eprintln!(
        "{}",
        r.summary(&format!("calls of {} functions", r.functions))
    );
    assert!(r.findings.is_empty(), "{}", r.listed());
    // the budget reaches most of the API, and most calls get past argument checks
    assert!(r.functions > 100, "{} functions", r.functions);
    std::fs::remove_dir_all(&out).ok();
}

/// Requirement (§6): the documented examples, with literals swapped for drawn values or a
/// drawn option key added, run or fail cleanly.
#[test]
fn mutated_documented_examples_run_or_fail_cleanly() {
    let out = std::env::temp_dir().join(format!("stayrail-fuzz-ex-{}", std::process::id()));
    let r = fuzzer::run_examples(300, 1, &out);
    eprintln!(
        "{}",
        r.summary(&format!(
            "mutated examples of {} documented ones",
            r.functions
        ))
    );
    assert!(r.findings.is_empty(), "{}", r.listed());
    assert!(r.values > 0 && r.errors > 0, "{r:?}");
    std::fs::remove_dir_all(&out).ok();
}
