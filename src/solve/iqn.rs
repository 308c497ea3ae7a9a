//! Interface quasi-Newton with inverse least squares (IQN-ILS; Degroote, Bathe & Vierendeels
//! 2009) for a fixed point `x = Φ(x)`: the wheel–rail forces of the train–bridge coupling.
//!
//! From the iterates' outputs `x̃ = Φ(x)` and residuals `r = x̃ − x`, the differences of
//! successive residuals (columns of V) and outputs (columns of W) define a least-squares
//! model of the inverse Jacobian on the columns' span; the next iterate is `x̃ + W c` with
//! `c = argmin ‖V c + r‖`. Columns of the last few time steps are kept, so a step starts
//! with the Jacobian learned before (the wheels move a few centimetres per step). Columns
//! that are nearly dependent on newer ones are skipped (modified Gram–Schmidt with a drop
//! tolerance).
//!
//! Outside the span, plain IQN-ILS takes a fixed-point step, which diverges here: each
//! wheel's force falls by more than a newton for every newton of extra load on its own
//! rail (a stiff Hertz contact on a softer rail), and a few dozen columns cannot span the
//! hundreds of wheel forces. So the base of the inverse model is a diagonal one learnt from
//! the same columns: each component's least-squares secant J of its output against its
//! input, damping its residual by `1 / (1 − J)` (a per-wheel Newton step on its own
//! contact). This is the multi-secant update with a non-identity initial inverse Jacobian
//! (the family of Fang & Saad 2009, "Two classes of multisecant methods"); with J = 0 it
//! is IQN-ILS. A correction
//! more than a few times the residual drops every column and takes the diagonal step
//! alone. Allocation-free once the column pool has filled.

/// The IQN-ILS state.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Iqn {
    n: usize,
    /// Columns (ΔR, ΔX̃, step index), oldest first.
    cols: Vec<(Vec<f64>, Vec<f64>, usize)>,
    spare: Vec<(Vec<f64>, Vec<f64>)>,
    max_cols: usize,
    reuse_steps: usize,
    step: usize,
    r_prev: Vec<f64>,
    xt_prev: Vec<f64>,
    have_prev: bool,
    q: Vec<Vec<f64>>,
    rmat: Vec<f64>,
    kept: Vec<usize>,
    rhs: Vec<f64>,
    c: Vec<f64>,
    /// The step of an update, `D (r + V c) + (W − V) c`.
    step_dx: Vec<f64>,
    /// The diagonal model: for each component, the secant sums Σ Δx̃ Δx and Σ Δx²
    /// (decayed by [`FORGET`] a column), and its damping `1 / (1 − J)` from its estimated
    /// Jacobian diagonal J; components `i % groups` form a group whose pooled estimate
    /// stands in for a component that has seen little change.
    sums: Vec<(f64, f64)>,
    /// Each group's pooled sums (scratch of [`Self::learn_diagonal`]; one per group).
    pooled: Vec<(f64, f64)>,
    /// The Jacobian diagonal assumed before any column.
    j0: f64,
    damp: Vec<f64>,
}

/// Largest accepted ratio of the quasi-Newton correction to the residual: the whole step
/// may be at most `1 + MAX_GAIN` times the residual (for plain IQN-ILS, whose step is the
/// residual plus the correction `W c`, a correction at most twice the residual). Near the
/// fixed point of a stiff contact the step is below the residual's size; a much larger
/// one comes from columns learnt in another contact state (a wheel lifting off, a flange
/// striking), which extrapolate wildly: a larger bound lets such an update throw a 60 kN
/// wheel load to the order of 1 MN, from which the step does not recover.
const MAX_GAIN: f64 = 2.0;

/// Decay of the diagonal model's secant sums per new column: about the last twenty
/// iterations count, a few time steps.
const FORGET: f64 = 0.95;

/// Weight of a group's pooled secant in a component's own, as a fraction of an average
/// component's: enough to stand in for a component that has barely moved, little enough
/// not to pull a component with its own history towards the group's mean.
const POOLED_WEIGHT: f64 = 0.01;

/// Bounds of the diagonal damping `1 / (1 − J)`: J is negative for a stiff contact on a
/// compliant rail (more load, more rail deflection, less compression), so the damping is
/// below one; the bounds keep a noisy estimate from stalling or overshooting.
const DAMP_RANGE: (f64, f64) = (0.05, 1.0);

impl Iqn {
    /// For vectors of length `n`, keeping at most `max_cols` columns from the current and
    /// the last `reuse_steps` steps; the diagonal model has `groups` groups (component `i`
    /// in group `i % groups`), each starting from the damping `omega`.
    pub fn new(n: usize, max_cols: usize, reuse_steps: usize, groups: usize, omega: f64) -> Self {
        Iqn {
            n,
            cols: Vec::with_capacity(max_cols),
            spare: Vec::with_capacity(max_cols),
            max_cols,
            reuse_steps,
            step: 0,
            r_prev: vec![0.0; n],
            xt_prev: vec![0.0; n],
            have_prev: false,
            q: (0..max_cols).map(|_| vec![0.0; n]).collect(),
            rmat: vec![0.0; max_cols * max_cols],
            kept: Vec::with_capacity(max_cols),
            rhs: vec![0.0; max_cols],
            c: vec![0.0; max_cols],
            step_dx: vec![0.0; n],
            sums: vec![(0.0, 0.0); n],
            pooled: vec![(0.0, 0.0); groups],
            j0: 1.0 - 1.0 / omega,
            damp: vec![omega; n],
        }
    }

    /// A new time step begins: forget the last iterate; drop columns that are too old.
    pub fn next_step(&mut self) {
        self.step += 1;
        self.have_prev = false;
        let (step, keep) = (self.step, self.reuse_steps);
        while let Some(first) = self.cols.first() {
            if step - first.2 > keep {
                let (v, w, _) = self.cols.remove(0);
                self.spare.push((v, w));
            } else {
                break;
            }
        }
    }

    /// The step size changed (a coupled step cut into sub-steps, or back): the columns of
    /// earlier steps describe another interface Jacobian, so drop them all; the diagonal
    /// model, a coarse per-component damping, is kept.
    pub fn forget_steps(&mut self) {
        while let Some((v, w, _)) = self.cols.pop() {
            self.spare.push((v, w));
        }
        self.have_prev = false;
    }

    /// The step was rejected: forget its columns.
    pub fn reject_step(&mut self) {
        while self.cols.last().is_some_and(|c| c.2 == self.step) {
            let (v, w, _) = self.cols.pop().expect("checked");
            self.spare.push((v, w));
        }
        self.have_prev = false;
    }

    /// Given the iterate `x` and its output `xt = Φ(x)`, write the next iterate into `x`.
    ///
    /// The multi-secant update with the diagonal model D = diag(1 / (1 − J)) as the base
    /// inverse Jacobian: `x ← x + D (r + V c) + ΔX c`, `c = argmin ‖V c + r‖`, where
    /// `ΔX = W − V` are the columns' input differences. On the columns' span it is IQN-ILS;
    /// across the rest (all of it, before any column) it damps each component by its own
    /// D instead of taking a plain fixed-point step. With D = 1 it is IQN-ILS.
    pub fn update(&mut self, x: &mut [f64], xt: &[f64]) {
        let n = self.n;
        if self.have_prev {
            let (mut v, mut w) = self
                .spare
                .pop()
                .unwrap_or_else(|| (vec![0.0; n], vec![0.0; n]));
            for i in 0..n {
                let r = xt[i] - x[i];
                v[i] = r - self.r_prev[i];
                w[i] = xt[i] - self.xt_prev[i];
            }
            self.learn_diagonal(&v, &w);
            if self.cols.len() == self.max_cols {
                let (ov, ow, _) = self.cols.remove(0);
                self.spare.push((ov, ow));
            }
            self.cols.push((v, w, self.step));
        }
        for i in 0..n {
            self.r_prev[i] = xt[i] - x[i];
            self.xt_prev[i] = xt[i];
        }
        self.have_prev = true;
        if self.cols.is_empty() {
            self.relax(x);
            return;
        }
        // Modified Gram–Schmidt on the columns, newest first, dropping dependent ones.
        let m = self.max_cols;
        self.kept.clear();
        for j in (0..self.cols.len()).rev() {
            let k = self.kept.len();
            let (qs, rest) = self.q.split_at_mut(k);
            let qk = &mut rest[0];
            qk.copy_from_slice(&self.cols[j].0);
            let norm0 = qk.iter().map(|a| a * a).sum::<f64>().sqrt();
            if norm0 == 0.0 {
                continue;
            }
            for (i, qi) in qs.iter().enumerate() {
                let d: f64 = qi.iter().zip(qk.iter()).map(|(a, b)| a * b).sum();
                self.rmat[i * m + k] = d;
                for (b, a) in qk.iter_mut().zip(qi) {
                    *b -= d * a;
                }
            }
            let nk = qk.iter().map(|a| a * a).sum::<f64>().sqrt();
            if nk < 1e-8 * norm0 {
                continue;
            }
            for b in qk.iter_mut() {
                *b /= nk;
            }
            self.rmat[k * m + k] = nk;
            self.kept.push(j);
        }
        let k = self.kept.len();
        if k == 0 {
            self.relax(x);
            return;
        }
        // R c = −Qᵀ r
        for i in 0..k {
            self.rhs[i] = -self.q[i]
                .iter()
                .zip(&self.r_prev)
                .map(|(a, b)| a * b)
                .sum::<f64>();
        }
        for i in (0..k).rev() {
            let mut s = self.rhs[i];
            for j in i + 1..k {
                s -= self.rmat[i * m + j] * self.c[j];
            }
            self.c[i] = s / self.rmat[i * m + i];
        }
        // x + D (r + V c) + (W − V) c, unless the model has gone wrong: a step much larger
        // than the residual (or not finite) means the columns no longer describe the
        // Jacobian; then forget them and take the diagonal step alone.
        let rn = self.r_prev.iter().map(|a| a * a).sum::<f64>().sqrt();
        let mut dx2 = 0.0;
        for i in 0..n {
            let (mut wc, mut vc) = (0.0, 0.0);
            for (k, &j) in self.kept.iter().enumerate() {
                wc += self.c[k] * self.cols[j].1[i];
                vc += self.c[k] * self.cols[j].0[i];
            }
            let d = self.damp[i] * (self.r_prev[i] + vc) + wc - vc;
            self.step_dx[i] = d;
            dx2 += d * d;
        }
        if !(dx2.is_finite() && dx2.sqrt() <= (1.0 + MAX_GAIN) * rn) {
            self.clear();
            self.relax(x);
            return;
        }
        for (a, d) in x.iter_mut().zip(&self.step_dx) {
            *a += d;
        }
    }

    /// Fold a new column (residual change `v`, output change `w`) into the diagonal model:
    /// per component, the least-squares secant J = Σ Δx̃ Δx / Σ Δx² with ΔX = w − v,
    /// regularised by its group's pooled secant (weight [`POOLED_WEIGHT`]).
    fn learn_diagonal(&mut self, v: &[f64], w: &[f64]) {
        let pooled = &mut self.pooled;
        let g = pooled.len();
        pooled.fill((0.0, 0.0));
        for (i, s) in self.sums.iter_mut().enumerate() {
            let dx = w[i] - v[i];
            s.0 = FORGET * s.0 + w[i] * dx;
            s.1 = FORGET * s.1 + dx * dx;
            pooled[i % g].0 += s.0;
            pooled[i % g].1 += s.1;
        }
        let members = (self.n / g).max(1) as f64;
        for (i, (d, s)) in self.damp.iter_mut().zip(&self.sums).enumerate() {
            let p = pooled[i % g];
            let jg = if p.1 > 0.0 { p.0 / p.1 } else { self.j0 };
            let weight = POOLED_WEIGHT * p.1 / members;
            let j = if s.1 + weight > 0.0 {
                (s.0 + jg * weight) / (s.1 + weight)
            } else {
                self.j0
            };
            let damp = 1.0 / (1.0 - j);
            *d = if damp.is_finite() && damp > 0.0 {
                damp.clamp(DAMP_RANGE.0, DAMP_RANGE.1)
            } else {
                DAMP_RANGE.1
            };
        }
    }

    /// The diagonal step alone: `x += D r`.
    fn relax(&self, x: &mut [f64]) {
        for (i, a) in x.iter_mut().enumerate() {
            *a += self.damp[i] * self.r_prev[i];
        }
    }

    /// Forget every column.
    fn clear(&mut self) {
        while let Some((v, w, _)) = self.cols.pop() {
            self.spare.push((v, w));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Requirement: on a diagonal linear fixed point x = A x + b of dimension 60 with
    /// coefficients from −4 to −1 (plain iteration diverges) and room for only three
    /// columns, the diagonal model learns every coefficient from the first column (to the
    /// small pull of the pooled estimate) and the update converges to 1e-10 within six
    /// updates; plain IQN-ILS, learning nothing outside the span of its three columns,
    /// would diverge.
    #[test]
    fn diagonal_model_solves_a_decoupled_fixed_point_in_a_few_updates() {
        let n = 60;
        let a: Vec<f64> = (0..n).map(|i| -1.0 - 3.0 * i as f64 / n as f64).collect();
        let b: Vec<f64> = (0..n).map(|i| 1.0 + 0.5 * (i as f64 * 0.7).sin()).collect();
        let mut iqn = Iqn::new(n, 3, 0, 3, 0.3);
        iqn.next_step();
        let mut x = vec![0.0; n];
        let mut its = 0;
        loop {
            let xt: Vec<f64> = (0..n).map(|i| a[i] * x[i] + b[i]).collect();
            let res = xt
                .iter()
                .zip(&x)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            if res <= 1e-10 || its == 20 {
                assert!(res <= 1e-10, "residual {res} after {its} updates");
                break;
            }
            iqn.update(&mut x, &xt);
            its += 1;
        }
        assert!(its <= 6, "{its} updates");
    }

    /// Requirement: on a linear fixed point x = A x + b of dimension n, IQN-ILS converges
    /// in at most n + 1 updates (it learns the inverse Jacobian exactly), even where plain
    /// iteration diverges.
    #[test]
    fn solves_a_linear_fixed_point_in_n_plus_one_iterations() {
        let n = 4;
        // spectral radius > 1: plain iteration diverges
        let a = [
            [-2.0, 0.3, 0.0, 0.1],
            [0.2, -1.5, 0.4, 0.0],
            [0.0, 0.3, -2.5, 0.2],
            [0.1, 0.0, 0.2, -1.8],
        ];
        let b = [1.0, -2.0, 0.5, 3.0];
        let phi = |x: &[f64]| -> Vec<f64> {
            (0..n)
                .map(|i| (0..n).map(|j| a[i][j] * x[j]).sum::<f64>() + b[i])
                .collect()
        };
        let mut iqn = Iqn::new(n, 10, 0, 1, 0.3);
        iqn.next_step();
        let mut x = vec![0.0; n];
        let mut res = f64::INFINITY;
        let mut its = 0;
        while res > 1e-10 && its < 20 {
            let xt = phi(&x);
            res = xt
                .iter()
                .zip(&x)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            if res <= 1e-10 {
                break;
            }
            iqn.update(&mut x, &xt);
            its += 1;
        }
        assert!(res <= 1e-10, "residual {res}");
        assert!(its <= n + 1, "{its} updates");
    }
}
