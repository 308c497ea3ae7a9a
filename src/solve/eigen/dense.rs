//! The whole spectrum of a small pencil `K x = λ M x` by dense reduction.
//!
//! With the Cholesky factor `K = L Lᵀ` (K positive definite), the pencil becomes the
//! standard problem `C y = μ y`, `C = L⁻¹ M L⁻ᵀ`, `μ = 1/λ`, `x = L⁻ᵀ y`. A semi-definite
//! M (massless DOFs) only gives `μ = 0`, an infinite λ, which is dropped; no inverse of M
//! is ever formed. Since `xᵀ M x = μ yᵀ y`, the mass-normalised vector is `x / √μ`.

use super::{Eigenpairs, SymCsc};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par, Side};

/// Why the dense reduction failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DenseError {
    /// K is not positive definite (its Cholesky factorisation broke down).
    NotPositiveDefinite,
    /// The symmetric eigen-solver did not converge.
    NoConvergence,
}

/// Every finite eigenpair of `K x = λ M x`, ascending. `μ` below `rel_zero · max μ` counts as
/// an infinite eigenvalue (a massless direction) and is dropped.
pub fn all_eigenpairs(k: &SymCsc, m: &SymCsc, rel_zero: f64) -> Result<Eigenpairs, DenseError> {
    let n = k.n();
    let kd = k.to_dense();
    let md = m.to_dense();
    let llt = kd
        .llt(Side::Lower)
        .map_err(|_| DenseError::NotPositiveDefinite)?;
    let l = llt.L();
    // C = L⁻¹ M L⁻ᵀ: X = L⁻¹ M, then C = L⁻¹ Xᵀ (M symmetric, so Xᵀ = M L⁻ᵀ).
    let mut x = md.clone();
    solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
    let mut c = x.transpose().to_owned();
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let evd = c
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| DenseError::NoConvergence)?;
    let mu = evd.S().column_vector();
    let y = evd.U();
    let mu_max = (0..n).map(|i| mu[i]).fold(0.0f64, f64::max);
    // Ascending λ = descending μ.
    let keep: Vec<usize> = (0..n)
        .rev()
        .filter(|&i| mu[i] > rel_zero * mu_max && mu_max > 0.0)
        .collect();
    let mut v = Mat::<f64>::from_fn(n, keep.len(), |i, j| y[(i, keep[j])]);
    solve_upper_triangular_in_place(l.transpose(), v.as_mut(), Par::Seq);
    let mut out = Eigenpairs::default();
    for (j, &i) in keep.iter().enumerate() {
        out.lambda.push(1.0 / mu[i]);
        let s = 1.0 / mu[i].sqrt();
        for r in 0..n {
            out.x.push(v[(r, j)] * s);
        }
    }
    out.mx = vec![0.0; out.x.len()];
    m.mul(&out.x, &mut out.mx, keep.len());
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Requirement: a chain of springs and masses with one massless node gives the
    /// analytic frequencies of the remaining masses, mass-normalised.
    #[test]
    fn spring_chain_with_a_massless_node() {
        // Three DOFs, springs k between ground-1, 1-2, 2-3; masses m1 = 1, m2 = 0, m3 = 1.
        // Condensing the massless DOF 2 gives a 2-DOF system: k11 = 2k − k/2, k13 = −k/2,
        // k33 = k − k/2 with k = 1 → [[1.5, −0.5], [−0.5, 0.5]].
        let kcp = [0, 1, 3, 5];
        let kri = [0, 0, 1, 1, 2];
        let kv = [2.0, -1.0, 2.0, -1.0, 1.0];
        let k = SymCsc::from_upper(3, &kcp, &kri, &kv);
        let m = SymCsc::from_upper(3, &[0, 1, 2, 3], &[0, 1, 2], &[1.0, 0.0, 1.0]);
        let e = all_eigenpairs(&k, &m, 1e-12).unwrap();
        assert_eq!(e.lambda.len(), 2);
        // Eigenvalues of [[1.5, −0.5], [−0.5, 0.5]]: 1 ± √0.5.
        let expect = [1.0 - 0.5f64.sqrt(), 1.0 + 0.5f64.sqrt()];
        for (l, x) in e.lambda.iter().zip(expect) {
            assert!((l - x).abs() < 1e-12, "{l} vs {x}");
        }
        for j in 0..2 {
            let xj = &e.x[3 * j..3 * j + 3];
            let mxj = &e.mx[3 * j..3 * j + 3];
            let nrm: f64 = xj.iter().zip(mxj).map(|(a, b)| a * b).sum();
            assert!((nrm - 1.0).abs() < 1e-12);
        }
    }
}
