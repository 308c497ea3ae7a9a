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
        "{} calls of {} functions: {} values, {} errors, {} findings; slowest {:.2} s: {}",
        r.calls,
        r.functions,
        r.values,
        r.errors,
        r.findings.len(),
        r.slowest.1.as_secs_f64(),
        r.slowest.0
    );
    let listed: Vec<String> = r
        .findings
        .iter()
        .map(|f| format!("{}\n    {}", f.call, f.what))
        .collect();
    assert!(listed.is_empty(), "{}", listed.join("\n"));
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
        "{} mutated examples of {} documented ones: {} ran, {} errors, {} findings; slowest {:.2} s",
        r.calls,
        r.functions,
        r.values,
        r.errors,
        r.findings.len(),
        r.slowest.1.as_secs_f64()
    );
    let listed: Vec<String> = r
        .findings
        .iter()
        .map(|f| format!("{}\n    {}", f.call, f.what))
        .collect();
    assert!(listed.is_empty(), "{}", listed.join("\n"));
    assert!(r.values > 0 && r.errors > 0, "{r:?}");
    std::fs::remove_dir_all(&out).ok();
}
