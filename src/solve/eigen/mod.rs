//! Eigen-solvers for the symmetric pencil `K x = λ M x` (`K` positive definite, `M`
//! positive semi-definite), used by [`crate::solve::modal`]:
//!
//! * [`lanczos`]: block shift-invert Lanczos with full reorthogonalisation in the
//!   M-inner product, on the sparse LDLᵀ factorisation of `K − σM`;
//! * [`slicing`]: spectrum slicing with that Lanczos: several shifts, each window of the
//!   spectrum checked complete by Sturm counts (negative pivots of `K − σM`);
//! * [`dense`]: the whole spectrum of a small model from a dense Cholesky reduction.
//!
//! All of them return mass-normalised eigenvectors (`xᵀ M x = 1`) with their `M x`.

pub mod dense;
pub mod lanczos;
pub mod slicing;

/// A symmetric sparse matrix stored as its upper triangle in compressed sparse columns.
#[derive(Debug, Clone)]
pub struct SymCsc {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    val: Vec<f64>,
}

impl SymCsc {
    /// Copy the upper-triangular CSC matrix (`col_ptr`, `row_idx`, `val`), dropping the
    /// entries that are exactly zero (the mass matrix has many in the stiffness pattern).
    pub fn from_upper(n: usize, col_ptr: &[usize], row_idx: &[usize], val: &[f64]) -> Self {
        let mut cp = Vec::with_capacity(n + 1);
        let mut ri = Vec::new();
        let mut v = Vec::new();
        cp.push(0);
        for j in 0..n {
            for k in col_ptr[j]..col_ptr[j + 1] {
                if val[k] != 0.0 {
                    ri.push(row_idx[k]);
                    v.push(val[k]);
                }
            }
            cp.push(ri.len());
        }
        SymCsc {
            n,
            col_ptr: cp,
            row_idx: ri,
            val: v,
        }
    }

    /// Size.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The diagonal.
    pub fn diagonal(&self) -> Vec<f64> {
        let mut d = vec![0.0; self.n];
        for (j, dj) in d.iter_mut().enumerate() {
            for k in self.col_ptr[j]..self.col_ptr[j + 1] {
                if self.row_idx[k] == j {
                    *dj = self.val[k];
                }
            }
        }
        d
    }

    /// `y = A x` for the `ncols` columns of `x` (column-major `n × ncols`).
    pub fn mul(&self, x: &[f64], y: &mut [f64], ncols: usize) {
        let n = self.n;
        y[..n * ncols].fill(0.0);
        for c in 0..ncols {
            let xc = &x[c * n..(c + 1) * n];
            let yc = &mut y[c * n..(c + 1) * n];
            for j in 0..n {
                let xj = xc[j];
                let mut acc = 0.0;
                for k in self.col_ptr[j]..self.col_ptr[j + 1] {
                    let i = self.row_idx[k];
                    let a = self.val[k];
                    if i == j {
                        acc += a * xj;
                    } else {
                        // Upper entry (i, j) and its mirror (j, i).
                        yc[i] += a * xj;
                        acc += a * xc[i];
                    }
                }
                yc[j] += acc;
            }
        }
    }

    /// The dense (full, symmetric) matrix, column-major.
    pub fn to_dense(&self) -> faer::Mat<f64> {
        let mut a = faer::Mat::<f64>::zeros(self.n, self.n);
        for j in 0..self.n {
            for k in self.col_ptr[j]..self.col_ptr[j + 1] {
                let i = self.row_idx[k];
                a[(i, j)] = self.val[k];
                a[(j, i)] = self.val[k];
            }
        }
        a
    }
}

/// Mass-normalised eigenpairs of `K x = λ M x`, ascending in λ.
#[derive(Debug, Clone, Default)]
pub struct Eigenpairs {
    /// Eigenvalues λ = ω² (rad²/s²), ascending.
    pub lambda: Vec<f64>,
    /// Eigenvectors, column-major `n × lambda.len()`, with `xᵀ M x = 1`.
    pub x: Vec<f64>,
    /// `M x` of each eigenvector, same layout.
    pub mx: Vec<f64>,
}

/// A small deterministic generator of uniform numbers in (−1, 1) for starting vectors
/// (xorshift64*), so that runs are reproducible.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// Next number in (−1, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Requirement: the symmetric product uses both triangles and drops stored zeros.
    #[test]
    fn symmetric_product_uses_both_triangles() {
        // A = [[2, 1, 0], [1, 3, 4], [0, 4, 5]] as upper CSC with a stored zero at (0, 2).
        let cp = [0, 1, 3, 6];
        let ri = [0, 0, 1, 0, 1, 2];
        let v = [2.0, 1.0, 3.0, 0.0, 4.0, 5.0];
        let a = SymCsc::from_upper(3, &cp, &ri, &v);
        assert_eq!(a.row_idx.len(), 5);
        let x = [1.0, 2.0, 3.0, 0.0, 1.0, 0.0];
        let mut y = [0.0; 6];
        a.mul(&x, &mut y, 2);
        assert_eq!(y, [4.0, 19.0, 23.0, 1.0, 3.0, 4.0]);
        assert_eq!(a.diagonal(), vec![2.0, 3.0, 5.0]);
    }
}
