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
