//! 3D corotational beam-column.
//!
//! The formulation follows the corotational approach of Crisfield and of Battini & Pacoste
//! (2002): a frame `Rr` rides with the element (its first axis along the current chord,
//! the second fixed by the mean of the nodal triads' second axes), and the element's
//! deformation is measured in that frame by seven local quantities — the elongation `ū` and
//! the local end rotations `θ̄₁`, `θ̄₂`. Rigid-body motion, however large, leaves them
//! unchanged (objectivity), so the element is valid for large displacements and rotations.
//!
//! Local law: linear elasticity plus the shallow-arch term of the axial strain,
//! `e = ū + (L/30)(2θ₁² − θ₁θ₂ + 2θ₂²)` in each bending plane, which adds the beam-column
//! (P–δ inside the element) effect: the bending moments gain `N·L/30·(4θ₁ − θ₂, −θ₁ + 4θ₂)`,
//! so that Euler loads are met closely with few elements.
//!
//! Local rotations are extracted from `R̄ = Rrᵀ·R_node·R0` as `θ̄ = a·(1 + |a|²/6 + 3|a|⁴/40)`
//! with `a = axial(skew R̄) = sin φ · e`; the series is `asin` to O(φ⁷), exact enough for the
//! small local rotations of a corotational element and smooth at zero.
//!
//! The resisting force is written once, generic over the scalar; the tangent is its exact
//! Jacobian, obtained by running the same code on dual numbers (forward-mode automatic
//! differentiation) with the nodal rotations perturbed by spins, `R ← (I + S(δw))·R`.
//! This is the consistent tangent of the multiplicative rotation update; it is not symmetric
//! away from equilibrium, and the global assembly uses its symmetric part.

use super::vec3::*;
use nalgebra::{SMatrix, SVector};
use num_dual::{jacobian, DualSVec64};

/// Section and material constants of one beam, and its length as built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamProps {
    /// Axial stiffness E·A (N).
    pub ea: f64,
    /// Bending stiffness about local y, E·Iy (N·m²).
    pub eiy: f64,
    /// Bending stiffness about local z, E·Iz (N·m²).
    pub eiz: f64,
    /// Torsional stiffness G·J (N·m²).
    pub gj: f64,
    /// Length as built (m).
    pub l0: f64,
}

/// The geometry a beam is built with: end positions and the initial element frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamGeom {
    /// Node 1 position as built.
    pub x1: V3<f64>,
    /// Node 2 position as built.
    pub x2: V3<f64>,
    /// Initial element frame; its columns are the local x (along the element), y and z axes.
    pub r0: M3<f64>,
}

/// The element's current kinematic state: nodal displacements and nodal rotation matrices.
#[derive(Debug, Clone, Copy)]
pub struct BeamTrial<'a> {
    /// Displacement of node 1.
    pub u1: V3<f64>,
    /// Displacement of node 2.
    pub u2: V3<f64>,
    /// Rotation of node 1 (global, from the undeformed state).
    pub rot1: &'a M3<f64>,
    /// Rotation of node 2.
    pub rot2: &'a M3<f64>,
}

/// Local (corotated-frame) results, for recorders and checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamLocal {
    /// Axial force N (tension positive).
    pub axial: f64,
    /// Torque.
    pub torque: f64,
    /// End moments about local y at node 1 and node 2.
    pub my: [f64; 2],
    /// End moments about local z at node 1 and node 2.
    pub mz: [f64; 2],
    /// The corotated frame they are measured in (columns: local x along the current chord,
    /// y and z).
    pub frame: M3<f64>,
}

/// The initial element frame from the chord and an `up` vector: local x along the chord,
/// local z in the plane of the chord and `up`, local y = z × x. `None` if `up` is parallel
/// to the chord.
pub fn initial_frame(x1: &V3<f64>, x2: &V3<f64>, up: &V3<f64>) -> Option<M3<f64>> {
    let d = sub(x2, x1);
    let l = norm(&d);
    let e1 = scale(1.0 / l, &d);
    let upn = norm(up);
    if upn == 0.0 {
        return None;
    }
    let z = sub(up, &scale(dot(up, &e1), &e1));
    let zn = norm(&z);
    if zn < 1e-6 * upn {
        return None;
    }
    let e3 = scale(1.0 / zn, &z);
    let e2 = cross(&e3, &e1);
    Some([
        [e1[0], e2[0], e3[0]],
        [e1[1], e2[1], e3[1]],
        [e1[2], e2[2], e3[2]],
    ])
}

/// The default `up` vector: global z, or global x for a (near-)vertical member.
pub fn default_up(x1: &V3<f64>, x2: &V3<f64>) -> V3<f64> {
    let d = sub(x2, x1);
    if d[2].abs() > 0.999 * norm(&d) {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    }
}

/// Section forces at a beam's two ends from its end actions `s` (the 12 forces and moments
/// the nodes exert on the element, global axes) in the element frame `frame`: per end
/// `[N, Vy, Vz, T, My, Mz]`. They are the stress resultants that the part of the beam
/// towards node 2 exerts on the part towards node 1 (so they agree with the next element's
/// at a shared node): N tension positive, Vy and Vz along local y and z, T the torque about
/// local x (right-hand); the bending moments by the curvature they cause, My positive when
/// the beam is concave towards +z (sagging for local z up: the −z fibres in tension), Mz
/// positive when concave towards +y. At end 1 the resultants are −S₁, at end 2 +S₂, and a
/// right-hand moment about y is −My (about z, +Mz).
pub fn section_forces(s: &[f64; 12], frame: &M3<f64>) -> [[f64; 6]; 2] {
    let local = |v: &[f64]| -> V3<f64> {
        std::array::from_fn(|i| (0..3).map(|k| frame[k][i] * v[k]).sum())
    };
    std::array::from_fn(|end| {
        let sign = if end == 0 { -1.0 } else { 1.0 };
        let f = local(&s[6 * end..6 * end + 3]);
        let m = local(&s[6 * end + 3..6 * end + 6]);
        [
            sign * f[0],
            sign * f[1],
            sign * f[2],
            sign * m[0],
            -sign * m[1],
            sign * m[2],
        ]
    })
}

/// Generic resisting force: 12 components (node 1 force, node 1 moment, node 2 force,
/// node 2 moment; global axes; moments conjugate to spins) and the local results.
fn force_generic<T: Real>(
    p: &BeamProps,
    g: &BeamGeom,
    u1: V3<T>,
    u2: V3<T>,
    rn1: &M3<T>,
    rn2: &M3<T>,
) -> ([T; 12], [T; 7], [V3<T>; 3]) {
    let half = T::from(0.5);
    // Element triads at the two nodes (global).
    let rg1 = mat_mul_f(rn1, &g.r0);
    let rg2 = mat_mul_f(rn2, &g.r0);
    // Corotated frame.
    let d0 = lift::<T>(&sub(&g.x2, &g.x1));
    let du = sub(&u2, &u1);
    let x21 = add(&d0, &du);
    let ln = norm(&x21);
    let r1 = scale(ln.recip(), &x21);
    let q1 = col(&rg1, 1);
    let q2 = col(&rg2, 1);
    let q = scale(half, &add(&q1, &q2));
    let n = cross(&r1, &q);
    let r3 = scale(norm(&n).recip(), &n);
    let r2 = cross(&r3, &r1);
    let rr = [r1, r2, r3];
    // Local rotations.
    let local_rot = |rg: &M3<T>| -> (V3<T>, M3<T>, V3<T>, T, T) {
        let mut rb = [[T::from(0.0); 3]; 3];
        for (row, r) in rb.iter_mut().zip(&rr) {
            for (b, x) in row.iter_mut().enumerate() {
                *x = dot(r, &col(rg, b));
            }
        }
        let ax = [
            (rb[2][1] - rb[1][2]) * half,
            (rb[0][2] - rb[2][0]) * half,
            (rb[1][0] - rb[0][1]) * half,
        ];
        let s = dot(&ax, &ax);
        let c = T::from(1.0) + s / 6.0 + s * s * (3.0 / 40.0);
        let dc = T::from(1.0 / 6.0) + s * (3.0 / 20.0);
        (scale(c, &ax), rb, ax, c, dc)
    };
    let (th1, rb1, a1, c1, dc1) = local_rot(&rg1);
    let (th2, rb2, a2, c2, dc2) = local_rot(&rg2);
    // Local law.
    let l0 = p.l0;
    // ū = ln − l0 without cancellation: (ln² − l0²)/(ln + l0) = (2 d0·Δu + Δu·Δu)/(ln + l0).
    let ubar = (dot(&d0, &du) * 2.0 + dot(&du, &du)) / (ln + l0);
    let arch = |a: T, b: T| (a * a * 2.0 - a * b + b * b * 2.0) * (l0 / 30.0);
    let strain = ubar + arch(th1[1], th2[1]) + arch(th1[2], th2[2]);
    let axial = strain * (p.ea / l0);
    let torque = (th2[0] - th1[0]) * (p.gj / l0);
    let geo = axial * (l0 / 30.0);
    let bend = |ei: f64, a: T, b: T| -> (T, T) {
        (
            (a * 4.0 + b * 2.0) * (ei / l0) + geo * (a * 4.0 - b),
            (a * 2.0 + b * 4.0) * (ei / l0) + geo * (b * 4.0 - a),
        )
    };
    let (m1y, m2y) = bend(p.eiy, th1[1], th2[1]);
    let (m1z, m2z) = bend(p.eiz, th1[2], th2[2]);
    let mh1 = [-torque, m1y, m1z];
    let mh2 = [torque, m2y, m2z];
    // Moments conjugate to the local spins: v = Hᵀ J m̂, J = dθ̄/da, H = ½(tr R̄ I − R̄).
    let conj = |m: &V3<T>, a: &V3<T>, c: T, dc: T, rb: &M3<T>| -> V3<T> {
        let w = add(&scale(c, m), &scale(dc * dot(a, m) * 2.0, a));
        let tr = rb[0][0] + rb[1][1] + rb[2][2];
        let mut v = [T::from(0.0); 3];
        for (i, vi) in v.iter_mut().enumerate() {
            let rtw = rb[0][i] * w[0] + rb[1][i] * w[1] + rb[2][i] * w[2];
            *vi = (tr * w[i] - rtw) * half;
        }
        v
    };
    let v1 = conj(&mh1, &a1, c1, dc1, &rb1);
    let v2 = conj(&mh2, &a2, c2, dc2, &rb2);
    let vs = add(&v1, &v2);
    // Spin of the corotated frame (its local components ω₂, ω₃ from the chord, ω₁ from q).
    let qc1 = dot(&q, &r1);
    let qc2 = dot(&q, &r2);
    let eta = qc1 / qc2;
    let fx = sub(
        &scale((vs[0] * eta + vs[1]) / ln, &r3),
        &scale(vs[2] / ln, &r2),
    );
    let fn_ = scale(axial, &r1);
    let global = |v: &V3<T>| {
        add(
            &add(&scale(v[0], &r1), &scale(v[1], &r2)),
            &scale(v[2], &r3),
        )
    };
    let k = vs[0] / (qc2 * 2.0);
    let spin_term = |qi: &V3<T>| sub(&scale(k * dot(qi, &r2), &r1), &scale(k * dot(qi, &r1), &r2));
    let fw1 = sub(&global(&v1), &spin_term(&q1));
    let fw2 = sub(&global(&v2), &spin_term(&q2));
    let fu2 = add(&fn_, &fx);
    let mut f = [T::from(0.0); 12];
    for i in 0..3 {
        f[i] = -fu2[i];
        f[3 + i] = fw1[i];
        f[6 + i] = fu2[i];
        f[9 + i] = fw2[i];
    }
    (f, [axial, torque, m1y, m2y, m1z, m2z, ubar], rr)
}

/// Resisting force at a trial state (12 components, global axes) and the local results.
pub fn resisting_force(p: &BeamProps, g: &BeamGeom, t: &BeamTrial) -> ([f64; 12], BeamLocal) {
    let (f, l, [a, b, c]) = force_generic::<f64>(p, g, t.u1, t.u2, t.rot1, t.rot2);
    (
        f,
        BeamLocal {
            axial: l[0],
            torque: l[1],
            my: [l[2], l[3]],
            mz: [l[4], l[5]],
            frame: [[a[0], b[0], c[0]], [a[1], b[1], c[1]], [a[2], b[2], c[2]]],
        },
    )
}

/// Consistent tangent stiffness (12×12, generally unsymmetric) at a trial state: the exact
/// Jacobian of [`resisting_force`] with respect to nodal translations and spins.
pub fn tangent(p: &BeamProps, g: &BeamGeom, t: &BeamTrial) -> SMatrix<f64, 12, 12> {
    let x0 = SVector::<f64, 12>::zeros();
    let (_, jac) = jacobian(
        |d: SVector<DualSVec64<12>, 12>| {
            let u1 = [d[0] + t.u1[0], d[1] + t.u1[1], d[2] + t.u1[2]];
            let u2 = [d[6] + t.u2[0], d[7] + t.u2[1], d[8] + t.u2[2]];
            let rn1 = spin_first_order(&[d[3], d[4], d[5]], t.rot1);
            let rn2 = spin_first_order(&[d[9], d[10], d[11]], t.rot2);
            let (f, _, _) = force_generic(p, g, u1, u2, &rn1, &rn2);
            SVector::from(f)
        },
        &x0,
    );
    jac
}

/// Consistent mass matrix (12×12, global axes, the frame as built): translational and axial
/// inertia from the cubic and linear shape functions, rotary inertia of the cross-section
/// (ρI about local y and z) and torsional inertia ρ·Ip (Przemieniecki's matrices).
/// `mass_per_length` is ρA (kg/m), `rho_iy`, `rho_iz`, `rho_ip` are ρ·I (kg·m).
pub fn mass_matrix(
    g: &BeamGeom,
    l: f64,
    mass_per_length: f64,
    rho_iy: f64,
    rho_iz: f64,
    rho_ip: f64,
) -> SMatrix<f64, 12, 12> {
    let mut m = SMatrix::<f64, 12, 12>::zeros();
    let ml = mass_per_length * l;
    // Axial (u1, u2) and torsion (θx1, θx2): linear shape functions.
    for (a, b, c) in [(0, 6, ml), (3, 9, rho_ip * l)] {
        m[(a, a)] += c / 3.0;
        m[(b, b)] += c / 3.0;
        m[(a, b)] += c / 6.0;
        m[(b, a)] += c / 6.0;
    }
    // Bending: (v, θz) with sign +1, (w, θy) with sign −1 on the coupling terms.
    for (t1, r1, t2, r2, s, ri) in [(1, 5, 7, 11, 1.0, rho_iz), (2, 4, 8, 10, -1.0, rho_iy)] {
        let idx = [t1, r1, t2, r2];
        let c = ml / 420.0;
        let tm = [
            [156.0, 22.0 * l * s, 54.0, -13.0 * l * s],
            [22.0 * l * s, 4.0 * l * l, 13.0 * l * s, -3.0 * l * l],
            [54.0, 13.0 * l * s, 156.0, -22.0 * l * s],
            [-13.0 * l * s, -3.0 * l * l, -22.0 * l * s, 4.0 * l * l],
        ];
        let cr = ri / (30.0 * l);
        let rm = [
            [36.0, 3.0 * l * s, -36.0, 3.0 * l * s],
            [3.0 * l * s, 4.0 * l * l, -3.0 * l * s, -l * l],
            [-36.0, -3.0 * l * s, 36.0, -3.0 * l * s],
            [3.0 * l * s, -l * l, -3.0 * l * s, 4.0 * l * l],
        ];
        for i in 0..4 {
            for j in 0..4 {
                m[(idx[i], idx[j])] += c * tm[i][j] + cr * rm[i][j];
            }
        }
    }
    // To global axes: each 3-block rotates with the frame as built.
    let mut t = SMatrix::<f64, 12, 12>::zeros();
    for b in 0..4 {
        for i in 0..3 {
            for j in 0..3 {
                t[(3 * b + i, 3 * b + j)] = g.r0[i][j];
            }
        }
    }
    t * m * t.transpose()
}

/// Equivalent nodal loads of a uniform load `q` (N/m, global) along a beam of length `l`
/// with axis `e1`: `q·l/2` at each end and end moments `±(l²/12)·(e1 × q)` (the
/// consistent loads of the cubic shape functions).
pub fn uniform_load(e1: &V3<f64>, l: f64, q: &V3<f64>) -> [f64; 12] {
    let m = scale(l * l / 12.0, &cross(e1, q));
    let mut f = [0.0; 12];
    for i in 0..3 {
        f[i] = q[i] * l / 2.0;
        f[6 + i] = q[i] * l / 2.0;
        f[3 + i] = m[i];
        f[9 + i] = -m[i];
    }
    f
}

/// A corotational beam-column between two nodes, as the model stores it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Beam {
    /// End nodes.
    pub nodes: [usize; 2],
    /// Material id.
    pub material: usize,
    /// Section id.
    pub section: usize,
    /// Initial element frame (columns: local x, y, z).
    pub frame: M3<f64>,
}

impl Beam {
    fn geom(&self, at: &super::Trial) -> BeamGeom {
        BeamGeom {
            x1: at.x[0],
            x2: at.x[1],
            r0: self.frame,
        }
    }

    /// The beam's view of the trial motion of its nodes.
    fn trial<'a>(at: &super::Trial<'a>) -> BeamTrial<'a> {
        BeamTrial {
            u1: at.u[0],
            u2: at.u[1],
            rot1: at.rot[0],
            rot2: at.rot[1],
        }
    }

    /// Section forces at both ends ([`section_forces`], in the corotated frame) at the trial
    /// motion `at`, with `member` the equivalent nodal loads (element DOFs, global) of what
    /// acts between the nodes — self-weight, point loads, the element's own inertia with
    /// the opposite sign — which the resisting force carries and the ends do not.
    pub fn section_forces(
        &self,
        model: &crate::model::Model,
        at: &super::Trial,
        member: &[f64; 12],
    ) -> [[f64; 6]; 2] {
        let p = model.beam_props(
            self.material,
            self.section,
            model.length_between(self.nodes),
        );
        let g = self.geom(at);
        let t = Self::trial(at);
        let (f, local) = resisting_force(&p, &g, &t);
        let s: [f64; 12] = std::array::from_fn(|i| f[i] - member[i]);
        section_forces(&s, &local.frame)
    }
}

impl super::Element for Beam {
    fn kind(&self) -> &'static str {
        "beam"
    }

    fn nodes(&self) -> [usize; 2] {
        self.nodes
    }

    fn node_dofs(&self) -> usize {
        6
    }

    fn mass_per_length(&self, model: &crate::model::Model) -> f64 {
        let s = &model.sections[self.section];
        model.materials[self.material].rho * s.a + s.extra_mass
    }

    fn response(
        &self,
        model: &crate::model::Model,
        at: &super::Trial,
        _own: &super::ElementState,
        f: &mut [f64; 12],
        k: Option<&mut super::LocalMatrix>,
    ) {
        let l0 = model.length_between(self.nodes);
        let p = model.beam_props(self.material, self.section, l0);
        let g = self.geom(at);
        let t = Self::trial(at);
        *f = resisting_force(&p, &g, &t).0;
        if let Some(k) = k {
            let kt = tangent(&p, &g, &t);
            *k = (kt + kt.transpose()) * 0.5;
        }
    }

    fn mass(&self, model: &crate::model::Model, m: &mut super::LocalMatrix) -> bool {
        let rho = model.materials[self.material].rho;
        let s = &model.sections[self.section];
        let g = BeamGeom {
            x1: model.nodes[self.nodes[0]],
            x2: model.nodes[self.nodes[1]],
            r0: self.frame,
        };
        let l = model.length_between(self.nodes);
        // Non-structural mass adds translational inertia only.
        *m = mass_matrix(
            &g,
            l,
            self.mass_per_length(model),
            rho * s.iy,
            rho * s.iz,
            rho * s.ip,
        );
        true
    }

    /// The consistent loads of the uniform weight (end moments included).
    fn self_weight(&self, model: &crate::model::Model, g: f64, f: &mut [f64; 12]) {
        let w = self.mass_per_length(model) * g;
        let [a, b] = self.nodes;
        let l = model.length_between(self.nodes);
        let d = sub(&model.nodes[b], &model.nodes[a]);
        let e1 = [d[0] / l, d[1] / l, d[2] / l];
        *f = uniform_load(&e1, l, &[0.0, 0.0, -w]);
    }

    /// The stretch of the chord (current length over length as built, minus one).
    fn axial_strain(
        &self,
        model: &crate::model::Model,
        at: &super::Trial,
        _own: &super::ElementState,
    ) -> f64 {
        let (d0, du) = at.chord();
        super::cable::length_and_elongation(&d0, &du).1 / model.length_between(self.nodes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn props() -> BeamProps {
        BeamProps {
            ea: 2.0e9,
            eiy: 3.0e7,
            eiz: 5.0e7,
            gj: 1.5e7,
            l0: 0.0,
        }
    }

    fn setup() -> (BeamProps, BeamGeom) {
        let x1 = [0.3, -0.2, 0.1];
        let x2 = [2.1, 0.9, 0.6];
        let mut p = props();
        p.l0 = norm(&sub(&x2, &x1));
        let r0 = initial_frame(&x1, &x2, &[0.0, 0.0, 1.0]).unwrap();
        (p, BeamGeom { x1, x2, r0 })
    }

    /// A deterministic pseudo-random sequence in [-1, 1] (no RNG crate needed for tests).
    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    fn trial_state(seed: &mut u64) -> (V3<f64>, V3<f64>, M3<f64>, M3<f64>) {
        let mut v = || lcg(seed);
        let u1 = [0.05 * v(), 0.05 * v(), 0.05 * v()];
        let u2 = [0.05 * v(), 0.05 * v(), 0.05 * v()];
        // A large common rotation plus small relative ones.
        let big = [0.8 * v(), 0.8 * v(), 0.8 * v()];
        let r1 = mat_mul(&exp_so3(&[0.1 * v(), 0.1 * v(), 0.1 * v()]), &exp_so3(&big));
        let r2 = mat_mul(&exp_so3(&[0.1 * v(), 0.1 * v(), 0.1 * v()]), &exp_so3(&big));
        (u1, u2, r1, r2)
    }

    /// Requirement: the beam tangent is the derivative of its resisting force (central
    /// differences with spin perturbations, relative error ≤ 1e-5) at random trial states.
    #[test]
    fn tangent_matches_central_differences() {
        let (p, g) = setup();
        let mut seed = 7;
        for _ in 0..5 {
            let (u1, u2, r1, r2) = trial_state(&mut seed);
            let t = BeamTrial {
                u1,
                u2,
                rot1: &r1,
                rot2: &r2,
            };
            let k = tangent(&p, &g, &t);
            let h = 1e-7;
            let mut kn = SMatrix::<f64, 12, 12>::zeros();
            for j in 0..12 {
                let eval = |s: f64| {
                    let (mut a1, mut a2, mut b1, mut b2) = (u1, u2, r1, r2);
                    let mut w = [0.0; 3];
                    match j {
                        0..=2 => a1[j] += s,
                        3..=5 => {
                            w[j - 3] = s;
                            b1 = mat_mul(&exp_so3(&w), &r1);
                        }
                        6..=8 => a2[j - 6] += s,
                        _ => {
                            w[j - 9] = s;
                            b2 = mat_mul(&exp_so3(&w), &r2);
                        }
                    }
                    let t = BeamTrial {
                        u1: a1,
                        u2: a2,
                        rot1: &b1,
                        rot2: &b2,
                    };
                    resisting_force(&p, &g, &t).0
                };
                let fp = eval(h);
                let fm = eval(-h);
                for i in 0..12 {
                    kn[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
                }
            }
            let err = (k - kn).norm() / k.norm();
            assert!(err < 1e-5, "relative tangent error {err}");
        }
    }

    /// Requirement: a rigid-body motion (translation plus a large rotation) of a stressed
    /// element leaves its local forces unchanged and rotates its global forces with it.
    #[test]
    fn rigid_body_rotation_gives_no_spurious_force() {
        let (p, g) = setup();
        let mut seed = 11;
        let (u1, u2, r1, r2) = trial_state(&mut seed);
        let t = BeamTrial {
            u1,
            u2,
            rot1: &r1,
            rot2: &r2,
        };
        let (f, loc) = resisting_force(&p, &g, &t);
        let q = exp_so3(&[1.1, -0.7, 2.3]);
        let c = [4.0, -3.0, 2.0];
        // New positions: x' = Q x + c; displacements follow.
        let moved = |x0: &V3<f64>, u: &V3<f64>| {
            let x = add(x0, u);
            sub(&add(&mat_vec(&q, &x), &c), x0)
        };
        let (q1, q2) = (mat_mul(&q, &r1), mat_mul(&q, &r2));
        let t2 = BeamTrial {
            u1: moved(&g.x1, &u1),
            u2: moved(&g.x2, &u2),
            rot1: &q1,
            rot2: &q2,
        };
        let (f2, loc2) = resisting_force(&p, &g, &t2);
        let scale_f = f.iter().map(|x| x.abs()).fold(0.0, f64::max);
        assert!(scale_f > 1e3, "the trial state should be stressed");
        for (a, b) in [
            (loc.axial, loc2.axial),
            (loc.torque, loc2.torque),
            (loc.my[0], loc2.my[0]),
            (loc.mz[1], loc2.mz[1]),
        ] {
            assert!((a - b).abs() <= 1e-9 * scale_f, "{a} vs {b}");
        }
        for b in 0..4 {
            let v = [f[3 * b], f[3 * b + 1], f[3 * b + 2]];
            let rv = mat_vec(&q, &v);
            for i in 0..3 {
                assert!((rv[i] - f2[3 * b + i]).abs() <= 1e-8 * scale_f);
            }
        }
    }

    /// Requirement: reversing the node order changes nothing (forces and mass).
    #[test]
    fn reversing_node_order_changes_nothing() {
        let (p, g) = setup();
        let mut seed = 5;
        let (u1, u2, r1, r2) = trial_state(&mut seed);
        let t = BeamTrial {
            u1,
            u2,
            rot1: &r1,
            rot2: &r2,
        };
        let (f, _) = resisting_force(&p, &g, &t);
        // Reversed element: same up vector, so its local y and z axes flip sign with x.
        let r0r = initial_frame(&g.x2, &g.x1, &[0.0, 0.0, 1.0]).unwrap();
        let gr = BeamGeom {
            x1: g.x2,
            x2: g.x1,
            r0: r0r,
        };
        let tr = BeamTrial {
            u1: u2,
            u2: u1,
            rot1: &r2,
            rot2: &r1,
        };
        let (fr, _) = resisting_force(&p, &gr, &tr);
        let sc = f.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for i in 0..6 {
            assert!((f[i] - fr[6 + i]).abs() < 1e-7 * sc, "dof {i}");
            assert!((f[6 + i] - fr[i]).abs() < 1e-7 * sc, "dof {}", 6 + i);
        }
        let m = mass_matrix(&g, p.l0, 100.0, 2.0, 3.0, 5.0);
        let mr = mass_matrix(&gr, p.l0, 100.0, 2.0, 3.0, 5.0);
        let perm = |i: usize| (i + 6) % 12;
        for i in 0..12 {
            for j in 0..12 {
                assert!((m[(i, j)] - mr[(perm(i), perm(j))]).abs() < 1e-9 * m.norm());
            }
        }
    }

    /// Requirement: the consistent mass moves a rigid translation with the element's mass.
    #[test]
    fn mass_matrix_carries_the_element_mass() {
        let (p, g) = setup();
        let m = mass_matrix(&g, p.l0, 120.0, 1.0, 2.0, 3.0);
        let mut ux = SVector::<f64, 12>::zeros();
        ux[0] = 1.0;
        ux[6] = 1.0;
        let f = m * ux;
        let fx = f[0] + f[6];
        let fy = f[1] + f[7];
        let fz = f[2] + f[8];
        let expect = 120.0 * p.l0;
        assert!((fx - expect).abs() < 1e-9 * expect, "{fx} vs {expect}");
        assert!(fy.abs() < 1e-9 * expect && fz.abs() < 1e-9 * expect);
    }
}
