//! The track: irregularity spectra and samples (the track-on-deck model comes later).

pub mod irregularity;
