//! What is *done* to a model: DOF numbering, sparse assembly, linear solution, nonlinear
//! statics, the initial-shape method, modal analysis, and the nonlinear transient analysis
//! (Newmark-β / HHT-α with moving axle loads, and the [`newmark::Interaction`] a coupled
//! load such as a train plugs into). Algorithms borrow a [`crate::model::Model`] and a
//! [`State`]; matrices and factorisations live in their own workspaces. This layer knows
//! nothing of recorders, trains or scripts ([`crate::analysis`] joins them).

pub mod assembly;
pub mod beamline;
pub mod dofs;
pub mod eigen;
pub mod iqn;
pub mod linear;
pub mod modal;
pub mod moving;
pub mod newmark;
pub mod newton;
pub mod shape;
pub mod state;
pub mod statics;

pub use state::State;
