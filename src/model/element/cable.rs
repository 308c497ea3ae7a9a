//! The stay-cable truss of Zhu et al. (2019), Eq. 7–10: an updated-Lagrangian two-node
//! truss with translational DOFs only.
//!
//! Basic force (Eq. 7–8): `P = P_c + (E·A/L0)·(L − L_c)`, where `P_c` and `L_c` are the force
//! and length at the last committed state and `L0` the length as built. Lengths enter as
//! elongations from `L0`, computed without cancellation from the chord as built and the
//! end displacements, so that small strains of long, stiff stays keep their precision. The
//! modulus is constant, so the law is path-independent, `P = P0 + (E·A/L0)(L − L0)`. For a
//! one-element stay (OECS) `E` is Ernst's equivalent (tangent) modulus at the stay's initial
//! stress P0/A — the dead-load stress once the shape is found. It is not re-evaluated as the
//! tension changes: integrating Ernst's tangent modulus along a loading path that starts at
//! low tension (as self-weight and prestress grow together) would make the stay far too soft,
//! since the parabolic formula behind it fails at low stress.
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

/// The committed state of a cable element: its elastic force (negative while a slack cable
/// hangs slack; see [`elastic_force`]), elongation, and the modulus in force for the next
/// increment (E, or Ernst's modulus for a one-element stay).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CableCommit {
    /// Committed elastic force P_c (N, tension positive).
    pub force: f64,
    /// Committed elongation L_c − L0 (m).
    pub elongation: f64,
    /// Modulus for the next increment (Pa).
    pub modulus: f64,
}

/// Current length and elongation `L − L0` of a segment with chord `d0` as built and end
/// displacement difference `du = u2 − u1`: `(2 d0·du + du·du)/(L + L0)`, free of cancellation.
pub fn length_and_elongation(d0: &V3<f64>, du: &V3<f64>) -> (f64, f64) {
    let l0 = norm(d0);
    let l = norm(&add(d0, du));
    (l, (2.0 * dot(d0, du) + dot(du, du)) / (l + l0))
}

/// The elastic force `P_c + (E·A/L0)(e − e_c)` at elongation `e = L − L0`: the force the
/// cable would carry if it could take compression. A slack cable's commit keeps this value
/// (negative while slack), not the clamped one, so that the stress-free length is not lost
/// while the cable hangs slack: reloaded, it picks up tension where it left it.
pub fn elastic_force(p: &CableProps, c: &CableCommit, e: f64) -> f64 {
    c.force + c.modulus * p.area / p.l0 * (e - c.elongation)
}

/// The force a cable with elastic force `elastic` carries: none while a slack
/// (tension-only) cable would be compressed.
pub fn carried(slack: bool, elastic: f64) -> f64 {
    if slack && elastic < 0.0 {
        0.0
    } else {
        elastic
    }
}

/// The basic force at elongation `e = L − L0` from the committed state: the elastic force,
/// or none while a slack cable would be compressed.
pub fn basic_force(p: &CableProps, c: &CableCommit, e: f64) -> f64 {
    carried(p.slack, elastic_force(p, c, e))
}

/// Resisting force (node 1 then node 2, global) for chord `d0` as built and end
/// displacement difference `du`, and the force P.
pub fn resisting_force(
    p: &CableProps,
    c: &CableCommit,
    d0: &V3<f64>,
    du: &V3<f64>,
) -> ([f64; 6], f64) {
    let (l, e) = length_and_elongation(d0, du);
    let n = scale(1.0 / l, &add(d0, du));
    let force = basic_force(p, c, e);
    let mut f = [0.0; 6];
    for i in 0..3 {
        f[i] = -force * n[i];
        f[3 + i] = force * n[i];
    }
    (f, force)
}

/// Tangent stiffness (6×6) for chord `d0` and displacement difference `du` (Eq. 9 of the
/// paper).
pub fn tangent(p: &CableProps, c: &CableCommit, d0: &V3<f64>, du: &V3<f64>) -> SMatrix<f64, 6, 6> {
    let (l, e) = length_and_elongation(d0, du);
    let n = scale(1.0 / l, &add(d0, du));
    let force = basic_force(p, c, e);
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

/// One segment of a stay cable, as the model stores it: its nodes and the stay whose
/// properties it takes.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CableSegment {
    /// End nodes.
    pub nodes: [usize; 2],
    /// Stay the segment belongs to.
    pub stay: usize,
}

impl CableSegment {
    fn props(&self, model: &crate::model::Model) -> CableProps {
        model.stays[self.stay].props(model.length_between(self.nodes))
    }

    /// The committed reference of `own` (a cable's state always is one).
    fn committed(own: &super::ElementState) -> CableCommit {
        match own {
            super::ElementState::Cable(c) => *c,
            super::ElementState::None => CableCommit {
                force: 0.0,
                elongation: 0.0,
                modulus: 0.0,
            },
        }
    }

    /// The axial force at the trial motion (N, tension positive; none while a slack cable
    /// would be compressed).
    pub fn force(
        &self,
        model: &crate::model::Model,
        at: &super::Trial,
        own: &super::ElementState,
    ) -> f64 {
        let (d0, du) = at.chord();
        let (_, e) = length_and_elongation(&d0, &du);
        basic_force(&self.props(model), &Self::committed(own), e)
    }

    /// Whether the segment may carry compression (its stay was built with `slack: false`).
    pub fn takes_compression(&self, model: &crate::model::Model) -> bool {
        !model.stays[self.stay].slack
    }
}

impl super::Element for CableSegment {
    fn kind(&self) -> &'static str {
        "cable segment"
    }

    fn nodes(&self) -> [usize; 2] {
        self.nodes
    }

    fn node_dofs(&self) -> usize {
        3
    }

    fn mass_per_length(&self, model: &crate::model::Model) -> f64 {
        let s = &model.stays[self.stay];
        s.rho * s.area
    }

    fn response(
        &self,
        model: &crate::model::Model,
        at: &super::Trial,
        own: &super::ElementState,
        f: &mut [f64; 12],
        k: Option<&mut super::LocalMatrix>,
    ) {
        let p = self.props(model);
        let c = Self::committed(own);
        let (d0, du) = at.chord();
        f[..6].copy_from_slice(&resisting_force(&p, &c, &d0, &du).0);
        if let Some(k) = k {
            k.fill(0.0);
            k.fixed_view_mut::<6, 6>(0, 0)
                .copy_from(&tangent(&p, &c, &d0, &du));
        }
    }

    /// Half of ρ·A·L0 lumped at each node (Eq. 10 of the paper).
    fn mass(&self, model: &crate::model::Model, m: &mut super::LocalMatrix) -> bool {
        let half = self.mass_per_length(model) * model.length_between(self.nodes) / 2.0;
        m.fill(0.0);
        for i in 0..6 {
            m[(i, i)] = half;
        }
        true
    }

    fn initial_state(&self, model: &crate::model::Model) -> super::ElementState {
        super::ElementState::Cable(CableCommit {
            force: model.stays[self.stay].tension,
            elongation: 0.0,
            modulus: model.initial_modulus(self.stay),
        })
    }

    fn add_prestress(&self, model: &crate::model::Model, own: &mut super::ElementState, dl: f64) {
        if let super::ElementState::Cable(c) = own {
            c.force += dl * model.stays[self.stay].tension;
        }
    }

    /// Moves the reference (elastic force and elongation) to the trial motion; the modulus
    /// stays as it is: E for MECS segments, and for a one-element stay Ernst's modulus at
    /// its initial force (see the module notes).
    fn commit(
        &self,
        model: &crate::model::Model,
        at: &super::Trial,
        own: &mut super::ElementState,
    ) {
        let c = Self::committed(own);
        let (d0, du) = at.chord();
        let (_, elongation) = length_and_elongation(&d0, &du);
        *own = super::ElementState::Cable(CableCommit {
            force: elastic_force(&self.props(model), &c, elongation),
            elongation,
            modulus: c.modulus,
        });
    }

    /// Force over E·A (a slack cable hanging slack is not strained).
    fn axial_strain(
        &self,
        model: &crate::model::Model,
        at: &super::Trial,
        own: &super::ElementState,
    ) -> f64 {
        let s = &model.stays[self.stay];
        let modulus = Self::committed(own).modulus.max(s.e * 1e-12);
        self.force(model, at, own) / (modulus * s.area)
    }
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
            elongation: 0.0,
            modulus: p.e,
        };
        // As built from (0,0,0) to (6,0,8) (L0 = 10); displaced ends.
        let d0 = [6.0, 0.0, 8.0];
        let u1 = [0.1, 0.2, -0.1];
        let u2 = [0.3, 0.1, -0.05];
        let k = tangent(&p, &c, &d0, &sub(&u2, &u1));
        let h = 1e-6;
        for j in 0..6 {
            let mut a = [u1, u2];
            a[j / 3][j % 3] += h;
            let fp = resisting_force(&p, &c, &d0, &sub(&a[1], &a[0])).0;
            a[j / 3][j % 3] -= 2.0 * h;
            let fm = resisting_force(&p, &c, &d0, &sub(&a[1], &a[0])).0;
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
            elongation: 0.0,
            modulus: p.e,
        };
        // As built (0,0,0)–(3,0,4); node 2 moved up by 1 mm.
        let d0 = [3.0, 0.0, 4.0];
        let du = [0.0, 0.0, 0.001];
        let (f, t) = resisting_force(&p, &c, &d0, &du);
        let (fr, tr) = resisting_force(&p, &c, &scale(-1.0, &d0), &scale(-1.0, &du));
        assert!((t - tr).abs() < 1e-12 * t);
        for i in 0..3 {
            assert!((f[i] - fr[3 + i]).abs() < 1e-9 * t);
        }
        // Rigid rotation Q: positions x' = Q x, so d0 and d0 + du both rotate.
        let q = exp_so3(&[0.3, 1.2, -0.4]);
        let d1 = mat_vec(&q, &add(&d0, &du));
        let (_, tq) = resisting_force(&p, &c, &d0, &sub(&d1, &d0));
        assert!((tq - t).abs() < 1e-9 * t, "{tq} vs {t}");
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
            elongation: 0.0,
            modulus: p.e,
        };
        let (f, t) = resisting_force(&p, &c, &[5.0, 0.0, 0.0], &[-0.1, 0.0, 0.0]);
        assert_eq!(t, 0.0);
        assert!(f.iter().all(|x| *x == 0.0));
    }
}
