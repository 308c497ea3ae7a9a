//! Block shift-invert Lanczos in the M-inner product (Ericsson & Ruhe 1980; Grimes, Lewis &
//! Simon 1994), with full reorthogonalisation.
//!
//! For a shift σ the operator `A = (K − σM)⁻¹ M` is self-adjoint in the M-inner product
//! `⟨x, y⟩ = xᵀ M y`; its eigenvalues are `θ = 1/(λ − σ)`, so the eigenvalues λ nearest σ
//! (on both sides) become the largest |θ| and converge first. The block recurrence
//!
//! `A Q_j = Q_{j−1} B_{j−1}ᵀ + Q_j A_j + Q_{j+1} B_j`
//!
//! builds an M-orthonormal basis `Q` (each block `n × b`) and the block-tridiagonal
//! `T = Qᵀ M A Q`. Ritz pairs `(θ, Q s)` of `T` have the residual norm
//! `‖A y − θ y‖_M = ‖B_j s_last‖₂` (`s_last` the last `b` entries of `s`).
//!
//! * Full reorthogonalisation: every new block is orthogonalised twice (classical
//!   Gram–Schmidt, "CGS2") against the whole basis and against the deflation vectors
//!   (eigenvectors already accepted), using the stored `P = M Q` so that no extra mass
//!   products are needed: `Qᵀ M W = Pᵀ W`.
//! * The starting block is `A X` (X random), which purges components in the null space of
//!   `M` (massless DOFs): their eigenvalues are infinite and never appear.
//! * A block that loses rank (an invariant subspace, or an exactly multiple eigenvalue) has
//!   its deficient columns replaced by fresh random directions (with zero coupling in `T`).

use super::{Rng, SymCsc};
use crate::solve::linear::Factor;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};

/// The operator `(K − σM)⁻¹ M` on a factorised `K − σM`, with counters.
pub struct ShiftInvert<'a> {
    /// Factorisation of `K − σM`.
    pub factor: &'a mut Factor,
    /// The mass matrix.
    pub mass: &'a SymCsc,
    /// Right-hand sides solved.
    pub solves: usize,
}

impl ShiftInvert<'_> {
    /// `w ← (K − σM)⁻¹ w` for `ncols` columns.
    fn solve(&mut self, w: &mut [f64], ncols: usize) {
        self.factor.solve_many_in_place(w, ncols);
        self.solves += ncols;
    }
}

/// Vectors the Lanczos basis is kept M-orthogonal to (accepted eigenvectors), with `M x`.
#[derive(Debug, Clone, Default)]
pub struct Deflation {
    /// Vectors, column-major `n × d`.
    pub x: Vec<f64>,
    /// `M x`, same layout.
    pub mx: Vec<f64>,
}

impl Deflation {
    /// Number of vectors.
    pub fn len(&self, n: usize) -> usize {
        self.x.len().checked_div(n).unwrap_or(0)
    }

    /// Append the vectors of `x` (with `mx`) to the set.
    pub fn extend(&mut self, x: &[f64], mx: &[f64]) {
        self.x.extend_from_slice(x);
        self.mx.extend_from_slice(mx);
    }
}

/// One Ritz pair estimate.
#[derive(Debug, Clone, Copy)]
pub struct Ritz {
    /// Eigenvalue of the pencil, `λ = σ + 1/θ`.
    pub lambda: f64,
    /// Residual relative to |θ|: `‖B_j s_last‖ / |θ|`.
    pub residual: f64,
    /// Index of the eigenvector of `T`.
    pub index: usize,
}

/// The eigen-decomposition of the current `T` (eigenvectors kept for Ritz vectors).
pub struct RitzSet {
    /// Every Ritz value, in the order of `T`'s eigenvalues.
    pub pairs: Vec<Ritz>,
    /// Eigenvectors of `T` (`kk × kk`).
    s: Mat<f64>,
    kk: usize,
}

/// Workspace and basis of one block Lanczos run.
pub struct Lanczos {
    n: usize,
    b: usize,
    cap: usize,
    /// Basis Q, column-major `n × cap`.
    q: Vec<f64>,
    /// P = M Q.
    p: Vec<f64>,
    /// T, column-major `cap × cap` (the block coupling to the newest block is stored too).
    t: Vec<f64>,
    /// Blocks whose diagonal block `A_j` is known (T is complete up to `blocks · b`).
    blocks: usize,
    w: Vec<f64>,
    s: Vec<f64>,
    h: Vec<f64>,
    /// Coefficients on the deflation vectors (grows to the largest deflation set).
    hd: Vec<f64>,
    /// The diagonal block `A_j` being accumulated (`b × b`).
    a: Vec<f64>,
    /// Largest |entry| of T so far, the scale of the breakdown test.
    tscale: f64,
    /// The Krylov space (with the deflation) is exhausted: no new direction exists.
    pub exhausted: bool,
    rng: Rng,
}

/// Relative size below which a new Lanczos direction counts as lost (breakdown).
const BREAKDOWN: f64 = 1e-10;

fn view(x: &[f64], n: usize, k: usize) -> MatRef<'_, f64> {
    MatRef::from_column_major_slice(&x[..n * k], n, k)
}

fn view_mut(x: &mut [f64], n: usize, k: usize) -> MatMut<'_, f64> {
    MatMut::from_column_major_slice_mut(&mut x[..n * k], n, k)
}

/// `w ← w − X (Mx)ᵀ w` over basis columns `from..to` of `(x, mx)` (classical Gram–Schmidt
/// in the M-inner product, two matrix products). The coefficients are left in `h`
/// (`ncols × (to − from)`, column-major: entry `(c, r)` for column c, basis vector r).
fn project(
    w: &mut [f64],
    n: usize,
    ncols: usize,
    (x, mx): (&[f64], &[f64]),
    (from, to): (usize, usize),
    h: &mut Vec<f64>,
) {
    let m = to.saturating_sub(from);
    if m == 0 {
        return;
    }
    if h.len() < ncols * m {
        h.resize(ncols * m, 0.0);
    }
    let mut ht = view_mut(h, ncols, m);
    // hᵀ = Wᵀ (M X): the small matrix on the left is the faster orientation.
    matmul(
        ht.as_mut(),
        Accum::Replace,
        view(w, n, ncols).transpose(),
        MatRef::from_column_major_slice(&mx[from * n..to * n], n, m),
        1.0,
        Par::Seq,
    );
    matmul(
        view_mut(w, n, ncols),
        Accum::Add,
        MatRef::from_column_major_slice(&x[from * n..to * n], n, m),
        ht.as_ref().transpose(),
        -1.0,
        Par::Seq,
    );
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Lanczos {
    /// Workspace for `n` equations, blocks of `b` vectors, at most `cap` basis vectors
    /// (rounded down to whole blocks).
    pub fn new(n: usize, b: usize, cap: usize, seed: u64) -> Self {
        let cap = (cap / b).max(2) * b;
        Lanczos {
            n,
            b,
            cap,
            q: vec![0.0; n * cap],
            p: vec![0.0; n * cap],
            t: vec![0.0; cap * cap],
            blocks: 0,
            w: vec![0.0; n * b],
            s: vec![0.0; n * b],
            h: vec![0.0; cap.max(1) * b],
            hd: Vec::new(),
            a: vec![0.0; b * b],
            tscale: 0.0,
            exhausted: false,
            rng: Rng::new(seed),
        }
    }

    /// Number of basis vectors with a complete `T` (the size of the Ritz problem).
    pub fn size(&self) -> usize {
        self.blocks * self.b
    }

    /// Can another step be taken (room for the next block)?
    pub fn can_step(&self) -> bool {
        !self.exhausted && (self.blocks + 2) * self.b <= self.cap
    }

    /// Orthogonalise the `ncols` columns of `w` (or of `s`, if `w_is_s`) against the first
    /// `kq` basis vectors and the deflation vectors. Columns `local..kq` (the current and
    /// previous blocks, against which a Lanczos vector has large components) are removed
    /// first, twice; then one global pass removes the rounding-level rest, repeated once
    /// if a column lost more than 30% of its norm in it (the DGKS criterion). When `diag`
    /// is given, the coefficients on basis columns `[d0, d0 + ncols)` are accumulated into
    /// it (`ncols × ncols`, column-major): the block `A_j`.
    fn orthogonalise(
        &mut self,
        w_is_s: bool,
        ncols: usize,
        (local, kq): (usize, usize),
        defl: &Deflation,
        mut diag: Option<(usize, &mut [f64])>,
    ) {
        let n = self.n;
        let nd = defl.len(n);
        let w = if w_is_s { &mut self.s } else { &mut self.w };
        let h = &mut self.h;
        let mut collect = |h: &[f64], from: usize, to: usize| {
            if let Some((d0, a)) = diag.as_mut() {
                for r in 0..ncols {
                    let j = *d0 + r;
                    if j >= from && j < to {
                        for c in 0..ncols {
                            a[c * ncols + r] += h[(j - from) * ncols + c];
                        }
                    }
                }
            }
        };
        for _ in 0..2 {
            project(w, n, ncols, (&self.q, &self.p), (local, kq), h);
            collect(h, local, kq);
        }
        let norms = |w: &[f64]| -> Vec<f64> {
            (0..ncols)
                .map(|c| dot(&w[c * n..(c + 1) * n], &w[c * n..(c + 1) * n]).sqrt())
                .collect()
        };
        for _ in 0..2 {
            let before = norms(w);
            project(w, n, ncols, (&defl.x, &defl.mx), (0, nd), &mut self.hd);
            project(w, n, ncols, (&self.q, &self.p), (0, kq), h);
            collect(h, 0, kq);
            let after = norms(w);
            if before.iter().zip(&after).all(|(b, a)| *a >= 0.7 * b) {
                break;
            }
        }
    }

    /// A fresh random direction, purified (`A x`), M-orthogonal to the deflation vectors,
    /// the first `kq` basis vectors and columns `0..c` of the new block (held in the basis
    /// at `kq..kq + c`). Written into column `c` of the new block (`q`, `p` at `kq + c`).
    /// Returns false if no such direction is left (the space is exhausted).
    fn random_direction(
        &mut self,
        op: &mut ShiftInvert<'_>,
        defl: &Deflation,
        kq: usize,
        c: usize,
    ) -> bool {
        let n = self.n;
        let mut x: Vec<f64> = (0..n).map(|_| self.rng.next_f64()).collect();
        let mut y = vec![0.0; n];
        op.mass.mul(&x, &mut y, 1);
        op.solve(&mut y, 1);
        op.mass.mul(&y, &mut x, 1);
        let scale = dot(&y, &x).max(0.0).sqrt();
        // The first column of s is the working vector.
        self.s[..n].copy_from_slice(&y);
        self.orthogonalise(true, 1, (kq + c, kq + c), defl, None);
        y.copy_from_slice(&self.s[..n]);
        op.mass.mul(&y, &mut x, 1);
        let nrm = dot(&y, &x).max(0.0).sqrt();
        if nrm.is_nan() || nrm <= 1e-8 * scale {
            return false;
        }
        let j = kq + c;
        for i in 0..n {
            self.q[j * n + i] = y[i] / nrm;
            self.p[j * n + i] = x[i] / nrm;
        }
        true
    }

    /// M-orthonormalise the block `w` (with `s = M w`) into basis columns `kq..kq + b`
    /// (modified Gram–Schmidt, twice), returning the triangular factor `B` (`b × b`,
    /// column-major) with `w = Q_new B`.
    fn orthonormalise_block(
        &mut self,
        op: &mut ShiftInvert<'_>,
        defl: &Deflation,
        kq: usize,
    ) -> Vec<f64> {
        let (n, b) = (self.n, self.b);
        let mut bm = vec![0.0; b * b];
        for c in 0..b {
            for _ in 0..2 {
                for cp in 0..c {
                    let j = kq + cp;
                    let pcol = &self.p[j * n..(j + 1) * n];
                    let h = dot(pcol, &self.w[c * n..(c + 1) * n]);
                    let qcol = &self.q[j * n..(j + 1) * n];
                    for i in 0..n {
                        self.w[c * n + i] -= h * qcol[i];
                        self.s[c * n + i] -= h * pcol[i];
                    }
                    bm[c * b + cp] += h;
                }
            }
            let nrm = dot(&self.w[c * n..(c + 1) * n], &self.s[c * n..(c + 1) * n])
                .max(0.0)
                .sqrt();
            let j = kq + c;
            if nrm > BREAKDOWN * self.tscale.max(f64::MIN_POSITIVE) {
                bm[c * b + c] = nrm;
                for i in 0..n {
                    self.q[j * n + i] = self.w[c * n + i] / nrm;
                    self.p[j * n + i] = self.s[c * n + i] / nrm;
                }
            } else {
                // Breakdown in this column: a new random direction, uncoupled in T.
                bm[c * b + c] = 0.0;
                let saved = self.s.clone();
                let ok = self.random_direction(op, defl, kq, c);
                self.s.copy_from_slice(&saved);
                if !ok {
                    self.exhausted = true;
                    return bm;
                }
            }
        }
        bm
    }

    /// Start a run: a random block, purified and M-orthonormalised against `defl`.
    pub fn start(&mut self, op: &mut ShiftInvert<'_>, defl: &Deflation) {
        let (n, b) = (self.n, self.b);
        self.blocks = 0;
        self.exhausted = false;
        self.t.fill(0.0);
        for v in self.s.iter_mut() {
            *v = self.rng.next_f64();
        }
        op.mass.mul(&self.s, &mut self.w, b);
        op.solve(&mut self.w, b);
        self.orthogonalise(false, b, (0, 0), defl, None);
        op.mass.mul(&self.w, &mut self.s, b);
        self.tscale = (0..b)
            .map(|c| dot(&self.w[c * n..(c + 1) * n], &self.s[c * n..(c + 1) * n]))
            .fold(0.0f64, f64::max)
            .sqrt();
        self.orthonormalise_block(op, defl, 0);
        // From here on the breakdown scale is that of T (|θ|), not of the random start.
        self.tscale = 0.0;
    }

    /// One block step: `W = A Q_j`, orthogonalised against everything, gives `A_j`, `B_j`
    /// and the next block. Returns false if no step could be taken.
    pub fn step(&mut self, op: &mut ShiftInvert<'_>, defl: &Deflation) -> bool {
        if !self.can_step() {
            return false;
        }
        let (n, b, cap) = (self.n, self.b, self.cap);
        let j0 = self.blocks * b;
        // W = (K − σM)⁻¹ (M Q_j).
        self.w.copy_from_slice(&self.p[j0 * n..(j0 + b) * n]);
        op.solve(&mut self.w, b);
        let mut a = std::mem::take(&mut self.a);
        a.fill(0.0);
        self.orthogonalise(
            false,
            b,
            (j0.saturating_sub(b), j0 + b),
            defl,
            Some((j0, &mut a)),
        );
        for c in 0..b {
            for r in 0..b {
                let v = 0.5 * (a[c * b + r] + a[r * b + c]);
                self.t[(j0 + c) * cap + j0 + r] = v;
                self.tscale = self.tscale.max(v.abs());
            }
        }
        self.a = a;
        op.mass.mul(&self.w, &mut self.s, b);
        let bm = self.orthonormalise_block(op, defl, j0 + b);
        // T block (j+1, j) = B_j and its transpose.
        for c in 0..b {
            for r in 0..b {
                let v = bm[c * b + r];
                self.tscale = self.tscale.max(v.abs());
                self.t[(j0 + c) * cap + j0 + b + r] = v;
                self.t[(j0 + b + r) * cap + j0 + c] = v;
            }
        }
        self.blocks += 1;
        true
    }

    /// Ritz values of the current `T` with their relative residuals.
    pub fn ritz(&self, sigma: f64) -> RitzSet {
        let (b, cap) = (self.b, self.cap);
        let kk = self.size();
        let tm = Mat::<f64>::from_fn(kk, kk, |i, j| self.t[j * cap + i]);
        let Ok(evd) = tm.self_adjoint_eigen(Side::Lower) else {
            return RitzSet {
                pairs: Vec::new(),
                s: Mat::zeros(0, 0),
                kk: 0,
            };
        };
        let theta = evd.S().column_vector();
        let s = evd.U().to_owned();
        let mut pairs = Vec::with_capacity(kk);
        for i in 0..kk {
            let th = theta[i];
            // Residual ‖B_j s_last‖: B_j sits in T at rows kk..kk+b, columns kk−b..kk.
            let mut r2 = 0.0;
            for r in 0..b {
                let mut acc = 0.0;
                for c in 0..b {
                    let bj = if kk + r < cap {
                        self.t[(kk - b + c) * cap + kk + r]
                    } else {
                        0.0
                    };
                    acc += bj * s[(kk - b + c, i)];
                }
                r2 += acc * acc;
            }
            let residual = r2.sqrt() / th.abs();
            if th != 0.0 && th.is_finite() {
                pairs.push(Ritz {
                    lambda: sigma + 1.0 / th,
                    residual,
                    index: i,
                });
            }
        }
        RitzSet { pairs, s, kk }
    }

    /// Ritz vectors `Q s` and `P s` (= M Q s) of the pairs `which`, appended to `x`, `mx`.
    pub fn vectors(&self, set: &RitzSet, which: &[usize], x: &mut Vec<f64>, mx: &mut Vec<f64>) {
        let n = self.n;
        let kk = set.kk;
        let m = which.len();
        if m == 0 {
            return;
        }
        let sel = Mat::<f64>::from_fn(kk, m, |i, j| set.s[(i, which[j])]);
        let start = x.len();
        x.resize(start + n * m, 0.0);
        mx.resize(start + n * m, 0.0);
        matmul(
            view_mut(&mut x[start..], n, m),
            Accum::Replace,
            view(&self.q, n, kk),
            sel.as_ref(),
            1.0,
            Par::Seq,
        );
        matmul(
            view_mut(&mut mx[start..], n, m),
            Accum::Replace,
            view(&self.p, n, kk),
            sel.as_ref(),
            1.0,
            Par::Seq,
        );
    }
}
