//! Requirements of names: nodes and cables named in the script are taken in place of their
//! ids by the model's functions and by a history's, and head the record file's columns and
//! the plots' legends; a name that is taken, empty or not fit for a CSV header is refused.

mod common;

fn run(tag: &str, src: &str) -> Result<Vec<String>, String> {
    let dir = std::env::temp_dir().join(format!("stayrail-names-{tag}-{}", std::process::id()));
    common::run_printing(&dir, src)
}

const MODEL: &str = r#"
let m = model();
let a = m.node(0, 0, 30, #{ name: "P2 top" });
let b = m.node(40, 0, 0);
m.fix(a, "all");
m.fix(b, "all");
let c = m.cable(a, b, #{ e: 1.95e11, area: 0.005, tension: 3e6, segments: 2, name: "C40" });
let mid = m.cable_nodes(c)[1];
m.gravity(9.81);
m.statics();
"#;

/// Requirement: a name stands for its id in the model's and the history's functions, and
/// heads the record file's columns and the plot's legend.
#[test]
fn names_stand_for_ids_and_head_records() {
    let src = format!(
        "{MODEL}print(m.tension(\"C40\") == m.tension(c));\nprint(m.disp(\"P2 top\") == m.disp(a));\nlet h = m.transient(#{{ dt: 0.01, duration: 0.03, record: #{{ nodes: [a, mid], cables: [c] }}, file: \"run.csv\" }});\nprint(h.disp(\"P2 top\", \"uz\") == h.disp(a, \"uz\") && h.tension(\"C40\", 1) == h.tension(c, 1) && h.cable_check(\"C40\").max_stress == h.cable_check(c).max_stress && m.cable_check(\"C40\").utilisation == m.cable_check(c).utilisation);\nprint(plot_history(h, #{{ file: \"p.svg\", series: [[\"P2 top\", \"ux\"], [mid, \"uz\"]] }}));"
    );
    let lines = run("use", &src).unwrap();
    assert_eq!(&lines[..3], ["true", "true", "true"]);
    let svg = std::fs::read_to_string(&lines[3]).unwrap();
    assert!(
        svg.contains("P2 top ux") && svg.contains("node 2 uz"),
        "legend names"
    );
    let csv = std::path::Path::new(&lines[3]).with_file_name("run.csv");
    let header = std::fs::read_to_string(csv).unwrap();
    let header = header.lines().next().unwrap();
    assert!(header.starts_with("time,P2 top_disp_ux,"), "{header}");
    assert!(
        header.contains(",n2_disp_ux,") && header.ends_with(",C40_s0,C40_s1"),
        "{header}"
    );
}

/// Requirement: a name already taken, an empty one, one with a comma, and an unknown one
/// are errors that say so.
#[test]
fn bad_names_are_refused() {
    for (call, want) in [
        (
            "m.node(1, 1, 1, #{ name: \"P2 top\" })",
            "node: name \"P2 top\" is already node 0's",
        ),
        (
            "m.node(1, 1, 1, #{ name: \" \" })",
            "node: name \" \" must not be empty nor hold commas, quotes or line breaks",
        ),
        (
            "m.cable(a, b, #{ e: 1e11, area: 1e-3, tension: 1e5, name: \"C,1\" })",
            "cable: name \"C,1\" must not be empty",
        ),
        (
            "m.tension(\"C41\")",
            "tension: no cable is named \"C41\" (named cables: \"C40\")",
        ),
        (
            "m.disp(\"P3\")",
            "disp: no node is named \"P3\" (named nodes: \"P2 top\")",
        ),
        (
            "m.transient(#{ dt: 0.01, duration: 0.02, record: #{ cables: [c] } }).tension(\"C41\", 0)",
            "tension: no recorded cable is named \"C41\" (recorded cables: [0])",
        ),
    ] {
        let e = run("bad", &format!("{MODEL}{call};")).unwrap_err();
        assert!(e.contains(want), "{call}: {e}");
    }
    // a refused cable adds nothing
    let lines = run(
        "nothing",
        &format!("{MODEL}try {{ m.cable(a, b, #{{ e: 1e11, area: 1e-3, tension: 1e5, name: \"C40\" }}); }} catch {{}}\nprint(m.cable_nodes(0).len());\nprint(m.node(5, 5, 5));"),
    )
    .unwrap();
    assert_eq!(lines, ["3", "3"]);
}
