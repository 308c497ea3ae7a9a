//! Small 3-vector and 3×3-matrix helpers, generic over the scalar so that the same element
//! code runs on `f64` (resisting force) and on dual numbers (exact tangent by forward-mode
//! automatic differentiation, see [`super::beam`]).

use num_dual::DualNum;

/// A scalar the element code can run on: `f64` or a `num_dual` dual number.
pub trait Real: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Real for T {}

/// A 3-vector.
pub type V3<T> = [T; 3];
/// A 3×3 matrix, row-major: `m[row][col]`.
pub type M3<T> = [[T; 3]; 3];

/// Lift an `f64` vector into the scalar type `T`.
pub fn lift<T: Real>(a: &V3<f64>) -> V3<T> {
    [T::from(a[0]), T::from(a[1]), T::from(a[2])]
}

/// a + b
pub fn add<T: Real>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// a − b
pub fn sub<T: Real>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// s·a
pub fn scale<T: Real>(s: T, a: &V3<T>) -> V3<T> {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// a · b
pub fn dot<T: Real>(a: &V3<T>, b: &V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a × b
pub fn cross<T: Real>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// |a|
pub fn norm<T: Real>(a: &V3<T>) -> T {
    dot(a, a).sqrt()
}

/// Column `j` of `m`.
pub fn col<T: Real>(m: &M3<T>, j: usize) -> V3<T> {
    [m[0][j], m[1][j], m[2][j]]
}

/// m · a
pub fn mat_vec<T: Real>(m: &M3<T>, a: &V3<T>) -> V3<T> {
    [dot(&m[0], a), dot(&m[1], a), dot(&m[2], a)]
}

/// a · b for a `T` matrix and an `f64` matrix.
pub fn mat_mul_f<T: Real>(a: &M3<T>, b: &M3<f64>) -> M3<T> {
    let mut c = [[T::from(0.0); 3]; 3];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, cij) in row.iter_mut().enumerate() {
            *cij = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    c
}

/// The rotation `(I + S(w))·r` to first order in `w` (exact for the first derivative at
/// `w = 0`, which is all the automatic differentiation needs).
pub fn spin_first_order<T: Real>(w: &V3<T>, r: &M3<f64>) -> M3<T> {
    let mut out = [[T::from(0.0); 3]; 3];
    for j in 0..3 {
        let c = lift::<T>(&[r[0][j], r[1][j], r[2][j]]);
        let wc = cross(w, &c);
        for i in 0..3 {
            out[i][j] = c[i] + wc[i];
        }
    }
    out
}

/// Rotation matrix of the rotation vector `w` (Rodrigues' formula).
pub fn exp_so3(w: &V3<f64>) -> M3<f64> {
    let th2 = dot(w, w);
    let th = th2.sqrt();
    // sin(θ)/θ and (1 − cos θ)/θ² with their series near zero.
    let (a, b) = if th < 1e-6 {
        (1.0 - th2 / 6.0, 0.5 - th2 / 24.0)
    } else {
        (th.sin() / th, (1.0 - th.cos()) / th2)
    };
    let [x, y, z] = *w;
    let s = [[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]];
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let ss: f64 = (0..3).map(|k| s[i][k] * s[k][j]).sum();
            r[i][j] = if i == j { 1.0 } else { 0.0 } + a * s[i][j] + b * ss;
        }
    }
    r
}

/// a · b for `f64` matrices.
pub fn mat_mul(a: &M3<f64>, b: &M3<f64>) -> M3<f64> {
    mat_mul_f(a, b)
}

/// The identity matrix.
pub const IDENTITY: M3<f64> = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
