//! Running-safety checks made at every step of a run, and the peaks of their indices:
//! wheel lift, derailment quotient, wheel unloading, wheelset lateral force and hunting,
//! each reported once per wheelset (or bogie) as a [`Warning`] with the time it first
//! happened and its worst value.
//!
//! The indices are taken at every step, unfiltered: stricter than the standards' evaluation
//! of filtered signals, so a warning here asks for a look, not a verdict. Limits (straight
//! track, v ≤ 160 km/h) after GB/T 5599-2019: Q/P ≤ 0.8, ΔP/P ≤ 0.65, H ≤ 15 + P0/3 kN with
//! P0 the static axle load in kN. Hunting follows the bogie-frame criterion of UIC 515:
//! the lateral acceleration of a bogie frame, low-passed at 10 Hz, reaching 8 m/s² in six
//! consecutive cycles. A sustained lateral oscillation of a wheelset, which a bogie's
//! acceleration need not show (a car body swaying at 2–3 Hz on its wheelsets), follows the
//! stability criterion of UIC 518 and EN 14363: the rms of the wheelset's lateral force H
//! over 100 m of track, slid in 10 m steps, against half the Prud'homme limit,
//! (10 + P0/3)/2 kN. The standards band-pass H about the instability frequency first; here
//! the rms is of H itself (on straight track its mean is nil), which is stricter.

use super::dynamics::{TrainDynamics, NWHEELS};
use super::vehicle::{body_dof, NWS};
use std::f64::consts::PI;
use std::fmt;

/// Peak values over the whole run (every step, not only recorded ones).
#[derive(Debug, Clone, Copy, Default, serde::Serialize, serde::Deserialize)]
pub struct Peaks {
    /// max |Q|/P over all wheels.
    pub q_over_p: f64,
    /// max (P_static − P)/P_static.
    pub unloading: f64,
    /// max |H| over wheelsets, N.
    pub wheelset_lateral: f64,
    /// max |a_z| of the car bodies, m/s².
    pub body_vertical: f64,
    /// max |a_y| of the car bodies, m/s².
    pub body_lateral: f64,
}

/// The limits a run is checked against.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SafetyLimits {
    /// Derailment quotient Q/P of a wheel.
    pub q_over_p: f64,
    /// Wheel unloading ΔP/P.
    pub unloading: f64,
    /// Wheelset lateral force H: the constant part, N (the limit is this plus P0/3).
    pub lateral_base: f64,
    /// Bogie-frame lateral acceleration of hunting, m/s² (10 Hz low-pass).
    pub hunting_acc: f64,
    /// Consecutive cycles at that level that make hunting.
    pub hunting_cycles: usize,
    /// Constant part of the Prud'homme limit of a wheelset's lateral force, N: the rms of H
    /// over [`STABILITY_WINDOW`] may reach half of this plus P0/3.
    pub prudhomme_base: f64,
}

/// Track length over which the rms of a wheelset's lateral force is taken, m (UIC 518).
pub const STABILITY_WINDOW: f64 = 100.0;

/// Step by which that window slides, m (EN 14363).
const STABILITY_STEP: f64 = 10.0;

/// Steps of [`STABILITY_STEP`] in one window.
const STABILITY_BLOCKS: usize = (STABILITY_WINDOW / STABILITY_STEP) as usize;

impl Default for SafetyLimits {
    fn default() -> Self {
        SafetyLimits {
            q_over_p: 0.8,
            unloading: 0.65,
            lateral_base: 15.0e3,
            hunting_acc: 8.0,
            hunting_cycles: 6,
            prudhomme_base: 10.0e3,
        }
    }
}

/// What a warning is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum WarningKind {
    /// A wheel left the rail (P = 0, ΔP/P = 1).
    WheelLift,
    /// Q/P above its limit.
    DerailmentQuotient,
    /// ΔP/P above its limit.
    Unloading,
    /// Wheelset lateral force above its limit.
    WheelsetLateral,
    /// A bogie hunting.
    Hunting,
    /// A wheelset's lateral force oscillating, sustained over 100 m (the rms of H above half
    /// the Prud'homme limit).
    Instability,
    /// A coupled train–bridge step accepted with its wheel force unsettled (a passage with
    /// `accept_stalls`): the value is the force left between train and bridge, N.
    CouplingStall,
}

impl WarningKind {
    const ALL: [WarningKind; 7] = [
        WarningKind::WheelLift,
        WarningKind::DerailmentQuotient,
        WarningKind::Unloading,
        WarningKind::WheelsetLateral,
        WarningKind::Hunting,
        WarningKind::Instability,
        WarningKind::CouplingStall,
    ];

    /// Short name, as scripts see it.
    pub fn name(self) -> &'static str {
        match self {
            WarningKind::WheelLift => "wheel lift",
            WarningKind::DerailmentQuotient => "Q/P",
            WarningKind::Unloading => "dP/P",
            WarningKind::WheelsetLateral => "H",
            WarningKind::Hunting => "hunting",
            WarningKind::Instability => "instability",
            WarningKind::CouplingStall => "coupling stall",
        }
    }
}

/// One warning: the first time a check failed on one wheelset (a bogie for hunting), and
/// the worst value it reached.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Warning {
    /// What was exceeded.
    pub kind: WarningKind,
    /// Vehicle (train order, from 0).
    pub vehicle: usize,
    /// Wheelset of the vehicle (0..4, front first), or bogie (0 front, 1 rear) for hunting.
    pub wheelset: usize,
    /// Wheel side of the first exceedance ("left", "right"), where it is a wheel's.
    pub side: Option<String>,
    /// Time of the first exceedance, s.
    pub time: f64,
    /// Value then.
    pub first: f64,
    /// Worst value over the run, and when.
    pub worst: (f64, f64),
    /// The limit (N for H and, as an rms, for an instability; m/s² for hunting; 1 for wheel
    /// lift).
    pub limit: f64,
    /// Steps at which the limit was exceeded (for an instability: positions of its sliding
    /// window).
    pub steps: usize,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let place = if self.kind == WarningKind::Hunting {
            format!(
                "vehicle {}, {} bogie",
                self.vehicle,
                ["front", "rear"][self.wheelset.min(1)]
            )
        } else {
            format!(
                "vehicle {}, wheelset {}{}",
                self.vehicle,
                self.wheelset,
                self.side
                    .as_ref()
                    .map(|s| format!(" ({s} wheel)"))
                    .unwrap_or_default()
            )
        };
        let what = match self.kind {
            WarningKind::WheelLift => "a wheel left the rail (dP/P = 1)".to_string(),
            WarningKind::DerailmentQuotient => format!(
                "Q/P {:.2} above its limit {:.2} (worst {:.2} at t = {:.3} s)",
                self.first, self.limit, self.worst.0, self.worst.1
            ),
            WarningKind::Unloading => format!(
                "dP/P {:.2} above its limit {:.2} (worst {:.2} at t = {:.3} s)",
                self.first, self.limit, self.worst.0, self.worst.1
            ),
            WarningKind::WheelsetLateral => format!(
                "wheelset lateral force {:.1} kN above its limit {:.1} kN (worst {:.1} kN at t = {:.3} s)",
                self.first / 1e3,
                self.limit / 1e3,
                self.worst.0 / 1e3,
                self.worst.1
            ),
            WarningKind::Hunting => format!(
                "hunting: bogie-frame lateral acceleration above {:.1} m/s² for {} cycles (worst {:.1} m/s² at t = {:.3} s)",
                self.limit, self.first, self.worst.0, self.worst.1
            ),
            WarningKind::Instability => format!(
                "sustained lateral oscillation: rms of the wheelset lateral force over {STABILITY_WINDOW} m {:.1} kN above its limit {:.1} kN (worst {:.1} kN at t = {:.3} s)",
                self.first / 1e3,
                self.limit / 1e3,
                self.worst.0 / 1e3,
                self.worst.1
            ),
            WarningKind::CouplingStall => format!(
                "coupled step accepted stalled, {:.1} N between the train's and the bridge's wheel force (tolerance {:.1} N; worst {:.1} N at t = {:.3} s)",
                self.first, self.limit, self.worst.0, self.worst.1
            ),
        };
        // the stability window is checked once per step of the window, not per time step
        let unit = if self.kind == WarningKind::Instability {
            "window positions"
        } else {
            "steps"
        };
        write!(
            f,
            "t = {:.3} s, {place}: {what}; over the limit at {} {unit}",
            self.time, self.steps
        )
    }
}

/// Second-order Butterworth low-pass (bilinear transform), one signal.
#[derive(Debug, Clone, Copy, Default, serde::Serialize, serde::Deserialize)]
struct LowPass {
    b: [f64; 3],
    a: [f64; 2],
    x: [f64; 2],
    y: [f64; 2],
}

impl LowPass {
    fn new(fc: f64, dt: f64) -> Self {
        // prewarped cut-off; H(s) = 1/(s² + √2 s + 1) at s = (2/dt)(z − 1)/(z + 1)/ωc
        let k = (PI * fc * dt).tan();
        let norm = 1.0 / (1.0 + 2f64.sqrt() * k + k * k);
        LowPass {
            b: [k * k * norm, 2.0 * k * k * norm, k * k * norm],
            a: [
                2.0 * (k * k - 1.0) * norm,
                (1.0 - 2f64.sqrt() * k + k * k) * norm,
            ],
            ..Default::default()
        }
    }

    fn next(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.b[1] * self.x[0] + self.b[2] * self.x[1]
            - self.a[0] * self.y[0]
            - self.a[1] * self.y[1];
        self.x = [x, self.x[0]];
        self.y = [y, self.y[0]];
        y
    }
}

/// Hunting detector of one bogie: counts consecutive half-cycles of the filtered lateral
/// acceleration whose peak reaches the limit.
#[derive(Debug, Clone, Copy, Default, serde::Serialize, serde::Deserialize)]
struct HuntingDetector {
    filter: LowPass,
    sign: f64,
    peak: f64,
    half_cycles: usize,
}

impl HuntingDetector {
    /// Take the next sample `acc` of the bogie's lateral acceleration; returns the number
    /// of consecutive full cycles whose filtered peaks reached `limit`, while the current
    /// half-cycle reaches it too (0 otherwise).
    fn next(&mut self, acc: f64, limit: f64) -> usize {
        let y = self.filter.next(acc);
        let s = if y >= 0.0 { 1.0 } else { -1.0 };
        if s != self.sign {
            // a half-cycle ended: count it if its peak reached the limit
            if self.peak >= limit {
                self.half_cycles += 1;
            } else {
                self.half_cycles = 0;
            }
            self.sign = s;
            self.peak = 0.0;
        }
        self.peak = self.peak.max(y.abs());
        if self.peak >= limit {
            self.half_cycles / 2
        } else {
            0
        }
    }
}

/// The rms of one wheelset's lateral force over the last [`STABILITY_WINDOW`] m of track,
/// kept as sums of H² over steps of [`STABILITY_STEP`] m.
#[derive(Debug, Clone, Copy, Default, serde::Serialize, serde::Deserialize)]
struct SlidingRms {
    /// Sum of H² and sample count of each of the last steps (a ring).
    steps: [(f64, usize); STABILITY_BLOCKS],
    /// The step being filled.
    current: (f64, usize),
    /// Steps completed so far (the current one ends at `done + 1` steps travelled).
    done: usize,
}

impl SlidingRms {
    /// Take the lateral force `h` at `distance` travelled; at the end of each step, once a
    /// whole window has passed, returns the rms over it.
    fn next(&mut self, h: f64, distance: f64) -> Option<f64> {
        self.current.0 += h * h;
        self.current.1 += 1;
        if distance < (self.done + 1) as f64 * STABILITY_STEP {
            return None;
        }
        self.steps[self.done % STABILITY_BLOCKS] = std::mem::take(&mut self.current);
        self.done += 1;
        if self.done < STABILITY_BLOCKS {
            return None;
        }
        let (sum, n) = self
            .steps
            .iter()
            .fold((0.0, 0), |(s, n), b| (s + b.0, n + b.1));
        (n > 0).then(|| (sum / n as f64).sqrt())
    }
}

/// Checks a train's safety indices at every step, and keeps their peaks and the warnings.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SafetyMonitor {
    limits: SafetyLimits,
    /// Peaks of each vehicle.
    peaks: Vec<Peaks>,
    /// Static load of every wheel (train order), N.
    p_static: Vec<f64>,
    /// Index into `warnings` of each (vehicle, wheelset or bogie, kind), if raised.
    raised: Vec<[[Option<usize>; WarningKind::ALL.len()]; NWS]>,
    hunting: Vec<[HuntingDetector; 2]>,
    stability: Vec<[SlidingRms; NWS]>,
    warnings: Vec<Warning>,
}

impl SafetyMonitor {
    /// A monitor for `td` whose wheels carry `p_static`, stepped every `dt` s.
    pub fn new(td: &TrainDynamics, p_static: Vec<f64>, limits: SafetyLimits, dt: f64) -> Self {
        let n = td.vehicles.len();
        let det = HuntingDetector {
            filter: LowPass::new(10.0, dt),
            sign: 0.0,
            peak: 0.0,
            half_cycles: 0,
        };
        SafetyMonitor {
            limits,
            peaks: vec![Peaks::default(); n],
            p_static,
            raised: vec![[[None; WarningKind::ALL.len()]; NWS]; n],
            hunting: vec![[det; 2]; n],
            stability: vec![[SlidingRms::default(); NWS]; n],
            warnings: Vec::new(),
        }
    }

    /// Each vehicle's peaks so far.
    pub fn peaks(&self) -> &[Peaks] {
        &self.peaks
    }

    /// The warnings so far, in the order they were first raised.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// Record an exceedance; returns whether it raised a new warning.
    #[allow(clippy::too_many_arguments)]
    fn exceed(
        &mut self,
        kind: WarningKind,
        vehicle: usize,
        slot: usize,
        side: Option<&'static str>,
        t: f64,
        value: f64,
        limit: f64,
    ) -> bool {
        let k = WarningKind::ALL
            .iter()
            .position(|&x| x == kind)
            .unwrap_or(0);
        match self.raised[vehicle][slot][k] {
            Some(i) => {
                let w = &mut self.warnings[i];
                w.steps += 1;
                if value > w.worst.0 {
                    w.worst = (value, t);
                }
                false
            }
            None => {
                self.raised[vehicle][slot][k] = Some(self.warnings.len());
                self.warnings.push(Warning {
                    kind,
                    vehicle,
                    wheelset: slot,
                    side: side.map(str::to_string),
                    time: t,
                    first: value,
                    worst: (value, t),
                    limit,
                    steps: 1,
                });
                true
            }
        }
    }

    /// Record a coupled step accepted stalled at time `t`, at `wheel` (train order, eight
    /// to a vehicle), with `mismatch` N left against the tolerance `tol` N.
    pub fn stall(&mut self, wheel: usize, t: f64, mismatch: f64, tol: f64) {
        let (v, w) = (
            wheel / super::dynamics::NWHEELS,
            wheel % super::dynamics::NWHEELS,
        );
        let side = if w % 2 == 0 { "left" } else { "right" };
        self.exceed(
            WarningKind::CouplingStall,
            v,
            w / 2,
            Some(side),
            t,
            mismatch,
            tol,
        );
    }

    /// Check the committed state of `td` at time `t`, `distance` m travelled since the
    /// start; returns how many new warnings it raised.
    pub fn check(&mut self, td: &TrainDynamics, t: f64, distance: f64) -> usize {
        let before = self.warnings.len();
        let l = self.limits;
        for (i, d) in td.vehicles.iter().enumerate() {
            for k in 0..NWS {
                let mut axle = 0.0;
                for (j, side) in ["left", "right"].into_iter().enumerate() {
                    let wheel = 2 * k + j;
                    let ps = self.p_static[NWHEELS * i + wheel];
                    axle += ps;
                    let c = &d.contacts[wheel];
                    let (p, q) = (c.vertical(), c.lateral());
                    let dp = (ps - p) / ps;
                    let pk = &mut self.peaks[i];
                    if p > 0.0 {
                        pk.q_over_p = pk.q_over_p.max(q.abs() / p);
                    }
                    pk.unloading = pk.unloading.max(dp);
                    if p <= 0.0 {
                        self.exceed(WarningKind::WheelLift, i, k, Some(side), t, 1.0, 1.0);
                    } else if q.abs() / p > l.q_over_p {
                        let v = q.abs() / p;
                        self.exceed(
                            WarningKind::DerailmentQuotient,
                            i,
                            k,
                            Some(side),
                            t,
                            v,
                            l.q_over_p,
                        );
                    }
                    if dp > l.unloading {
                        self.exceed(WarningKind::Unloading, i, k, Some(side), t, dp, l.unloading);
                    }
                }
                let h = (d.contacts[2 * k].lateral() + d.contacts[2 * k + 1].lateral()).abs();
                let pk = &mut self.peaks[i];
                pk.wheelset_lateral = pk.wheelset_lateral.max(h);
                let limit = l.lateral_base + axle / 3.0;
                if h > limit {
                    self.exceed(WarningKind::WheelsetLateral, i, k, None, t, h, limit);
                }
                if let Some(rms) = self.stability[i][k].next(h, distance) {
                    let limit = 0.5 * (l.prudhomme_base + axle / 3.0);
                    if rms > limit {
                        self.exceed(WarningKind::Instability, i, k, None, t, rms, limit);
                    }
                }
            }
            let pk = &mut self.peaks[i];
            pk.body_vertical = pk.body_vertical.max(d.a[body_dof(0) + 1].abs());
            pk.body_lateral = pk.body_lateral.max(d.a[body_dof(0)].abs());
            for b in 0..2 {
                let cycles = self.hunting[i][b].next(d.a[body_dof(1 + b)], l.hunting_acc);
                if cycles >= l.hunting_cycles {
                    let v = cycles as f64;
                    self.exceed(WarningKind::Hunting, i, b, None, t, v, l.hunting_acc);
                }
            }
        }
        self.warnings.len() - before
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hunting_is_six_cycles_at_the_limit() {
        // Requirement: a bogie oscillating laterally at 5 Hz with 10 m/s² is hunting once
        // six full cycles have reached 8 m/s² (about 1.2 s with the filter's settling);
        // at 6 m/s², or in a burst of four cycles, it is not.
        let dt = 5e-4;
        let first = |amp: f64, cycles: f64| {
            let mut det = HuntingDetector {
                filter: LowPass::new(10.0, dt),
                ..Default::default()
            };
            let n = (cycles / 5.0 / dt) as usize;
            (0..n + 2000)
                .map(|i| {
                    let t = i as f64 * dt;
                    if i < n {
                        amp * (2.0 * PI * 5.0 * t).sin()
                    } else {
                        0.0
                    }
                })
                .position(|a| det.next(a, 8.0) >= 6)
                .map(|i| i as f64 * dt)
        };
        let t = first(10.0, 20.0).expect("hunting at 10 m/s²");
        assert!(t > 1.1 && t < 1.5, "raised at {t} s");
        assert_eq!(first(6.0, 20.0), None);
        assert_eq!(first(10.0, 4.0), None);
    }

    #[test]
    fn sliding_rms_is_over_the_last_hundred_metres() {
        // Requirement: the stability check gives nothing before a whole 100 m window has
        // passed, then every 10 m the rms over the last 100 m: A/√2 for a sine of amplitude
        // A, and after the sine stops it decays as the window leaves it (after 50 m more,
        // A/2: half the window still holds it).
        let (v, dt, amp) = (30.0, 1e-3, 60.0e3);
        let mut s = SlidingRms::default();
        let mut out = Vec::new();
        for i in 1..=(205.0 / (v * dt)) as usize {
            let x = i as f64 * v * dt;
            let h = if x <= 150.0 {
                amp * (2.0 * PI * 2.5 * i as f64 * dt).sin()
            } else {
                0.0
            };
            if let Some(r) = s.next(h, x) {
                out.push((x, r));
            }
        }
        assert!(
            (out[0].0 - 100.0).abs() < 0.1,
            "first window at {} m",
            out[0].0
        );
        assert_eq!(out.len(), 11, "{out:?}");
        let rms = amp / 2f64.sqrt();
        for &(x, r) in out.iter().filter(|(x, _)| *x <= 150.05) {
            assert!((r - rms).abs() < 0.01 * rms, "{r} at {x} m against {rms}");
        }
        let (x, r) = out[10];
        assert!((x - 200.0).abs() < 0.1);
        assert!((r - amp / 2.0).abs() < 0.02 * amp, "{r} at {x} m");
    }

    #[test]
    fn low_pass_passes_slow_and_stops_fast_signals() {
        // Requirement: the hunting filter is a 10 Hz Butterworth: gain 1/√2 at 10 Hz, ~1 at
        // 2 Hz, and −40 dB per decade above (0.01 at 100 Hz).
        let dt = 5e-4;
        for (f, expect, tol) in [
            (2.0, 1.0, 0.01),
            (10.0, 0.5f64.sqrt(), 0.01),
            (100.0, 0.0101, 0.002),
        ] {
            let mut lp = LowPass::new(10.0, dt);
            let n = (4.0 / dt) as usize;
            let mut amp: f64 = 0.0;
            for i in 0..n {
                let y = lp.next((2.0 * PI * f * i as f64 * dt).sin());
                if i > n / 2 {
                    amp = amp.max(y.abs());
                }
            }
            assert!(
                (amp - expect).abs() < tol,
                "gain at {f} Hz: {amp} vs {expect}"
            );
        }
    }
}
