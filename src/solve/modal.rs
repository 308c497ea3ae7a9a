//! Modal analysis about a (deformed) state: the lowest eigenpairs of
//!
//! `K_T x = ω² M x`,
//!
//! with `K_T` the tangent stiffness at the state (so the cable tensions and sag of a static
//! solution are in it) and `M` the mass matrix (consistent beam mass, lumped cable mass,
//! nodal masses).
//!
//! * Method: spectrum slicing with block shift-invert Lanczos on the sparse LDLᵀ
//!   factorisation of `K − σM` ([`crate::solve::eigen::slicing`]); a dense reduction for
//!   small models ([`crate::solve::eigen::dense`]). Modes are mass-normalised: `xᵀ M x = 1`.
//! * Completeness: every window of the spectrum is checked complete by a Sturm count
//!   (negative pivots of `K − σM` = number of eigenvalues below σ), and a final count just
//!   above the highest returned frequency is reported in [`SturmCheck`].
//! * Massless DOFs (nodes with springs only) give infinite eigenvalues that shift-invert
//!   never sees. A mechanism or a free structure (singular `K_T`) is an error naming a node
//!   and direction; an unstable state (negative eigenvalues of `K_T`) is an error too.
//!
//! Classification: the **cable fraction** of a mode is the share of its kinetic energy
//! (`½ω² x̄ᵀ M x̄`, i.e. of `xᵀ M x`) carried by the DOFs of *internal cable nodes* — nodes
//! touched only by cable segments (the interior nodes of MECS stays; anchors on the deck or
//! tower are not included). Since cable mass is lumped, that share is `Σ M_qq x_q²` over
//! those DOFs. A mode is `cable` when the fraction is at least [`CABLE_KIND`] (0.97),
//! `global` when it is at most [`GLOBAL_KIND`] (0.85), and `coupled` in between. The
//! stays are a few per cent of a bridge's mass, so a mode in which the deck and towers
//! still carry 15 % of the energy is a deck mode whose stays resonate with it (the first
//! vertical mode of a long-span bridge with MECS stays typically carries 50–85 % of its
//! energy in the stays), and one in which they carry less than 3 % is a stay vibrating on
//! its own. A model without internal cable nodes (OECS) has only global modes.
//!
//! Direction: the kinetic energy of the structure (every DOF but the internal cable
//! nodes') split by global direction, `x_q (M x)_q` summed over the `ux`, `uy`, `uz` and
//! `rx` equations; a mode is longitudinal, lateral, vertical or torsional by the largest
//! share (a deck's torsion is its rotation about the bridge axis x).
//!
//! Participation: with `r_d` the rigid-body translation in direction `d` (1 on every `u_d`
//! equation, 0 on rotations), `Γ_d = xᵀ M r_d` and the effective modal mass ratio is
//! `Γ_d² / (r_dᵀ M r_d)`. The denominator is the mass free to move in `d` (mass sitting on
//! fixed supports is excluded), so the ratios of all modes sum to 1.

use super::assembly::{rotated_offset, Assembler};
use super::dofs::{DofMap, NodeDofs, NONE};
use super::eigen::slicing::{self, Pencil, SliceOptions};
use super::eigen::{dense, SymCsc};
use super::linear::{Factor, FactorError};
use super::state::State;
use crate::model::{ElementDef, Model, DOF_NAMES};
use crate::{Error, Result};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A mode is "cable" when its cable fraction is at least this.
pub const CABLE_KIND: f64 = 0.97;
/// A mode is "global" when its cable fraction is at most this.
pub const GLOBAL_KIND: f64 = 0.85;

/// The direction a mode moves the structure in most (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeDirection {
    /// Along the bridge (x).
    Longitudinal,
    /// Across the bridge (y).
    Lateral,
    /// Vertical (z).
    Vertical,
    /// Rotation about the bridge axis (x).
    Torsional,
}

impl ModeDirection {
    const ALL: [ModeDirection; 4] = [
        ModeDirection::Longitudinal,
        ModeDirection::Lateral,
        ModeDirection::Vertical,
        ModeDirection::Torsional,
    ];

    /// "longitudinal", "lateral", "vertical" or "torsional".
    pub fn as_str(self) -> &'static str {
        match self {
            ModeDirection::Longitudinal => "longitudinal",
            ModeDirection::Lateral => "lateral",
            ModeDirection::Vertical => "vertical",
            ModeDirection::Torsional => "torsional",
        }
    }

    /// The direction named `name` (as [`ModeDirection::as_str`] gives it).
    pub fn parse(name: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|d| d.as_str() == name)
            .ok_or_else(|| {
                Error::input(format!(
                    "unknown mode direction '{name}'; accepted: longitudinal, lateral, vertical, torsional"
                ))
            })
    }
}
/// Models up to this many equations use the dense path under [`Method::Auto`].
pub const DENSE_MAX: usize = 400;

/// Which eigen-solver to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Dense for at most [`DENSE_MAX`] equations, Lanczos otherwise.
    Auto,
    /// Dense reduction of the whole pencil.
    Dense,
    /// Spectrum slicing with block shift-invert Lanczos.
    Lanczos,
}

/// Options of a modal analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalOptions {
    /// Number of modes wanted (the lowest at or above `shift_hz`); `None` = all below
    /// `below_hz`.
    pub count: Option<usize>,
    /// Only modes below this frequency (Hz).
    pub below_hz: Option<f64>,
    /// Lower end of the frequency range searched (Hz): the modes returned are the lowest
    /// at or above it. 0 = from the fundamental.
    pub shift_hz: f64,
    /// Eigen-solver.
    pub method: Method,
    /// Lanczos block size (handles eigenvalues of up to this multiplicity in one run).
    pub block: usize,
    /// Modes aimed for per spectrum-slicing window (one shift each).
    pub window: usize,
    /// Relative residual `‖A y − θ y‖_M / |θ|` at which a Lanczos Ritz pair is accepted.
    pub tol: f64,
}

impl Default for ModalOptions {
    fn default() -> Self {
        ModalOptions {
            count: Some(10),
            below_hz: None,
            shift_hz: 0.0,
            method: Method::Auto,
            block: 8,
            window: 120,
            tol: 1e-10,
        }
    }
}

/// Kind of a mode, from its cable fraction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeKind {
    /// Cable fraction ≤ [`GLOBAL_KIND`]: deck and towers.
    Global,
    /// Cable fraction ≥ [`CABLE_KIND`]: local vibration of stays.
    Cable,
    /// In between: stays and structure together.
    Coupled,
}

impl ModeKind {
    /// The kind from a cable fraction.
    pub fn from_fraction(f: f64) -> Self {
        if f >= CABLE_KIND {
            ModeKind::Cable
        } else if f <= GLOBAL_KIND {
            ModeKind::Global
        } else {
            ModeKind::Coupled
        }
    }

    /// The kind named `name` ("global", "cable" or "coupled").
    pub fn parse(name: &str) -> Result<Self> {
        [ModeKind::Global, ModeKind::Cable, ModeKind::Coupled]
            .into_iter()
            .find(|k| k.as_str() == name)
            .ok_or_else(|| {
                Error::input(format!(
                    "unknown mode kind '{name}'; accepted: global, cable, coupled"
                ))
            })
    }

    /// "global", "cable" or "coupled".
    pub fn as_str(self) -> &'static str {
        match self {
            ModeKind::Global => "global",
            ModeKind::Cable => "cable",
            ModeKind::Coupled => "coupled",
        }
    }
}

/// The completeness check of the returned modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SturmCheck {
    /// Frequency (Hz) just above the highest returned mode (in the gap to the next one)
    /// at which `K − σM` was factorised.
    pub check_hz: f64,
    /// Eigenvalues between `shift_hz` and `check_hz` by the Sturm count.
    pub sturm_count: usize,
    /// Modes returned below `check_hz`.
    pub returned: usize,
}

impl SturmCheck {
    /// Does the count confirm that no mode was missed?
    pub fn passed(&self) -> bool {
        self.sturm_count == self.returned
    }
}

/// What the modal analysis did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalReport {
    /// Solver used.
    pub method: Method,
    /// Number of equations.
    pub neq: usize,
    /// Spectrum-slicing windows (Lanczos shifts).
    pub windows: usize,
    /// Numeric factorisations (stability check, shifts, Sturm counts).
    pub factorizations: usize,
    /// Seconds spent in them.
    pub factor_seconds: f64,
    /// Right-hand sides solved.
    pub solves: usize,
    /// Lanczos basis vectors built.
    pub basis_vectors: usize,
    /// Lanczos restarts.
    pub restarts: usize,
    /// Wall time of the whole analysis (s), assembly included.
    pub seconds: f64,
}

/// The modes of a model about a state.
#[derive(Debug, Clone)]
pub struct Modes {
    dofs: DofMap,
    /// Rotated offset of each rigid-link slave from its master (zero for other nodes).
    slave_r: Vec<[f64; 3]>,
    lambda: Vec<f64>,
    /// Mass-normalised vectors, column-major `neq × count`.
    x: Vec<f64>,
    cable_fraction: Vec<f64>,
    /// Share of the structure's kinetic energy in ux, uy, uz and rx of each mode.
    direction: Vec<[f64; 4]>,
    gamma: Vec<[f64; 3]>,
    dir_mass: [f64; 3],
    /// `M_qq` on the DOFs of internal cable nodes, 0 elsewhere.
    cable_mass: Vec<f64>,
    sturm: SturmCheck,
    report: ModalReport,
}

/// Direction index (0, 1, 2) of "x", "y" or "z".
pub fn direction(name: &str) -> Result<usize> {
    match name {
        "x" | "ux" => Ok(0),
        "y" | "uy" => Ok(1),
        "z" | "uz" => Ok(2),
        other => Err(Error::input(format!(
            "participation: unknown direction '{other}'; accepted: x, y, z"
        ))),
    }
}

/// Rayleigh damping coefficients `[a0, a1]` (`C = a0 M + a1 K`) giving the damping ratio
/// `zeta` at the two frequencies `f1`, `f2` (Hz): with `ω = 2πf`, `ζ(ω) = a0/(2ω) + a1 ω/2`,
/// so `a0 = 2ζ ω1 ω2/(ω1 + ω2)` and `a1 = 2ζ/(ω1 + ω2)`.
pub fn rayleigh(f1: f64, f2: f64, zeta: f64) -> Result<[f64; 2]> {
    for (k, v) in [("f1", f1), ("f2", f2)] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(Error::input(format!(
                "rayleigh: '{k}' must be > 0 Hz, got {v}"
            )));
        }
    }
    if !(zeta >= 0.0 && zeta.is_finite()) {
        return Err(Error::input(format!(
            "rayleigh: 'zeta' must be >= 0, got {zeta}"
        )));
    }
    let (w1, w2) = (
        2.0 * std::f64::consts::PI * f1,
        2.0 * std::f64::consts::PI * f2,
    );
    Ok([2.0 * zeta * w1 * w2 / (w1 + w2), 2.0 * zeta / (w1 + w2)])
}

/// Nodes touched only by cable segments (and not in a rigid link).
pub fn internal_cable_nodes(model: &Model) -> Vec<bool> {
    let n = model.nodes.len();
    let mut cable = vec![false; n];
    let mut other = vec![false; n];
    for e in &model.elements {
        let is_cable = matches!(e, ElementDef::Cable(_));
        for i in e.nodes() {
            if is_cable {
                cable[i] = true;
            } else {
                other[i] = true;
            }
        }
    }
    for &(m, s) in &model.rigid {
        other[m] = true;
        other[s] = true;
    }
    (0..n).map(|i| cable[i] && !other[i]).collect()
}

/// The stiffness and mass of `model` at `state`, assembled in one pattern.
struct Matrices {
    asm: Assembler,
    k: Vec<f64>,
    m: Vec<f64>,
}

fn assemble(model: &Model, state: &State) -> Result<Matrices> {
    if state.u.len() != model.nodes.len() || state.elements.len() != model.elements.len() {
        return Err(Error::input(format!(
            "modal: the state has {} nodes and {} elements but the model {} and {}; solve statics again or start from the undeformed state",
            state.u.len(),
            state.elements.len(),
            model.nodes.len(),
            model.elements.len()
        )));
    }
    let asm = Assembler::new(model)?;
    if asm.neq() == 0 {
        return Err(Error::input(
            "modal: the model has no free degree of freedom (add nodes and elements, or free some supports)",
        ));
    }
    let mut k = vec![0.0; asm.nnz()];
    let mut m = vec![0.0; asm.nnz()];
    let mut fnode = vec![[0.0; 6]; model.nodes.len()];
    asm.resisting(model, state, &mut fnode, Some(&mut k));
    asm.mass(model, state, &mut m);
    if let Some(q) = (0..asm.nnz()).find(|&i| !k[i].is_finite() || !m[i].is_finite()) {
        let col = asm.col_ptr.partition_point(|&p| p <= q) - 1;
        let (node, dof) = asm.dofs.describe(col);
        return Err(Error::input(format!(
            "modal: the stiffness or mass at node {node} {dof} is not finite at this state"
        )));
    }
    Ok(Matrices { asm, k, m })
}

fn check_options(opts: &ModalOptions) -> Result<()> {
    if let Some(0) = opts.count {
        return Err(Error::input("modes: 'count' must be at least 1"));
    }
    if opts.count.is_none() && opts.below_hz.is_none() {
        return Err(Error::input("modes: give 'count' or 'below_hz' (or both)"));
    }
    if !(opts.shift_hz >= 0.0 && opts.shift_hz.is_finite()) {
        return Err(Error::input(format!(
            "modes: 'shift_hz' must be >= 0, got {}",
            opts.shift_hz
        )));
    }
    if let Some(b) = opts.below_hz {
        if !(b > opts.shift_hz && b.is_finite()) {
            return Err(Error::input(format!(
                "modes: 'below_hz' must be finite and above 'shift_hz' ({}), got {b}",
                opts.shift_hz
            )));
        }
    }
    if !(1..=64).contains(&opts.block) {
        return Err(Error::input(format!(
            "modes: 'block' must be between 1 and 64, got {}",
            opts.block
        )));
    }
    if opts.window < 4 {
        return Err(Error::input(format!(
            "modes: 'window' must be at least 4, got {}",
            opts.window
        )));
    }
    if !(opts.tol > 0.0 && opts.tol < 1e-3) {
        return Err(Error::input(format!(
            "modes: 'tol' must lie in (0, 1e-3), got {}",
            opts.tol
        )));
    }
    Ok(())
}

fn singular(dofs: &DofMap, e: FactorError) -> Error {
    let FactorError::Singular { eq } = e;
    let (node, dof) = dofs.describe(eq);
    Error::Singular { node, dof }
}

/// λ = (2πf)².
fn lambda_of(hz: f64) -> f64 {
    (2.0 * std::f64::consts::PI * hz).powi(2)
}

/// f = √λ / 2π.
fn hz_of(lambda: f64) -> f64 {
    lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
}

/// The lowest modes of `model` about `state` (see the module documentation).
pub fn modes(model: &Model, state: &State, opts: &ModalOptions) -> Result<Modes> {
    let t0 = Instant::now();
    check_options(opts)?;
    let Matrices { asm, k, m } = assemble(model, state)?;
    let n = asm.neq();
    let mass = SymCsc::from_upper(n, &asm.col_ptr, &asm.row_idx, &m);
    let mdiag = mass.diagonal();
    let n_massive = mdiag.iter().filter(|&&d| d > 0.0).count();
    if n_massive == 0 {
        return Err(Error::input(
            "modal: the model has no mass (give the materials and cables a density, or add masses)",
        ));
    }
    let method = match opts.method {
        Method::Auto if n <= DENSE_MAX => Method::Dense,
        Method::Auto => Method::Lanczos,
        other => other,
    };
    if method == Method::Lanczos && n < 4 * opts.block {
        return Err(Error::input(format!(
            "modes: the model has only {n} equations, too few for Lanczos with block {}; use the dense method",
            opts.block
        )));
    }
    let mut report = slicing::SliceReport::default();
    let mut pencil = Pencil::new(&k, &m, &mass, &asm.col_ptr, &asm.row_idx);
    let mut f_shift = Factor::new(n, &asm.col_ptr, &asm.row_idx)?;
    let mut f_count = Factor::new(n, &asm.col_ptr, &asm.row_idx)?;
    // Stability: K_T itself must be positive definite.
    report.factorizations += 1;
    f_shift.factorize(&k).map_err(|e| singular(&asm.dofs, e))?;
    if f_shift.negative_pivots > 0 {
        return Err(Error::input(format!(
            "modal: the tangent stiffness at this state has {} negative eigenvalue(s): the state is unstable (buckled, or cables in compression); modal analysis needs a stable state",
            f_shift.negative_pivots
        )));
    }
    let lambda_lo = lambda_of(opts.shift_hz);
    let count_lo = if lambda_lo > 0.0 {
        pencil.factor_at(&mut f_count, lambda_lo, &mut report)?.1
    } else {
        0
    };
    let lambda_hi = opts.below_hz.map(lambda_of);
    let count = opts.count.unwrap_or(n_massive);
    if count > n_massive {
        return Err(Error::input(format!(
            "modes: asked for {count} modes but the model has only {n_massive} degrees of freedom with mass"
        )));
    }
    let in_range = |l: f64| l >= lambda_lo && lambda_hi.is_none_or(|h| l <= h);
    // Eigenpairs (ascending), and an eigenvalue known to lie above the last one kept (or
    // the end of the range checked complete), for the final Sturm check.
    let (mut pairs, above) = match method {
        Method::Dense | Method::Auto => {
            let ks = SymCsc::from_upper(n, &asm.col_ptr, &asm.row_idx, &k);
            let all = dense::all_eigenpairs(&ks, &mass, 1e-13).map_err(|e| {
                Error::NoConvergence(format!("modal: the dense eigen-solution failed ({e:?})"))
            })?;
            let keep: Vec<usize> = (0..all.lambda.len())
                .filter(|&i| in_range(all.lambda[i]))
                .take(count)
                .collect();
            let above = keep.last().and_then(|&i| all.lambda.get(i + 1).copied());
            let mut p = super::eigen::Eigenpairs::default();
            for &i in &keep {
                p.lambda.push(all.lambda[i]);
                p.x.extend_from_slice(&all.x[i * n..(i + 1) * n]);
                p.mx.extend_from_slice(&all.mx[i * n..(i + 1) * n]);
            }
            (p, above)
        }
        Method::Lanczos => {
            let so = SliceOptions {
                lambda_lo,
                count_lo,
                lambda_hi,
                count,
                block: opts.block,
                window: opts.window,
                tol: opts.tol,
            };
            let (mut p, r) = slicing::slice(&mut pencil, &mut f_shift, &mut f_count, &so)?;
            report.windows = r.windows;
            report.factorizations += r.factorizations;
            report.factor_seconds += r.factor_seconds;
            report.solves = r.solves;
            report.basis_vectors = r.basis_vectors;
            report.restarts = r.restarts;
            let keep = p
                .lambda
                .iter()
                .take(count)
                .take_while(|&&l| in_range(l))
                .count();
            let above = p.lambda.get(keep).copied().or(Some(r.lambda_verified));
            p.lambda.truncate(keep);
            p.x.truncate(keep * n);
            p.mx.truncate(keep * n);
            (p, above)
        }
    };
    let m_found = pairs.lambda.len();
    // Final Sturm check in the gap above the highest returned mode.
    let check = match (pairs.lambda.last(), above) {
        (Some(&top), Some(next)) if next > top => 0.5 * (top + next),
        (Some(&top), _) => 2.0 * top,
        (None, _) => lambda_hi.unwrap_or(lambda_lo),
    };
    let (check, n_check) = if check > 0.0 {
        pencil.factor_at(&mut f_count, check, &mut report)?
    } else {
        (0.0, 0)
    };
    let sturm = SturmCheck {
        check_hz: hz_of(check),
        sturm_count: n_check.saturating_sub(count_lo),
        returned: pairs.lambda.iter().filter(|&&l| l < check).count(),
    };
    if !sturm.passed() {
        return Err(Error::NoConvergence(format!(
            "modal: the Sturm count finds {} modes between {} Hz and {:.6} Hz but {} were computed; try a smaller 'window' or the other method",
            sturm.sturm_count, opts.shift_hz, sturm.check_hz, sturm.returned
        )));
    }
    // Sign: the largest component of each mode positive (reproducible shapes).
    for j in 0..m_found {
        let col = &pairs.x[j * n..(j + 1) * n];
        let big = col
            .iter()
            .copied()
            .max_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(0.0);
        if big < 0.0 {
            pairs.x[j * n..(j + 1) * n]
                .iter_mut()
                .for_each(|v| *v = -*v);
            pairs.mx[j * n..(j + 1) * n]
                .iter_mut()
                .for_each(|v| *v = -*v);
        }
    }
    // Cable DOFs, participation.
    let internal = internal_cable_nodes(model);
    let cable_mass: Vec<f64> = (0..n)
        .map(|q| {
            let (node, _) = asm.dofs.eq_dof[q];
            if internal[node] {
                mdiag[q]
            } else {
                0.0
            }
        })
        .collect();
    let mut cable_fraction = Vec::with_capacity(m_found);
    let mut direction = Vec::with_capacity(m_found);
    let mut gamma = Vec::with_capacity(m_found);
    for j in 0..m_found {
        let x = &pairs.x[j * n..(j + 1) * n];
        let mx = &pairs.mx[j * n..(j + 1) * n];
        let ke: f64 = x.iter().zip(mx).map(|(a, b)| a * b).sum();
        let kc: f64 = x.iter().zip(&cable_mass).map(|(a, c)| c * a * a).sum();
        cable_fraction.push((kc / ke).clamp(0.0, 1.0));
        let (mut g, mut dirs) = ([0.0; 3], [0.0; 4]);
        for (q, &(_, d)) in asm.dofs.eq_dof.iter().enumerate() {
            if d < 3 {
                g[d] += mx[q];
            }
            if d < 4 && cable_mass[q] == 0.0 {
                dirs[d] += x[q] * mx[q];
            }
        }
        gamma.push(g);
        let structure = (ke - kc).max(f64::MIN_POSITIVE);
        direction.push(dirs.map(|e| (e / structure).clamp(0.0, 1.0)));
    }
    let mut dir_mass = [0.0; 3];
    let mut r = vec![0.0; n];
    let mut mr = vec![0.0; n];
    for (d, dm) in dir_mass.iter_mut().enumerate() {
        for (q, &(_, dd)) in asm.dofs.eq_dof.iter().enumerate() {
            r[q] = if dd == d { 1.0 } else { 0.0 };
        }
        mass.mul(&r, &mut mr, 1);
        *dm = r.iter().zip(&mr).map(|(a, b)| a * b).sum();
    }
    let slave_r = asm
        .dofs
        .nodes
        .iter()
        .map(|nd| match *nd {
            NodeDofs::Slave { master, offset } => rotated_offset(&state.rot[master], &offset),
            NodeDofs::Own(_) => [0.0; 3],
        })
        .collect();
    let report = ModalReport {
        method,
        neq: n,
        windows: report.windows,
        factorizations: report.factorizations,
        factor_seconds: report.factor_seconds,
        solves: report.solves,
        basis_vectors: report.basis_vectors,
        restarts: report.restarts,
        seconds: t0.elapsed().as_secs_f64(),
    };
    Ok(Modes {
        dofs: asm.dofs,
        slave_r,
        lambda: pairs.lambda,
        x: pairs.x,
        cable_fraction,
        direction,
        gamma,
        dir_mass,
        cable_mass,
        sturm,
        report,
    })
}

impl Modes {
    fn check(&self, i: usize) -> Result<()> {
        if i < self.lambda.len() {
            Ok(())
        } else if self.lambda.is_empty() {
            Err(Error::input(format!("mode {i}: no modes were found")))
        } else {
            Err(Error::input(format!(
                "mode {i}: there are {} modes (0..{})",
                self.lambda.len(),
                self.lambda.len() - 1
            )))
        }
    }

    /// Number of modes.
    pub fn count(&self) -> usize {
        self.lambda.len()
    }

    /// Eigenvalue ω² of mode `i` (rad²/s²).
    pub fn eigenvalue(&self, i: usize) -> Result<f64> {
        self.check(i)?;
        Ok(self.lambda[i])
    }

    /// Circular frequency ω of mode `i` (rad/s).
    pub fn omega(&self, i: usize) -> Result<f64> {
        Ok(self.eigenvalue(i)?.max(0.0).sqrt())
    }

    /// Frequency of mode `i` (Hz), ascending in `i`.
    pub fn freq(&self, i: usize) -> Result<f64> {
        Ok(hz_of(self.eigenvalue(i)?))
    }

    /// Period of mode `i` (s).
    pub fn period(&self, i: usize) -> Result<f64> {
        Ok(1.0 / self.freq(i)?)
    }

    /// All frequencies (Hz), ascending.
    pub fn frequencies(&self) -> Vec<f64> {
        self.lambda.iter().map(|&l| hz_of(l)).collect()
    }

    /// Mode `i` in equation space (mass-normalised: `xᵀ M x = 1`), ordered as
    /// [`DofMap::eq_dof`].
    pub fn vector(&self, i: usize) -> Result<&[f64]> {
        self.check(i)?;
        let n = self.dofs.neq;
        Ok(&self.x[i * n..(i + 1) * n])
    }

    /// Mode `i` at node `node`: ux uy uz rx ry rz (zeros for fixed or absent DOFs; a
    /// rigid-link slave follows its master, `u_s = u_m + θ_m × r`).
    pub fn shape(&self, i: usize, node: usize) -> Result<[f64; 6]> {
        let x = self.vector(i)?;
        if node >= self.dofs.nodes.len() {
            return Err(Error::input(format!(
                "mode shape: unknown node id {node} (the model has {} nodes)",
                self.dofs.nodes.len()
            )));
        }
        Ok(self.node_value(x, node))
    }

    /// Mode `i` at every node (6 values each), for plots and exports.
    pub fn shapes(&self, i: usize) -> Result<Vec<[f64; 6]>> {
        let x = self.vector(i)?;
        Ok((0..self.dofs.nodes.len())
            .map(|nd| self.node_value(x, nd))
            .collect())
    }

    fn node_value(&self, x: &[f64], node: usize) -> [f64; 6] {
        let own = |eq: &[usize; 6]| {
            let mut v = [0.0; 6];
            for d in 0..6 {
                if eq[d] != NONE {
                    v[d] = x[eq[d]];
                }
            }
            v
        };
        match &self.dofs.nodes[node] {
            NodeDofs::Own(eq) => own(eq),
            NodeDofs::Slave { master, .. } => {
                let NodeDofs::Own(meq) = &self.dofs.nodes[*master] else {
                    return [0.0; 6];
                };
                let vm = own(meq);
                let r = self.slave_r[node];
                let w = [vm[3], vm[4], vm[5]];
                [
                    vm[0] + w[1] * r[2] - w[2] * r[1],
                    vm[1] + w[2] * r[0] - w[0] * r[2],
                    vm[2] + w[0] * r[1] - w[1] * r[0],
                    vm[3],
                    vm[4],
                    vm[5],
                ]
            }
        }
    }

    /// Share of mode `i`'s kinetic energy in internal cable nodes (see the module docs).
    pub fn cable_fraction(&self, i: usize) -> Result<f64> {
        self.check(i)?;
        Ok(self.cable_fraction[i])
    }

    /// Kind of mode `i`: global, cable or coupled (thresholds [`GLOBAL_KIND`], [`CABLE_KIND`]).
    pub fn kind(&self, i: usize) -> Result<ModeKind> {
        Ok(ModeKind::from_fraction(self.cable_fraction(i)?))
    }

    /// Shares of mode `i`'s structural kinetic energy in ux, uy, uz and rx (see the module
    /// docs).
    pub fn direction_shares(&self, i: usize) -> Result<[f64; 4]> {
        self.check(i)?;
        Ok(self.direction[i])
    }

    /// The direction mode `i` moves the structure in most.
    pub fn direction(&self, i: usize) -> Result<ModeDirection> {
        let s = self.direction_shares(i)?;
        let k = (0..4).fold(0, |b, k| if s[k] > s[b] { k } else { b });
        Ok(ModeDirection::ALL[k])
    }

    /// The modes of `kind` (any when `None`) moving in `direction` (any when `None`), in
    /// ascending frequency.
    pub fn select(&self, kind: Option<ModeKind>, direction: Option<ModeDirection>) -> Vec<usize> {
        (0..self.lambda.len())
            .filter(|&i| kind.is_none_or(|k| self.kind(i).is_ok_and(|x| x == k)))
            .filter(|&i| direction.is_none_or(|d| self.direction(i).is_ok_and(|x| x == d)))
            .collect()
    }

    /// Participation factor `Γ_d = xᵀ M r_d` of mode `i` in direction `d` (0 x, 1 y, 2 z).
    pub fn participation_factor(&self, i: usize, d: usize) -> Result<f64> {
        self.check(i)?;
        if d > 2 {
            return Err(Error::input(format!(
                "participation: direction {d} is not 0 (x), 1 (y) or 2 (z)"
            )));
        }
        Ok(self.gamma[i][d])
    }

    /// Effective modal mass ratio `Γ_d² / (r_dᵀ M r_d)` of mode `i` in direction `d`.
    pub fn participation(&self, i: usize, d: usize) -> Result<f64> {
        let g = self.participation_factor(i, d)?;
        let md = self.dir_mass[d];
        Ok(if md > 0.0 { g * g / md } else { 0.0 })
    }

    /// Mass free to move in direction `d` (kg): `r_dᵀ M r_d`.
    pub fn direction_mass(&self, d: usize) -> Result<f64> {
        self.dir_mass
            .get(d)
            .copied()
            .ok_or_else(|| Error::input(format!("direction {d} is not 0 (x), 1 (y) or 2 (z)")))
    }

    /// Share of mode `i`'s kinetic energy in the internal nodes of each stay of `model`
    /// (indexed by stay id); they sum to the cable fraction.
    pub fn stay_fractions(&self, model: &Model, i: usize) -> Result<Vec<f64>> {
        let x = self.vector(i)?;
        if model.nodes.len() != self.dofs.nodes.len() {
            return Err(Error::input(
                "stay_fractions: the model has changed since the modes were computed",
            ));
        }
        Ok(model
            .stays
            .iter()
            .map(|s| {
                s.nodes
                    .iter()
                    .filter_map(|&nd| match self.dofs.nodes[nd] {
                        NodeDofs::Own(eq) => Some(eq),
                        NodeDofs::Slave { .. } => None,
                    })
                    .flat_map(|eq| eq.into_iter().filter(|&q| q != NONE))
                    .map(|q| self.cable_mass[q] * x[q] * x[q])
                    .sum()
            })
            .collect())
    }

    /// The completeness check.
    pub fn sturm(&self) -> &SturmCheck {
        &self.sturm
    }

    /// What the analysis did.
    pub fn report(&self) -> &ModalReport {
        &self.report
    }

    /// The DOF map the vectors are numbered in.
    pub fn dofs(&self) -> &DofMap {
        &self.dofs
    }

    /// A table of the modes: mode, frequency, period, kind, cable fraction, and the
    /// effective mass ratios in x, y, z.
    pub fn to_csv(&self) -> String {
        let mut s = String::from(
            "mode,freq_hz,period_s,omega_rad_s,kind,cable_fraction,participation_x,participation_y,participation_z\n",
        );
        for i in 0..self.count() {
            let f = hz_of(self.lambda[i]);
            let p: Vec<f64> = (0..3)
                .map(|d| {
                    let md = self.dir_mass[d];
                    if md > 0.0 {
                        self.gamma[i][d].powi(2) / md
                    } else {
                        0.0
                    }
                })
                .collect();
            let _ = writeln!(
                s,
                "{i},{f:.9e},{:.9e},{:.9e},{},{:.6},{:.6e},{:.6e},{:.6e}",
                1.0 / f,
                self.lambda[i].max(0.0).sqrt(),
                ModeKind::from_fraction(self.cable_fraction[i]).as_str(),
                self.cable_fraction[i],
                p[0],
                p[1],
                p[2]
            );
        }
        s
    }

    /// Write [`Modes::to_csv`] to `path` (whole: temporary file, then rename).
    pub fn save_csv(&self, path: &Path) -> Result<()> {
        crate::output::write_atomic(path, self.to_csv().as_bytes())
    }
}

/// Files written by [`export_matrices`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExportedMatrices {
    /// Tangent stiffness, Matrix Market.
    pub stiffness: PathBuf,
    /// Mass, Matrix Market.
    pub mass: PathBuf,
    /// Equation → node, direction (CSV).
    pub dofs: PathBuf,
}

/// Matrix Market text (coordinate, real, symmetric: lower triangle, 1-based) of the upper
/// CSC matrix; exact zeros are left out except on the diagonal.
fn matrix_market(
    n: usize,
    col_ptr: &[usize],
    row_idx: &[usize],
    val: &[f64],
    what: &str,
) -> String {
    let mut entries = Vec::with_capacity(val.len());
    for j in 0..n {
        for k in col_ptr[j]..col_ptr[j + 1] {
            let i = row_idx[k];
            if val[k] != 0.0 || i == j {
                // Upper (i, j), i ≤ j, is the lower (j, i).
                entries.push((j + 1, i + 1, val[k]));
            }
        }
    }
    let mut s = String::with_capacity(40 * entries.len() + 200);
    s.push_str("%%MatrixMarket matrix coordinate real symmetric\n");
    let _ = writeln!(s, "% stayrail {what}, equations numbered as in dofs.csv");
    let _ = writeln!(s, "{n} {n} {}", entries.len());
    for (r, c, v) in entries {
        let _ = writeln!(s, "{r} {c} {v:.17e}");
    }
    s
}

/// Write the tangent stiffness at `state` and the mass matrix to `dir` as `K.mtx` and
/// `M.mtx` (Matrix Market, coordinate real symmetric; scipy.io.mmread reads them) and the
/// equation table `dofs.csv` (eq, node, dir; equations are 0-based there and 1-based in
/// the matrices).
pub fn export_matrices(model: &Model, state: &State, dir: &Path) -> Result<ExportedMatrices> {
    let Matrices { asm, k, m } = assemble(model, state)?;
    let n = asm.neq();
    let files = ExportedMatrices {
        stiffness: dir.join("K.mtx"),
        mass: dir.join("M.mtx"),
        dofs: dir.join("dofs.csv"),
    };
    let kt = matrix_market(
        n,
        &asm.col_ptr,
        &asm.row_idx,
        &k,
        "tangent stiffness K_T (N/m)",
    );
    crate::output::write_atomic(&files.stiffness, kt.as_bytes())?;
    let mt = matrix_market(n, &asm.col_ptr, &asm.row_idx, &m, "mass M (kg)");
    crate::output::write_atomic(&files.mass, mt.as_bytes())?;
    let mut csv = String::from("eq,node,dir\n");
    for (q, &(node, d)) in asm.dofs.eq_dof.iter().enumerate() {
        let _ = writeln!(csv, "{q},{node},{}", DOF_NAMES[d]);
    }
    crate::output::write_atomic(&files.dofs, csv.as_bytes())?;
    Ok(files)
}
