//! Nonlinear statics: Newton–Raphson with load stepping.
//!
//! The load (nodal loads and self-weight) is applied in `steps` equal increments of the
//! load factor λ. Each increment iterates on the full tangent until both the residual and
//! the displacement increment are small:
//!
//! * `‖r‖₂ ≤ tol_force · max(‖λ·F‖₂, ‖f_int‖₂)` (node-space norms, so prestress alone counts),
//! * `max |Δu| ≤ tol_disp · L_ref` and `max |Δθ| ≤ tol_disp` (rotations in rad; `L_ref` is
//!   the size of the model's bounding box).
//!
//! Starting from the undeformed state, the stays' initial forces P0 are ramped with the
//! load (λ·P0), so that prestress and self-weight grow together along the equilibrium path;
//! applying full prestress against a fraction of the weight would lift the deck and push
//! stays into compression. From a deformed state (a second analysis) the cable forces are
//! already in place and only the load is stepped.
//!
//! An increment that does not converge (iteration limit, growing or non-finite residual) is
//! reverted to the last committed state and halved, up to `max_cuts` times. Converged
//! increments are committed (the cables' updated-Lagrangian reference moves forward).

use super::assembly::{Assembler, NodeVec};
use super::linear::{Factor, FactorError};
use super::state::State;
use crate::model::element::beam;
use crate::model::element::cable;
use crate::model::element::vec3::{norm, sub};
use crate::model::{ElementDef, Model};
use crate::{Error, Result};

/// Options of a static analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticsOptions {
    /// Number of equal load increments.
    pub steps: usize,
    /// Newton iterations allowed per increment.
    pub max_iter: usize,
    /// Relative residual tolerance.
    pub tol_force: f64,
    /// Displacement-increment tolerance (relative to the model size; rad for rotations).
    pub tol_disp: f64,
    /// How many times an increment may be halved.
    pub max_cuts: usize,
}

impl Default for StaticsOptions {
    fn default() -> Self {
        StaticsOptions {
            steps: 1,
            max_iter: 40,
            tol_force: 1e-9,
            tol_disp: 1e-9,
            max_cuts: 10,
        }
    }
}

/// What a static analysis did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StaticsReport {
    /// Load increments completed (including those made by cutting).
    pub steps: usize,
    /// Newton iterations in total.
    pub iterations: usize,
    /// Numeric factorisations in total.
    pub factorizations: usize,
    /// Step cuts made.
    pub cuts: usize,
    /// Final relative residual.
    pub residual: f64,
}

/// Why one increment failed.
enum StepFailure {
    /// Did not converge: (relative residual, worst equation).
    Diverged(f64, usize),
    /// Hard error (singular matrix, interrupt).
    Fatal(Error),
}

/// The external load in node space: nodal loads plus self-weight (consistent beam loads,
/// half of each cable segment's weight at its ends, lumped masses).
pub fn external_load(model: &Model) -> Vec<NodeVec> {
    let mut f: Vec<NodeVec> = model.load.clone();
    let g = model.gravity;
    if g == 0.0 {
        return f;
    }
    for (n, &m) in model.mass.iter().enumerate() {
        f[n][2] -= m * g;
    }
    for e in &model.elements {
        let w = model.element_mass_per_length(e) * g;
        if w == 0.0 {
            continue;
        }
        let [a, b] = e.nodes();
        let l = model.length(e);
        match e {
            ElementDef::Beam { .. } => {
                let e1 = {
                    let d = sub(&model.nodes[b], &model.nodes[a]);
                    [d[0] / l, d[1] / l, d[2] / l]
                };
                let fe = beam::uniform_load(&e1, l, &[0.0, 0.0, -w]);
                for d in 0..6 {
                    f[a][d] += fe[d];
                    f[b][d] += fe[6 + d];
                }
            }
            _ => {
                f[a][2] -= w * l / 2.0;
                f[b][2] -= w * l / 2.0;
            }
        }
    }
    f
}

/// Size of the model's bounding box (m), the length scale of the displacement test.
pub fn model_size(model: &Model) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for x in &model.nodes {
        for d in 0..3 {
            lo[d] = lo[d].min(x[d]);
            hi[d] = hi[d].max(x[d]);
        }
    }
    norm(&sub(&hi, &lo)).max(1.0)
}

/// Move every cable segment's committed reference (force and elongation) to the current
/// state. The modulus stays as it is: E for MECS segments, and for a one-element stay
/// Ernst's modulus at its initial force (see `model::element::cable`).
pub fn commit_cables(model: &Model, state: &mut State) {
    for (id, e) in model.elements.iter().enumerate() {
        if let ElementDef::Cable {
            nodes: [a, b],
            stay,
        } = e
        {
            let (d0, du) = state.chord(model, *a, *b);
            let (_, elongation) = cable::length_and_elongation(&d0, &du);
            let p = model.stays[*stay].props(model.length(e));
            let force = cable::basic_force(&p, &state.cable[id], elongation);
            state.cable[id] = cable::CableCommit {
                force,
                elongation,
                modulus: state.cable[id].modulus,
            };
        }
    }
}

/// A static solver bound to one model: pattern, factorisation and work vectors.
pub struct StaticSolver<'m> {
    model: &'m Model,
    /// The assembler (DOF map and pattern).
    pub asm: Assembler,
    /// The factorisation of the last tangent.
    pub factor: Factor,
    values: Vec<f64>,
    fnode: Vec<NodeVec>,
    rnode: Vec<NodeVec>,
    fext: Vec<NodeVec>,
    r: Vec<f64>,
    l_ref: f64,
}

impl<'m> StaticSolver<'m> {
    /// Prepare the solver for `model`.
    pub fn new(model: &'m Model) -> Result<Self> {
        let asm = Assembler::new(model)?;
        if asm.neq() == 0 {
            return Err(Error::input(
                "statics: the model has no free degree of freedom (add nodes and elements, or free some supports)",
            ));
        }
        let factor = Factor::new(asm.neq(), &asm.col_ptr, &asm.row_idx);
        let n = model.nodes.len();
        Ok(StaticSolver {
            model,
            values: vec![0.0; asm.nnz()],
            r: vec![0.0; asm.neq()],
            asm,
            factor,
            fnode: vec![[0.0; 6]; n],
            rnode: vec![[0.0; 6]; n],
            fext: external_load(model),
            l_ref: model_size(model),
        })
    }

    /// The external load (node space; the model's loads and self-weight), to add loads the
    /// model does not hold — the wheels of a train standing on the rails.
    pub fn load_mut(&mut self) -> &mut [NodeVec] {
        &mut self.fext
    }

    /// Map a factorisation failure to the error that names the node and direction.
    pub fn singular(&self, e: FactorError) -> Error {
        let FactorError::Singular { eq } = e;
        let (node, dof) = self.asm.dofs.describe(eq);
        Error::Singular { node, dof }
    }

    /// Residual `λF − f_int` in equation space (into `self.r`); returns (‖r‖, scale).
    fn residual(&mut self, state: &State, lambda: f64, with_tangent: bool) -> (f64, f64) {
        let values = with_tangent.then_some(self.values.as_mut_slice());
        self.asm
            .resisting(self.model, state, &mut self.fnode, values);
        let mut fe2 = 0.0;
        let mut fi2 = 0.0;
        for ((r, f), fe) in self.rnode.iter_mut().zip(&self.fnode).zip(&self.fext) {
            for d in 0..6 {
                r[d] = lambda * fe[d] - f[d];
                fe2 += (lambda * fe[d]).powi(2);
                fi2 += f[d] * f[d];
            }
        }
        self.asm.gather(state, &mut self.rnode, &mut self.r);
        let rn = self.r.iter().map(|x| x * x).sum::<f64>().sqrt();
        (rn, fe2.sqrt().max(fi2.sqrt()).max(1e-30))
    }

    fn worst_eq(&self) -> usize {
        (0..self.r.len())
            .max_by(|&a, &b| self.r[a].abs().total_cmp(&self.r[b].abs()))
            .unwrap_or(0)
    }

    /// Newton iterations at load factor `lambda` from `state`.
    fn newton(
        &mut self,
        state: &mut State,
        lambda: f64,
        opts: &StaticsOptions,
        report: &mut StaticsReport,
    ) -> std::result::Result<(), StepFailure> {
        let mut dx_ok = false;
        let mut first = None;
        for _ in 0..opts.max_iter {
            crate::interrupt::check().map_err(StepFailure::Fatal)?;
            // Once the increment is small the iteration is likely converged: check the
            // residual alone and assemble the tangent only if another iteration is needed.
            let (rn, scale) = self.residual(state, lambda, !dx_ok);
            let rel = rn / scale;
            if !rel.is_finite() {
                return Err(StepFailure::Diverged(rel, self.worst_eq()));
            }
            report.residual = rel;
            if rel <= opts.tol_force && dx_ok {
                return Ok(());
            }
            if dx_ok {
                self.residual(state, lambda, true);
            }
            let r0 = *first.get_or_insert(rel);
            if rel > 1e8 * r0.max(opts.tol_force) {
                return Err(StepFailure::Diverged(rel, self.worst_eq()));
            }
            if let Err(e) = self.factor.factorize(&self.values) {
                // Singular at the very first tangent: the structure itself is (a mechanism,
                // a free node). Later, the path went somewhere unstable (stays pushed into
                // compression): treat it as divergence, so the increment is cut.
                if report.iterations == 0 {
                    return Err(StepFailure::Fatal(self.singular(e)));
                }
                let FactorError::Singular { eq } = e;
                return Err(StepFailure::Diverged(f64::INFINITY, eq));
            }
            report.factorizations += 1;
            report.iterations += 1;
            self.factor.solve_in_place(&mut self.r);
            let (mut du, mut dth) = (0.0f64, 0.0f64);
            for (q, &(_, d)) in self.asm.dofs.eq_dof.iter().enumerate() {
                if d < 3 {
                    du = du.max(self.r[q].abs());
                } else {
                    dth = dth.max(self.r[q].abs());
                }
            }
            if !(du.is_finite() && dth.is_finite()) {
                return Err(StepFailure::Diverged(f64::INFINITY, self.worst_eq()));
            }
            self.asm.update(state, &self.r);
            dx_ok = du <= opts.tol_disp * self.l_ref && dth <= opts.tol_disp;
        }
        let (rn, scale) = self.residual(state, lambda, false);
        let rel = rn / scale;
        if rel <= opts.tol_force && dx_ok {
            return Ok(());
        }
        Err(StepFailure::Diverged(rel, self.worst_eq()))
    }

    /// Apply the full load in `opts.steps` increments from `state` (which is updated).
    pub fn solve(&mut self, state: &mut State, opts: &StaticsOptions) -> Result<StaticsReport> {
        if opts.steps == 0 {
            return Err(Error::input("statics: 'steps' must be at least 1"));
        }
        let mut report = StaticsReport::default();
        let ramp = self.is_undeformed(state);
        if ramp {
            self.scale_prestress(state, -1.0);
        }
        let mut committed = state.clone();
        let mut lambda = 0.0;
        let mut dl = 1.0 / opts.steps as f64;
        let mut cuts_here = 0;
        while lambda < 1.0 - 1e-12 {
            let target = (lambda + dl).min(1.0);
            if ramp {
                self.scale_prestress(state, target - lambda);
            }
            match self.newton(state, target, opts, &mut report) {
                Ok(()) => {
                    commit_cables(self.model, state);
                    committed.clone_from(state);
                    lambda = target;
                    report.steps += 1;
                    cuts_here = 0;
                }
                Err(StepFailure::Fatal(e)) => {
                    state.clone_from(&committed);
                    return Err(e);
                }
                Err(StepFailure::Diverged(rel, worst)) => {
                    state.clone_from(&committed);
                    if cuts_here >= opts.max_cuts {
                        let (node, dof) = self.asm.dofs.describe(worst);
                        return Err(Error::NoConvergence(format!(
                            "statics: load factor {target:.4} did not converge after {} step cuts: relative residual {rel:.3e}, worst DOF node {node} {dof}",
                            opts.max_cuts
                        )));
                    }
                    dl /= 2.0;
                    cuts_here += 1;
                    report.cuts += 1;
                }
            }
        }
        Ok(report)
    }

    /// Is `state` the undeformed state with every cable at its initial force?
    fn is_undeformed(&self, state: &State) -> bool {
        state.u.iter().all(|u| *u == [0.0; 3])
            && self
                .model
                .elements
                .iter()
                .enumerate()
                .all(|(id, e)| match e {
                    ElementDef::Cable { stay, .. } => {
                        let c = &state.cable[id];
                        c.elongation == 0.0 && c.force == self.model.stays[*stay].tension
                    }
                    _ => true,
                })
    }

    /// Add `dl·P0` to every cable segment's committed force (the prestress ramp).
    fn scale_prestress(&self, state: &mut State, dl: f64) {
        for (id, e) in self.model.elements.iter().enumerate() {
            if let ElementDef::Cable { stay, .. } = e {
                state.cable[id].force += dl * self.model.stays[*stay].tension;
            }
        }
    }

    /// Reactions (node space) at `state` under the full load: `f_int − F` at every node;
    /// nonzero only where the node is supported.
    pub fn reactions(&mut self, state: &State) -> Vec<NodeVec> {
        self.asm.resisting(self.model, state, &mut self.fnode, None);
        for (r, (f, fe)) in self.rnode.iter_mut().zip(self.fnode.iter().zip(&self.fext)) {
            for d in 0..6 {
                r[d] = f[d] - fe[d];
            }
        }
        // Loads and forces at rigid-link slaves act on their masters.
        self.asm.gather(state, &mut self.rnode, &mut self.r);
        let mut out = vec![[0.0; 6]; self.rnode.len()];
        for ((o, r), fixed) in out.iter_mut().zip(&self.rnode).zip(&self.model.fixed) {
            for d in 0..6 {
                if fixed[d] {
                    o[d] = r[d];
                }
            }
        }
        out
    }

    /// Solve `K x = b` with the last factorised tangent (b in equation space, overwritten).
    pub fn solve_with_tangent(&mut self, b: &mut [f64]) {
        self.factor.solve_in_place(b);
    }

    /// The model this solver is bound to.
    pub fn model(&self) -> &Model {
        self.model
    }
}
