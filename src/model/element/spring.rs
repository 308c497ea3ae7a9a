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

/// A spring–dashpot between two nodes, as the model stores it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Spring {
    /// End nodes.
    pub nodes: [usize; 2],
    /// Stiffness kx, ky, kz (N/m).
    pub k: [f64; 3],
    /// Damping cx, cy, cz (N·s/m).
    pub c: [f64; 3],
}

impl super::Element for Spring {
    fn kind(&self) -> &'static str {
        "spring"
    }

    fn nodes(&self) -> [usize; 2] {
        self.nodes
    }

    fn node_dofs(&self) -> usize {
        3
    }

    fn response(
        &self,
        _model: &crate::model::Model,
        at: &super::Trial,
        _own: &super::ElementState,
        f: &mut [f64; 12],
        k: Option<&mut super::LocalMatrix>,
    ) {
        f[..6].copy_from_slice(&resisting_force(&self.k, &at.u[0], &at.u[1]));
        if let Some(k) = k {
            k.fill(0.0);
            k.fixed_view_mut::<6, 6>(0, 0).copy_from(&matrix(&self.k));
        }
    }

    fn damping(&self, c: &mut super::LocalMatrix) -> bool {
        if self.c.iter().all(|&x| x == 0.0) {
            return false;
        }
        c.fill(0.0);
        c.fixed_view_mut::<6, 6>(0, 0).copy_from(&matrix(&self.c));
        true
    }

    fn self_weight(&self, _model: &crate::model::Model, _g: f64, _f: &mut [f64; 12]) {}

    fn in_structure(&self) -> bool {
        false
    }
}
