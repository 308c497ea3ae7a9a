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

use crate::model::element::vec3::{norm, sub, M3};
use crate::model::{ElementDef, Model};
use crate::solve::assembly::NodeVec;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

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

/// One beam element of a prepared path.
#[derive(Debug, Clone, Copy)]
struct Segment {
    /// The element's own end nodes (its node order, not necessarily the path's).
    nodes: [usize; 2],
    /// Does the path run from the element's second node to its first?
    reversed: bool,
    /// Length as built (m).
    length: f64,
    /// Element frame as built (columns: local x, y, z).
    frame: M3<f64>,
}

/// A moving load bound to a model: the path resolved into beam elements.
#[derive(Debug, Clone)]
pub struct MovingPath {
    axles: AxleLoads,
    speed: f64,
    start: f64,
    segments: Vec<Segment>,
    /// Path coordinate of each path node (m), starting at 0.
    stations: Vec<f64>,
}

impl MovingPath {
    /// Resolve `m.path` into the beam elements of `model`.
    pub fn new(model: &Model, m: &MovingLoad) -> Result<Self> {
        let ctx = "moving load";
        if m.path.len() < 2 {
            return Err(Error::input(format!(
                "{ctx}: 'path' needs at least two node ids (got {})",
                m.path.len()
            )));
        }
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
        for &n in &m.path {
            model.check_node(ctx, n)?;
        }
        let mut beams: HashMap<(usize, usize), usize> = HashMap::new();
        for (id, e) in model.elements.iter().enumerate() {
            if let ElementDef::Beam { nodes: [a, b], .. } = e {
                beams.entry((*a.min(b), *a.max(b))).or_insert(id);
            }
        }
        let mut segments = Vec::with_capacity(m.path.len() - 1);
        let mut stations = Vec::with_capacity(m.path.len());
        stations.push(0.0);
        for w in m.path.windows(2) {
            let (p, q) = (w[0], w[1]);
            let Some(&id) = beams.get(&(p.min(q), p.max(q))) else {
                return Err(Error::input(format!(
                    "{ctx}: path nodes {p} and {q} are not joined by a beam element; the path must follow a beam line node by node"
                )));
            };
            let ElementDef::Beam { nodes, frame, .. } = &model.elements[id] else {
                unreachable!("the map holds beams only")
            };
            let length = norm(&sub(&model.nodes[q], &model.nodes[p]));
            segments.push(Segment {
                nodes: *nodes,
                reversed: nodes[0] != p,
                length,
                frame: *frame,
            });
            stations.push(stations.last().copied().unwrap_or(0.0) + length);
        }
        Ok(MovingPath {
            axles: m.axles.clone(),
            speed: m.speed,
            start: m.start,
            segments,
            stations,
        })
    }

    /// Length of the path (m).
    pub fn length(&self) -> f64 {
        self.stations.last().copied().unwrap_or(0.0)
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
        let total = self.length();
        for (i, &p) in self.axles.loads.iter().enumerate() {
            let s = self.position(i, t);
            if !(0.0..=total).contains(&s) {
                continue;
            }
            // The segment holding s: the last station ≤ s (the final node belongs to the last).
            let k = (self.stations.partition_point(|&x| x <= s) - 1).min(self.segments.len() - 1);
            let seg = &self.segments[k];
            let along = ((s - self.stations[k]) / seg.length).clamp(0.0, 1.0);
            let xi = if seg.reversed { 1.0 - along } else { along };
            add_point_load(seg, xi, &[0.0, 0.0, -p], fnode);
        }
    }
}

/// Equivalent nodal loads of the point load `g` (global) at element coordinate `xi` of
/// `seg`, added into `fnode`.
fn add_point_load(seg: &Segment, xi: f64, g: &[f64; 3], fnode: &mut [NodeVec]) {
    let r = &seg.frame;
    let l = seg.length;
    // Local components: p_j = (column j of the frame) · g.
    let p: [f64; 3] = std::array::from_fn(|j| r[0][j] * g[0] + r[1][j] * g[1] + r[2][j] * g[2]);
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let n1 = 1.0 - 3.0 * x2 + 2.0 * x3;
    let n2 = l * (xi - 2.0 * x2 + x3);
    let n3 = 3.0 * x2 - 2.0 * x3;
    let n4 = l * (x3 - x2);
    // Local end forces and moments at the element's node 1 and node 2.
    let f1 = [(1.0 - xi) * p[0], n1 * p[1], n1 * p[2]];
    let m1 = [0.0, -n2 * p[2], n2 * p[1]];
    let f2 = [xi * p[0], n3 * p[1], n3 * p[2]];
    let m2 = [0.0, -n4 * p[2], n4 * p[1]];
    let to_global = |v: &[f64; 3]| -> [f64; 3] {
        std::array::from_fn(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
    };
    for (node, f, m) in [(seg.nodes[0], f1, m1), (seg.nodes[1], f2, m2)] {
        let (fg, mg) = (to_global(&f), to_global(&m));
        for d in 0..3 {
            fnode[node][d] += fg[d];
            fnode[node][3 + d] += mg[d];
        }
    }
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
