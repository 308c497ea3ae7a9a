//! The track: the ballasted two-layer track laid on a deck line, and the irregularity
//! spectra and samples of its rails.

pub mod deck;
pub mod irregularity;
