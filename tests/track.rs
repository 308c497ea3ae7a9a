//! Verification of the track laid on a deck:
//! weights add up, and a rail on pads and ballast behaves as a beam on an elastic foundation.

use stayrail::model::{Material, Model, Section};
use stayrail::script::{create_engine, ScriptEnv};
use stayrail::solve::statics::{StaticSolver, StaticsOptions};
use stayrail::solve::State;
use stayrail::track::deck::{lay_track, TrackSpec};

fn deck(m: &mut Model, n: usize, dx: f64) -> Vec<usize> {
    let mat = m
        .add_material(Material {
            e: 2.06e11,
            nu: 0.3,
            rho: 7850.0,
        })
        .unwrap();
    let sec = m
        .add_section(Section {
            a: 0.8,
            iy: 1.5,
            iz: 20.0,
            j: 3.0,
            ip: 21.5,
            extra_mass: 0.0,
        })
        .unwrap();
    let d: Vec<usize> = (0..=n)
        .map(|i| m.add_node([i as f64 * dx, 0.0, 0.0]).unwrap())
        .collect();
    for i in 0..n {
        m.add_beam(d[i], d[i + 1], mat, sec, None).unwrap();
    }
    d
}

fn solve(m: &Model) -> (State, StaticSolver<'_>) {
    let mut st = State::undeformed(m);
    let mut s = StaticSolver::new(m).unwrap();
    s.solve(&mut st, &StaticsOptions::default()).unwrap();
    (st, s)
}

/// Requirement: the track's weight (rails, half-sleepers, ballast on the deck) is what the
/// spec says, and all of it reaches the supports (1e-9 relative).
#[test]
fn track_weight_reaches_the_supports() {
    let mut m = Model::new();
    let d = deck(&mut m, 4, 6.0);
    m.fix(d[0], "x y z rx").unwrap();
    m.fix(d[4], "y z rx").unwrap();
    let bare = m.total_mass();
    let spec = TrackSpec::new(d.clone());
    let t = lay_track(&mut m, &spec).unwrap();
    m.set_gravity(9.81).unwrap();
    // Stations every 0.6 m over 24 m of deck (41) plus 50 on each approach (30 m).
    let n_deck = 41;
    let n_app = 50;
    assert_eq!(t.x.len(), n_deck + 2 * n_app);
    let track_len = t.x.last().unwrap() - t.x[0];
    let expect = 2.0 * 60.64 * track_len
        + 2.0 * 125.5 * t.x.len() as f64
        + 1800.0 * 1.2 * 0.6 * n_deck as f64;
    let added = m.total_mass() - bare;
    assert!(
        (added - expect).abs() < 1e-9 * expect,
        "{added} vs {expect}"
    );
    let (st, mut s) = solve(&m);
    let r = s.reactions(&st);
    let fz: f64 = r.iter().map(|f| f[2]).sum();
    let w = m.total_mass() * 9.81;
    assert!((fz - w).abs() < 1e-9 * w, "reactions {fz} vs weight {w}");
}

/// Requirement: a point load on a rail far from its ends, with the deck held rigid, deflects
/// the rail as Winkler's beam on an elastic foundation, w = P·β/(2k) with the foundation
/// modulus k = (pad and ballast in series)/spacing and β = (k/(4EI))^(1/4), within 5%
/// (the discrete support at 0.6 m spacing is the difference).
#[test]
fn rail_on_pads_and_ballast_is_a_winkler_beam() {
    let mut m = Model::new();
    let d = deck(&mut m, 10, 6.0);
    let spec = TrackSpec::new(d.clone());
    let t = lay_track(&mut m, &spec).unwrap();
    // Hold the deck rigid: every deck node, including those the track added at sleepers.
    for &n in d.iter().chain(&t.deck_nodes) {
        m.fix(n, "all").unwrap();
    }
    let mid = t.rail_nodes[0].len() / 2;
    let node = t.rail_nodes[0][mid];
    let p = 1.0e5;
    m.add_load(node, [0.0, 0.0, -p, 0.0, 0.0, 0.0]).unwrap();
    let (st, _) = solve(&m);
    let (kp, kb) = (spec.pad.k[2], spec.ballast.k[2]);
    let k = kp * kb / (kp + kb) / spec.spacing;
    let ei = spec.rail.material.e * spec.rail.section.iy;
    let beta = (k / (4.0 * ei)).powf(0.25);
    let w_ref = p * beta / (2.0 * k);
    let w = -st.u[node][2];
    println!("rail deflection {w:.6e} m, Winkler {w_ref:.6e} m");
    assert!((w - w_ref).abs() < 0.05 * w_ref, "{w} vs {w_ref}");
    // The other rail carries nothing.
    let other = st.u[t.rail_nodes[1][mid]][2];
    assert!(other.abs() < 1e-9 * w, "other rail moved {other}");
}

/// Requirement: a track laid off the deck axis (offset e) loads the deck eccentrically: two
/// equal rail loads P at midspan twist a deck held in torsion at both ends by
/// θ = T L / (4 G J), T = 2 P e (St Venant torsion of a shaft fixed at both ends, the torque
/// at midspan; the rails spread it over a few sleepers, hence 3 %), and a second track at
/// −e on the same deck is laid beside it.
#[test]
fn a_track_off_the_axis_twists_the_deck() {
    let (engine, _) = create_engine(ScriptEnv::new(
        std::env::temp_dir().join("stayrail-track-offset"),
        None,
    ));
    let r: rhai::Map = engine
        .eval(
            r#"
            let m = model();
            let c = material(#{ e: 3.45e10, nu: 0.2, rho: 2500 });
            let s = section(#{ a: 6.0, iy: 5.0, iz: 40.0, j: 0.5 });
            let d = [];
            for i in 0..=30 { d.push(m.node(i * 2.0, 0, 0)); }
            for i in 0..30 { m.beam(d[i], d[i + 1], c, s); }
            m.fix(d[0], "x y z rx");
            m.fix(d[30], "y z rx");
            let t = m.track(#{ deck: d, offset: 2.0, approach: 3.0 });
            let t2 = m.track(#{ deck: d, offset: -2.0, approach: 3.0 });
            m.statics();
            let mid = 0; let y = [];
            for (n, i) in t.rail_nodes("left") { if (m.coords(n)[0] - 30.0).abs() < 1e-9 { mid = i; } }
            let left = t.rail_nodes("left")[mid]; let right = t.rail_nodes("right")[mid];
            let before = m.disp(d[15])[3];
            m.load(left, [0.0, 0.0, -1.0e5, 0.0, 0.0, 0.0]);
            m.load(right, [0.0, 0.0, -1.0e5, 0.0, 0.0, 0.0]);
            m.statics();
            #{ rx: m.disp(d[15])[3] - before, yl: m.coords(left)[1], yr: m.coords(right)[1],
               y2: m.coords(t2.rail_nodes("left")[mid])[1] }
            "#,
        )
        .unwrap();
    let g = 3.45e10 / (2.0 * 1.2);
    let theta = 2.0 * 1.0e5 * 2.0 * 60.0 / (4.0 * g * 0.5);
    let rx = r["rx"].as_float().unwrap();
    println!("midspan twist {rx:.4e} rad, St Venant {theta:.4e} rad");
    // the load on the left of the axis (y > 0) pushed down: rotation about +x is negative
    assert!(((-rx) / theta - 1.0).abs() < 0.03, "{rx} vs {theta}");
    assert_eq!(r["yl"].as_float().unwrap(), 2.75);
    assert_eq!(r["yr"].as_float().unwrap(), 1.25);
    assert_eq!(r["y2"].as_float().unwrap(), -1.25);
}
