//! The stay-cable builder: one stay between two anchor nodes, as many short segments with
//! internal nodes (MECS, the paper's multi-element cable system) or as one element with
//! Ernst's equivalent modulus (OECS).
//!
//! `tension` is the initial force P0 of every segment in the geometry as built (the straight
//! chord): the paper's "initial cable force" that the self-weight analysis starts from. The
//! tension at the self-weight state is the result of `statics` (read it with `m.tension(c)`),
//! and `m.shape(...)` (the zero-displacement method) adjusts P0 so that the deck anchors end
//! where they were built.

use super::element::cable::{ernst_modulus, CableSegment};
use super::{ElementDef, Model, Stay};
use crate::{Error, Result};

/// What a script gives to build a stay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaySpec {
    /// Young's modulus (Pa).
    pub e: f64,
    /// Metallic area (m²).
    pub area: f64,
    /// Density (kg/m³) for mass and self-weight (sheath and PE may be included in it).
    pub rho: f64,
    /// Initial force P0 of each segment (N).
    pub tension: f64,
    /// Number of segments; 1 = OECS (Ernst modulus).
    pub segments: usize,
    /// Tension-only segments.
    pub slack: bool,
}

impl Model {
    /// Add a stay from node `a` to node `b`; returns the stay (cable) id.
    pub fn add_stay(&mut self, a: usize, b: usize, s: StaySpec) -> Result<usize> {
        let ctx = "cable";
        self.check_node(ctx, a)?;
        self.check_node(ctx, b)?;
        let chord = super::element::vec3::sub(&self.nodes[b], &self.nodes[a]);
        if super::element::vec3::norm(&chord) <= 0.0 {
            return Err(Error::input(format!(
                "{ctx}: nodes {a} and {b} are at the same position (zero length)"
            )));
        }
        for (k, v) in [("e", s.e), ("area", s.area)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(Error::input(format!("{ctx}: '{k}' must be > 0, got {v}")));
            }
        }
        if !(s.rho >= 0.0 && s.rho.is_finite()) {
            return Err(Error::input(format!(
                "{ctx}: 'rho' must be >= 0, got {}",
                s.rho
            )));
        }
        if !s.tension.is_finite() || s.tension < 0.0 {
            return Err(Error::input(format!(
                "{ctx}: 'tension' must be >= 0, got {}",
                s.tension
            )));
        }
        if s.segments == 0 || s.segments > 10_000 {
            return Err(Error::input(format!(
                "{ctx}: 'segments' must be between 1 and 10000, got {}",
                s.segments
            )));
        }
        let id = self.stays.len();
        let (xa, xb) = (self.nodes[a], self.nodes[b]);
        let mut nodes = vec![a];
        for k in 1..s.segments {
            let t = k as f64 / s.segments as f64;
            let x = [
                xa[0] + t * (xb[0] - xa[0]),
                xa[1] + t * (xb[1] - xa[1]),
                xa[2] + t * (xb[2] - xa[2]),
            ];
            nodes.push(self.add_node(x)?);
        }
        nodes.push(b);
        let mut elements = Vec::with_capacity(s.segments);
        for w in nodes.windows(2) {
            self.elements.push(ElementDef::Cable(CableSegment {
                nodes: [w[0], w[1]],
                stay: id,
            }));
            elements.push(self.elements.len() - 1);
        }
        self.stays.push(Stay {
            nodes,
            elements,
            e: s.e,
            area: s.area,
            rho: s.rho,
            tension: s.tension,
            oecs: s.segments == 1,
            slack: s.slack,
        });
        Ok(id)
    }

    /// The modulus a cable segment starts with: E for MECS segments, Ernst's equivalent
    /// modulus at stress P0/A for a one-element stay (OECS).
    pub fn initial_modulus(&self, stay: usize) -> f64 {
        let s = &self.stays[stay];
        if !s.oecs {
            return s.e;
        }
        let (a, b) = (s.nodes[0], s.nodes[1]);
        self.ernst(stay, a, b, s.tension)
    }

    /// Ernst's modulus of stay `stay` (one element between `a` and `b`) at tension `t`.
    pub fn ernst(&self, stay: usize, a: usize, b: usize, t: f64) -> f64 {
        let s = &self.stays[stay];
        let (xa, xb) = (self.nodes[a], self.nodes[b]);
        let lh = ((xb[0] - xa[0]).powi(2) + (xb[1] - xa[1]).powi(2)).sqrt();
        ernst_modulus(s.e, s.rho * self.gravity, lh, t / s.area)
    }
}
