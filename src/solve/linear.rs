//! Sparse symmetric factorisation (faer): the AMD ordering and the supernodal symbolic
//! factorisation are computed once for a pattern; numeric LDLᵀ factorisations then reuse it
//! as often as the values change. Faer's sparse LDLᵀ does not pivot, so a zero (or
//! vanishing) pivot means a singular matrix: it is reported with the equation it belongs to,
//! and the count of negative pivots is the matrix inertia (Sturm count) used by modal
//! analysis.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LdltRef, SymbolicCholesky,
    SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};

/// Why a factorisation failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FactorError {
    /// The pivot of equation `eq` vanished (relative to the matrix diagonal) or was not
    /// finite: the matrix is singular there.
    Singular {
        /// Equation (original numbering) whose pivot vanished.
        eq: usize,
    },
}

/// A reusable sparse LDLᵀ factorisation of matrices with one fixed pattern.
pub struct Factor {
    n: usize,
    pattern: SymbolicSparseColMat<usize>,
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    mem: MemBuffer,
    /// Number of right-hand sides the workspace `mem` can solve at once.
    rhs_capacity: usize,
    /// Original equation of each pivot, in elimination order.
    perm_fwd: Vec<usize>,
    /// Number of numeric factorisations done.
    pub factorizations: usize,
    /// Number of negative pivots of the last factorisation (inertia).
    pub negative_pivots: usize,
    /// The equation whose pivot is the most negative relative to its scale, if any is
    /// negative: where an unstable equilibrium is most unstable.
    pub most_negative: Option<usize>,
    /// The smallest |pivot| of the last factorisation relative to its scale: near the
    /// round-off level, the signs of the pivots (the inertia) are not to be trusted.
    pub smallest_pivot: f64,
}

impl Factor {
    /// Analyse the upper-triangular CSC pattern (`col_ptr`, `row_idx`) once.
    pub fn new(n: usize, col_ptr: &[usize], row_idx: &[usize]) -> Self {
        let pattern =
            SymbolicSparseColMat::new_checked(n, n, col_ptr.to_vec(), None, row_idx.to_vec());
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_cholesky(
            pattern.as_ref(),
            Side::Upper,
            SymmetricOrdering::Amd,
            params,
        )
        .expect("symbolic factorisation of a valid pattern");
        let perm_fwd = match symbolic.perm() {
            Some(p) => p.arrays().0.to_vec(),
            None => (0..n).collect(),
        };
        let req = symbolic
            .factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        let l_values = vec![0.0; symbolic.len_val()];
        Factor {
            n,
            pattern,
            symbolic,
            l_values,
            mem: MemBuffer::new(req),
            rhs_capacity: 1,
            perm_fwd,
            factorizations: 0,
            negative_pivots: 0,
            most_negative: None,
            smallest_pivot: f64::INFINITY,
        }
    }

    /// Factorise the matrix with upper-triangle `values` (in the pattern's order). A pivot
    /// is judged against the magnitude of its own diagonal entry.
    pub fn factorize(&mut self, values: &[f64]) -> Result<(), FactorError> {
        self.factorize_scaled(values, None)
    }

    /// As [`Factor::factorize`], judging the pivot of equation `q` against `scale[q]`
    /// when given: for a shifted matrix `K − σM`, whose diagonal can itself cancel to
    /// nearly nothing, `|K_qq| + |σ M_qq|` is a scale that cannot vanish.
    pub fn factorize_scaled(
        &mut self,
        values: &[f64],
        scale: Option<&[f64]>,
    ) -> Result<(), FactorError> {
        let a = SparseColMatRef::new(self.pattern.as_ref(), values);
        let stack = MemStack::new(&mut self.mem);
        let res = self.symbolic.factorize_numeric_ldlt(
            &mut self.l_values,
            a,
            Side::Upper,
            LdltRegularization::default(),
            Par::Seq,
            stack,
            Default::default(),
        );
        self.factorizations += 1;
        if let Err(faer::linalg::cholesky::ldlt::factor::LdltError::ZeroPivot { index }) = res {
            return Err(FactorError::Singular {
                eq: self.perm_fwd[index],
            });
        }
        // Scan the pivots: a pivot tiny against the original diagonal is a singularity the
        // factorisation went through in floating point; count the negative ones.
        let diag = |q: usize| -> f64 {
            let (s, e) = (self.pattern.col_ptr()[q], self.pattern.col_ptr()[q + 1]);
            let rows = &self.pattern.row_idx()[s..e];
            match rows.last() {
                Some(&r) if r == q => values[e - 1].abs(),
                _ => 0.0,
            }
        };
        let mut neg = 0;
        let mut bad = None;
        let mut most = (None, 0.0f64);
        let mut smallest = f64::INFINITY;
        self.for_each_pivot(|k, d| {
            let q = self.perm_fwd[k];
            let scale = match scale {
                Some(s) => s[q],
                None => diag(q),
            };
            smallest = smallest.min(d.abs() / scale);
            if !d.is_finite() || d.abs() <= 1e-11 * scale || scale == 0.0 {
                bad.get_or_insert(q);
            }
            if d < 0.0 {
                neg += 1;
                let rel = d / scale.max(f64::MIN_POSITIVE);
                if rel < most.1 {
                    most = (Some(q), rel);
                }
            }
        });
        self.negative_pivots = neg;
        self.most_negative = most.0;
        self.smallest_pivot = smallest;
        match bad {
            Some(eq) => Err(FactorError::Singular { eq }),
            None => Ok(()),
        }
    }

    /// Call `f(k, d_k)` for every pivot in elimination order.
    fn for_each_pivot(&self, mut f: impl FnMut(usize, f64)) {
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(s) => {
                let begin = s.supernode_begin();
                let end = s.supernode_end();
                let vptr = s.col_ptr_for_val();
                let rptr = s.col_ptr_for_row_idx();
                for sn in 0..s.n_supernodes() {
                    let ncols = end[sn] - begin[sn];
                    let nrows = ncols + (rptr[sn + 1] - rptr[sn]);
                    let base = vptr[sn];
                    for j in 0..ncols {
                        f(begin[sn] + j, self.l_values[base + j * nrows + j]);
                    }
                }
            }
            SymbolicCholeskyRaw::Simplicial(s) => {
                let cp = s.col_ptr();
                for (j, &p) in cp.iter().take(self.n).enumerate() {
                    f(j, self.l_values[p]);
                }
            }
        }
    }

    /// Solve `A x = b` in place with the last factorisation.
    pub fn solve_in_place(&mut self, b: &mut [f64]) {
        let ldlt = LdltRef::new(&self.symbolic, &self.l_values);
        let stack = MemStack::new(&mut self.mem);
        let rhs = MatMut::from_column_major_slice_mut(b, self.n, 1);
        ldlt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, stack);
    }

    /// Solve `A X = B` in place for the `ncols` columns of `b` (column-major, `n × ncols`)
    /// with the last factorisation. The workspace grows once to the largest `ncols` asked.
    pub fn solve_many_in_place(&mut self, b: &mut [f64], ncols: usize) {
        assert_eq!(
            b.len(),
            self.n * ncols,
            "right-hand side block of the wrong size"
        );
        if ncols > self.rhs_capacity {
            let req = self
                .symbolic
                .factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Default::default())
                .or(self.symbolic.solve_in_place_scratch::<f64>(ncols, Par::Seq));
            self.mem = MemBuffer::new(req);
            self.rhs_capacity = ncols;
        }
        let ldlt = LdltRef::new(&self.symbolic, &self.l_values);
        let stack = MemStack::new(&mut self.mem);
        let rhs = MatMut::from_column_major_slice_mut(b, self.n, ncols);
        ldlt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, stack);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tridiagonal SPD matrix (upper CSC) of size n: 2 on the diagonal, −1 off it.
    fn tridiag(n: usize, d: f64) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
        let (mut cp, mut ri, mut v) = (vec![0], vec![], vec![]);
        for j in 0..n {
            if j > 0 {
                ri.push(j - 1);
                v.push(-1.0);
            }
            ri.push(j);
            v.push(d);
            cp.push(ri.len());
        }
        (cp, ri, v)
    }

    /// Requirement: the factorisation solves SPD systems and counts negative pivots.
    #[test]
    fn solves_and_counts_inertia() {
        let n = 50;
        let (cp, ri, v) = tridiag(n, 2.0);
        let mut f = Factor::new(n, &cp, &ri);
        f.factorize(&v).unwrap();
        assert_eq!(f.negative_pivots, 0);
        // x = 1 everywhere gives b = [1, 0, ..., 0, 1].
        let mut b = vec![0.0; n];
        b[0] = 1.0;
        b[n - 1] = 1.0;
        f.solve_in_place(&mut b);
        for x in &b {
            assert!((x - 1.0).abs() < 1e-10);
        }
        // Eigenvalues of tridiag(d, −1) are d − 2cos(kπ/(n+1)): with d = 1.05 some are
        // negative, and the negative pivots must count them.
        let (_, _, vshift) = tridiag(n, 1.05);
        f.factorize(&vshift).unwrap();
        let expect = (1..=n)
            .filter(|&k| {
                1.05 - 2.0 * (k as f64 * std::f64::consts::PI / (n as f64 + 1.0)).cos() < 0.0
            })
            .count();
        assert!(expect > 5);
        assert_eq!(f.negative_pivots, expect);
    }

    /// Requirement: a singular matrix is reported at the equation that lost its pivot.
    #[test]
    fn reports_singular_equation() {
        let n = 4;
        // Equation 2 decoupled and zero.
        let cp = vec![0, 1, 3, 4, 6];
        let ri = vec![0, 0, 1, 2, 1, 3];
        let v = vec![2.0, -1.0, 2.0, 0.0, -1.0, 2.0];
        let mut f = Factor::new(n, &cp, &ri);
        assert_eq!(f.factorize(&v), Err(FactorError::Singular { eq: 2 }));
    }
}
