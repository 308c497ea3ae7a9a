//! Interface quasi-Newton with inverse least squares (IQN-ILS; Degroote, Bathe & Vierendeels
//! 2009) for a fixed point `x = Φ(x)`: the wheel–rail forces of the train–bridge coupling.
//!
//! From the iterates' outputs `x̃ = Φ(x)` and residuals `r = x̃ − x`, the differences of
//! successive residuals (columns of V) and outputs (columns of W) define a least-squares
//! model of the inverse Jacobian; the next iterate is `x̃ + W c` with `c = argmin ‖V c + r‖`.
//! Columns of the last few time steps are kept, so a step starts with the Jacobian learned
//! before (the wheels move a few centimetres per step). Columns that are nearly dependent on
//! newer ones are skipped (modified Gram–Schmidt with a drop tolerance); a correction more than twice
//! the residual drops every column and falls back to relaxation. Allocation-free
//! once the column pool has filled.

/// The IQN-ILS state.
#[derive(Debug, Clone)]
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
    rhs_full: Vec<f64>,
}

/// Largest accepted ratio of the quasi-Newton correction to the residual. Near the
/// fixed point of a stiff contact the correction is about the residual's size; a much larger
/// one comes from columns learnt in another contact state (a wheel lifting off, a flange
/// striking), which extrapolate wildly: ten times let such an update throw a 60 kN wheel
/// load to 1 MN and the step never recovered, twice keeps it in check.
const MAX_GAIN: f64 = 2.0;

impl Iqn {
    /// For vectors of length `n`, keeping at most `max_cols` columns from the current and
    /// the last `reuse_steps` steps.
    pub fn new(n: usize, max_cols: usize, reuse_steps: usize) -> Self {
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
            rhs_full: vec![0.0; n],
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

    /// The step was rejected: forget its columns.
    pub fn reject_step(&mut self) {
        while self.cols.last().is_some_and(|c| c.2 == self.step) {
            let (v, w, _) = self.cols.pop().expect("checked");
            self.spare.push((v, w));
        }
        self.have_prev = false;
    }

    /// Given the iterate `x` and its output `xt = Φ(x)`, write the next iterate into `x`.
    /// Without any column yet, relax with `omega`.
    pub fn update(&mut self, x: &mut [f64], xt: &[f64], omega: f64) {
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
            relax(x, &self.r_prev, omega);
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
            relax(x, &self.r_prev, omega);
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
        // x = x̃ + W c, unless the model has gone wrong: a correction W c much larger than
        // the residual (or not finite) means the columns no longer describe the Jacobian;
        // then forget them and relax.
        let rn = self.r_prev.iter().map(|a| a * a).sum::<f64>().sqrt();
        let mut wc2 = 0.0;
        for i in 0..n {
            let s: f64 = self
                .kept
                .iter()
                .enumerate()
                .map(|(k, &j)| self.c[k] * self.cols[j].1[i])
                .sum();
            self.rhs_full[i] = s;
            wc2 += s * s;
        }
        if !(wc2.is_finite() && wc2.sqrt() <= MAX_GAIN * rn) {
            self.clear();
            relax(x, &self.r_prev, omega);
            return;
        }
        for i in 0..n {
            x[i] = xt[i] + self.rhs_full[i];
        }
    }

    /// Forget every column.
    fn clear(&mut self) {
        while let Some((v, w, _)) = self.cols.pop() {
            self.spare.push((v, w));
        }
    }
}

/// `x += ω r`.
fn relax(x: &mut [f64], r: &[f64], omega: f64) {
    for (a, b) in x.iter_mut().zip(r) {
        *a += omega * b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let mut iqn = Iqn::new(n, 10, 0);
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
            iqn.update(&mut x, &xt, 0.3);
            its += 1;
        }
        assert!(res <= 1e-10, "residual {res}");
        assert!(its <= n + 1, "{its} updates");
    }
}
