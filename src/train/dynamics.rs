//! One vehicle integrated in time by Newmark-beta (average acceleration), with the
//! wheel–rail contact forces evaluated from the rail state under each wheel.
//!
//! The step protocol serves both the rigid track and the coupled train–bridge loop:
//! [`VehicleDynamics::trial`] advances a trial state from the committed one for given rail
//! states at the end of the step (it may be called repeatedly within a step, each call
//! starting again from the committed state) and leaves the wheel–rail forces in
//! [`VehicleDynamics::contacts`]; [`VehicleDynamics::commit`] accepts the trial state.
//! Nothing is allocated per step.

use super::vehicle::{body_dof, wheelset_dof, SecondaryPoint, VehicleParams, NDOF, NWS};
use super::wedge::WedgeParams;
use crate::contact::{ContactModel, RailState, WheelContact};
use crate::{Error, Result};
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;
use std::sync::Arc;

type Mat = SMatrix<f64, NDOF, NDOF>;
type Vec31 = SVector<f64, NDOF>;

/// Newmark average-acceleration constants (β = 1/4, γ = 1/2: unconditionally stable, no
/// numerical damping).
const BETA: f64 = 0.25;
const GAMMA: f64 = 0.5;

/// Number of wheels of a vehicle (left and right of each wheelset).
pub const NWHEELS: usize = 2 * NWS;

/// A vehicle in motion: matrices, committed and trial states, contact forces.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct VehicleDynamics {
    /// The vehicle.
    pub params: VehicleParams,
    contact: Arc<ContactModel>,
    m: Vec31,
    c: Mat,
    k: Mat,
    gravity: Vec31,
    /// The friction wedges and the secondary points they act at (a three-piece bogie).
    wedge: Option<(WedgeParams, [SecondaryPoint; 4])>,
    /// Effective matrix of the last [`Self::factor_at`] without the wedges' tangent (its
    /// costly part, the contact tangent, is kept while the wedges' part is renewed).
    base: Mat,
    /// LU factors of the iteration matrix (the base plus the wedges' tangent).
    lu: nalgebra::LU<f64, nalgebra::Const<NDOF>, nalgebra::Const<NDOF>>,
    dt: f64,
    speed: f64,
    /// Committed displacement, velocity, acceleration (from the undeformed, just-touching
    /// position).
    pub u: Vec31,
    /// Committed velocity.
    pub v: Vec31,
    /// Committed acceleration.
    pub a: Vec31,
    /// Trial displacement.
    pub ut: Vec31,
    /// Trial velocity.
    pub vt: Vec31,
    /// Trial acceleration.
    pub at: Vec31,
    /// Wheel–rail contacts of the trial state, wheels ordered (wheelset 0 left, right,
    /// wheelset 1 left, …).
    pub contacts: [WheelContact; NWHEELS],
    committed_contacts: [WheelContact; NWHEELS],
    committed_rails: [RailState; NWHEELS],
    trial_rails: [RailState; NWHEELS],
    /// Newton iterations of the last trial.
    pub iterations: usize,
    /// How many times the iteration matrix was rebuilt because Newton converged slowly.
    pub refactors: usize,
    /// How many steps had to be split into sub-steps.
    pub substeps: usize,
    /// Sub-steps the trials of the current step use (1: the whole step). Once a trial has
    /// had to split the step, the later trials of the same step (the coupling's
    /// iterations) split it as finely from the start: a train whose response switched
    /// between a whole step and sub-steps from one iteration to the next would answer the
    /// same rail motion with forces that differ by the integration error, and the
    /// coupling could not converge.
    split: usize,
    /// A whole-step trial of the current step has converged: the next trial starts from it.
    warm: bool,
}

/// A Newton correction below this is converged (m or rad): 0.1 nm against contact
/// compressions of about 0.1 mm, so that the wheel forces balance the train's weight and
/// inertia to about 1e-7.
const TOL: f64 = 1.0e-10;
const MAX_ITER: usize = 60;
/// After this many iterations, rebuild the iteration matrix at the current state at every
/// iteration (full Newton) until it converges.
const REFACTOR_AFTER: usize = 12;
/// Every this many iterations, renew the wedges' part of the iteration matrix.
const WEDGE_REFRESH: usize = 3;

impl VehicleDynamics {
    /// Set up `params` running at `speed` (m/s, > 0) with step `dt` on the contact model,
    /// in static equilibrium on the rails `rails` (one state per wheel).
    pub fn new(
        params: VehicleParams,
        contact: Arc<ContactModel>,
        speed: f64,
        dt: f64,
        rails: &[RailState; NWHEELS],
    ) -> Result<Self> {
        params.validate()?;
        if !(speed >= 0.0 && speed.is_finite()) {
            return Err(Error::input(format!(
                "run: speed must be >= 0 m/s, got {speed}"
            )));
        }
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(Error::input(format!("run: dt must be > 0 s, got {dt}")));
        }
        let mats = params.matrices();
        let m = Vec31::from_column_slice(&mats.m);
        let gravity = Vec31::from_column_slice(&params.gravity());
        let wedge = params.wedge.map(|w| (w, params.secondary_points()));
        let mut d = VehicleDynamics {
            params,
            contact,
            m,
            c: mats.c,
            k: mats.k,
            gravity,
            wedge,
            base: Mat::zeros(),
            lu: Mat::identity().lu(),
            dt,
            speed,
            u: Vec31::zeros(),
            v: Vec31::zeros(),
            a: Vec31::zeros(),
            ut: Vec31::zeros(),
            vt: Vec31::zeros(),
            at: Vec31::zeros(),
            contacts: [WheelContact::default(); NWHEELS],
            committed_contacts: [WheelContact::default(); NWHEELS],
            committed_rails: *rails,
            trial_rails: *rails,
            iterations: 0,
            refactors: 0,
            substeps: 0,
            split: 1,
            warm: false,
        };
        d.equilibrate(rails)?;
        let (u, v) = (d.u, d.v);
        d.factor_at(&u, &v, rails)?;
        Ok(d)
    }

    /// Put the vehicle at rest (rolling at its speed) in static equilibrium on `rails`, as
    /// the committed state: a train standing on a track that has deflected under it.
    pub fn rest_on(&mut self, rails: &[RailState; NWHEELS]) -> Result<()> {
        self.v = Vec31::zeros();
        self.vt = self.v;
        self.equilibrate(rails)?;
        self.committed_rails = *rails;
        self.trial_rails = *rails;
        let (u, v) = (self.u, self.v);
        self.factor_at(&u, &v, rails)
    }

    /// Time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Have the next contact evaluation scan every wheel's trace line for valleys (at a
    /// step's converged state: its Newton iterates move the wheels by micrometres and follow
    /// the valleys known).
    fn rescan_contacts(&mut self) {
        for c in &mut self.contacts {
            c.rescan = true;
        }
    }

    /// Wheel–rail generalized forces of state (u, v) into `f` (only wheelset DOFs).
    fn contact_forces(
        &mut self,
        u: &Vec31,
        v: &Vec31,
        speed: f64,
        rails: &[RailState; NWHEELS],
        f: &mut Vec31,
    ) {
        f.fill(0.0);
        for w in 0..NWS {
            let i = wheelset_dof(w);
            let q = [u[i], u[i + 1], u[i + 2], u[i + 3]];
            let qd = [v[i], v[i + 1], v[i + 2], v[i + 3]];
            let pair: &mut [WheelContact; 2] = (&mut self.contacts[2 * w..2 * w + 2])
                .try_into()
                .expect("two wheels per wheelset");
            let r = [rails[2 * w], rails[2 * w + 1]];
            let g = self.contact.wheelset(&q, &qd, speed, &r, pair);
            for (k, gk) in g.iter().enumerate() {
                f[i + k] = *gk;
            }
        }
    }

    /// Rolling equilibrium under gravity on `rails`: the DOF velocities are zero but the
    /// wheels roll at the running speed, so the contact forces include the creep forces of
    /// the contact geometry (spin, rolling-radius difference). Newton with the suspension
    /// stiffness plus the contact tangent.
    fn equilibrate(&mut self, rails: &[RailState; NWHEELS]) -> Result<()> {
        let p0 = self.params.total_mass() * super::GRAVITY / NWHEELS as f64;
        let g = crate::contact::hertz::zhai_constant(
            crate::contact::profile::TreadKind::Conical,
            self.params.r0,
        );
        // Start from the wheels compressed by the static load on the rails' mean height and
        // the bodies carried with them (on a deflected track the rails are millimetres
        // down: starting above them, off contact, the fixed-tangent iteration oscillates).
        let d0 = crate::contact::hertz::compression(p0, g);
        let mut u = Vec31::zeros();
        let mut mean = [0.0; 2];
        for w in 0..NWS {
            let (l, r) = (&rails[2 * w], &rails[2 * w + 1]);
            let (y, z) = (0.5 * (l.y + r.y), 0.5 * (l.z + r.z));
            u[wheelset_dof(w)] = y;
            u[wheelset_dof(w) + 1] = z - d0;
            // rolled with its rails (a twisted track), so that both wheels start in contact
            u[wheelset_dof(w) + 2] = (l.z - r.z) / (2.0 * self.params.b0);
            mean[0] += y / NWS as f64;
            mean[1] += z / NWS as f64;
        }
        for b in 0..3 {
            u[body_dof(b)] = mean[0];
            u[body_dof(b) + 1] = mean[1];
        }
        // Newton with the contact tangent (central differences; the rolling contact's creep
        // terms couple lateral and yaw unsymmetrically, so a fixed symmetric guess spirals
        // off), rebuilt every few iterations.
        let mut f = Vec31::zeros();
        let zero = Vec31::zeros();
        let mut kinv = Mat::zeros();
        let mut res_norm = f64::INFINITY;
        for it in 0..200 {
            if it % 5 == 0 {
                let mut kt = self.k;
                self.add_contact_tangent(&u, &zero, rails, 1.0, 0.0, &mut kt);
                kinv = kt.try_inverse().ok_or_else(|| {
                    Error::input("vehicle: the static stiffness is singular (a motion is not held)")
                })?;
            }
            // the pose moves far between these iterates: look for every valley each time
            self.rescan_contacts();
            self.contact_forces(&u, &zero, self.speed, rails, &mut f);
            let r = self.gravity + f - self.k * u;
            let du = kinv * r;
            u += du;
            res_norm = du.amax();
            if !res_norm.is_finite() || res_norm < 1e-13 {
                break;
            }
        }
        if res_norm.is_nan() || res_norm >= 1e-9 {
            return Err(Error::NoConvergence(format!(
                "vehicle: no static equilibrium on the rails (last correction {res_norm:e} m)"
            )));
        }
        self.u = u;
        self.ut = u;
        self.contact_forces(&u, &zero, self.speed, rails, &mut f);
        self.a = (self.gravity + f - self.k * u).component_div(&self.m);
        self.at = self.a;
        self.committed_contacts = self.contacts;
        Ok(())
    }

    /// Add `−ks ∂F/∂q − kd ∂F/∂q̇` of the wheel–rail forces of each wheelset at the state
    /// `(u, v)` on `rails` to `ke` (central differences).
    fn add_contact_tangent(
        &self,
        u: &Vec31,
        v: &Vec31,
        rails: &[RailState; NWHEELS],
        ks: f64,
        kd: f64,
        ke: &mut Mat,
    ) {
        let mut pair = [WheelContact::default(); 2];
        for w in 0..NWS {
            let i = wheelset_dof(w);
            let r = [rails[2 * w], rails[2 * w + 1]];
            let q = [u[i], u[i + 1], u[i + 2], u[i + 3]];
            let qd = [v[i], v[i + 1], v[i + 2], v[i + 3]];
            pair.copy_from_slice(&self.contacts[2 * w..2 * w + 2]);
            for j in 0..4 {
                for (h, scale, rate) in [(1.0e-7, ks, false), (1.0e-5, kd, true)] {
                    if scale == 0.0 {
                        continue;
                    }
                    let (mut qp, mut qm, mut dp, mut dm) = (q, q, qd, qd);
                    if rate {
                        dp[j] += h;
                        dm[j] -= h;
                    } else {
                        qp[j] += h;
                        qm[j] -= h;
                    }
                    let fp = self.contact.wheelset(&qp, &dp, self.speed, &r, &mut pair);
                    let fm = self.contact.wheelset(&qm, &dm, self.speed, &r, &mut pair);
                    for k in 0..4 {
                        ke[(i + k, i + j)] -= scale * (fp[k] - fm[k]) / (2.0 * h);
                    }
                }
            }
        }
    }

    /// Effective matrix of the modified Newton iteration, factored: K + a0 M + a1 C plus
    /// the tangent of the wheel–rail forces of each wheelset (stiffness −∂F/∂q and damping
    /// −∂F/∂q̇, by central differences) at the state `(u, v)` on `rails`, plus the wedges'.
    fn factor_at(&mut self, u: &Vec31, v: &Vec31, rails: &[RailState; NWHEELS]) -> Result<()> {
        let a0 = 1.0 / (BETA * self.dt * self.dt);
        let a1 = GAMMA / (BETA * self.dt);
        let mut ke = self.k + self.c * a1;
        for i in 0..NDOF {
            ke[(i, i)] += a0 * self.m[i];
        }
        self.add_contact_tangent(u, v, rails, 1.0, a1, &mut ke);
        self.base = ke;
        self.refresh_wedges(u, v)
    }

    /// Renew the wedges' part of the iteration matrix at the state `(u, v)` (the friction
    /// slope swings between μN/v0 sticking and almost nothing sliding, so it is kept
    /// current, unlike the contact tangent), and factor it.
    fn refresh_wedges(&mut self, u: &Vec31, v: &Vec31) -> Result<()> {
        let mut ke = self.base;
        if self.wedge.is_some() {
            let a1 = GAMMA / (BETA * self.dt);
            self.wedges(u, v, None, Some((a1, &mut ke)));
        }
        let lu = ke.lu();
        if !lu.is_invertible() {
            return Err(Error::input(
                "vehicle: the effective stiffness matrix is singular",
            ));
        }
        self.lu = lu;
        Ok(())
    }

    /// The friction-wedge forces of state `(u, v)` added into `f`, and, when `tangent` is
    /// given as `(a1, ke)`, `−∂F/∂u − a1 ∂F/∂v` added into `ke`.
    fn wedges(
        &self,
        u: &Vec31,
        v: &Vec31,
        f: Option<&mut Vec31>,
        tangent: Option<(f64, &mut Mat)>,
    ) {
        let Some((w, points)) = &self.wedge else {
            return;
        };
        let (mut f, mut tangent) = (f, tangent);
        for sp in points {
            let (c0, b0) = (body_dof(0), body_dof(sp.bogie));
            let uc = u.fixed_rows::<5>(c0);
            let ub = u.fixed_rows::<5>(b0);
            let vc = v.fixed_rows::<5>(c0);
            let vb = v.fixed_rows::<5>(b0);
            let d = sp.body * uc - sp.frame * ub;
            let r = sp.body * vc - sp.frame * vb;
            let g = w.force([d[0], d[1]], [r[0], r[1]]);
            if let Some(f) = f.as_deref_mut() {
                for q in 0..5 {
                    for k in 0..2 {
                        f[c0 + q] += sp.body[(k, q)] * g.f[k];
                        f[b0 + q] -= sp.frame[(k, q)] * g.f[k];
                    }
                }
            }
            if let Some((a1, ke)) = tangent.as_mut() {
                // −Jᵀ (∂f/∂d + a1 ∂f/∂w) J, with J = [body, −frame] on (c0, b0)
                let mut dk = nalgebra::Matrix2::<f64>::zeros();
                for i in 0..2 {
                    for j in 0..2 {
                        dk[(i, j)] = g.df_dd[i][j] + *a1 * g.df_dw[i][j];
                    }
                }
                let cols = [(c0, sp.body, 1.0), (b0, sp.frame, -1.0)];
                for &(ri, ja, sa) in &cols {
                    let left = ja.transpose() * dk * sa;
                    for &(ci, jb, sb) in &cols {
                        let blk = left * jb * sb;
                        for p in 0..5 {
                            for q in 0..5 {
                                ke[(ri + p, ci + q)] -= blk[(p, q)];
                            }
                        }
                    }
                }
            }
        }
    }

    /// Take steps of `dt` from now on (a coupled step cut into sub-steps, or back), with
    /// the iteration matrix rebuilt for it at the committed state.
    pub fn set_step(&mut self, dt: f64) -> Result<()> {
        if dt == self.dt {
            return Ok(());
        }
        self.dt = dt;
        let (u, v) = (self.u, self.v);
        let from = self.committed_rails;
        self.factor_at(&u, &v, &from)
    }

    /// Advance a trial state from the committed one to the end of the step, for the rail
    /// states `rails` (one per wheel) at that time. Leaves the contact forces in
    /// [`Self::contacts`]. `time` only names the step in errors. When Newton fails (a wheel
    /// lifting off and landing, a flange striking), the step is split into 2, 4, then 8
    /// sub-steps with the rail states interpolated linearly from the committed ones; the
    /// later trials of the same step start from the split that worked.
    pub fn trial(&mut self, rails: &[RailState; NWHEELS], time: f64) -> Result<()> {
        let mut result = Ok(());
        if self.split == 1 {
            result = self.step(rails, time);
            if result.is_ok() {
                self.trial_rails = *rails;
                self.warm = true;
                return result;
            }
            self.warm = false;
        }
        let dt = self.dt;
        let saved = (self.u, self.v, self.a, self.committed_contacts);
        let from_split = self.split;
        for n in [2usize, 4, 8].into_iter().filter(|&n| n >= from_split) {
            self.dt = dt / n as f64;
            let (u, v) = (self.u, self.v);
            let from = self.committed_rails;
            result = self.factor_at(&u, &v, &from).and_then(|_| {
                for j in 1..=n {
                    let w = j as f64 / n as f64;
                    let mut r = from;
                    for (k, rk) in r.iter_mut().enumerate() {
                        let (a, b) = (from[k], rails[k]);
                        let l = |x: f64, y: f64| x + w * (y - x);
                        *rk = RailState {
                            y: l(a.y, b.y),
                            z: l(a.z, b.z),
                            roll: l(a.roll, b.roll),
                            vy: l(a.vy, b.vy),
                            vz: l(a.vz, b.vz),
                            vroll: l(a.vroll, b.vroll),
                        };
                    }
                    self.step(&r, time - dt + w * dt)?;
                    if j < n {
                        self.commit_inner();
                    }
                }
                Ok(())
            });
            // the sub-steps' end is the trial state; the committed state is the step's start
            let trial = (self.ut, self.vt, self.at, self.contacts);
            (self.u, self.v, self.a, self.committed_contacts) = saved;
            (self.ut, self.vt, self.at, self.contacts) = trial;
            if result.is_ok() {
                if self.split == 1 {
                    self.substeps += 1;
                }
                self.split = n;
                break;
            }
        }
        self.dt = dt;
        let (u, v) = (self.u, self.v);
        let from = self.committed_rails;
        self.factor_at(&u, &v, &from)?;
        self.trial_rails = *rails;
        result
    }

    /// One Newmark step of `self.dt` from the committed state, by modified Newton.
    fn step(&mut self, rails: &[RailState; NWHEELS], time: f64) -> Result<()> {
        let dt = self.dt;
        let a0 = 1.0 / (BETA * dt * dt);
        let a2 = 1.0 / (BETA * dt);
        let a3 = 1.0 / (2.0 * BETA) - 1.0;
        // From the last trial of this step when there is one (the rails moved a fraction of
        // a micrometre since), else from the Newmark predictor.
        let mut u = if self.warm {
            self.ut
        } else {
            self.contacts = self.committed_contacts;
            self.u + self.v * dt + self.a * (0.5 * dt * dt)
        };
        // Newmark's acceleration and velocity at the end of the step for displacement u
        let kinematics = |d: &Self, u: &Vec31| {
            let acc = (u - d.u) * a0 - d.v * a2 - d.a * a3;
            (acc, d.v + (d.a * (1.0 - GAMMA) + acc * GAMMA) * dt)
        };
        if self.wedge.is_some() && !self.warm {
            let (_, vel) = kinematics(self, &u);
            self.refresh_wedges(&u, &vel)?;
        }
        let mut f = Vec31::zeros();
        let mut last = f64::INFINITY;
        for it in 0..MAX_ITER {
            let (acc, vel) = kinematics(self, &u);
            let speed = self.speed;
            self.contact_forces(&u, &vel, speed, rails, &mut f);
            self.wedges(&u, &vel, Some(&mut f), None);
            let r = self.gravity + f - self.m.component_mul(&acc) - self.c * vel - self.k * u;
            // a failed solve (the factors were checked invertible) reads as divergence
            let du = self.lu.solve(&r).unwrap_or_else(|| Vec31::repeat(f64::NAN));
            u += du;
            last = du.amax();
            if !last.is_finite() {
                break;
            }
            if self.wedge.is_some() && it > 0 && it % WEDGE_REFRESH == 0 && it < REFACTOR_AFTER {
                // a wedge may have passed from sticking to sliding within the step
                let (_, vel) = kinematics(self, &u);
                self.refresh_wedges(&u, &vel)?;
            }
            if it >= REFACTOR_AFTER {
                // converging slowly: the contact state has moved away from the tangent
                let (_, vel) = kinematics(self, &u);
                self.factor_at(&u, &vel, rails)?;
                self.refactors += 1;
            }
            if last < TOL {
                self.iterations = it + 1;
                self.ut = u;
                (self.at, self.vt) = kinematics(self, &u);
                // The contacts of the converged state itself, so that the wheel forces and
                // the accelerations reported balance (to the residual of that state), from
                // a full scan of every trace line: the iterates only followed the valleys
                // they knew, and a contact that has moved to another one (a flange coming
                // into contact during the step) sends Newton on from there.
                let hints = self.contacts.map(|c| c.hint);
                let (ut, vt) = (self.ut, self.vt);
                self.rescan_contacts();
                self.contact_forces(&ut, &vt, speed, rails, &mut f);
                if self.contacts.iter().zip(&hints).all(|(c, h)| c.hint == *h) {
                    return Ok(());
                }
            }
        }
        let worst = (0..NDOF)
            .max_by(|&i, &j| {
                (u[i] - self.u[i])
                    .abs()
                    .total_cmp(&(u[j] - self.u[j]).abs())
            })
            .unwrap_or(0);
        let mut patches = String::new();
        if worst >= 15 {
            let w = (worst - 15) / 4;
            for (side, c) in ["left", "right"]
                .iter()
                .zip(&self.contacts[2 * w..2 * w + 2])
            {
                let p = c.vertical();
                if p > 0.0 {
                    patches.push_str(&format!("; {side} wheel Q/P {:.2}", c.lateral().abs() / p));
                } else {
                    patches.push_str(&format!("; {side} wheel off the rail"));
                }
                for (name, p) in ["tread", "flange"].iter().zip(&c.patches) {
                    if p.active {
                        patches.push_str(&format!(
                            "; {side} {name}: N {:.0} N at y {:.4} m, angle {:.3} rad",
                            p.normal_force, p.point[1], p.angle
                        ));
                    }
                }
            }
        }
        Err(Error::NoConvergence(format!(
            "vehicle step at t = {time:.6} s did not converge in {MAX_ITER} iterations (last \
             correction {last:e}, largest motion at DOF {worst}: {}{patches}); reduce dt, \
             or, if a flange carries a large Q/P, the wheel is climbing it (derailment)",
            dof_name(worst)
        )))
    }

    /// Replace the committed state by displacements `u` and velocities `v` (e.g. an
    /// initial disturbance), with the acceleration that the equations of motion give on
    /// `rails`.
    pub fn set_state(&mut self, u: &[f64; NDOF], v: &[f64; NDOF], rails: &[RailState; NWHEELS]) {
        self.u = Vec31::from_column_slice(u);
        self.v = Vec31::from_column_slice(v);
        let (uu, vv) = (self.u, self.v);
        let mut f = Vec31::zeros();
        self.contacts = [WheelContact::default(); NWHEELS];
        self.contact_forces(&uu, &vv, self.speed, rails, &mut f);
        self.wedges(&uu, &vv, Some(&mut f), None);
        self.a = (self.gravity + f - self.c * vv - self.k * uu).component_div(&self.m);
        self.committed_contacts = self.contacts;
        self.committed_rails = *rails;
        self.revert();
    }

    /// Accept the trial state.
    pub fn commit(&mut self) {
        self.commit_inner();
        self.committed_rails = self.trial_rails;
        self.split = 1;
        self.warm = false;
    }

    fn commit_inner(&mut self) {
        self.u = self.ut;
        self.v = self.vt;
        self.a = self.at;
        self.committed_contacts = self.contacts;
    }

    /// Forget the trial state (the next [`Self::trial`] starts from the committed one).
    pub fn revert(&mut self) {
        self.ut = self.u;
        self.vt = self.v;
        self.at = self.a;
        self.contacts = self.committed_contacts;
        self.trial_rails = self.committed_rails;
        self.split = 1;
        self.warm = false;
    }
}

/// Name of vehicle DOF `i`, e.g. "wheelset 2 yaw".
pub fn dof_name(i: usize) -> String {
    const BODY: [&str; 5] = ["sway", "bounce", "roll", "pitch", "yaw"];
    const WS: [&str; 4] = ["lateral", "vertical", "roll", "yaw"];
    match i {
        0..=4 => format!("car body {}", BODY[i]),
        5..=9 => format!("front bogie {}", BODY[i - 5]),
        10..=14 => format!("rear bogie {}", BODY[i - 10]),
        _ => format!("wheelset {} {}", (i - 15) / 4 + 1, WS[(i - 15) % 4]),
    }
}

/// All vehicles of a train stepped together: the interface of the train–bridge coupling.
/// Per step: [`TrainDynamics::axle_x`] gives where each wheelset is, the caller finds the
/// rail state under each wheel, [`TrainDynamics::trial`] advances every vehicle and leaves
/// the wheel–rail forces in each vehicle's `contacts` (the rails receive their opposites),
/// possibly several times per step, then [`TrainDynamics::commit`] accepts the step.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct TrainDynamics {
    /// The vehicles, front first.
    pub vehicles: Vec<VehicleDynamics>,
    /// Distance of each axle behind the train's front, m.
    pub axles: Vec<f64>,
}

impl TrainDynamics {
    /// Every vehicle of `train` at `speed` with step `dt`, in rolling equilibrium on a
    /// perfect track; `contacts` gives each vehicle's wheel–rail contact model (vehicles
    /// with the same wheels share one).
    pub fn new(
        train: &super::Train,
        contacts: &[Arc<ContactModel>],
        speed: f64,
        dt: f64,
    ) -> Result<Self> {
        if contacts.len() != train.vehicles.len() {
            return Err(Error::input(format!(
                "train step: {} contact models for {} vehicles",
                contacts.len(),
                train.vehicles.len()
            )));
        }
        let zero = [RailState::default(); NWHEELS];
        let mut vehicles = Vec::with_capacity(train.vehicles.len());
        for (i, (p, c)) in train.vehicles.iter().zip(contacts).enumerate() {
            let d = VehicleDynamics::new(p.clone(), c.clone(), speed, dt, &zero)
                .map_err(|e| Error::input(format!("vehicle {i}: {e}")))?;
            vehicles.push(d);
        }
        Ok(TrainDynamics {
            vehicles,
            axles: train.axle_positions(),
        })
    }

    /// Number of wheels (two per axle).
    pub fn wheels(&self) -> usize {
        NWHEELS * self.vehicles.len()
    }

    /// Position x of every axle when the train's front is at `front`, into `out`.
    pub fn axle_x(&self, front: f64, out: &mut [f64]) {
        for (o, a) in out.iter_mut().zip(&self.axles) {
            *o = front - a;
        }
    }

    /// Trial step of every vehicle for the rail states under its wheels (`rails`: one per
    /// wheel, train order: axle 0 left, right, axle 1 …) at the end of the step.
    pub fn trial(&mut self, rails: &[RailState], time: f64) -> Result<()> {
        if rails.len() != self.wheels() {
            return Err(Error::input(format!(
                "train step: {} rail states for {} wheels",
                rails.len(),
                self.wheels()
            )));
        }
        self.each_vehicle(rails, |d, r| d.trial(r, time))
    }

    /// Apply `f` to every vehicle with the rail states under its wheels (`rails`: one per
    /// wheel, train order), naming the vehicle in an error (the first failing one). The
    /// vehicles are independent given their rails, so they run in parallel.
    fn each_vehicle(
        &mut self,
        rails: &[RailState],
        f: impl Fn(&mut VehicleDynamics, &[RailState; NWHEELS]) -> Result<()> + Sync,
    ) -> Result<()> {
        let failed = self
            .vehicles
            .par_iter_mut()
            .zip(rails.par_chunks_exact(NWHEELS))
            .enumerate()
            .filter_map(|(i, (d, r))| {
                let r: &[RailState; NWHEELS] =
                    r.try_into().expect("chunks of one vehicle's wheels");
                f(d, r).err().map(|e| (i, e))
            })
            .min_by_key(|(i, _)| *i);
        match failed {
            Some((i, e)) => Err(Error::NoConvergence(format!("vehicle {i}: {e}"))),
            None => Ok(()),
        }
    }

    /// Put every vehicle at rest in static equilibrium on the rail states under its wheels
    /// (`rails`: one per wheel, train order).
    pub fn rest_on(&mut self, rails: &[RailState]) -> Result<()> {
        self.each_vehicle(rails, |d, r| d.rest_on(r))
    }

    /// Accept the trial step of every vehicle.
    pub fn commit(&mut self) {
        self.vehicles.iter_mut().for_each(VehicleDynamics::commit);
    }

    /// Forget the trial step of every vehicle.
    pub fn revert(&mut self) {
        self.vehicles.iter_mut().for_each(VehicleDynamics::revert);
    }

    /// Take steps of `dt` from now on (see [`VehicleDynamics::set_step`]).
    pub fn set_step(&mut self, dt: f64) -> Result<()> {
        self.vehicles.iter_mut().try_for_each(|v| v.set_step(dt))
    }
}
