//! Spring–dashpot between two nodes with three translational stiffnesses and dampings in
//! global axes (rail pads, ballast, bearings). Linear: `f = K (u2 − u1)`, `c = C (v2 − v1)`.

use nalgebra::SMatrix;

/// The 6×6 matrix of diagonal 3-direction constants `k` between two nodes
/// (stiffness or damping).
pub fn matrix(k: &[f64; 3]) -> SMatrix<f64, 6, 6> {
    let mut m = SMatrix::<f64, 6, 6>::zeros();
    for i in 0..3 {
        m[(i, i)] = k[i];
        m[(i + 3, i + 3)] = k[i];
        m[(i, i + 3)] = -k[i];
        m[(i + 3, i)] = -k[i];
    }
    m
}

/// Resisting force (node 1 then node 2) for displacements `u1`, `u2`.
pub fn resisting_force(k: &[f64; 3], u1: &[f64; 3], u2: &[f64; 3]) -> [f64; 6] {
    let mut f = [0.0; 6];
    for i in 0..3 {
        let s = k[i] * (u2[i] - u1[i]);
        f[i] = -s;
        f[3 + i] = s;
    }
    f
}
