//! One railway vehicle of the paper's 31-DOF type: a car body and two bogies with 5 DOFs
//! each (sway y, bounce z, roll, pitch, yaw) and four wheelsets with 4 DOFs each (y, z,
//! roll, yaw), joined by linear primary and secondary springs and dampers in three
//! directions on each side.
//!
//! DOF order: body 0..5, front bogie 5..10, rear bogie 10..15, wheelsets 1..4 (front to
//! rear) 15..31; within a body `[y, z, roll, pitch, yaw]`, within a wheelset
//! `[y, z, roll, yaw]`. Displacements are measured from the static position of each body's
//! centre of gravity; rotations are small (roll about +x, pitch about +y, yaw about +z).
//!
//! The vehicle has no longitudinal DOFs (as in Zhai's model), so a longitudinal spring
//! is deformed by yaw only: `Δx = −ψ·d_y` for an attachment `d_y` to the side of the
//! centre. (Letting pitch times the attachment height deform it too would be equivalent to
//! holding the bodies longitudinally, which the couplers and the wheels do not do.)

use super::wedge::WedgeParams;
use crate::{Error, Result};
use nalgebra::{DMatrix, SMatrix};

/// Number of DOFs of one vehicle.
pub const NDOF: usize = 31;
/// Number of wheelsets of one vehicle.
pub const NWS: usize = 4;
/// Standard gravity, m/s².
pub const GRAVITY: f64 = 9.81;

/// The parameters of a vehicle, all SI. Suspension values are per side (per axle box for
/// the primary, per bogie side for the secondary), as in Zhai's and VTCM's notation.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VehicleParams {
    /// Car-body mass, kg.
    pub mc: f64,
    /// Car-body roll inertia, kg m².
    pub jcx: f64,
    /// Car-body pitch inertia, kg m².
    pub jcy: f64,
    /// Car-body yaw inertia, kg m².
    pub jcz: f64,
    /// Bogie mass, kg.
    pub mt: f64,
    /// Bogie roll inertia, kg m².
    pub jtx: f64,
    /// Bogie pitch inertia, kg m².
    pub jty: f64,
    /// Bogie yaw inertia, kg m².
    pub jtz: f64,
    /// Wheelset mass, kg.
    pub mw: f64,
    /// Wheelset roll inertia, kg m².
    pub jwx: f64,
    /// Wheelset yaw inertia, kg m².
    pub jwz: f64,
    /// Primary spring stiffness per axle box: longitudinal, lateral, vertical, N/m.
    pub kp: [f64; 3],
    /// Primary damping per axle box: longitudinal, lateral, vertical, N s/m.
    pub cp: [f64; 3],
    /// Secondary spring stiffness per bogie side: longitudinal, lateral, vertical, N/m.
    pub ks: [f64; 3],
    /// Secondary damping per bogie side: longitudinal, lateral, vertical, N s/m.
    pub cs: [f64; 3],
    /// Half distance between bogie centres, m.
    pub lc: f64,
    /// Half wheelbase of a bogie, m.
    pub lt: f64,
    /// Half lateral span of the primary suspension, m.
    pub dw: f64,
    /// Half lateral span of the secondary suspension, m.
    pub ds: f64,
    /// Height of the car-body CG above the secondary suspension, m.
    pub hcb: f64,
    /// Height of the secondary suspension above the bogie CG, m (negative: below).
    pub hbt: f64,
    /// Height of the bogie CG above the wheelset centre (the primary acts at wheelset-centre
    /// height), m.
    pub htw: f64,
    /// Nominal wheel rolling radius, m.
    pub r0: f64,
    /// Half distance between the nominal contact (tape) circles, m.
    pub b0: f64,
    /// Length over couplers, m.
    pub length: f64,
    /// Share of the primary's vertical stiffness that resists the twist of a bogie's four
    /// axle boxes: 1 for a rigid bogie frame (the paper's vehicle), near 0 for a three-piece
    /// bogie whose two side frames pitch independently and so follow a track twist.
    #[serde(default = "rigid_frame")]
    pub primary_twist: f64,
    /// Friction wedges at every secondary suspension point (a three-piece freight bogie),
    /// or none (a bogie with viscous secondary dampers only).
    #[serde(default)]
    pub wedge: Option<WedgeParams>,
}

fn rigid_frame() -> f64 {
    1.0
}

/// One secondary suspension point: which bogie it joins to the car body, and the rows y, z
/// of the car-body and bogie point Jacobians there (where the friction wedges act).
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub struct SecondaryPoint {
    /// Bogie (1 front, 2 rear).
    pub bogie: usize,
    /// Car-body point Jacobian, rows y and z, columns the body's five DOFs.
    pub body: SMatrix<f64, 2, 5>,
    /// Bogie point Jacobian, rows y and z.
    pub frame: SMatrix<f64, 2, 5>,
}

/// A body's point Jacobian: rows x, y, z of the displacement of a point at offset
/// `(dx, dy, dz)` from the CG, columns the body's DOFs. Small rotations θ = (φ, β, ψ):
/// u = t + θ × d; the x row keeps only the yaw term (see the module note).
fn body_point(dx: f64, dy: f64, dz: f64) -> SMatrix<f64, 3, 5> {
    // columns: y, z, roll φ, pitch β, yaw ψ
    SMatrix::<f64, 3, 5>::from_row_slice(&[
        0.0, 0.0, 0.0, 0.0, -dy, // x: −ψ dy
        1.0, 0.0, -dz, 0.0, dx, // y: ψ dx − φ dz
        0.0, 1.0, dy, -dx, 0.0, // z: φ dy − β dx
    ])
}

/// The same for a wheelset (columns y, z, roll, yaw), attachment at centre height.
fn wheelset_point(dy: f64) -> SMatrix<f64, 3, 4> {
    SMatrix::<f64, 3, 4>::from_row_slice(&[
        0.0, 0.0, 0.0, -dy, //
        1.0, 0.0, 0.0, 0.0, //
        0.0, 1.0, dy, 0.0,
    ])
}

/// The assembled linear vehicle: diagonal mass, damping and stiffness matrices.
#[derive(Debug, Clone)]
pub struct VehicleMatrices {
    /// Mass (diagonal: every DOF is a CG translation or a rotation about principal axes).
    pub m: [f64; NDOF],
    /// Damping.
    pub c: SMatrix<f64, NDOF, NDOF>,
    /// Stiffness.
    pub k: SMatrix<f64, NDOF, NDOF>,
}

/// First DOF of body `b` (0 car body, 1 front bogie, 2 rear bogie).
pub fn body_dof(b: usize) -> usize {
    5 * b
}

/// First DOF of wheelset `w` (0..4, front to rear).
pub fn wheelset_dof(w: usize) -> usize {
    15 + 4 * w
}

/// Longitudinal offset of wheelset `w` from the vehicle centre (+ towards the front).
pub fn wheelset_x(p: &VehicleParams, w: usize) -> f64 {
    let bogie = if w < 2 { p.lc } else { -p.lc };
    bogie + wheelset_x_in_bogie(p, w)
}

/// Longitudinal offset of wheelset `w` from its bogie's centre (+ towards the front).
fn wheelset_x_in_bogie(p: &VehicleParams, w: usize) -> f64 {
    if w.is_multiple_of(2) {
        p.lt
    } else {
        -p.lt
    }
}

impl VehicleParams {
    /// Check that every parameter is physical; the message names the offending one.
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("mc", self.mc),
            ("jcx", self.jcx),
            ("jcy", self.jcy),
            ("jcz", self.jcz),
            ("mt", self.mt),
            ("jtx", self.jtx),
            ("jty", self.jty),
            ("jtz", self.jtz),
            ("mw", self.mw),
            ("jwx", self.jwx),
            ("jwz", self.jwz),
            ("lc", self.lc),
            ("lt", self.lt),
            ("dw", self.dw),
            ("ds", self.ds),
            ("r0", self.r0),
            ("b0", self.b0),
            ("length", self.length),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::input(format!(
                    "vehicle: '{name}' must be > 0, got {v}"
                )));
            }
        }
        let dirs = ["x", "y", "z"];
        for (name, arr) in [
            ("kp", self.kp),
            ("cp", self.cp),
            ("ks", self.ks),
            ("cs", self.cs),
        ] {
            for (d, v) in dirs.iter().zip(arr) {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(Error::input(format!(
                        "vehicle: '{name}{d}' must be >= 0, got {v}"
                    )));
                }
            }
        }
        for (name, v) in [("hcb", self.hcb), ("hbt", self.hbt), ("htw", self.htw)] {
            if !v.is_finite() {
                return Err(Error::input(format!(
                    "vehicle: '{name}' must be finite, got {v}"
                )));
            }
        }
        if !(0.0..=1.0).contains(&self.primary_twist) {
            return Err(Error::input(format!(
                "vehicle: 'primary_twist' must be in [0, 1], got {}",
                self.primary_twist
            )));
        }
        if let Some(w) = &self.wedge {
            w.validate("vehicle")?;
            if w.kw > self.ks[2] {
                return Err(Error::input(format!(
                    "vehicle: the wedge springs (kw = {}) are part of the spring nest and \
                     cannot be stiffer than it (ksz = {})",
                    w.kw, self.ks[2]
                )));
            }
        }
        if self.lt >= self.lc {
            return Err(Error::input(format!(
                "vehicle: half wheelbase lt = {} must be smaller than half bogie spacing lc = {}",
                self.lt, self.lc
            )));
        }
        if 2.0 * (self.lc + self.lt) >= self.length {
            return Err(Error::input(format!(
                "vehicle: the axles span {} m, more than the length over couplers {} m",
                2.0 * (self.lc + self.lt),
                self.length
            )));
        }
        Ok(())
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.mc + 2.0 * self.mt + NWS as f64 * self.mw
    }

    /// Vertical inertia force Σ m a_z of the car body, bogies and wheelsets for the
    /// accelerations `a` (31 DOFs): with the weight, what the wheels must carry.
    pub fn vertical_inertia(&self, a: &nalgebra::SVector<f64, NDOF>) -> f64 {
        let bogies = a[body_dof(1) + 1] + a[body_dof(2) + 1];
        let wheelsets: f64 = (0..NWS).map(|w| a[wheelset_dof(w) + 1]).sum();
        self.mc * a[body_dof(0) + 1] + self.mt * bogies + self.mw * wheelsets
    }

    /// Assemble M, C, K. Each spring–damper joins a point of one body to a point of
    /// another; its contribution is `Σ_d k_d (J_a,d − J_b,d)ᵀ (J_a,d − J_b,d)` over the
    /// three directions d, with J the point Jacobians above.
    pub fn matrices(&self) -> VehicleMatrices {
        let mut m = [0.0; NDOF];
        m[0..5].copy_from_slice(&[self.mc, self.mc, self.jcx, self.jcy, self.jcz]);
        for b in 1..3 {
            let i = body_dof(b);
            m[i..i + 5].copy_from_slice(&[self.mt, self.mt, self.jtx, self.jty, self.jtz]);
        }
        for w in 0..NWS {
            let i = wheelset_dof(w);
            m[i..i + 4].copy_from_slice(&[self.mw, self.mw, self.jwx, self.jwz]);
        }
        let mut k = SMatrix::<f64, NDOF, NDOF>::zeros();
        let mut c = SMatrix::<f64, NDOF, NDOF>::zeros();
        let mut add = |ja: &[(usize, SMatrix<f64, 3, 1>)], kk: [f64; 3], cc: [f64; 3]| {
            for d in 0..3 {
                for &(ia, ref ca) in ja {
                    for &(ib, ref cb) in ja {
                        k[(ia, ib)] += kk[d] * ca[d] * cb[d];
                        c[(ia, ib)] += cc[d] * ca[d] * cb[d];
                    }
                }
            }
        };
        // Secondary: body point (±lc, ±ds, −hcb) to bogie point (0, ±ds, hbt).
        for (b, xb, y) in self.secondary_layout() {
            let jc = body_point(xb, y, -self.hcb);
            let jt = body_point(0.0, y, self.hbt);
            let mut cols = Vec::with_capacity(10);
            for q in 0..5 {
                cols.push((body_dof(0) + q, jc.column(q).into_owned()));
                cols.push((body_dof(b) + q, -jt.column(q).into_owned()));
            }
            add(&cols, self.ks, self.cs);
        }
        // Primary: bogie point (±lt, ±dw, −htw) to wheelset point (0, ±dw, 0).
        for w in 0..NWS {
            let b = 1 + w / 2;
            let xw = wheelset_x_in_bogie(self, w);
            for side in [1.0, -1.0] {
                let y = side * self.dw;
                let jt = body_point(xw, y, -self.htw);
                let jw = wheelset_point(y);
                let mut cols = Vec::with_capacity(9);
                for q in 0..5 {
                    cols.push((body_dof(b) + q, jt.column(q).into_owned()));
                }
                for q in 0..4 {
                    cols.push((wheelset_dof(w) + q, -jw.column(q).into_owned()));
                }
                add(&cols, self.kp, self.cp);
            }
        }
        // Side frames that pitch independently (a three-piece bogie): the primary's vertical
        // springs of a bogie do not resist the twist pattern of its four axle boxes (front
        // left and rear right down, the other two up), which the side frames follow freely;
        // only the share `primary_twist` of it is kept. With A the box deflections' rows
        // (δ = A q) and t = [1, −1, −1, 1], this takes (1 − τ) kpz/4 (Aᵀt)(Aᵀt)ᵀ off the
        // primary's kpz AᵀA (and likewise for cpz).
        if self.primary_twist < 1.0 {
            let mut g = [0.0; NDOF];
            for b in 1..3 {
                g.fill(0.0);
                for (w, ws) in [(2 * (b - 1), 1.0), (2 * (b - 1) + 1, -1.0f64)] {
                    let xw = wheelset_x_in_bogie(self, w);
                    for side in [1.0, -1.0] {
                        let t = ws * side;
                        let y = side * self.dw;
                        let jt = body_point(xw, y, -self.htw);
                        let jw = wheelset_point(y);
                        for q in 0..5 {
                            g[body_dof(b) + q] += t * jt[(2, q)];
                        }
                        for q in 0..4 {
                            g[wheelset_dof(w) + q] -= t * jw[(2, q)];
                        }
                    }
                }
                let share = (1.0 - self.primary_twist) / 4.0;
                for i in 0..NDOF {
                    for j in 0..NDOF {
                        k[(i, j)] -= share * self.kp[2] * g[i] * g[j];
                        c[(i, j)] -= share * self.cp[2] * g[i] * g[j];
                    }
                }
            }
        }
        VehicleMatrices { m, c, k }
    }

    /// Bogie, longitudinal and lateral position of the four secondary suspension points
    /// (front bogie left, right, rear bogie left, right).
    fn secondary_layout(&self) -> [(usize, f64, f64); 4] {
        [
            (1, self.lc, self.ds),
            (1, self.lc, -self.ds),
            (2, -self.lc, self.ds),
            (2, -self.lc, -self.ds),
        ]
    }

    /// The four secondary suspension points with their point Jacobians (rows y, z): car
    /// body at (±lc, ±ds, −hcb) from its CG, bogie at (0, ±ds, hbt) from its CG.
    pub fn secondary_points(&self) -> [SecondaryPoint; 4] {
        self.secondary_layout()
            .map(|(bogie, xb, y)| SecondaryPoint {
                bogie,
                body: body_point(xb, y, -self.hcb).fixed_rows::<2>(1).into_owned(),
                frame: body_point(0.0, y, self.hbt).fixed_rows::<2>(1).into_owned(),
            })
    }

    /// Gravity load vector (−m g on every bounce DOF).
    pub fn gravity(&self) -> [f64; NDOF] {
        let mm = self.matrices().m;
        let mut f = [0.0; NDOF];
        for b in 0..3 {
            f[body_dof(b) + 1] = -mm[body_dof(b) + 1] * GRAVITY;
        }
        for w in 0..NWS {
            f[wheelset_dof(w) + 1] = -self.mw * GRAVITY;
        }
        f
    }

    /// Static wheel loads `[[left, right]; 4]` (N, front wheelset first) on a rigid track
    /// with the wheelsets held: solve the body and bogie DOFs under gravity, then the
    /// support reaction of each wheelset (vertical force and roll moment) is split between
    /// its wheels at ±b0.
    pub fn static_wheel_loads(&self) -> Result<[[f64; 2]; NWS]> {
        let mats = self.matrices();
        let f = self.gravity();
        let kff = mats.k.fixed_view::<15, 15>(0, 0).into_owned();
        let chol = kff.cholesky().ok_or_else(|| {
            Error::input(
                "vehicle: the car body and bogies are not held by the suspension (a stiffness \
                 that holds some motion is zero), so no static position exists",
            )
        })?;
        let ff = SMatrix::<f64, 15, 1>::from_column_slice(&f[0..15]);
        let uf = chol.solve(&ff);
        let ksf = mats.k.fixed_view::<16, 15>(15, 0).into_owned();
        let spring = ksf * uf; // K_sf u_f: forces the wheelsets need to hold the suspension
        let mut loads = [[0.0; 2]; NWS];
        for (w, load) in loads.iter_mut().enumerate() {
            let i = 4 * w;
            // support force S = K_sf u_f − F_s (equilibrium of the held wheelset)
            let fz = spring[i + 1] - f[wheelset_dof(w) + 1];
            let mx = spring[i + 2] - f[wheelset_dof(w) + 2];
            *load = [
                fz / 2.0 + mx / (2.0 * self.b0),
                fz / 2.0 - mx / (2.0 * self.b0),
            ];
        }
        Ok(loads)
    }

    /// Natural frequencies (Hz, ascending) of the car body and bogies with the wheelsets
    /// held, each labelled by its dominant motion (e.g. "body bounce", "bogie yaw").
    /// `locked`: with the friction wedges stuck, so that the spring nests are rigid
    /// laterally and vertically (a penalty stiffness 10⁴ times the stiffest spring) and the
    /// car body rides on the primary suspension; otherwise the wedges slide freely and only
    /// the springs act.
    pub fn frequencies(&self, locked: bool) -> Result<Vec<(f64, String)>> {
        let mut mats = self.matrices();
        if locked && self.wedge.is_none() {
            return Err(Error::input(
                "vehicle: frequencies with the wedges locked: this vehicle has no friction wedges",
            ));
        }
        if locked {
            let stiffest = self.kp.iter().chain(&self.ks).cloned().fold(0.0, f64::max);
            let pen = 1.0e4 * stiffest;
            for sp in self.secondary_points() {
                for d in 0..2 {
                    let mut row = [(0usize, 0.0f64); 10];
                    for q in 0..5 {
                        row[q] = (body_dof(0) + q, sp.body[(d, q)]);
                        row[5 + q] = (body_dof(sp.bogie) + q, -sp.frame[(d, q)]);
                    }
                    for &(i, a) in &row {
                        for &(j, b) in &row {
                            mats.k[(i, j)] += pen * a * b;
                        }
                    }
                }
            }
        }
        let n = 15;
        let mut a = DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] = mats.k[(i, j)] / (mats.m[i] * mats.m[j]).sqrt();
            }
        }
        let eig = a.symmetric_eigen();
        let names = ["sway", "bounce", "roll", "pitch", "yaw"];
        let mut out = Vec::with_capacity(n);
        for (j, &lam) in eig.eigenvalues.iter().enumerate() {
            if lam <= 0.0 {
                return Err(Error::input(
                    "vehicle: a car-body or bogie motion is not held by the suspension \
                     (zero stiffness), so it has no natural frequency",
                ));
            }
            // mode shape in mass-normalised coordinates: the energy share of DOF i is v_i².
            let v = eig.eigenvectors.column(j);
            let mut share = [0.0; 10]; // body 5 motions, bogies (both) 5 motions
            for i in 0..n {
                let slot = if i < 5 { i } else { 5 + (i % 5) };
                share[slot] += v[i] * v[i];
            }
            let (best, _) =
                share.iter().enumerate().fold(
                    (0, -1.0),
                    |acc, (i, &s)| if s > acc.1 { (i, s) } else { acc },
                );
            let label = if best < 5 {
                format!("body {}", names[best])
            } else {
                format!("bogie {}", names[best - 5])
            };
            out.push((lam.sqrt() / (2.0 * std::f64::consts::PI), label));
        }
        out.sort_by(|x, y| x.0.total_cmp(&y.0));
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A vehicle made of round numbers for the unit tests.
    pub fn test_vehicle() -> VehicleParams {
        VehicleParams {
            mc: 40000.0,
            jcx: 1.0e5,
            jcy: 2.0e6,
            jcz: 2.0e6,
            mt: 3000.0,
            jtx: 2000.0,
            jty: 3000.0,
            jtz: 3000.0,
            mw: 1500.0,
            jwx: 900.0,
            jwz: 900.0,
            kp: [1.0e7, 5.0e6, 1.0e6],
            cp: [0.0, 0.0, 1.0e4],
            ks: [2.0e5, 2.0e5, 4.0e5],
            cs: [0.0, 5.0e4, 5.0e4],
            lc: 9.0,
            lt: 1.25,
            dw: 1.0,
            ds: 1.0,
            hcb: 1.4,
            hbt: -0.1,
            htw: 0.15,
            r0: 0.45,
            b0: 0.7465,
            length: 25.0,
            primary_twist: 1.0,
            wedge: None,
        }
    }

    #[test]
    fn stiffness_is_symmetric_and_holds_rigid_translation_free_of_force() {
        let m = test_vehicle().matrices();
        assert!((m.k - m.k.transpose()).abs().max() < 1e-6);
        // A rigid vertical translation of the whole vehicle stretches no spring.
        let mut u = SMatrix::<f64, NDOF, 1>::zeros();
        for b in 0..3 {
            u[body_dof(b) + 1] = 1.0;
        }
        for w in 0..NWS {
            u[wheelset_dof(w) + 1] = 1.0;
        }
        assert!((m.k * u).abs().max() < 1e-6);
    }
}
