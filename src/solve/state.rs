//! The solution state of a model: nodal displacements and rotations, each element's own
//! committed state, and the load the state is in equilibrium with. Kept apart from the
//! model and serialisable, so a run can be checkpointed and resumed.

use super::assembly::NodeVec;
use crate::model::element::vec3::{exp_so3, mat_mul, IDENTITY, M3};
use crate::model::element::{Element, ElementState, Trial};
use crate::model::Model;
use serde::{Deserialize, Serialize};

/// Displacements, rotations and committed element states.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Translation of every node (m).
    pub u: Vec<[f64; 3]>,
    /// Rotation matrix of every node (identity for nodes without rotations).
    pub rot: Vec<M3<f64>>,
    /// Each element's own committed state, by element id.
    pub elements: Vec<ElementState>,
    /// The external load (node space) this state is in equilibrium with: the constant load
    /// pattern a further static analysis starts from (OpenSees' `loadConst`). Zero in the
    /// undeformed state.
    #[serde(default)]
    pub applied: Vec<NodeVec>,
    /// The gravity (m/s²) whose self-weight `applied` holds: the beams' weight between
    /// their nodes, which their section forces leave out. Zero in the undeformed state.
    #[serde(default)]
    pub gravity: f64,
}

impl State {
    /// The undeformed state of `model`, every element in its initial state (cables at
    /// their initial force P0).
    pub fn undeformed(model: &Model) -> Self {
        let n = model.nodes.len();
        State {
            u: vec![[0.0; 3]; n],
            rot: vec![IDENTITY; n],
            elements: model
                .elements
                .iter()
                .map(|e| e.element().initial_state(model))
                .collect(),
            applied: vec![[0.0; 6]; n],
            gravity: 0.0,
        }
    }

    /// Does the state hold every node and element of `model`?
    pub fn covers(&self, model: &Model) -> bool {
        self.u.len() == model.nodes.len()
            && self.elements.len() == model.elements.len()
            && self.applied.len() == model.nodes.len()
    }

    /// Bring a state made for a smaller model up to `model` (nodes and elements added since
    /// start undeformed).
    pub fn extend_to(&mut self, model: &Model) {
        if self.covers(model) {
            return;
        }
        let fresh = State::undeformed(model);
        self.u.extend_from_slice(&fresh.u[self.u.len()..]);
        self.rot.extend_from_slice(&fresh.rot[self.rot.len()..]);
        self.elements
            .extend_from_slice(&fresh.elements[self.elements.len()..]);
        self.applied.resize(self.u.len(), [0.0; 6]);
    }

    /// The trial motion of element `e`'s nodes.
    pub fn trial<'a>(&'a self, model: &Model, e: &dyn Element) -> Trial<'a> {
        let [a, b] = e.nodes();
        Trial {
            x: [model.nodes[a], model.nodes[b]],
            u: [self.u[a], self.u[b]],
            rot: [&self.rot[a], &self.rot[b]],
        }
    }

    /// Chord as built and end-displacement difference of the element between `a` and `b`.
    pub fn chord(&self, model: &Model, a: usize, b: usize) -> ([f64; 3], [f64; 3]) {
        let (xa, xb) = (model.nodes[a], model.nodes[b]);
        let (ua, ub) = (self.u[a], self.u[b]);
        (
            [xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]],
            [ub[0] - ua[0], ub[1] - ua[1], ub[2] - ua[2]],
        )
    }

    /// Current position of node `i`.
    pub fn position(&self, model: &Model, i: usize) -> [f64; 3] {
        let x = model.nodes[i];
        let u = self.u[i];
        [x[0] + u[0], x[1] + u[1], x[2] + u[2]]
    }

    /// Apply the spin increment `w` to node `i`'s rotation: R ← exp(S(w))·R.
    pub fn spin(&mut self, i: usize, w: &[f64; 3]) {
        self.rot[i] = mat_mul(&exp_so3(w), &self.rot[i]);
    }

    /// The rotation vector of node `i` (log of its rotation matrix), for reports.
    pub fn rotation_vector(&self, i: usize) -> [f64; 3] {
        let r = &self.rot[i];
        let c = ((r[0][0] + r[1][1] + r[2][2] - 1.0) / 2.0).clamp(-1.0, 1.0);
        let a = [
            (r[2][1] - r[1][2]) / 2.0,
            (r[0][2] - r[2][0]) / 2.0,
            (r[1][0] - r[0][1]) / 2.0,
        ];
        let s = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let phi = s.atan2(c);
        if s < 1e-12 {
            return a;
        }
        if phi > std::f64::consts::PI - 1e-6 {
            // Near a half turn the axis comes from the symmetric part.
            let d = [r[0][0], r[1][1], r[2][2]];
            let k = (0..3).max_by(|&i, &j| d[i].total_cmp(&d[j])).unwrap_or(0);
            let mut axis = [0.0; 3];
            for (j, ax) in axis.iter_mut().enumerate() {
                *ax = (r[j][k] + r[k][j]) / 2.0;
            }
            axis[k] = ((d[k] + 1.0) / 2.0).max(0.0).sqrt();
            let n = (axis[0].powi(2) + axis[1].powi(2) + axis[2].powi(2)).sqrt();
            return [phi * axis[0] / n, phi * axis[1] / n, phi * axis[2] / n];
        }
        [phi * a[0] / s, phi * a[1] / s, phi * a[2] / s]
    }
}
