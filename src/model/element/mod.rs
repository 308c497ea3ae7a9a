//! Element families. Each file answers, at a trial state, the questions the solvers ask:
//! resisting force, tangent stiffness, mass, damping. The model stores element *definitions*
//! (nodes and properties); the state the elements read lives in `solve::State`.

pub mod beam;
pub mod cable;
pub mod spring;
pub mod vec3;
