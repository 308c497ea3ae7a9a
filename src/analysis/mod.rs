//! Analyses run from end to end, above the solution core: the drivers that join the
//! integrators of [`crate::solve`] with the recorders of [`crate::results`], and the
//! train–track–bridge coupling, which joins them with [`crate::train`], [`crate::track`]
//! and [`crate::contact`]. Nothing below depends on this layer.

pub mod checkpoint;
pub mod checks;
pub mod passage;
pub mod transient;
