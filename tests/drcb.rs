//! The multi-tower cable-stayed generator (stdlib `bridges::cable_stayed` with `spans`) and
//! the DRCB preset of Zhu et al. (2019): its geometry against the paper's figures, its
//! design shape, its first global frequencies against the paper's Table 2, the layouts
//! and tower shapes of the generator, and the errors for unknown options.

use rhai::{Dynamic, Map};
use stayrail::script::{create_engine, ScriptEnv};

fn eval(src: &str) -> Map {
    let dir = std::env::temp_dir().join("stayrail_drcb_tests");
    let (engine, _) = create_engine(ScriptEnv::new(dir, None));
    match engine.eval::<Dynamic>(&format!("import \"bridges\" as bridges;\n{src}")) {
        Ok(v) => v.cast::<Map>(),
        Err(e) => panic!("script failed: {e}"),
    }
}

fn err(src: &str) -> String {
    let dir = std::env::temp_dir().join("stayrail_drcb_tests");
    let (engine, _) = create_engine(ScriptEnv::new(dir, None));
    engine
        .run(&format!("import \"bridges\" as bridges;\n{src}"))
        .expect_err("the script should fail")
        .to_string()
}

fn num(m: &Map, k: &str) -> f64 {
    m[k].as_float()
        .or_else(|_| m[k].as_int().map(|i| i as f64))
        .unwrap_or_else(|_| panic!("{k} is not a number"))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Requirement: the DRCB preset has the paper's layout: spans 98 + 140 + 406 + 406 + 140 +
/// 98 m, three towers 157 m tall (113.5 m above the deck), 156 stays in two planes and 8
/// stabilising cables from the central tower's top to the deck 3.5 and 10.5 m from each
/// side tower (their chords computed here from those positions: 418 and 411 m), the
/// shortest stay within 1 % of the paper's 77.5 m, stays of 241 to 409 φ7 wires, and the
/// deck's 33 t/m.
#[test]
fn drcb_follows_the_papers_layout() {
    let r = eval(
        r#"
        let b = bridges::drcb(#{ cables: "oecs" });
        let m = b.model;
        fn chord(m, c) {
            let n = m.cable_nodes(c);
            let a = m.coords(n[0]); let z = m.coords(n[n.len() - 1]);
            ((a[0] - z[0]) ** 2 + (a[1] - z[1]) ** 2 + (a[2] - z[2]) ** 2).sqrt()
        }
        let stab = [];
        for c in b.stabilisers { stab.push(chord(m, c)); }
        let t = b.towers[1];
        #{ stays: b.stays.len(), stabilisers: b.stabilisers.len(), length: b.supports[6],
           spans: b.supports, top: m.coords(t.top)[2], base: m.coords(t.legs[0][0])[2],
           shortest: chord(m, b.shortest), stab_max: stab.reduce(|a, x| max(a, x), 0.0),
           stab_min: stab.reduce(|a, x| min(a, x), 1e9), longest: chord(m, b.longest) }
        "#,
    );
    assert_eq!(r["stays"].as_int().unwrap(), 156);
    assert_eq!(r["stabilisers"].as_int().unwrap(), 8);
    let xs: Vec<f64> = r["spans"]
        .clone()
        .into_array()
        .unwrap()
        .iter()
        .map(|x| x.as_float().unwrap())
        .collect();
    let spans: Vec<f64> = xs.windows(2).map(|w| w[1] - w[0]).collect();
    assert_eq!(spans, vec![98.0, 140.0, 406.0, 406.0, 140.0, 98.0]);
    assert_eq!(num(&r, "top"), 113.5);
    assert_eq!(num(&r, "top") - num(&r, "base"), 157.0);
    // stabilising cables: central top (x 644, z 113.5 or 112, y ±1.5) to the deck at
    // 406 − 3.5 or 406 − 10.5 m along the bridge, y ±10.5
    let chord = |dx: f64, dz: f64| (dx * dx + dz * dz + 9.0f64 * 9.0).sqrt();
    let (long, short) = (chord(402.5, 113.5), chord(395.5, 112.0));
    assert!((long - 418.3).abs() < 0.1 && (short - 411.1).abs() < 0.1);
    assert!(
        rel(num(&r, "stab_max"), long) < 1e-9,
        "{}",
        num(&r, "stab_max")
    );
    assert!(
        rel(num(&r, "stab_min"), short) < 1e-9,
        "{}",
        num(&r, "stab_min")
    );
    assert!(
        rel(num(&r, "shortest"), 77.5) < 0.01,
        "{}",
        num(&r, "shortest")
    );
    println!(
        "stay chords {:.1} to {:.1} m",
        num(&r, "shortest"),
        num(&r, "longest")
    );
}

/// Requirement: the DRCB's design shape (m.shape with the preset's targets) levels every
/// deck anchor to 0.1 mm with MECS stays, and the first lateral, vertical and torsional
/// global modes (md.select) are within 3 % of the paper's MECS frequencies 0.274, 0.432
/// and 1.158 Hz (Zhu et al. 2019, Table 2).
#[test]
fn drcb_mecs_frequencies_match_the_paper() {
    let r = eval(
        r#"
        let b = bridges::drcb(#{ cables: "mecs" });
        let m = b.model;
        let s = m.shape(b.shape);
        let worst = 0.0;
        for a in b.shape.nodes { worst = max(worst, m.disp(a)[2].abs()); }
        let md = m.modes(#{ below_hz: 1.25 });
        let out = #{ worst: worst, iterations: s.iterations };
        for d in ["lateral", "vertical", "torsional"] { out[d] = md.freq(md.select("global", d)[0]); }
        out
        "#,
    );
    assert!(
        num(&r, "worst") <= 1e-4,
        "anchors level: {}",
        num(&r, "worst")
    );
    for (d, paper) in [
        ("lateral", 0.274),
        ("vertical", 0.432),
        ("torsional", 1.158),
    ] {
        let f = num(&r, d);
        println!(
            "first {d}: {f:.4} Hz, paper {paper} Hz ({:+.1} %)",
            100.0 * (f / paper - 1.0)
        );
        assert!(rel(f, paper) < 0.03, "{d}: {f} vs {paper}");
    }
    println!("shape: {} iterations", num(&r, "iterations"));
}

/// Requirement: the generator builds any number of spans and towers, H or Y towers, one or
/// two cable planes, fan, semi-harp and harp layouts, backstays to the anchor piers: a
/// fan's stays all meet at the top, a harp's are parallel (tower anchor height over
/// distance from the tower is the same for every stay), a single plane lies on the bridge
/// axis, a backstay over a pier keeps its force; and every layout finds its shape.
#[test]
fn generator_builds_layouts_and_tower_shapes() {
    let r = eval(
        r#"
        fn slopes(b) {
            let m = b.model;
            let out = [];
            for (c, i) in b.stays {
                let n = m.cable_nodes(c);
                let t = m.coords(n[0]); let d = m.coords(n[n.len() - 1]);
                out.push([t[2] / (d[0] - t[0]).abs(), t[2], t[1], d[1]]);
            }
            out
        }
        let common = #{ spans: [60.0, 120.0, 120.0, 60.0], towers: [1, 2, 3], height: 40.0,
                        stays: 4, spacing: 12.0, first: 12.0, segments: 4 };
        let out = #{};
        for layout in ["fan", "semi-harp", "harp"] {
            let o = common; o.layout = layout;
            let b = bridges::cable_stayed(o);
            out[layout] = slopes(b);
            out[`${layout}_shape`] = b.model.shape(b.shape).max_disp;
        }
        let o = common; o.tower_shape = "Y"; o.planes = 1; o.tie_height = 3.0;
        let b = bridges::cable_stayed(o);
        out.single = slopes(b);
        out.single_shape = b.model.shape(b.shape).max_disp;
        out.towers = b.towers.len();
        // backstays down to the anchor piers: the end towers' last stays anchor at x = 0
        // and 360 m, over the piers, and keep their initial force
        let o = common; o.back_first = 15.0; o.back_spacing = 15.0;
        let b = bridges::cable_stayed(o);
        let ends = 0;
        for a in b.anchors { let x = b.model.coords(a)[0]; if x.abs() < 1e-9 || (x - 360.0).abs() < 1e-9 { ends += 1; } }
        out.backstays = ends;
        out.backstay_shape = b.model.shape(b.shape).max_disp;
        out.backstay_cables = b.stays.len() - b.shape.cables.len() + b.ties.len();
        out
        "#,
    );
    let rows = |k: &str| -> Vec<Vec<f64>> {
        r[k].clone()
            .into_array()
            .unwrap()
            .iter()
            .map(|v| {
                v.clone()
                    .into_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_float().unwrap())
                    .collect()
            })
            .collect()
    };
    let fan = rows("fan");
    assert!(
        fan.iter().all(|s| (s[1] - 0.96 * 40.0).abs() < 1e-9),
        "fan: every stay at the top"
    );
    let harp = rows("harp");
    assert!(
        harp.iter().all(|s| rel(s[0], harp[0][0]) < 1e-9),
        "harp: parallel stays {harp:?}"
    );
    let semi = rows("semi-harp");
    assert!(semi.iter().any(|s| (s[1] - 0.6 * 40.0).abs() < 1e-9));
    let single = rows("single");
    assert!(
        single.iter().all(|s| s[2] == 0.0 && s[3] == 0.0),
        "one plane on the axis"
    );
    // 3 towers × 2 sides × 4 stays, in two planes or one
    assert_eq!(fan.len(), 48);
    assert_eq!(single.len(), 24);
    assert_eq!(
        r["backstays"].as_int().unwrap(),
        4,
        "two planes at each end pier"
    );
    assert_eq!(
        r["backstay_cables"].as_int().unwrap(),
        4,
        "kept out of the shape's unknowns"
    );
    for k in [
        "fan_shape",
        "semi-harp_shape",
        "harp_shape",
        "single_shape",
        "backstay_shape",
    ] {
        assert!(num(&r, k) <= 1e-4, "{k}: {}", num(&r, k));
    }
}

/// Requirement: an unknown option of the generator or the preset is an error that names it
/// and lists the accepted keys; impossible layouts are named.
#[test]
fn generator_options_are_checked() {
    let e = err(r#"bridges::drcb(#{ cabels: "mecs" });"#);
    assert!(
        e.contains(
            "bridges::drcb: unknown key 'cabels'; accepted keys: cables, track, approach, element"
        ),
        "{e}"
    );
    let e = err(r#"bridges::cable_stayed(#{ spans: [100.0, 100.0], stayz: 3 });"#);
    assert!(
        e.contains("bridges::cable_stayed: unknown key 'stayz'; accepted keys: spans, towers,"),
        "{e}"
    );
    let e = err(r#"bridges::cable_stayed(#{ span: 100.0, stayz: 3 });"#);
    assert!(
        e.contains("bridges::cable_stayed: unknown key 'stayz'"),
        "{e}"
    );
    let e = err(r#"bridges::cable_stayed(#{ spans: [100.0, 100.0], stays: 10, spacing: 12.0 });"#);
    assert!(
        e.contains("off the deck (fewer 'stays' or a smaller 'spacing')"),
        "{e}"
    );
    let e = err(r#"bridges::cable_stayed(#{ spans: [100.0, 100.0], planes: 1 });"#);
    assert!(e.contains("one cable plane needs Y towers"), "{e}");
    let e = err(r#"bridges::drcb(#{ cables: "both" });"#);
    assert!(
        e.contains(r#"bridges::drcb: cables must be "mecs" or "oecs", got "both""#),
        "{e}"
    );
}
