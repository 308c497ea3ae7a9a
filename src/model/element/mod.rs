//! Element families. Each file holds one element: its definition (nodes and properties, as
//! the model stores it) and its answers, at a trial motion, to the questions the solvers
//! ask through [`Element`]: resisting force, tangent stiffness, mass, damping, equivalent
//! loads of self-weight, and the commit of its own state. The state the elements read
//! (displacements, rotations, each element's [`ElementState`]) lives in `solve::State`.
//!
//! A new element is one file with a definition type implementing [`Element`], and one
//! variant of [`crate::model::ElementDef`] (with its arm in `ElementDef::element`).

pub mod beam;
pub mod cable;
pub mod spring;
pub mod vec3;

use crate::model::Model;
use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};
use vec3::{M3, V3};

/// A local element matrix: 12×12, of which a two-node element with three DOFs per node
/// uses the leading 6×6 block.
pub type LocalMatrix = SMatrix<f64, 12, 12>;

/// The trial motion of an element's two nodes: positions as built, displacements, and
/// rotation matrices (identity for nodes without rotations).
#[derive(Debug, Clone, Copy)]
pub struct Trial<'a> {
    /// Positions as built.
    pub x: [V3<f64>; 2],
    /// Displacements.
    pub u: [V3<f64>; 2],
    /// Rotations (global, from the undeformed state).
    pub rot: [&'a M3<f64>; 2],
}

impl Trial<'_> {
    /// Chord as built and end-displacement difference (node 2 minus node 1).
    pub fn chord(&self) -> (V3<f64>, V3<f64>) {
        let [x1, x2] = self.x;
        let [u1, u2] = self.u;
        (
            [x2[0] - x1[0], x2[1] - x1[1], x2[2] - x1[2]],
            [u2[0] - u1[0], u2[1] - u1[1], u2[2] - u1[2]],
        )
    }
}

/// The committed state an element keeps of its own, beyond the nodal motion: restored
/// with the rest of a state when a step is reverted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub enum ElementState {
    /// The element keeps nothing (it is elastic in the nodal motion alone).
    #[default]
    None,
    /// A cable segment's updated-Lagrangian reference.
    Cable(cable::CableCommit),
}

/// What the solvers ask of an element. Local DOFs are the element's nodes in order, each
/// with [`Element::node_dofs`] components (ux uy uz, then rx ry rz when 6).
pub trait Element {
    /// Kind name for messages.
    fn kind(&self) -> &'static str;

    /// End nodes.
    fn nodes(&self) -> [usize; 2];

    /// DOFs per node it connects: 6 (translations and rotations) or 3 (translations).
    fn node_dofs(&self) -> usize;

    /// Mass per unit length (kg/m), for the total mass and self-weight.
    fn mass_per_length(&self, _model: &Model) -> f64 {
        0.0
    }

    /// Resisting force (local DOFs) at the trial motion `at` with its committed state
    /// `own`, into `f`; and, if asked, the symmetric part of the tangent into `k`.
    fn response(
        &self,
        model: &Model,
        at: &Trial,
        own: &ElementState,
        f: &mut [f64; 12],
        k: Option<&mut LocalMatrix>,
    );

    /// Mass matrix (local DOFs, the frame as built) into `m`; false if it has none.
    fn mass(&self, _model: &Model, _m: &mut LocalMatrix) -> bool {
        false
    }

    /// Damping matrix of its own dashpots into `c`; false if it has none.
    fn damping(&self, _c: &mut LocalMatrix) -> bool {
        false
    }

    /// Equivalent nodal loads (local DOFs) of its self-weight under gravity `g` (−z) into
    /// `f`; the default lumps half the weight at each node.
    fn self_weight(&self, model: &Model, g: f64, f: &mut [f64; 12]) {
        let w = self.mass_per_length(model) * g * model.length_between(self.nodes());
        let nd = self.node_dofs();
        f[2] -= w / 2.0;
        f[nd + 2] -= w / 2.0;
    }

    /// Its own state in the undeformed model, before any analysis.
    fn initial_state(&self, _model: &Model) -> ElementState {
        ElementState::None
    }

    /// Add `dl` times its initial force to its committed state (the prestress ramped with
    /// the load in a first static analysis); nothing for an element without prestress.
    fn add_prestress(&self, _model: &Model, _own: &mut ElementState, _dl: f64) {}

    /// Make the trial motion `at` its committed reference.
    fn commit(&self, _model: &Model, _at: &Trial, _own: &mut ElementState) {}

    /// Axial strain of its material at the trial motion (0 where it has none), for the
    /// plausibility check of a static equilibrium.
    fn axial_strain(&self, _model: &Model, _at: &Trial, _own: &ElementState) -> f64 {
        0.0
    }

    /// Whether it belongs to the structure that Rayleigh damping acts on by default
    /// (springs and dashpots carry their own damping).
    fn in_structure(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::vec3::{exp_so3, mat_mul};
    use super::*;
    use crate::model::cable::StaySpec;

    /// One element of each kind: a beam, a one-segment stay, a spring.
    fn model() -> Model {
        let mut m = Model::new();
        let (mat, sec) = crate::model::fixtures::steel_section(&mut m);
        let n: Vec<usize> = [
            [0.0, 0.0, 0.0],
            [6.0, 1.0, 2.0],
            [0.0, 0.0, 10.0],
            [8.0, 0.0, 4.0],
            [1.0, 1.0, 1.0],
            [1.0, 2.0, 0.5],
        ]
        .into_iter()
        .map(|x| m.add_node(x).unwrap())
        .collect();
        m.add_beam(n[0], n[1], mat, sec, None).unwrap();
        let spec = StaySpec {
            e: 1.95e11,
            area: 0.004,
            rho: 7850.0,
            tension: 2e6,
            segments: 1,
            slack: true,
        };
        m.add_stay(n[2], n[3], spec).unwrap();
        m.add_spring(n[4], n[5], [1e6, 2e6, 3e6], [1e3, 0.0, 0.0])
            .unwrap();
        m
    }

    /// Requirement: through the [`Element`] trait, every element's tangent is the
    /// derivative of its resisting force: the symmetric part of central differences (spins
    /// for rotations, `R ← exp(S(δw))·R`) agrees to 1e-6 of the largest entry.
    #[test]
    fn every_element_tangent_matches_central_differences() {
        let m = model();
        for def in &m.elements {
            let e = def.element();
            let own = e.initial_state(&m);
            let nd = e.node_dofs();
            let [a, b] = e.nodes();
            let x = [m.nodes[a], m.nodes[b]];
            let u = [[0.01, -0.02, 0.015], [0.03, 0.01, -0.02]];
            let rot = [exp_so3(&[0.02, -0.01, 0.03]), exp_so3(&[-0.03, 0.02, 0.01])];
            let force = |u: &[V3<f64>; 2], rot: &[M3<f64>; 2]| {
                let at = Trial {
                    x,
                    u: *u,
                    rot: [&rot[0], &rot[1]],
                };
                let mut f = [0.0; 12];
                e.response(&m, &at, &own, &mut f, None);
                f
            };
            let at = Trial {
                x,
                u,
                rot: [&rot[0], &rot[1]],
            };
            let mut f = [0.0; 12];
            let mut k = LocalMatrix::zeros();
            e.response(&m, &at, &own, &mut f, Some(&mut k));
            let n = 2 * nd;
            let h = 1e-7;
            let mut kn = LocalMatrix::zeros();
            for j in 0..n {
                let (node, d) = (j / nd, j % nd);
                let shifted = |s: f64| {
                    let (mut u2, mut r2) = (u, rot);
                    if d < 3 {
                        u2[node][d] += s;
                    } else {
                        let mut w = [0.0; 3];
                        w[d - 3] = s;
                        r2[node] = mat_mul(&exp_so3(&w), &rot[node]);
                    }
                    force(&u2, &r2)
                };
                let (fp, fm) = (shifted(h), shifted(-h));
                for i in 0..n {
                    kn[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
                }
            }
            let scale = k.abs().max();
            for i in 0..n {
                for j in 0..n {
                    let sym = 0.5 * (kn[(i, j)] + kn[(j, i)]);
                    assert!(
                        (sym - k[(i, j)]).abs() <= 1e-6 * scale,
                        "{}: K[{i}][{j}] = {} but differences give {sym}",
                        e.kind(),
                        k[(i, j)]
                    );
                }
            }
        }
    }

    /// Requirement: an element's mass matrix holds its mass: the translational rigid-body
    /// mass in each direction is mass per length × length (springs: none).
    #[test]
    fn every_element_mass_sums_to_its_mass() {
        let m = model();
        for def in &m.elements {
            let e = def.element();
            let mut mm = LocalMatrix::zeros();
            let has = e.mass(&m, &mut mm);
            let total = e.mass_per_length(&m) * m.length_between(e.nodes());
            assert_eq!(has, total > 0.0, "{}", e.kind());
            if !has {
                continue;
            }
            let nd = e.node_dofs();
            for d in 0..3 {
                // rigid translation in d: unit at both nodes' d
                let idx = [d, nd + d];
                let s: f64 = idx
                    .iter()
                    .flat_map(|&i| idx.iter().map(move |&j| (i, j)))
                    .map(|(i, j)| mm[(i, j)])
                    .sum();
                assert!(
                    (s - total).abs() <= 1e-9 * total,
                    "{} direction {d}: {s} vs {total}",
                    e.kind()
                );
            }
        }
    }
}
