//! The typed error of stayrail. Every failure a user can cause or meet is a value of
//! [`Error`]; the script layer turns it into a Rhai error carrying the script position.

use std::fmt;

/// Result alias used throughout the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// Everything that can go wrong in stayrail, with a message that names the offending thing.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input: an unknown id, a zero length, a negative area, a missing or unknown key.
    #[error("{0}")]
    Input(String),
    /// A singular system: a rigid-body motion or a free node left unrestrained.
    #[error("singular system: node {node} is free in direction {dof} (no stiffness holds it); fix it or connect it")]
    Singular {
        /// Node id (as scripts see it).
        node: usize,
        /// Direction name: ux uy uz rx ry rz.
        dof: &'static str,
    },
    /// A nonlinear solution (static load step or time step) that did not converge.
    #[error("{0}")]
    NoConvergence(String),
    /// An equilibrium that was found but cannot stand: negative pivots of the tangent (a
    /// buckled or snapping structure), or strains no bridge material survives.
    #[error("{0}")]
    Unstable(String),
    /// The user pressed Ctrl-C while an analysis was running.
    #[error("interrupted by the user")]
    Interrupted,
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
}

impl Error {
    /// Shorthand for an [`Error::Input`] from anything printable.
    pub fn input(msg: impl fmt::Display) -> Self {
        Error::Input(msg.to_string())
    }
}
