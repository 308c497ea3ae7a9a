//! The zero-displacement initial-shape method (Zhu et al. 2019): find the initial force P0
//! of each stay (one unknown per stay) such that, under self-weight, the stays' deck anchor
//! nodes end with (near-)zero vertical displacement — the bridge stands in its design shape.
//!
//! Each iteration solves the nonlinear statics from the undeformed state, then corrects P0
//! by Newton's method on the anchor displacements. The sensitivity of the displacements to
//! each stay's P0 comes from the converged tangent: `∂u/∂P0_j = −K⁻¹ ∂f_int/∂P0_j`, where
//! `∂f_int/∂P0_j` is the pair of unit chord forces along every segment of stay j. One
//! back-substitution per stay, no extra nonlinear solves.

use super::state::State;
use super::statics::{StaticSolver, StaticsOptions, StaticsReport};
use crate::model::element::vec3::{norm, sub};
use crate::model::Model;
use crate::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// Options of the shape-finding iteration.
#[derive(Debug, Clone)]
pub struct ShapeOptions {
    /// Deck anchor nodes whose vertical displacement is driven to zero.
    pub nodes: Vec<usize>,
    /// The stay tensioned for each node (same length as `nodes`).
    pub stays: Vec<usize>,
    /// Tolerance on |uz| (m).
    pub tol: f64,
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
    /// Largest |uz| at the anchors after the last one (m).
    pub max_disp: f64,
    /// Final P0 of each stay in `stays` (N).
    pub tensions: Vec<f64>,
    /// The last static solution's report.
    pub statics: StaticsReport,
}

/// Run the zero-displacement method on `model` (stay tensions updated in place); returns
/// the report and the final self-weight state.
pub fn find_shape(model: &mut Model, opts: &ShapeOptions) -> Result<(ShapeReport, State)> {
    if opts.nodes.is_empty() {
        return Err(Error::input("shape: 'nodes' is empty"));
    }
    if opts.nodes.len() != opts.stays.len() {
        return Err(Error::input(format!(
            "shape: {} nodes but {} cables; give one deck anchor node per cable",
            opts.nodes.len(),
            opts.stays.len()
        )));
    }
    for &n in &opts.nodes {
        model.check_node("shape", n)?;
    }
    for &s in &opts.stays {
        model.check_stay("shape", s)?;
    }
    for it in 1..=opts.max_iter {
        let mut state = State::undeformed(model);
        // The solver borrows the model only until the tensions are corrected below.
        let (rep, j) = {
            let mut solver = StaticSolver::new(model)?;
            let rep = solver.solve(&mut state, &opts.statics)?;
            (rep, sensitivities(&mut solver, &state, opts))
        };
        let uz: Vec<f64> = opts.nodes.iter().map(|&k| state.u[k][2]).collect();
        let max_disp = uz.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if max_disp <= opts.tol {
            let tensions = opts.stays.iter().map(|&s| model.stays[s].tension).collect();
            return Ok((
                ShapeReport {
                    iterations: it,
                    max_disp,
                    tensions,
                    statics: rep,
                },
                state,
            ));
        }
        // Damped (Levenberg–Marquardt) Newton step: (JᵀJ + μ·diag(JᵀJ)) ΔP = −Jᵀ·uz. Stays
        // near a stiff support compete for the same load, so J is ill-conditioned along
        // their differences; the damping keeps those differences near their current values
        // while the well-determined directions level the anchors.
        let n = opts.nodes.len();
        let rhs = -(j.transpose() * DVector::from_iterator(n, uz.iter().copied()));
        let mut jtj = j.transpose() * &j;
        let dmax = jtj.diagonal().max();
        for k in 0..n {
            jtj[(k, k)] += 1e-4 * jtj[(k, k)].max(1e-12 * dmax);
        }
        let dp = jtj.lu().solve(&rhs).ok_or_else(|| {
            Error::input(
                "shape: the anchor displacements do not respond independently to the stay tensions (check that each node is the deck anchor of its cable)",
            )
        })?;
        for (k, &s) in opts.stays.iter().enumerate() {
            let t = model.stays[s].tension + dp[k];
            if t <= 0.0 {
                return Err(Error::input(format!(
                    "shape: cable {s} would need a negative initial force ({t:.4e} N) to hold node {} level",
                    opts.nodes[k]
                )));
            }
            model.stays[s].tension = t;
        }
    }
    Err(Error::NoConvergence(format!(
        "shape: the anchor displacements did not fall below {} m in {} iterations",
        opts.tol, opts.max_iter
    )))
}

/// The sensitivity matrix `J[i][j] = ∂uz_i/∂P0_j` at the converged `state`, from the
/// solver's last factorised tangent: `∂u/∂P0_j = −K⁻¹ ∂f_int/∂P0_j`, with `∂f_int/∂P0_j`
/// the pair of unit chord forces (−n at the first node, +n at the second) along every
/// segment of stay j.
fn sensitivities(solver: &mut StaticSolver, state: &State, opts: &ShapeOptions) -> DMatrix<f64> {
    let model = solver.model();
    let n = opts.nodes.len();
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
            for k in 0..3 {
                // b = −∂f_int/∂P0, so that K⁻¹ b = ∂u/∂P0.
                fnode[p][k] += d[k] / l;
                fnode[q][k] -= d[k] / l;
            }
        }
        solver.asm.gather(state, &mut fnode, &mut b);
        solver.solve_with_tangent(&mut b);
        for (row, &node) in opts.nodes.iter().enumerate() {
            j[(row, col)] = solver.asm.node_component(state, &b, node, 2);
        }
    }
    j
}
