//! Every documented script function carries a runnable example; run each one in a fresh
//! engine writing to a temporary folder. This covers every area's registrations.

use stayrail::script::run::locate;
use stayrail::script::{create_engine, ScriptEnv};

#[test]
fn every_documented_example_runs() {
    let (_, docs) = create_engine(ScriptEnv::new(std::env::temp_dir(), None));
    assert!(!docs.is_empty());
    let mut failures = Vec::new();
    for (i, d) in docs.iter().enumerate() {
        assert!(
            d.signature.contains(d.name) && !d.doc.is_empty() && !d.example.trim().is_empty(),
            "the documentation of {} is incomplete",
            d.name
        );
        let out = std::env::temp_dir().join(format!("stayrail-example-{}-{i}", std::process::id()));
        let (engine, _) = create_engine(ScriptEnv::new(&out, None));
        if let Err(e) = engine.run(d.example) {
            failures.push(locate(&format!("example of {}", d.name), &e));
        }
        let _ = std::fs::remove_dir_all(&out);
    }
    assert!(
        failures.is_empty(),
        "failing examples:\n{}",
        failures.join("\n")
    );
}
