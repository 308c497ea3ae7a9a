//! The track: the ballasted two-layer track laid on a deck line.

pub mod deck;
