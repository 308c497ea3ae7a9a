//! The stay-cable truss of Zhu et al. (2019), Eq. 7–10: an updated-Lagrangian two-node
//! truss with translational DOFs only.
//!
//! Basic force (Eq. 7–8): `P = P_c + (E·A/L0)·(L − L_c)`, where `P_c` and `L_c` are the force
//! and length at the last committed state and `L0` the length as built. With a constant
//! modulus this is path-independent, `P = P0 + (E·A/L0)(L − L0)`; for a one-element stay
//! (OECS) `E` is Ernst's equivalent modulus re-evaluated at each commit from the committed
//! stress, which makes the law incremental, as in the paper.
//!
//! Tangent (Eq. 9): `K = (E·A/L0)·n nᵀ + (P/L)·(I − n nᵀ)` in each 3×3 block (with signs),
//! `n` the current unit chord. Mass (Eq. 10): half of `ρ·A·L0` lumped at each node.
//! A slack cable (`slack: true`) carries no compression: force and tangent vanish while
//! `P < 0`.

use super::vec3::*;
use nalgebra::SMatrix;

/// Constants of one cable element.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CableProps {
    /// Young's modulus of the cable steel (Pa).
    pub e: f64,
    /// Metallic area (m²).
    pub area: f64,
    /// Length as built (m).
    pub l0: f64,
    /// Tension-only behaviour.
    pub slack: bool,
}

/// The committed state of a cable element: its force, length, and the modulus in force for
/// the next increment (E, or Ernst's modulus for a one-element stay).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CableCommit {
    /// Committed basic force P_c (N, tension positive).
    pub force: f64,
    /// Committed length L_c (m).
    pub length: f64,
    /// Modulus for the next increment (Pa).
    pub modulus: f64,
}

/// The basic force at current length `l` from the committed state.
pub fn basic_force(p: &CableProps, c: &CableCommit, l: f64) -> f64 {
    let f = c.force + c.modulus * p.area / p.l0 * (l - c.length);
    if p.slack && f < 0.0 {
        0.0
    } else {
        f
    }
}

/// Resisting force (node 1 then node 2, global) at positions `x1`, `x2`, and the force P.
pub fn resisting_force(
    p: &CableProps,
    c: &CableCommit,
    x1: &V3<f64>,
    x2: &V3<f64>,
) -> ([f64; 6], f64) {
    let d = sub(x2, x1);
    let l = norm(&d);
    let n = scale(1.0 / l, &d);
    let force = basic_force(p, c, l);
    let mut f = [0.0; 6];
    for i in 0..3 {
        f[i] = -force * n[i];
        f[3 + i] = force * n[i];
    }
    (f, force)
}

/// Tangent stiffness (6×6) at positions `x1`, `x2` (Eq. 9 of the paper).
pub fn tangent(p: &CableProps, c: &CableCommit, x1: &V3<f64>, x2: &V3<f64>) -> SMatrix<f64, 6, 6> {
    let d = sub(x2, x1);
    let l = norm(&d);
    let n = scale(1.0 / l, &d);
    let force = basic_force(p, c, l);
    let mut k = SMatrix::<f64, 6, 6>::zeros();
    if p.slack && force <= 0.0 {
        return k;
    }
    let ka = c.modulus * p.area / p.l0;
    for i in 0..3 {
        for j in 0..3 {
            let nn = n[i] * n[j];
            let eye = if i == j { 1.0 } else { 0.0 };
            let kij = ka * nn + force / l * (eye - nn);
            k[(i, j)] = kij;
            k[(i + 3, j + 3)] = kij;
            k[(i, j + 3)] = -kij;
            k[(i + 3, j)] = -kij;
        }
    }
    k
}

/// Ernst's tangent equivalent modulus `E / (1 + (γ·Lh)²·E / (12·σ³))` of a stay with
/// horizontal projection `lh` (m), specific weight `gamma = ρ·g` (N/m³) and stress `sigma`
/// (Pa). A stay without tension has no axial stiffness left (returns 0).
pub fn ernst_modulus(e: f64, gamma: f64, lh: f64, sigma: f64) -> f64 {
    if sigma <= 0.0 {
        return 0.0;
    }
    e / (1.0 + (gamma * lh).powi(2) * e / (12.0 * sigma.powi(3)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Requirement: the cable tangent is the derivative of its resisting force
    /// (central differences, relative error ≤ 1e-5).
    #[test]
    fn tangent_matches_central_differences() {
        let p = CableProps {
            e: 1.95e11,
            area: 0.01,
            l0: 10.0,
            slack: false,
        };
        let c = CableCommit {
            force: 3.0e6,
            length: 10.0,
            modulus: p.e,
        };
        let x1 = [0.1, 0.2, -0.1];
        let x2 = [8.0, 1.0, 5.9];
        let k = tangent(&p, &c, &x1, &x2);
        let h = 1e-6;
        for j in 0..6 {
            let mut a = [x1, x2];
            a[j / 3][j % 3] += h;
            let fp = resisting_force(&p, &c, &a[0], &a[1]).0;
            a[j / 3][j % 3] -= 2.0 * h;
            let fm = resisting_force(&p, &c, &a[0], &a[1]).0;
            for i in 0..6 {
                let kn = (fp[i] - fm[i]) / (2.0 * h);
                assert!((kn - k[(i, j)]).abs() <= 1e-5 * k.norm(), "{i},{j}");
            }
        }
    }

    /// Requirement: reversing the node order changes nothing; a rigid rotation keeps P.
    #[test]
    fn reversal_and_rigid_rotation() {
        let p = CableProps {
            e: 2e11,
            area: 0.02,
            l0: 5.0,
            slack: false,
        };
        let c = CableCommit {
            force: 1e6,
            length: 5.0,
            modulus: p.e,
        };
        let (x1, x2) = ([0.0, 0.0, 0.0], [3.0, 0.0, 4.001]);
        let (f, t) = resisting_force(&p, &c, &x1, &x2);
        let (fr, tr) = resisting_force(&p, &c, &x2, &x1);
        assert_eq!(t, tr);
        for i in 0..3 {
            assert!((f[i] - fr[3 + i]).abs() < 1e-9 * t);
        }
        let q = exp_so3(&[0.3, 1.2, -0.4]);
        let (_, tq) = resisting_force(&p, &c, &mat_vec(&q, &x1), &mat_vec(&q, &x2));
        assert!((tq - t).abs() < 1e-9 * t);
    }

    /// Requirement: a slack cable carries no compression.
    #[test]
    fn slack_cable_carries_no_compression() {
        let p = CableProps {
            e: 2e11,
            area: 0.02,
            l0: 5.0,
            slack: true,
        };
        let c = CableCommit {
            force: 0.0,
            length: 5.0,
            modulus: p.e,
        };
        let (f, t) = resisting_force(&p, &c, &[0.0; 3], &[4.9, 0.0, 0.0]);
        assert_eq!(t, 0.0);
        assert!(f.iter().all(|x| *x == 0.0));
    }
}
