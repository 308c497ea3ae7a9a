//! Normal contact: Hertz's law N = (δ/G)^1.5 with loss of contact, Zhai's empirical
//! contact constants, the exact Hertz constant from the profile curvatures, and the
//! contact-ellipse semi-axes. Formulas and tables: Zhai's spatial wheel–rail model, as coded
//! in VTCM (`physics_modules/wheel_rail_contact.py` of the VTCM_simulation repository).

use super::profile::TreadKind;
use super::table::interp;

/// Normal force N (N) for normal compression `delta` (m) and contact constant `g`
/// (m/N^(2/3)): N = (δ/G)^1.5 for δ > 0, else 0 (the wheel has left the rail).
pub fn normal_force(delta: f64, g: f64) -> f64 {
    if delta > 0.0 {
        (delta / g).powf(1.5)
    } else {
        0.0
    }
}

/// Static compression for a load: δ = G N^(2/3).
pub fn compression(n: f64, g: f64) -> f64 {
    g * n.max(0.0).powf(2.0 / 3.0)
}

/// Zhai's contact constant G (m/N^(2/3)) for wheel rolling radius `r` (m):
/// conical 4.57 R^−0.149 × 10⁻⁸, worn-type (LM) 3.86 R^−0.115 × 10⁻⁸.
pub fn zhai_constant(kind: TreadKind, r: f64) -> f64 {
    match kind {
        TreadKind::Conical => 4.57e-8 * r.powf(-0.149),
        TreadKind::Worn => 3.86e-8 * r.powf(-0.115),
    }
}

/// θ (deg) of Hertz's r(θ) coefficient table (VTCM `calc_Gwr`, table G8).
const R_THETA: [f64; 25] = [
    0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 18.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0,
    55.0, 60.0, 65.0, 70.0, 75.0, 80.0, 85.0, 90.0,
];
/// r(θ) of the same table.
const R_COEF: [f64; 25] = [
    0.08073, 0.12126, 0.15152, 0.17923, 0.22286, 0.26277, 0.3274, 0.38105, 0.42838, 0.57419,
    0.60425, 0.67295, 0.72627, 0.7753, 0.81781, 0.85476, 0.88662, 0.91388, 0.93758, 0.95651,
    0.97197, 0.98407, 0.99298, 0.99836, 1.0,
];
/// θ (deg) of the Hertz m, n table (VTCM `wheel_rail_contact.py`).
const MN_THETA: [f64; 15] = [
    10.0, 20.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0, 65.0, 70.0, 75.0, 80.0, 85.0, 90.0,
];
/// Hertz m.
const M_COEF: [f64; 15] = [
    6.612, 3.778, 2.731, 2.397, 2.13, 1.926, 1.754, 1.611, 1.486, 1.378, 1.284, 1.202, 1.128,
    1.061, 1.0,
];
/// Hertz n.
const N_COEF: [f64; 15] = [
    0.319, 0.408, 0.493, 0.53, 0.567, 0.604, 0.641, 0.678, 0.717, 0.759, 0.802, 0.846, 0.893,
    0.944, 1.0,
];

/// Curvature sums of a contact: `a_sum` in the rolling direction, `b_sum` across it (1/m,
/// each half the sum of the two bodies' principal curvatures, convex positive).
#[derive(Debug, Clone, Copy)]
pub struct Curvatures {
    /// A = ½(1/R_w + 1/R_r) along x.
    pub a_sum: f64,
    /// B = ½(1/R'_w + 1/R'_r) across.
    pub b_sum: f64,
}

impl Curvatures {
    /// θ (deg) with cos θ = |B − A|/(A + B).
    pub fn theta_deg(&self) -> f64 {
        ((self.b_sum - self.a_sum).abs() / (self.a_sum + self.b_sum))
            .clamp(0.0, 1.0)
            .acos()
            .to_degrees()
    }
}

/// Exact Hertz contact constant (identical materials of Young's modulus `e`, Poisson
/// ratio `nu`): G = r(θ) [(3(1−ν²)/(2E))² (A+B)]^(1/3).
pub fn exact_constant(k: Curvatures, e: f64, nu: f64) -> f64 {
    let r = interp(&R_THETA, &R_COEF, k.theta_deg());
    let c = 3.0 * (1.0 - nu * nu) / (2.0 * e);
    r * (c * c * (k.a_sum + k.b_sum)).cbrt()
}

/// Contact-ellipse semi-axes `(a, b)` (m): `a` along the rolling direction, `b` across,
/// for normal force `n`: [m or n]·[3N(1−ν²)/(2E(A+B))]^(1/3); the larger semi-axis (m)
/// lies along the direction of the smaller curvature sum.
pub fn ellipse(k: Curvatures, n: f64, e: f64, nu: f64) -> (f64, f64) {
    let th = k.theta_deg().max(MN_THETA[0]);
    let m = interp(&MN_THETA, &M_COEF, th);
    let nn = interp(&MN_THETA, &N_COEF, th);
    let c = (3.0 * n * (1.0 - nu * nu) / (2.0 * e * (k.a_sum + k.b_sum))).cbrt();
    if k.a_sum <= k.b_sum {
        (m * c, nn * c)
    } else {
        (nn * c, m * c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hertz_law_inverts_and_releases() {
        let g = zhai_constant(TreadKind::Worn, 0.42);
        // reference: G = 3.86e-8 · 0.42^−0.115 computed here
        assert!((g - 3.86e-8 * 0.42f64.powf(-0.115)).abs() < 1e-20);
        let n = 125_000.0;
        let d = compression(n, g);
        assert!((d - g * n.powf(2.0 / 3.0)).abs() < 1e-15);
        assert!((normal_force(d, g) - n).abs() < 1e-6 * n);
        assert_eq!(normal_force(-1e-5, g), 0.0);
    }

    #[test]
    fn exact_constant_follows_its_formula_for_a_conical_wheel_on_a_crown() {
        // R_w = 0.42 m, crown 0.30 m, E = 2.06e11, ν = 0.3: θ from cos θ = |B−A|/(A+B)
        let k = Curvatures {
            a_sum: 0.5 / 0.42,
            b_sum: 0.5 / 0.30,
        };
        let th = k.theta_deg();
        let expect_th = ((0.5f64 / 0.30 - 0.5 / 0.42) / (0.5 / 0.30 + 0.5 / 0.42)).acos();
        assert!((th - expect_th.to_degrees()).abs() < 1e-9);
        let c = 3.0 * (1.0 - 0.09) / (2.0 * 2.06e11);
        let r_at = 0.99298 + (th - 80.0) / 5.0 * (0.99836 - 0.99298);
        let expect = r_at * (c * c * (k.a_sum + k.b_sum)).cbrt();
        assert!((exact_constant(k, 2.06e11, 0.3) - expect).abs() < 1e-12 * expect);
        let (a, b) = ellipse(k, 125e3, 2.06e11, 0.3);
        assert!(
            a > b,
            "a along the rolling direction is the larger for A < B"
        );
    }
}
