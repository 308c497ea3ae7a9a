//! The three-span MECS cable-stayed bridge the benchmarks share (`benches/transient.rs`,
//! `benches/coupled.rs`).

use stayrail::model::cable::StaySpec;
use stayrail::model::{Material, Model, Section};

/// Spans 180 + `main_span` + 180 m, a spine deck beam at z = 0, two towers from z = −40 m
/// to 120 m, 16 stays on each side of each tower (single plane), each stay with `segments`
/// MECS segments. Deck elements of `dx` m, tower elements of `dz` m. Returns the model and
/// the deck line (node ids, west to east).
pub fn cable_stayed(dx: f64, dz: f64, segments: usize, main_span: f64) -> (Model, Vec<usize>) {
    let mut m = Model::new();
    let steel = m
        .add_material(Material {
            e: 2.06e11,
            nu: 0.3,
            rho: 7850.0,
        })
        .unwrap();
    let concrete = m
        .add_material(Material {
            e: 3.45e10,
            nu: 0.2,
            rho: 2500.0,
        })
        .unwrap();
    let deck_sec = m
        .add_section(Section {
            a: 1.2,
            iy: 2.5,
            iz: 60.0,
            j: 5.0,
            ip: 62.5,
            extra_mass: 15000.0,
        })
        .unwrap();
    let tower_sec = m
        .add_section(Section {
            a: 30.0,
            iy: 150.0,
            iz: 150.0,
            j: 200.0,
            ip: 300.0,
            extra_mass: 0.0,
        })
        .unwrap();
    let length = 360.0 + main_span;
    let nd = (length / dx).round() as usize;
    let deck: Vec<usize> = (0..=nd)
        .map(|i| m.add_node([dx * i as f64, 0.0, 0.0]).unwrap())
        .collect();
    for w in deck.windows(2) {
        m.add_beam(w[0], w[1], steel, deck_sec, None).unwrap();
    }
    m.fix(deck[0], "x y z rx").unwrap();
    m.fix(deck[nd], "y z rx").unwrap();
    let at = |x: f64| deck[(x / dx).round() as usize];
    for xt in [180.0, 180.0 + main_span] {
        let nz = (160.0 / dz).round() as usize;
        let mut tower = Vec::with_capacity(nz + 1);
        for k in 0..=nz {
            let z = -40.0 + dz * k as f64;
            if z.abs() < 1e-9 {
                tower.push(at(xt));
            } else {
                tower.push(m.add_node([xt, 0.0, z]).unwrap());
            }
        }
        m.fix(tower[0], "all").unwrap();
        for w in tower.windows(2) {
            m.add_beam(w[0], w[1], concrete, tower_sec, None).unwrap();
        }
        for k in 0..16 {
            let top = tower[((100.0 + 4.0 * k as f64) / dz).round() as usize];
            for side in [-1.0, 1.0] {
                let d = 20.0 + 10.0 * k as f64;
                m.add_stay(
                    top,
                    at(xt + side * d),
                    StaySpec {
                        e: 1.95e11,
                        area: 0.008,
                        rho: 8000.0,
                        tension: 4.0e6,
                        segments,
                        slack: false,
                    },
                )
                .unwrap();
            }
        }
    }
    m.set_gravity(9.81).unwrap();
    (m, deck)
}
