//! Tangential contact: Kalker's linear theory (coefficients C11, C22, C23, C33 of the
//! contact ellipse) saturated by Shen–Hedrick–Elkins. Tables and formulas: Kalker (1990), Table E.3, as
//! tabulated in CONTACT and ORVD; C33 from VTCM.

use super::table::interp;
use std::f64::consts::PI;

/// a/b axis of the Kalker tables (a/b = 0.1…1, then b/a = 0.9…0.1).
const G_AXIS: [f64; 19] = [
    0.1,
    0.2,
    0.3,
    0.4,
    0.5,
    0.6,
    0.7,
    0.8,
    0.9,
    1.0,
    1.0 / 0.9,
    1.25,
    1.0 / 0.7,
    1.0 / 0.6,
    2.0,
    2.5,
    1.0 / 0.3,
    5.0,
    10.0,
];
const C11: [[f64; 19]; 3] = [
    [
        2.51, 2.59, 2.68, 2.78, 2.88, 2.98, 3.09, 3.19, 3.29, 3.40, 3.51, 3.65, 3.82, 4.06, 4.37,
        4.84, 5.57, 6.96, 10.7,
    ],
    [
        3.31, 3.37, 3.44, 3.53, 3.62, 3.72, 3.81, 3.91, 4.01, 4.12, 4.22, 4.36, 4.54, 4.78, 5.10,
        5.57, 6.34, 7.78, 11.7,
    ],
    [
        4.85, 4.81, 4.80, 4.82, 4.83, 4.91, 4.97, 5.05, 5.12, 5.20, 5.30, 5.42, 5.58, 5.80, 6.11,
        6.57, 7.34, 8.82, 12.9,
    ],
];
#[allow(clippy::approx_constant)] // table data (3.14 is Kalker's value, not π)
const C22: [[f64; 19]; 3] = [
    [
        2.51, 2.59, 2.68, 2.78, 2.88, 2.98, 3.09, 3.19, 3.29, 3.40, 3.51, 3.65, 3.82, 4.06, 4.37,
        4.84, 5.57, 6.96, 10.7,
    ],
    [
        2.52, 2.63, 2.75, 2.88, 3.01, 3.14, 3.28, 3.41, 3.54, 3.67, 3.81, 3.99, 4.21, 4.50, 4.90,
        5.48, 6.40, 8.14, 12.8,
    ],
    [
        2.53, 2.66, 2.81, 2.98, 3.14, 3.31, 3.48, 3.65, 3.82, 3.98, 4.16, 4.39, 4.67, 5.04, 5.56,
        6.31, 7.51, 9.79, 16.0,
    ],
];
const C23: [[f64; 19]; 3] = [
    [
        0.334, 0.483, 0.607, 0.720, 0.827, 0.930, 1.03, 1.13, 1.23, 1.33, 1.44, 1.58, 1.76, 2.01,
        2.35, 2.88, 3.79, 5.72, 12.2,
    ],
    [
        0.473, 0.603, 0.715, 0.823, 0.929, 1.03, 1.14, 1.25, 1.36, 1.47, 1.59, 1.75, 1.95, 2.23,
        2.62, 3.24, 4.32, 6.63, 14.6,
    ],
    [
        0.731, 0.809, 0.889, 0.977, 1.07, 1.18, 1.29, 1.40, 1.51, 1.63, 1.77, 1.94, 2.18, 2.50,
        2.96, 3.70, 5.01, 7.89, 18.0,
    ],
];
/// C33 (VTCM, one column, apparently ν ≈ 0.3; not checked against Kalker's own table).
const C33: [f64; 19] = [
    8.964, 4.548, 3.112, 2.41, 1.988, 1.716, 1.52, 1.38, 1.27, 1.184, 1.1, 1.0228, 0.9424, 0.8638,
    0.7852, 0.7074, 0.6284, 0.549, 0.4664,
];

/// Kalker's coefficients for an ellipse of semi-axes `a` (rolling direction) and `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalkerC {
    /// Longitudinal.
    pub c11: f64,
    /// Lateral.
    pub c22: f64,
    /// Lateral–spin.
    pub c23: f64,
    /// Spin.
    pub c33: f64,
}

/// Linear interpolation in ν between the table's columns ν = 0, 0.25, 0.5.
fn in_nu(col: &[[f64; 19]; 3], g: f64, nu: f64) -> f64 {
    let v: [f64; 3] = [0, 1, 2].map(|k| interp(&G_AXIS, &col[k], g));
    if nu <= 0.25 {
        v[0] + (v[1] - v[0]) * nu / 0.25
    } else {
        v[1] + (v[2] - v[1]) * (nu - 0.25) / 0.25
    }
}

/// Kalker's C11, C22, C23, C33 for `a/b = ratio` and Poisson ratio `nu` (0…0.5): the
/// table inside 0.1 ≤ a/b ≤ 10 and Kalker's asymptotes outside it.
pub fn kalker_coefficients(ratio: f64, nu: f64) -> KalkerC {
    let nu = nu.clamp(0.0, 0.5);
    if ratio < 0.1 {
        let g = ratio;
        KalkerC {
            c11: PI * PI / (4.0 * (1.0 - nu)),
            c22: PI * PI / 4.0,
            c23: PI * g.sqrt() / (3.0 * (1.0 - nu)) * (1.0 + nu * ((16.0 / g).ln() - 5.0)),
            c33: PI * PI / (16.0 * (1.0 - nu) * g),
        }
    } else if ratio > 10.0 {
        let g = 1.0 / ratio;
        let l = (16.0 / (g * g)).ln();
        let ln4 = 4f64.ln();
        let d = (1.0 - nu) * l + 2.0 * nu;
        KalkerC {
            c11: 2.0 * PI / ((l - 2.0 * nu) * g) * (1.0 + (3.0 - ln4) / (l - 2.0 * nu)),
            c22: 2.0 * PI / g * (1.0 + (1.0 - nu) * (3.0 - ln4) / d) / d,
            c23: 2.0 * PI / (3.0 * g.powf(1.5) * ((1.0 - nu) * l - 2.0 + 4.0 * nu)),
            c33: PI / 4.0 * (1.0 - (nu * l - 2.0) / ((1.0 - nu) * l - 2.0 + 4.0 * nu)),
        }
    } else {
        KalkerC {
            c11: in_nu(&C11, ratio, nu),
            c22: in_nu(&C22, ratio, nu),
            c23: in_nu(&C23, ratio, nu),
            c33: interp(&G_AXIS, &C33, ratio),
        }
    }
}

/// Creep coefficients f11, f22, f23, f33 (N, N m, N m²) for semi-axes `a`, `b` and shear
/// modulus `g`: f11 = G ab C11, f22 = G ab C22, f23 = G (ab)^1.5 C23, f33 = G (ab)² C33.
pub fn creep_coefficients(a: f64, b: f64, g: f64, nu: f64) -> [f64; 4] {
    let c = kalker_coefficients(a / b, nu);
    let ab = a * b;
    [
        g * ab * c.c11,
        g * ab * c.c22,
        g * ab.powf(1.5) * c.c23,
        g * ab * ab * c.c33,
    ]
}

/// Creep forces `(Fx, Fy, Mz)` on the wheel for creepages ξx, ξy, ξsp (1/m), creep
/// coefficients `f`, normal force `n` and friction `mu`: Kalker's linear forces
/// Fx = −f11 ξx, Fy = −f22 ξy − f23 ξsp, Mz = f23 ξy − f33 ξsp, then scaled by
/// Shen–Hedrick–Elkins: β = F0/(μN), F' = μN(β − β²/3 + β³/27) for β ≤ 3, else μN.
pub fn creep_forces(xi: [f64; 3], f: [f64; 4], n: f64, mu: f64) -> (f64, f64, f64) {
    let fx = -f[0] * xi[0];
    let fy = -f[1] * xi[1] - f[2] * xi[2];
    let mz = f[2] * xi[1] - f[3] * xi[2];
    let f0 = fx.hypot(fy);
    if f0 == 0.0 || n <= 0.0 {
        return if n <= 0.0 {
            (0.0, 0.0, 0.0)
        } else {
            (fx, fy, mz)
        };
    }
    let limit = mu * n;
    let beta = f0 / limit;
    let fs = if beta <= 3.0 {
        limit * (beta - beta * beta / 3.0 + beta * beta * beta / 27.0)
    } else {
        limit
    };
    let eps = fs / f0;
    (eps * fx, eps * fy, eps * mz)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kalker_table_reads_kalkers_values_and_meets_the_asymptotes() {
        let c = kalker_coefficients(1.0, 0.25);
        assert_eq!((c.c11, c.c22, c.c23), (4.12, 3.67, 1.47));
        // VTCM's a/b = 1 values at ν = 0.3 are a linear interpolation: 4.336, 3.732, 1.502
        let c = kalker_coefficients(1.0, 0.3);
        assert!((c.c11 - 4.336).abs() < 1e-9 && (c.c22 - 3.732).abs() < 1e-9);
        // asymptote near a/b = 0.1 close to the table's first entry (ν = 0: C22 = π²/4)
        let inside = kalker_coefficients(0.1, 0.0).c22;
        let outside = kalker_coefficients(0.0999, 0.0).c22;
        assert!(
            (inside - outside).abs() / inside < 0.02,
            "{inside} vs {outside}"
        );
    }

    #[test]
    fn creep_saturates_at_mu_n_and_is_linear_for_small_creepage() {
        let f = creep_coefficients(6e-3, 5e-3, 8.0e10, 0.25);
        let (n, mu) = (100e3, 0.3);
        // tiny creepage: Kalker slope (β → 0: F' → μN β)
        let xi = 1e-7;
        let (fx, _, _) = creep_forces([xi, 0.0, 0.0], f, n, mu);
        assert!((fx / (-f[0] * xi) - 1.0).abs() < 1e-3);
        // large creepage: saturation
        let (fx, fy, _) = creep_forces([0.05, 0.05, 0.0], f, n, mu);
        assert!((fx.hypot(fy) - mu * n).abs() < 1e-9 * n);
        assert_eq!(creep_forces([0.1, 0.0, 0.0], f, 0.0, mu), (0.0, 0.0, 0.0));
    }
}
