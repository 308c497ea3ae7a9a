//! Design checks on computed responses: the deck against the code limits a railway bridge
//! is designed to (acceleration, deflection over span, dynamic amplification), and the
//! stays against resonance with the train's periodic loading.

use crate::model::element::vec3::{norm, sub};
use crate::model::Model;
use crate::results::History;
use crate::solve::statics::segment_force;
use crate::solve::State;
use crate::{Error, Result};

/// One line of a check: what, the value found, the limit (`None` when the quantity has no
/// limit and is reported for the record), whether it passes, and where the limit is from.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckLine {
    /// What is checked, with the node or span.
    pub check: String,
    /// The value found.
    pub value: f64,
    /// The limit it is held to.
    pub limit: Option<f64>,
    /// `value` within `limit` (true without a limit).
    pub pass: bool,
    /// The source of the limit.
    pub source: &'static str,
}

/// A span to check: its midspan node, its length, and the static midspan deflection under
/// the same train (for the dynamic amplification), when known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpanCheck {
    /// The node whose vertical deflection is checked (recorded in the run).
    pub node: usize,
    /// Span length (m).
    pub length: f64,
    /// Static deflection under the train at that node (m, magnitude), if known.
    pub static_deflection: Option<f64>,
}

/// EN 1990 A2.4.4.2.1(4): peak deck acceleration of a ballasted track.
const ACC_BALLASTED: f64 = 3.5;
/// EN 1990 A2.4.4.2.1(4): peak deck acceleration with direct fastening.
const ACC_DIRECT: f64 = 5.0;
/// Zhu et al. (2019), after CMR 2005: lateral deck acceleration.
const ACC_LATERAL: f64 = 1.4;

/// The least span over deflection L/δ for `speed` (m/s) on a one- or two-track deck of
/// span ≥ 30 m: 600 up to 120 km/h, 800 up to 200 km/h, 1000 above (NBN EN 1990 ANB:2021
/// Table A2.10, which adopts the Annex's scheme with national values).
fn deflection_limit(speed: f64) -> f64 {
    let kmh = speed * 3.6;
    if kmh <= 120.0 + 1e-9 {
        600.0
    } else if kmh <= 200.0 {
        800.0
    } else {
        1000.0
    }
}

fn peak(xs: &[f64]) -> f64 {
    xs.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The deck checks of a run: the largest vertical and lateral acceleration over the `deck`
/// nodes (recorded in `h`), against EN 1990 A2's 3.5 m/s² (ballasted) or 5 m/s² (direct
/// fastening) and the paper's 1.4 m/s²; for each span, L over the largest deflection
/// against the code's least L/δ at `speed`, and the dynamic amplification (peak over the
/// static deflection, minus 1) when the static deflection is given. Accelerations are the
/// computed ones, unfiltered (EN 1990 A2.4.4.2.1 asks for frequencies up to the larger of
/// 30 Hz and 1.5 times the first mode's: a time step of a few ms keeps them).
pub fn deck_checks(
    h: &History,
    deck: &[usize],
    spans: &[SpanCheck],
    speed: f64,
    ballasted: bool,
) -> Result<Vec<CheckLine>> {
    if deck.is_empty() && spans.is_empty() {
        return Err(Error::input(
            "code_check: give the deck nodes ('deck') or the spans ('spans') to check",
        ));
    }
    let mut out = Vec::new();
    let worst = |dof: usize| -> Result<(f64, usize)> {
        let mut best = (0.0, deck[0]);
        for &n in deck {
            let a = peak(&h.acc(n, dof)?);
            if a > best.0 {
                best = (a, n);
            }
        }
        Ok(best)
    };
    if !deck.is_empty() {
        let (az, nz) = worst(2)?;
        let limit = if ballasted { ACC_BALLASTED } else { ACC_DIRECT };
        out.push(CheckLine {
            check: format!("deck vertical acceleration (m/s², node {nz})"),
            value: az,
            limit: Some(limit),
            pass: az <= limit,
            source: if ballasted {
                "EN 1990:2002/A1:2005 A2.4.4.2.1(4): 3.5 m/s² for a ballasted track"
            } else {
                "EN 1990:2002/A1:2005 A2.4.4.2.1(4): 5 m/s² for direct fastening"
            },
        });
        let (ay, ny) = worst(1)?;
        out.push(CheckLine {
            check: format!("deck lateral acceleration (m/s², node {ny})"),
            value: ay,
            limit: Some(ACC_LATERAL),
            pass: ay <= ACC_LATERAL,
            source: "Zhu et al. (2019) after CMR 2005 (TB 10621): 1.4 m/s² (not verified in the code's text)",
        });
    }
    for s in spans {
        if s.length.is_nan() || s.length <= 0.0 {
            return Err(Error::input(format!(
                "code_check: span at node {}: 'length' must be > 0, got {}",
                s.node, s.length
            )));
        }
        let w = peak(&h.disp(s.node, 2)?);
        let ratio = if w > 0.0 { s.length / w } else { f64::INFINITY };
        let limit = deflection_limit(speed);
        out.push(CheckLine {
            check: format!("span {} m at node {}: span / deflection", s.length, s.node),
            value: ratio,
            limit: Some(limit),
            pass: ratio >= limit,
            source: "NBN EN 1990 ANB:2021 Table A2.10 (EN 1990 A2.4.4.2.3 scheme), span ≥ 30 m, 1–2 tracks: L/600 up to 120 km/h, L/800 up to 200, L/1000 above (a least value)",
        });
        if let Some(ws) = s.static_deflection {
            out.push(CheckLine {
                check: format!("span {} m at node {}: impact factor", s.length, s.node),
                value: w / ws.abs() - 1.0,
                limit: None,
                pass: true,
                source: "no limit: the peak over the static deflection, minus 1, for the record",
            });
        }
    }
    Ok(out)
}

/// One stay against the train's periodic loading.
#[derive(Debug, Clone, PartialEq)]
pub struct CableResonance {
    /// Stay id.
    pub stay: usize,
    /// Chord length at the state (m).
    pub length: f64,
    /// Mean segment tension at the state (N).
    pub tension: f64,
    /// First frequency of the taut string, (1/2L)√(T/m) (Hz).
    pub f1: f64,
    /// Excitation frequency over f1.
    pub ratio: f64,
    /// The resonance it is near, within the tolerance: "f1" (direct), "2 f1" (the anchors
    /// moving at twice the stay's frequency: parametric resonance, the paper's case for
    /// C11–C14) or "3 f1"; `None` when far from all.
    pub near: Option<&'static str>,
}

/// Each stay of `model` at `state` against an excitation at `excitation` Hz (the train's
/// speed over its repeating vehicle length): the first taut-string frequency from its
/// mean tension, chord and mass per metre, and the nearest of the resonances n·f1 = f
/// (n = 1, 2, 3) within `tol` (relative).
pub fn cable_resonance(
    model: &Model,
    state: &State,
    excitation: f64,
    tol: f64,
) -> Vec<CableResonance> {
    model
        .stays
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let (a, b) = (s.nodes[0], s.nodes[s.nodes.len() - 1]);
            let length = norm(&sub(&state.position(model, b), &state.position(model, a)));
            let tension = s
                .elements
                .iter()
                .map(|&e| segment_force(model, state, e))
                .sum::<f64>()
                / s.elements.len() as f64;
            let f1 = (tension.max(0.0) / (s.rho * s.area)).sqrt() / (2.0 * length);
            let ratio = excitation / f1;
            let near = [("f1", 1.0), ("2 f1", 2.0), ("3 f1", 3.0)]
                .into_iter()
                .find(|&(_, n)| (ratio / n - 1.0).abs() <= tol)
                .map(|(name, _)| name);
            CableResonance {
                stay: k,
                length,
                tension,
                f1,
                ratio,
                near,
            }
        })
        .collect()
}
