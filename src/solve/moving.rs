//! Moving axle loads: a train of vertical point loads travelling along a line of beam
//! elements (a deck beam line) at constant speed.
//!
//! Axle `i` sits at the path coordinate `s_i(t) = start + speed·t − offset_i` (m, measured
//! along the path from its first node, through the nodes as built). While `0 ≤ s_i ≤ L_path`
//! the axle acts on the beam element it is on, at the element coordinate `ξ ∈ [0, 1]`,
//! through the beam's shape functions — not shared linearly between the two nodes:
//!
//! * transverse load components (local y and z) through the cubic Hermite functions
//!   `N1 = 1 − 3ξ² + 2ξ³`, `N2 = L(ξ − 2ξ² + ξ³)`, `N3 = 3ξ² − 2ξ³`, `N4 = L(ξ³ − ξ²)`,
//!   giving end forces `N1·p, N3·p` and end moments `N2·p, N4·p` (about local z for a
//!   local-y load, `θz = dv/dx`; with the opposite sign about local y for a local-z load,
//!   `θy = −dw/dx`);
//! * the axial component (an inclined deck) through the linear functions `1 − ξ`, `ξ`.
//!
//! The decomposition uses the element frame **as built** (the frame the element was
//! created with): the load stays vertical (global −z) and the deck rotations under traffic
//! are small, so the current frame would change the result only at second order.
//! Axles before the first node or past the last node carry nothing.

use super::beamline::{BeamLine, PointMap};
use crate::model::Model;
use crate::solve::assembly::NodeVec;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// A train of vertical axle loads: each load (N, downwards) and its distance behind the
/// first axle (m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxleLoads {
    /// Axle loads (N), acting downwards (−z).
    pub loads: Vec<f64>,
    /// Distance of each axle behind the first axle (m, ≥ 0).
    pub offsets: Vec<f64>,
}

impl AxleLoads {
    /// Check and build a set of axle loads.
    pub fn new(loads: Vec<f64>, offsets: Vec<f64>) -> Result<Self> {
        if loads.is_empty() {
            return Err(Error::input(
                "axle_loads: 'loads' is empty; give at least one axle load (N)",
            ));
        }
        if loads.len() != offsets.len() {
            return Err(Error::input(format!(
                "axle_loads: {} loads but {} offsets; give one offset (m behind the first axle) per load",
                loads.len(),
                offsets.len()
            )));
        }
        for (i, &p) in loads.iter().enumerate() {
            if !p.is_finite() {
                return Err(Error::input(format!(
                    "axle_loads: load {i} must be finite, got {p}"
                )));
            }
        }
        for (i, &o) in offsets.iter().enumerate() {
            if !(o.is_finite() && o >= 0.0) {
                return Err(Error::input(format!(
                    "axle_loads: offset {i} must be >= 0 (m behind the first axle), got {o}"
                )));
            }
        }
        Ok(AxleLoads { loads, offsets })
    }

    /// Sum of the axle loads (N).
    pub fn total(&self) -> f64 {
        self.loads.iter().sum()
    }

    /// Distance from the first to the last axle (m).
    pub fn length(&self) -> f64 {
        self.offsets.iter().copied().fold(0.0, f64::max)
    }
}

/// What a script gives for a moving load: the axles, the path, the speed and where the
/// first axle is at time 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MovingLoad {
    /// The axle loads.
    pub axles: AxleLoads,
    /// Node ids along the path, in the direction of travel; consecutive nodes must be
    /// joined by a beam element.
    pub path: Vec<usize>,
    /// Speed (m/s, ≥ 0).
    pub speed: f64,
    /// Path coordinate of the first axle at time 0 (m; negative = before the path).
    pub start: f64,
}

/// A moving load bound to a model: the path resolved into beam elements.
#[derive(Debug, Clone)]
pub struct MovingPath {
    axles: AxleLoads,
    speed: f64,
    start: f64,
    /// The path as a beam line (shape functions, consistent loads).
    line: BeamLine,
}

impl MovingPath {
    /// Resolve `m.path` into the beam elements of `model`.
    pub fn new(model: &Model, m: &MovingLoad) -> Result<Self> {
        let ctx = "moving load";
        if !(m.speed.is_finite() && m.speed >= 0.0) {
            return Err(Error::input(format!(
                "{ctx}: 'speed' must be >= 0 (m/s), got {}",
                m.speed
            )));
        }
        if !m.start.is_finite() {
            return Err(Error::input(format!(
                "{ctx}: 'start' must be finite, got {}",
                m.start
            )));
        }
        let line = BeamLine::new(model, &m.path, ctx)?;
        Ok(MovingPath {
            axles: m.axles.clone(),
            speed: m.speed,
            start: m.start,
            line,
        })
    }

    /// Length of the path (m).
    pub fn length(&self) -> f64 {
        self.line.length()
    }

    /// Path coordinate of axle `i` at time `t` (m).
    pub fn position(&self, i: usize, t: f64) -> f64 {
        self.start + self.speed * t - self.axles.offsets[i]
    }

    /// The time at which the last axle leaves the path (s); infinite for speed 0.
    pub fn exit_time(&self) -> f64 {
        (self.length() + self.axles.length() - self.start) / self.speed
    }

    /// Add the nodal forces and moments of every axle on the path at time `t` into
    /// `fnode` (node space, global axes).
    pub fn add_forces(&self, t: f64, fnode: &mut [NodeVec]) {
        for (i, &p) in self.axles.loads.iter().enumerate() {
            // Axles off the path carry nothing.
            self.line
                .add_point_load(self.position(i, t), &axle_force(p), fnode);
        }
    }

    /// The axles on the path at time `t`, each as its interpolation on the beam it is on
    /// and its force (global), into `out` (cleared first; allocation-free once `out`
    /// holds as many as there are axles).
    pub fn axles_on_path(&self, t: f64, out: &mut Vec<(PointMap, NodeVec)>) {
        out.clear();
        for (i, &p) in self.axles.loads.iter().enumerate() {
            if let Some(pm) = self.line.at(self.position(i, t)) {
                out.push((pm, axle_force(p)));
            }
        }
    }

    /// How many axles the train has.
    pub fn axle_count(&self) -> usize {
        self.axles.loads.len()
    }
}

/// The force of an axle load `p` (N, acting downwards): global −z.
fn axle_force(p: f64) -> NodeVec {
    [0.0, 0.0, -p, 0.0, 0.0, 0.0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Material, Section};

    fn deck(n: usize, reverse_middle: bool) -> (Model, Vec<usize>) {
        let mut m = Model::new();
        let mat = m
            .add_material(Material {
                e: 2e11,
                nu: 0.3,
                rho: 7850.0,
            })
            .unwrap();
        let sec = m
            .add_section(Section {
                a: 0.1,
                iy: 1e-3,
                iz: 2e-3,
                j: 1e-3,
                ip: 3e-3,
                extra_mass: 0.0,
            })
            .unwrap();
        let nodes: Vec<usize> = (0..=n)
            .map(|i| m.add_node([2.0 * i as f64, 0.0, 0.0]).unwrap())
            .collect();
        for i in 0..n {
            let (a, b) = if reverse_middle && i == n / 2 {
                (nodes[i + 1], nodes[i])
            } else {
                (nodes[i], nodes[i + 1])
            };
            m.add_beam(a, b, mat, sec, None).unwrap();
        }
        (m, nodes)
    }

    /// Requirement: an axle inside an element gives the Hermite end forces and moments
    /// (P·b²(3a + b)/L³ and P·a·b²/L² for a load at a from node 1, b = L − a), whatever
    /// the element's node order; the loads balance the axle; axles off the path carry
    /// nothing.
    #[test]
    fn hermite_loads_and_off_path_axles() {
        for reverse in [false, true] {
            let (m, path) = deck(4, reverse);
            let ml = MovingLoad {
                axles: AxleLoads::new(vec![1000.0, 500.0], vec![0.0, 100.0]).unwrap(),
                path: path.clone(),
                speed: 10.0,
                start: 4.5,
            };
            let mp = MovingPath::new(&m, &ml).unwrap();
            let mut f = vec![[0.0; 6]; m.nodes.len()];
            mp.add_forces(0.0, &mut f);
            // Axle at x = 4.5: element 2..3 (x 4..6), a = 0.5, b = 1.5, L = 2.
            let (p, a, b, l): (f64, f64, f64, f64) = (1000.0, 0.5, 1.5, 2.0);
            let fz1 = -p * b * b * (3.0 * a + b) / l.powi(3);
            let fz2 = -p * a * a * (a + 3.0 * b) / l.powi(3);
            // A downward load gives a hogging moment at the left end: about +y there.
            let my1 = p * a * b * b / (l * l);
            let my2 = -p * a * a * b / (l * l);
            assert!((f[2][2] - fz1).abs() < 1e-9, "{} vs {fz1}", f[2][2]);
            assert!((f[3][2] - fz2).abs() < 1e-9);
            assert!((f[2][4] - my1).abs() < 1e-9, "{} vs {my1}", f[2][4]);
            assert!((f[3][4] - my2).abs() < 1e-9);
            let sum: f64 = f.iter().map(|v| v[2]).sum();
            assert!(
                (sum + 1000.0).abs() < 1e-9,
                "the second axle is off the path"
            );
        }
    }

    /// Requirement: a path that leaves the beam line is refused, naming the nodes.
    #[test]
    fn path_must_follow_beams() {
        let (m, path) = deck(3, false);
        let ml = MovingLoad {
            axles: AxleLoads::new(vec![1.0], vec![0.0]).unwrap(),
            path: vec![path[0], path[2]],
            speed: 1.0,
            start: 0.0,
        };
        let e = MovingPath::new(&m, &ml).unwrap_err().to_string();
        assert!(e.contains("nodes 0 and 2 are not joined"), "{e}");
    }
}
