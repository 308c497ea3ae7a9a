//! The script-API fuzzer with a budget of its own: `cargo bench --bench fuzz -- CALLS SEED`
//! (default 20000 calls, seed 1), then a tenth as many mutated documented examples. Prints
//! what it did and every finding.

#[path = "../tests/fuzzer/mod.rs"]
mod fuzzer;

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let calls: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(20000);
    let seed: u64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(1);
    let out = std::env::temp_dir().join(format!("stayrail-fuzz-bench-{}", std::process::id()));
    let r = fuzzer::run(calls, seed, &out);
    println!(
        "{}",
        r.summary(&format!("calls of {} functions (seed {seed})", r.functions))
    );
    print!("{}", r.listed());
    let e = fuzzer::run_examples(calls / 10, seed, &out);
    println!(
        "{}",
        e.summary(&format!(
            "mutated examples of {} documented ones",
            e.functions
        ))
    );
    print!("{}", e.listed());
    std::fs::remove_dir_all(&out).ok();
    if !r.findings.is_empty() || !e.findings.is_empty() {
        std::process::exit(1);
    }
}
