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

/// Requirement: every option a stdlib function accepts (the keys of its `check_keys`
/// calls) is named in that function's documentation, which `stayrail doc` prints.
#[test]
fn every_stdlib_option_is_documented() {
    let docs = stayrail::script::stdlib_doc::stdlib_docs();
    let dir = stayrail::script::stdlib_dir();
    let mut missing = Vec::new();
    let mut checked = 0;
    for module in ["bridges", "vehicles"] {
        let src = std::fs::read_to_string(dir.join(format!("{module}.rhai"))).unwrap();
        for call in src.split("check_keys(").skip(1) {
            let ctx = call.split('"').nth(1).unwrap();
            let name = ctx.split(':').take(3).collect::<Vec<_>>().join(":");
            let keys: Vec<&str> = call[call.find('[').unwrap() + 1..call.find(']').unwrap()]
                .split(',')
                .map(|k| k.trim().trim_matches('"'))
                .collect();
            let doc = docs
                .iter()
                .find(|d| d.signature.starts_with(&format!("{name}(")))
                .unwrap_or_else(|| panic!("no documentation for {name}"));
            for k in keys {
                checked += 1;
                if !doc
                    .doc
                    .split(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .any(|w| w == k)
                {
                    missing.push(format!("{name}: {k}"));
                }
            }
        }
    }
    assert!(checked > 30, "{checked} keys checked");
    assert!(missing.is_empty(), "undocumented options: {missing:?}");
}
