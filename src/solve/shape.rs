//! The zero-displacement initial-shape method (Zhu et al. 2019): find the initial force P0
//! of each stay (one unknown per stay) such that, under self-weight, the bridge stands in
//! its design shape: the stays' deck anchors level (near-zero vertical displacement), and,
//! where asked, tower tops held in place (the backstays and stabilising cables among the
//! unknowns) and cables at a given tension (a cable whose anchors cannot move, over a pier).
//!
//! Each iteration solves the nonlinear statics from the undeformed state, then corrects P0
//! by a damped Newton step on the targets' residuals. The sensitivity of the displacements
//! to each stay's P0 comes from the converged tangent: `∂u/∂P0_j = −K⁻¹ ∂f_int/∂P0_j`, where
//! `∂f_int/∂P0_j` is the pair of unit chord forces along every segment of stay j; one
//! back-substitution per stay, no extra nonlinear solves. A segment's force is
//! `P = P0 + (E·A/L0)(L − L0)`, so its sensitivity is `δ_cj + (E·A/L0)·n·(∂u_2 − ∂u_1)/∂P0_j`.

use super::state::State;
use super::statics::{segment_force, StaticSolver, StaticsOptions, StaticsReport};
use crate::model::element::vec3::{norm, sub};
use crate::model::element::ElementState;
use crate::model::Model;
use crate::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// A condition the self-weight state must meet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShapeTarget {
    /// Displacement `dof` (0 ux, 1 uy, 2 uz) of `node` equal to `value` (m): a deck
    /// anchor level, a tower top held.
    Disp {
        /// Node id.
        node: usize,
        /// Direction 0..3.
        dof: usize,
        /// Displacement sought (m).
        value: f64,
    },
    /// The mean force over the segments of stay `stay` equal to `value` (N).
    Tension {
        /// Stay (cable) id.
        stay: usize,
        /// Tension sought (N), positive.
        value: f64,
    },
}

impl ShapeTarget {
    /// Zero vertical displacement at each of `nodes` (the deck anchors of the classic
    /// method).
    pub fn level(nodes: &[usize]) -> Vec<ShapeTarget> {
        nodes
            .iter()
            .map(|&node| ShapeTarget::Disp {
                node,
                dof: 2,
                value: 0.0,
            })
            .collect()
    }

    fn describe(&self) -> String {
        match *self {
            ShapeTarget::Disp { node, dof, .. } => {
                format!("node {node} {}", ["ux", "uy", "uz"][dof.min(2)])
            }
            ShapeTarget::Tension { stay, .. } => format!("the tension of cable {stay}"),
        }
    }
}

/// Options of the shape-finding iteration.
#[derive(Debug, Clone)]
pub struct ShapeOptions {
    /// What the self-weight state must meet, one target per unknown stay.
    pub targets: Vec<ShapeTarget>,
    /// The stays whose initial force P0 is sought (as many as targets).
    pub stays: Vec<usize>,
    /// Tolerance on a displacement target (m).
    pub tol: f64,
    /// Tolerance on a tension target, relative to the tension sought.
    pub tol_tension: f64,
    /// Iteration limit.
    pub max_iter: usize,
    /// Options of each static solution.
    pub statics: StaticsOptions,
}

/// What the shape-finding did.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeReport {
    /// Iterations (static solutions) made.
    pub iterations: usize,
    /// Largest miss of a displacement target after the last one (m).
    pub max_disp: f64,
    /// Largest miss of a tension target, relative to the tension sought.
    pub max_tension_error: f64,
    /// Final P0 of each stay in `stays` (N).
    pub tensions: Vec<f64>,
    /// The last static solution's report.
    pub statics: StaticsReport,
}

/// Mean force over the segments of `stay` at `state` (N).
pub fn mean_tension(model: &Model, state: &State, stay: usize) -> f64 {
    let el = &model.stays[stay].elements;
    el.iter()
        .map(|&e| segment_force(model, state, e))
        .sum::<f64>()
        / el.len() as f64
}

fn check(model: &Model, opts: &ShapeOptions) -> Result<()> {
    if opts.targets.is_empty() {
        return Err(Error::input(
            "shape: no targets (give 'nodes', 'hold' or 'tension')",
        ));
    }
    if opts.targets.len() != opts.stays.len() {
        let count = |f: fn(&ShapeTarget) -> bool| opts.targets.iter().filter(|t| f(t)).count();
        return Err(Error::input(format!(
            "shape: {} targets ({} displacements, {} tensions) but {} cables; give one cable whose initial force is sought per target",
            opts.targets.len(),
            count(|t| matches!(t, ShapeTarget::Disp { .. })),
            count(|t| matches!(t, ShapeTarget::Tension { .. })),
            opts.stays.len()
        )));
    }
    for (i, &s) in opts.stays.iter().enumerate() {
        model.check_stay("shape", s)?;
        if opts.stays[..i].contains(&s) {
            return Err(Error::input(format!(
                "shape: cable {s} is listed twice in 'cables'"
            )));
        }
    }
    for t in &opts.targets {
        match *t {
            ShapeTarget::Disp { node, dof, value } => {
                model.check_node("shape", node)?;
                if dof > 2 {
                    return Err(Error::input(format!(
                        "shape: node {node}: a target direction must be ux, uy or uz"
                    )));
                }
                if !value.is_finite() {
                    return Err(Error::input(format!(
                        "shape: node {node}: the displacement sought is {value}"
                    )));
                }
            }
            ShapeTarget::Tension { stay, value } => {
                model.check_stay("shape", stay)?;
                if !(value > 0.0 && value.is_finite()) {
                    return Err(Error::input(format!(
                        "shape: the tension sought for cable {stay} must be > 0 N, got {value}"
                    )));
                }
                if !opts.stays.contains(&stay) {
                    return Err(Error::input(format!(
                        "shape: cable {stay} has a tension target but is not among 'cables' (its own initial force is what sets its tension)"
                    )));
                }
            }
        }
    }
    if !(opts.tol > 0.0 && opts.tol_tension > 0.0) {
        return Err(Error::input("shape: 'tol' and 'tol_tension' must be > 0"));
    }
    Ok(())
}

/// Run the zero-displacement method on `model` (stay tensions updated in place); returns
/// the report and the final self-weight state.
pub fn find_shape(model: &mut Model, opts: &ShapeOptions) -> Result<(ShapeReport, State)> {
    check(model, opts)?;
    let n = opts.targets.len();
    // Levenberg–Marquardt: a step that raises the residual is taken back and retried
    // shorter (more damping); each accepted one eases the damping.
    let mut mu = 1e-4f64;
    let mut best: Option<Best> = None;
    let mut worst = String::new();
    let mut progress = crate::progress::Progress::stages();
    for it in 1..=opts.max_iter {
        let mut state = State::undeformed(model);
        // The solver borrows the model only until the tensions are corrected below.
        // A statics that fails after a step is a step that went too far: it is taken back.
        let solved = {
            let mut solver = StaticSolver::new(model)?;
            match solver.solve(&mut state, &opts.statics) {
                Ok(rep) => Some((rep, sensitivities(&mut solver, &state, opts))),
                Err(Error::NoConvergence(_)) if best.is_some() => None,
                Err(e) => return Err(e),
            }
        };
        let Some((rep, j)) = solved else {
            mu = (mu * 4.0).min(1e6);
            let b = best
                .as_ref()
                .expect("a failed statics is retried from the best point");
            for (k, &s) in opts.stays.iter().enumerate() {
                model.stays[s].tension = b.p0[k];
            }
            step_from(model, opts, b, mu)?;
            continue;
        };
        // residuals in units of their tolerances: converged when each is within one
        let mut r = DVector::<f64>::zeros(n);
        let (mut max_disp, mut max_tension_error) = (0.0f64, 0.0f64);
        let mut js = j;
        for (i, t) in opts.targets.iter().enumerate() {
            let scale = match *t {
                ShapeTarget::Disp { node, dof, value } => {
                    r[i] = state.u[node][dof] - value;
                    max_disp = max_disp.max(r[i].abs());
                    opts.tol
                }
                ShapeTarget::Tension { stay, value } => {
                    r[i] = mean_tension(model, &state, stay) - value;
                    max_tension_error = max_tension_error.max(r[i].abs() / value);
                    opts.tol_tension * value
                }
            };
            r[i] /= scale;
            for k in 0..n {
                js[(i, k)] /= scale;
            }
        }
        let iw = r.iamax();
        let miss = match opts.targets[iw] {
            ShapeTarget::Disp { .. } => format!("{:.3e} m", r[iw].abs() * opts.tol),
            ShapeTarget::Tension { .. } => format!("{:.3e} tolerances", r[iw].abs()),
        };
        worst = format!("{} misses by {miss}", opts.targets[iw].describe());
        progress.note(|| format!("shape: iteration {it}: {worst}"));
        if r.amax() <= 1.0 {
            let tensions = opts.stays.iter().map(|&s| model.stays[s].tension).collect();
            return Ok((
                ShapeReport {
                    iterations: it,
                    max_disp,
                    max_tension_error,
                    tensions,
                    statics: rep,
                },
                state,
            ));
        }
        let rows: Vec<f64> = (0..n).map(|i| js.row(i).norm()).collect();
        let biggest = rows.iter().fold(0.0f64, |m, &x| m.max(x));
        if let Some(i) = (0..n).find(|&i| rows[i] <= 1e-9 * biggest) {
            return Err(Error::input(format!(
                "shape: {} does not respond to any of the cables' initial forces (an anchor over a support?); leave its cable out of 'nodes' and 'cables', or give the cable's tension: tension: [#{{ cable, value }}]",
                opts.targets[i].describe()
            )));
        }
        let norm = r.norm();
        match &best {
            Some(b) if norm >= b.norm => {
                mu = (mu * 4.0).min(1e6);
                for (k, &s) in opts.stays.iter().enumerate() {
                    model.stays[s].tension = b.p0[k];
                }
            }
            _ => {
                if best.is_some() {
                    mu = (mu / 3.0).max(1e-12);
                }
                let p0 = opts.stays.iter().map(|&s| model.stays[s].tension).collect();
                best = Some(Best { p0, r, j: js, norm });
            }
        }
        let b = best.as_ref().expect("set above");
        step_from(model, opts, b, mu)?;
    }
    // the model keeps the best initial forces found; a cable that the targets would drive
    // below zero is the likely reason for the failure
    let mut why = String::new();
    if let Some(b) = &best {
        for (k, &s) in opts.stays.iter().enumerate() {
            model.stays[s].tension = b.p0[k];
        }
        let rhs = -(b.j.transpose() * &b.r);
        if let Some(dp) = (b.j.transpose() * &b.j).lu().solve(&rhs) {
            let k = (0..dp.len()).fold(0, |w, k| {
                if b.p0[k] + dp[k] < b.p0[w] + dp[w] {
                    k
                } else {
                    w
                }
            });
            if b.p0[k] + dp[k] <= 0.0 {
                why = format!(
                    "; cable {} would need a negative initial force ({:.4e} N): leave it out and keep its force, or give its tension (tension: [#{{ cable: {}, value }}])",
                    opts.stays[k],
                    b.p0[k] + dp[k],
                    opts.stays[k]
                );
            }
        }
    }
    Err(Error::NoConvergence(format!(
        "shape: the targets were not met within 'tol' ({} m) and 'tol_tension' ({}) in {} iterations; {worst}{why}",
        opts.tol, opts.tol_tension, opts.max_iter
    )))
}

/// `∂P/∂P0` of segment `e` of stay `s` at fixed geometry: 1 for a MECS segment, whose law
/// is `P = P0 + (E·A/L0)(L − L0)`; for a one-element (OECS) stay, whose modulus is Ernst's
/// at the stress P0/A, `1 + (∂E_eq/∂P0)(A/L0)(L − L0) = 1 + (∂E_eq/∂σ)(L − L0)/L0`,
/// with `E_eq = E/(1 + c/σ³)`,
/// `c = (γ l_h)² E/12`, so that `∂E_eq/∂σ = 3 E_eq² c / (E σ⁴)`.
fn force_per_p0(model: &Model, state: &State, s: usize, e: usize) -> f64 {
    let stay = &model.stays[s];
    let ElementState::Cable(c) = state.elements[e] else {
        return 1.0;
    };
    if !stay.oecs || c.modulus <= 0.0 {
        return 1.0;
    }
    let [p, q] = model.elements[e].nodes();
    let sigma = stay.tension / stay.area;
    // c/σ³ from E/E_eq − 1
    let c_over = stay.e / c.modulus - 1.0;
    let de_dsigma = 3.0 * c.modulus * c.modulus * c_over / (stay.e * sigma);
    let l0 = model.length_between([p, q]);
    1.0 + de_dsigma * c.elongation / l0
}

/// Set the P0 of `opts.stays` one damped Newton step from `b`: (JᵀJ + μ·diag(JᵀJ)) ΔP =
/// −Jᵀ·r. Stays near a stiff support compete for the same load, so J is ill-conditioned
/// along their differences; the damping keeps those differences near their current values
/// while the well-determined directions meet the targets. A step that would take a cable's
/// P0 below half or above twice its value is scaled back (the first steps from a rough
/// estimate overshoot).
fn step_from(model: &mut Model, opts: &ShapeOptions, b: &Best, mu: f64) -> Result<()> {
    let n = b.p0.len();
    let rhs = -(b.j.transpose() * &b.r);
    let mut jtj = b.j.transpose() * &b.j;
    let dmax = jtj.diagonal().max();
    for k in 0..n {
        jtj[(k, k)] += mu * jtj[(k, k)].max(1e-12 * dmax);
    }
    let dp = jtj.lu().solve(&rhs).ok_or_else(|| {
        Error::input(
            "shape: the targets do not respond independently to the cables' initial forces (check that each target has a cable that moves it)",
        )
    })?;
    let mut scale_back = 1.0f64;
    for k in 0..n {
        if b.p0[k] + dp[k] < 0.5 * b.p0[k] {
            scale_back = scale_back.min(0.5 * b.p0[k] / -dp[k]);
        } else if dp[k] > b.p0[k] {
            scale_back = scale_back.min(b.p0[k] / dp[k]);
        }
    }
    for (k, &s) in opts.stays.iter().enumerate() {
        model.stays[s].tension = b.p0[k] + scale_back * dp[k];
    }
    Ok(())
}

/// The best point of the iteration so far: its initial forces, scaled residuals and
/// sensitivities, and the residual's norm.
struct Best {
    p0: Vec<f64>,
    r: DVector<f64>,
    j: DMatrix<f64>,
    norm: f64,
}

/// The sensitivity matrix `J[i][j]` of target i to the P0 of stay j at the converged
/// `state`, from the solver's last factorised tangent: `∂u/∂P0_j = −K⁻¹ ∂f_int/∂P0_j`, with
/// `∂f_int/∂P0_j` the pair of unit chord forces (−n at the first node, +n at the second)
/// along every segment of stay j; a tension target's row follows from each segment's
/// force law.
fn sensitivities(solver: &mut StaticSolver, state: &State, opts: &ShapeOptions) -> DMatrix<f64> {
    let model = solver.model();
    let n = opts.targets.len();
    let mut j = DMatrix::<f64>::zeros(n, n);
    let mut fnode = vec![[0.0; 6]; model.nodes.len()];
    let mut b = vec![0.0; solver.asm.neq()];
    for (col, &s) in opts.stays.iter().enumerate() {
        fnode.fill([0.0; 6]);
        let model = solver.model();
        for &e in &model.stays[s].elements {
            let [p, q] = model.elements[e].nodes();
            let d = sub(&state.position(model, q), &state.position(model, p));
            let l = norm(&d);
            let dp = force_per_p0(model, state, s, e);
            for k in 0..3 {
                // b = −∂f_int/∂P0, so that K⁻¹ b = ∂u/∂P0.
                fnode[p][k] += dp * d[k] / l;
                fnode[q][k] -= dp * d[k] / l;
            }
        }
        solver.asm.gather(state, &mut fnode, &mut b);
        solver.solve_with_tangent(&mut b);
        let model = solver.model();
        let du = |node: usize, k: usize| solver.asm.node_component(state, &b, node, k);
        for (row, t) in opts.targets.iter().enumerate() {
            j[(row, col)] = match *t {
                ShapeTarget::Disp { node, dof, .. } => du(node, dof),
                ShapeTarget::Tension { stay, .. } => {
                    let el = &model.stays[stay].elements;
                    let mut sum = 0.0;
                    for &e in el {
                        let [p, q] = model.elements[e].nodes();
                        let ElementState::Cable(c) = state.elements[e] else {
                            continue;
                        };
                        if model.stays[stay].slack && c.force <= 0.0 {
                            continue; // a slack segment's force does not move
                        }
                        let d = sub(&state.position(model, q), &state.position(model, p));
                        let l = norm(&d);
                        let l0 = model.length_between([p, q]);
                        let stretch: f64 = (0..3).map(|k| d[k] / l * (du(q, k) - du(p, k))).sum();
                        sum += if stay == s {
                            force_per_p0(model, state, s, e)
                        } else {
                            0.0
                        } + c.modulus * model.stays[stay].area / l0 * stretch;
                    }
                    sum / el.len() as f64
                }
            };
        }
    }
    j
}
