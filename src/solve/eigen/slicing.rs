//! Spectrum slicing: many eigenpairs of `K x = λ M x` from several shifted block
//! Lanczos runs, each window of the spectrum checked complete by a Sturm count — a check,
//! not a proof: the LDLᵀ does not pivot (see [`Pencil::factor_at`] for how a doubtful
//! pivot is handled).
//!
//! Sylvester's law of inertia: with K positive definite and M semi-definite, the number of
//! negative pivots of the LDLᵀ factorisation of `K − σM` equals the number of (finite)
//! eigenvalues below σ, `N(σ)`. The spectrum is cut into windows `[lo, hi)`, ascending:
//!
//! 1. a shift σ is placed above `lo` (at `lo` for the first window), 0.6 of the way (in ω)
//!    to where the eigenvalue density of the last window predicts `window` eigenvalues;
//! 2. a block Lanczos run on `(K − σM)⁻¹ M`, kept M-orthogonal to the previous window's
//!    eigenvectors, is extended until the converged Ritz values form an unbroken run from
//!    `lo` (no unconverged Ritz value among them) of the size wanted;
//! 3. `hi` is put in the widest relative gap of the upper part of that run, `K − hi·M` is
//!    factorised, and the window is accepted only if the run holds exactly
//!    `N(hi) − N(lo)` eigenvalues. If some are missing (a multiple eigenvalue, a cluster),
//!    the run is extended, or restarted from a new random block kept M-orthogonal to what
//!    was found; if that fails repeatedly the analysis stops with an error naming the
//!    window: a gap is never returned silently.

use super::lanczos::{Deflation, Lanczos, ShiftInvert};
use super::{Eigenpairs, SymCsc};
use crate::solve::linear::Factor;
use crate::{Error, Result};
use std::time::Instant;

/// How the slicing is run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliceOptions {
    /// Lower end of the spectrum searched (λ, rad²/s²); `N(lambda_lo)` is known.
    pub lambda_lo: f64,
    /// Sturm count `N(lambda_lo)`.
    pub count_lo: usize,
    /// Upper end (λ), if any.
    pub lambda_hi: Option<f64>,
    /// Number of eigenpairs wanted (the lowest above `lambda_lo`).
    pub count: usize,
    /// Block size of the Lanczos runs.
    pub block: usize,
    /// Eigenpairs aimed for in one window.
    pub window: usize,
    /// Relative residual at which a Ritz pair is accepted.
    pub tol: f64,
}

/// What the slicing did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SliceReport {
    /// Windows (shifts) used.
    pub windows: usize,
    /// Numeric factorisations of `K − σM` (shifts and Sturm counts).
    pub factorizations: usize,
    /// Seconds spent in those factorisations.
    pub factor_seconds: f64,
    /// Right-hand sides solved with them.
    pub solves: usize,
    /// Lanczos basis vectors built in total.
    pub basis_vectors: usize,
    /// Lanczos restarts made to complete a window.
    pub restarts: usize,
    /// Upper end λ of the last window checked complete.
    pub lambda_verified: f64,
    /// Sturm count `N` at that point.
    pub count_verified: usize,
}

/// Restarts allowed in one window before giving up.
const MAX_RESTARTS: usize = 4;

/// The matrices of the pencil in the assembler's pattern, and the workspace to factorise
/// `K − σM`.
pub struct Pencil<'a> {
    /// Stiffness values (upper CSC, assembler pattern).
    pub k: &'a [f64],
    /// Mass values (same pattern).
    pub m: &'a [f64],
    /// The mass matrix for products.
    pub mass: &'a SymCsc,
    /// Scratch for the shifted values.
    pub buf: Vec<f64>,
    /// |K_qq| and |M_qq| of every equation, and the pivot scale `|K_qq| + |σ M_qq|`.
    kd: Vec<f64>,
    md: Vec<f64>,
    scale: Vec<f64>,
}

/// A pivot below this fraction of its scale passes, but the count is confirmed at a second
/// shift: the pivots' signs are not to be trusted that close to round-off.
const CONFIRM_PIVOT: f64 = 1e-8;

impl<'a> Pencil<'a> {
    /// The pencil of `k` and `m`, stored as upper triangles of the CSC pattern `col_ptr`,
    /// `row_idx`.
    pub fn new(
        k: &'a [f64],
        m: &'a [f64],
        mass: &'a SymCsc,
        col_ptr: &[usize],
        row_idx: &[usize],
    ) -> Self {
        let n = col_ptr.len() - 1;
        let diag = |v: &[f64], q: usize| {
            let e = col_ptr[q + 1];
            match row_idx[col_ptr[q]..e].last() {
                Some(&r) if r == q => v[e - 1].abs(),
                _ => 0.0,
            }
        };
        Pencil {
            k,
            m,
            mass,
            buf: vec![0.0; k.len()],
            kd: (0..n).map(|q| diag(k, q)).collect(),
            md: (0..n).map(|q| diag(m, q)).collect(),
            scale: vec![0.0; n],
        }
    }

    /// Factorise `K − σM` into `f` and count its negative pivots. The pivots are judged
    /// against `|K_qq| + |σ M_qq|`, which cannot vanish as the shifted diagonal can; a
    /// vanishing pivot (σ on an eigenvalue) nudges σ upwards a little, and a small one has
    /// its count confirmed by a second shift just above. Returns the σ used and its Sturm
    /// count `N(σ)`.
    pub fn factor_at(
        &mut self,
        f: &mut Factor,
        sigma: f64,
        report: &mut SliceReport,
    ) -> Result<(f64, usize)> {
        let t0 = Instant::now();
        let mut result = None;
        for attempt in 0..8 {
            let s = sigma * (1.0 + 1e-7 * attempt as f64);
            let Some(count) = self.count_at(f, s, report) else {
                if sigma == 0.0 {
                    break;
                }
                continue;
            };
            if f.smallest_pivot > CONFIRM_PIVOT || sigma == 0.0 {
                result = Some((s, count));
                break;
            }
            let check = self.count_at(f, s * (1.0 + 1e-9), report);
            if check == Some(count) {
                // leave `f` holding the factorisation at s, as the caller expects
                self.count_at(f, s, report);
                result = Some((s, count));
                break;
            }
        }
        report.factor_seconds += t0.elapsed().as_secs_f64();
        result.ok_or_else(|| {
            Error::NoConvergence(format!(
                "modal: K − σM stays singular near {:.6} Hz (σ = {sigma:.6e}); try another shift",
                sigma.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
            ))
        })
    }

    /// The negative pivots of `K − sM`, or `None` if a pivot vanishes.
    fn count_at(&mut self, f: &mut Factor, s: f64, report: &mut SliceReport) -> Option<usize> {
        for ((b, k), m) in self.buf.iter_mut().zip(self.k).zip(self.m) {
            *b = k - s * m;
        }
        for ((c, k), m) in self.scale.iter_mut().zip(&self.kd).zip(&self.md) {
            *c = k + s.abs() * m;
        }
        report.factorizations += 1;
        f.factorize_scaled(&self.buf, Some(&self.scale))
            .ok()
            .map(|()| f.negative_pivots)
    }
}

/// Hertz of an eigenvalue, for messages.
fn hz(lambda: f64) -> f64 {
    lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
}

/// One converged eigenvalue of the current window: from the running Lanczos (index into
/// its Ritz set) or locked from an earlier run of the same window.
#[derive(Debug, Clone, Copy)]
enum Source {
    Run(usize),
    Locked(usize),
}

/// The lowest eigenpairs above `opts.lambda_lo`, ascending and checked complete by Sturm
/// counts: at least `opts.count` of them (whole windows are returned, so a few more may
/// come), or all up to the first window end beyond `lambda_hi`. `f_shift` and `f_count` are two factorisations of the
/// pencil's pattern (one holds the Lanczos shift while the other counts).
pub fn slice(
    pencil: &mut Pencil<'_>,
    f_shift: &mut Factor,
    f_count: &mut Factor,
    opts: &SliceOptions,
) -> Result<(Eigenpairs, SliceReport)> {
    let n = pencil.mass.n();
    let b = opts.block;
    let mut report = SliceReport {
        lambda_verified: opts.lambda_lo,
        count_verified: opts.count_lo,
        ..Default::default()
    };
    let mut out = Eigenpairs::default();
    let (mut lo, mut n_lo) = (opts.lambda_lo, opts.count_lo);
    let hi_bound = opts.lambda_hi.unwrap_or(f64::INFINITY);
    let mut prev = Deflation::default();
    // Converged eigenpairs above the last cut: (λ, x, M x), kept for the next window.
    let mut carry: (Vec<f64>, Vec<f64>, Vec<f64>) = Default::default();
    // Density estimate of the last window: (eigenvalues, width in ω).
    let mut density: Option<(usize, f64)> = None;
    let cap_for = |m: usize| (4 * m + 4 * b).max(24 * b).min(n / b * b);
    let mut lanczos = Lanczos::new(n, b, cap_for(opts.window.min(opts.count)), 0x5eed);
    let mut progress = crate::progress::Progress::stages();
    while out.lambda.len() < opts.count && lo < hi_bound {
        crate::interrupt::check()?;
        progress.note(|| {
            format!(
                "modes: {} of {} found, complete up to {:.4} Hz; window {}",
                out.lambda.len(),
                opts.count,
                hz(lo),
                report.windows + 1
            )
        });
        let want = (opts.count - out.lambda.len()).min(opts.window);
        let sigma = match density {
            None => lo,
            Some((m, width)) => {
                let w = sqrt_pos(lo);
                // Extrapolate at most twice the last window's count.
                let dw = width * (want as f64 / m as f64).min(2.0);
                let s = (w + 0.6 * dw).powi(2);
                if hi_bound.is_finite() {
                    s.min(hi_bound)
                } else {
                    s
                }
            }
        };
        let (mut sigma, _) = pencil.factor_at(f_shift, sigma, &mut report)?;
        report.windows += 1;
        let mut op = ShiftInvert {
            factor: f_shift,
            mass: pencil.mass,
            solves: 0,
        };
        // Eigenpairs already converged above lo (carried from the last window) start locked.
        let (mut locked, mut locked_x, mut locked_mx) = std::mem::take(&mut carry);
        let mut defl = prev.clone();
        defl.extend(&locked_x, &locked_mx);
        let mut restarts = 0;
        lanczos.start(&mut op, &defl);
        let first_check = ((3 * want) / 2 + 2 * b).div_ceil(b) * b;
        let mut next_check = first_check;
        // Sturm count cached for the hi chosen last (σ, N).
        let mut cached: Option<(f64, usize)> = None;
        let accepted: Vec<(f64, Source)>;
        let hi: f64;
        let n_hi: usize;
        let set;
        loop {
            crate::interrupt::check()?;
            let stepped = lanczos.size() < next_check && lanczos.step(&mut op, &defl);
            if stepped {
                continue;
            }
            next_check = lanczos.size() + (lanczos.size() / 4).max(2 * b);
            let at_end = !lanczos.can_step();
            let ritz = lanczos.ritz(sigma);
            // Every candidate at or above lo, ascending, with its convergence.
            let mut cand: Vec<(f64, bool, Source)> = ritz
                .pairs
                .iter()
                .filter(|r| r.lambda >= lo)
                .map(|r| (r.lambda, r.residual <= opts.tol, Source::Run(r.index)))
                .collect();
            cand.extend(
                locked
                    .iter()
                    .enumerate()
                    .map(|(i, &l)| (l, true, Source::Locked(i))),
            );
            cand.sort_by(|a, b| a.0.total_cmp(&b.0));
            let run: Vec<(f64, Source)> = cand
                .iter()
                .take_while(|c| c.1)
                .map(|c| (c.0, c.2))
                .collect();
            let covers_bound = run.last().is_some_and(|r| r.0 > hi_bound);
            let ready = run.len() >= want || covers_bound || at_end;
            if !ready {
                continue;
            }
            // Where to cut: at the bound; above everything (space exhausted); or in the
            // widest relative gap of the upper part of the run, the gap up to the first
            // unconverged Ritz value included (the Sturm count checks any cut).
            let mut upper: Vec<f64> = run.iter().map(|r| r.0).collect();
            if let Some(u) = cand.iter().find(|c| !c.1) {
                upper.push(u.0);
            }
            let h = if covers_bound {
                let i = run.iter().take_while(|r| r.0 <= hi_bound).count();
                let below = if i == 0 { lo } else { run[i - 1].0 };
                (0.5 * (below + run[i].0)).max(hi_bound)
            } else if lanczos.exhausted && !run.is_empty() {
                2.0 * run[run.len() - 1].0 + 1.0
            } else if !run.is_empty() && upper.len() >= 2 {
                let from = if run.len() >= want {
                    (want * 3 / 4).max(1)
                } else {
                    run.len() / 2
                };
                let from = from.clamp(1, upper.len() - 1);
                let gap = |k: usize| (upper[k] - upper[k - 1]) / upper[k].abs().max(1e-300);
                let i = (from..upper.len())
                    .max_by(|&a, &c| gap(a).total_cmp(&gap(c)))
                    .unwrap_or(upper.len() - 1);
                0.5 * (upper[i - 1] + upper[i])
            } else {
                f64::NAN
            };
            let mut count_ok = None;
            if h.is_finite() {
                let (hs, nh) = match cached {
                    Some((c, nc)) if c == h => (c, nc),
                    _ => {
                        let r = pencil.factor_at(f_count, h, &mut report)?;
                        cached = Some(r);
                        r
                    }
                };
                let got = run.iter().take_while(|r| r.0 < hs).count();
                let expected = nh.saturating_sub(n_lo);
                if got == expected && nh >= n_lo {
                    count_ok = Some((hs, nh, got));
                } else if got > expected {
                    return Err(Error::NoConvergence(format!(
                        "modal: between {:.6} and {:.6} Hz the Sturm count gives {expected} modes but {got} were found (loss of orthogonality); try a smaller 'window'",
                        hz(lo),
                        hz(hs)
                    )));
                }
            }
            if let Some((hs, nh, got)) = count_ok {
                hi = hs;
                n_hi = nh;
                accepted = run[..got].to_vec();
                set = ritz;
                break;
            }
            if !at_end {
                continue;
            }
            // The run is at its end and the window is incomplete: lock what converged in
            // it and restart from a fresh block kept M-orthogonal to it.
            restarts += 1;
            report.restarts += 1;
            if restarts > MAX_RESTARTS {
                let upto = if h.is_finite() { h } else { lo };
                return Err(Error::NoConvergence(format!(
                    "modal: the window from {:.6} Hz to {:.6} Hz could not be completed after {MAX_RESTARTS} restarts ({} of the modes the Sturm count asks for were found); try a smaller 'window' or another 'shift_hz'",
                    hz(lo),
                    hz(upto),
                    run.len()
                )));
            }
            if run.iter().all(|r| matches!(r.1, Source::Locked(_))) && sigma > lo {
                // No progress from lo: the shift is too far above it. Move it halfway
                // down (in ω) and refactorise.
                let s_new = (0.5 * (sqrt_pos(lo) + sqrt_pos(sigma))).powi(2);
                sigma = pencil.factor_at(op.factor, s_new, &mut report)?.0;
            }
            let idx: Vec<usize> = run
                .iter()
                .filter_map(|r| match r.1 {
                    Source::Run(i) => Some(i),
                    Source::Locked(_) => None,
                })
                .collect();
            let start = locked_x.len();
            lanczos.vectors(&ritz, &idx, &mut locked_x, &mut locked_mx);
            defl.extend(&locked_x[start..], &locked_mx[start..]);
            for r in &run {
                if let Source::Run(_) = r.1 {
                    locked.push(r.0);
                }
            }
            report.basis_vectors += lanczos.size();
            lanczos.start(&mut op, &defl);
            next_check = first_check;
        }
        report.basis_vectors += lanczos.size();
        report.solves += op.solves;
        // Gather the accepted eigenpairs of the window, ascending.
        let run_idx: Vec<usize> = accepted
            .iter()
            .filter_map(|a| match a.1 {
                Source::Run(i) => Some(i),
                Source::Locked(_) => None,
            })
            .collect();
        let (mut rx, mut rmx) = (Vec::new(), Vec::new());
        lanczos.vectors(&set, &run_idx, &mut rx, &mut rmx);
        // Converged pairs above hi need not be found again: carry them to the next window
        // (its Sturm count checks them like the rest).
        let above: Vec<(f64, usize)> = set
            .pairs
            .iter()
            .filter(|r| r.residual <= opts.tol && r.lambda >= hi)
            .map(|r| (r.lambda, r.index))
            .collect();
        let idx: Vec<usize> = above.iter().map(|a| a.1).collect();
        lanczos.vectors(&set, &idx, &mut carry.1, &mut carry.2);
        carry.0.extend(above.iter().map(|a| a.0));
        for (i, &l) in locked.iter().enumerate() {
            if l >= hi {
                carry.0.push(l);
                carry.1.extend_from_slice(&locked_x[i * n..(i + 1) * n]);
                carry.2.extend_from_slice(&locked_mx[i * n..(i + 1) * n]);
            }
        }
        let mut window = Deflation::default();
        let mut next_run = 0;
        for a in &accepted {
            let (xs, ms) = match a.1 {
                Source::Run(_) => {
                    let k = next_run;
                    next_run += 1;
                    (&rx[k * n..(k + 1) * n], &rmx[k * n..(k + 1) * n])
                }
                Source::Locked(i) => (
                    &locked_x[i * n..(i + 1) * n],
                    &locked_mx[i * n..(i + 1) * n],
                ),
            };
            window.extend(xs, ms);
            out.lambda.push(a.0);
        }
        out.x.extend_from_slice(&window.x);
        out.mx.extend_from_slice(&window.mx);
        // Density in ω; a window that began at zero is measured from its first mode.
        let w_from = if lo <= 0.0 {
            accepted.first().map_or(0.0, |a| sqrt_pos(a.0))
        } else {
            sqrt_pos(lo)
        };
        density = Some((
            accepted.len().max(1),
            (sqrt_pos(hi) - w_from).max(1e-12 * sqrt_pos(hi)),
        ));
        report.lambda_verified = hi;
        report.count_verified = n_hi;
        lo = hi;
        n_lo = n_hi;
        prev = window;
        if lanczos.exhausted {
            break;
        }
    }
    Ok((out, report))
}

fn sqrt_pos(x: f64) -> f64 {
    x.max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A diagonal pencil K = diag(k), M = diag(m) (upper CSC, diagonal only).
    fn diagonal(k: &[f64], m: &[f64]) -> (Vec<usize>, Vec<usize>, Vec<f64>, Vec<f64>) {
        let n = k.len();
        ((0..=n).collect(), (0..n).collect(), k.to_vec(), m.to_vec())
    }

    /// Requirement: eigenvalues of multiplicity larger than the block size (12 copies,
    /// block 4) and a massless DOF are all found over several windows, each checked by its
    /// Sturm count; the vectors are M-orthonormal.
    #[test]
    fn multiple_eigenvalues_beyond_the_block_size_are_all_found() {
        let n = 300;
        // λ = k/m: 1..=n with λ = 50 repeated 12 times (replacing 50..61); DOF 7 massless.
        let mut k: Vec<f64> = (1..=n).map(|i| i as f64).collect();
        for v in k.iter_mut().take(61).skip(49) {
            *v = 50.0;
        }
        let mut m = vec![1.0; n];
        m[7] = 0.0;
        let (cp, ri, kv, mv) = diagonal(&k, &m);
        let mass = SymCsc::from_upper(n, &cp, &ri, &mv);
        let mut pencil = Pencil::new(&kv, &mv, &mass, &cp, &ri);
        let mut f1 = Factor::new(n, &cp, &ri).unwrap();
        let mut f2 = Factor::new(n, &cp, &ri).unwrap();
        let opts = SliceOptions {
            lambda_lo: 0.0,
            count_lo: 0,
            lambda_hi: None,
            count: 80,
            block: 4,
            window: 20,
            tol: 1e-10,
        };
        let (e, r) = slice(&mut pencil, &mut f1, &mut f2, &opts).unwrap();
        // A Krylov block holds at most `block` copies of a multiple eigenvalue: the Sturm
        // count asks for 12, which come from the random directions that replace a lost
        // rank (or from a restart).
        assert!(r.windows >= 3, "{r:?}");
        // Expected: the finite eigenvalues ascending (DOF 7's λ = 8 is infinite).
        let mut expect: Vec<f64> = (0..n).filter(|&i| i != 7).map(|i| k[i]).collect();
        expect.sort_by(f64::total_cmp);
        // Whole windows are returned: at least the count asked for.
        assert!(e.lambda.len() >= 80);
        for (a, b) in e.lambda.iter().zip(&expect) {
            assert!((a - b).abs() < 1e-8 * b, "{a} vs {b}");
        }
        for i in 0..80 {
            for j in 0..80 {
                let g = dot(&e.x[i * n..(i + 1) * n], &e.mx[j * n..(j + 1) * n]);
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((g - want).abs() < 1e-8, "({i}, {j}): {g}");
            }
        }
    }

    /// Requirement: single-vector Lanczos (block 1) holds one copy of a multiple eigenvalue
    /// per run; a triple eigenvalue is still completed (by further runs kept M-orthogonal
    /// to the copies found: a new window with its carried pairs, or a restart).
    #[test]
    fn single_vector_runs_complete_a_triple_eigenvalue() {
        let n = 120;
        let mut k: Vec<f64> = (1..=n).map(|i| i as f64).collect();
        // λ = 3 three times, within the first (and only) window.
        k[3] = 3.0;
        k[4] = 3.0;
        let m = vec![1.0; n];
        let (cp, ri, kv, mv) = diagonal(&k, &m);
        let mass = SymCsc::from_upper(n, &cp, &ri, &mv);
        let mut pencil = Pencil::new(&kv, &mv, &mass, &cp, &ri);
        let mut f1 = Factor::new(n, &cp, &ri).unwrap();
        let mut f2 = Factor::new(n, &cp, &ri).unwrap();
        let opts = SliceOptions {
            lambda_lo: 0.0,
            count_lo: 0,
            lambda_hi: None,
            count: 6,
            block: 1,
            window: 30,
            tol: 1e-10,
        };
        let (e, r) = slice(&mut pencil, &mut f1, &mut f2, &opts).unwrap();
        let mut expect = k.clone();
        expect.sort_by(f64::total_cmp);
        for (a, b) in e.lambda.iter().zip(&expect) {
            assert!((a - b).abs() < 1e-8 * b, "{a} vs {b}");
        }
        assert!(e.lambda.len() >= 6);
        assert!(r.windows + r.restarts >= 3, "{r:?}");
    }

    /// Requirement: a shift whose shifted diagonal cancels to round-off gets the right
    /// Sturm count. The 2×2 pencil K = [[2, c], [c, 1]], M = diag(0, m) at a σ where σm
    /// rounds down to just below 1: the computed diagonal 1 − fl(σm) is larger than the
    /// exact 1 − σm, and c²/2 is put between the two, so the exact second pivot
    /// `1 − σm − c²/2` is negative (N(σ) = 1) while the computed one is positive. Judged
    /// against its own diagonal (one ulp) that pivot looks sound and the count is 0;
    /// judged against |K_qq| + |σM_qq| it is round-off, and σ is moved off it.
    #[test]
    fn a_pivot_lost_in_round_off_does_not_decide_the_count() {
        let m2 = 1.0 / 3.0;
        // Search the ulps about 1/m for a σ whose product rounds the wrong way.
        let mut sigma = 3.0f64;
        let mut found = None;
        for _ in 0..200 {
            let exact = (-sigma).mul_add(m2, 1.0); // 1 − σm, rounded once
            let computed = 1.0 - sigma * m2;
            if exact > 0.0 && computed > exact * (1.0 + 1e-3) {
                found = Some((sigma, exact, computed));
                break;
            }
            sigma = f64::from_bits(sigma.to_bits() - 1);
        }
        let (sigma, exact, computed) = found.expect("a σ whose product rounds up");
        let c = (2.0 * 0.5 * (exact + computed)).sqrt();
        // upper CSC of [[2, c], [c, 1]] and diag(0, m)
        let (cp, ri) = (vec![0, 1, 3], vec![0, 0, 1]);
        let (kv, mv) = (vec![2.0, c, 1.0], vec![0.0, 0.0, m2]);
        let mass = SymCsc::from_upper(2, &cp, &ri, &mv);
        let mut pencil = Pencil::new(&kv, &mv, &mass, &cp, &ri);
        let mut f = Factor::new(2, &cp, &ri).unwrap();
        let mut report = SliceReport::default();
        let (s, count) = pencil.factor_at(&mut f, sigma, &mut report).unwrap();
        // The one finite eigenvalue: det(K − λM) = 2(1 − λm) − c² = 0.
        let lambda = (1.0 - c * c / 2.0) / m2;
        let expect = if s == sigma {
            1
        } else {
            usize::from(s > lambda)
        };
        assert!(
            (s - lambda).abs() > 1e-12 * lambda || s == sigma,
            "σ {s} too close to λ {lambda} to judge"
        );
        assert_eq!(count, expect, "σ = {s}, λ = {lambda}");
        // The old test, against the shifted diagonal itself, accepts the wrong count.
        let mut shifted = kv.clone();
        shifted[2] -= sigma * m2;
        f.factorize(&shifted).unwrap();
        assert_eq!(
            f.negative_pivots, 0,
            "the round-off pivot passes its own scale"
        );
    }

    fn dot(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| x * y).sum()
    }
}
