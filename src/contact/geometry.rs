//! Contact geometry of a wheelset on two rails by the trace-line method, and the contact
//! forces that follow from it.
//!
//! The wheelset (lateral y, vertical z, roll φ, yaw ψ relative to the track; z = 0 when
//! the centred wheels just touch the rails) has its axle along
//! `l = (−cos φ sin ψ, cos φ cos ψ, sin φ)`. On each circle of the wheel profile
//! (axial coordinate η, radius R, slope R' = dR/dη) the possible contact point is the
//! point whose surface normal has no x component, because the rail is straight along x:
//! `P = C + η l + R u` with `u_x = R' l_x`,
//! `u_y = (−R' l_x² l_y + m l_z)/(1 − l_x²)`, `u_z = (−R' l_x² l_z − m l_y)/(1 − l_x²)`,
//! `m = √(1 − l_x²(1 + R'²))` (derived for this code; the same trace line as Chen & Zhai's,
//! as coded in VTCM, there written with z down). The contact point of a profile region
//! (tread, flange) is the point of the trace line with the smallest vertical distance to
//! the rail surface; a negative distance is the compression that Hertz's law turns into
//! a normal force.

use super::creep::{creep_coefficients, creep_forces};
use super::hertz::{self, Curvatures};
use super::profile::{RailProfile, WheelProfile};
use super::{ContactPatch, RailState, WheelContact};
use crate::{Error, Result};

/// Rolling radius (m), contact angle (rad) and contact-point lateral position (m).
pub type PointGeometry = (f64, f64, f64);

/// Stride of the coarse scan for a second valley of the gap along a trace line.
const COARSE: usize = 8;

/// Largest reach a scan records, m: even where every coarse point lies near the known
/// valleys (a narrow region), a wheel that has moved half a millimetre is scanned again.
const REACH_CAP: f64 = 5.0e-4;

/// Coarse samples of a region kept for its scan's reach (a region longer than this many
/// strides is rescanned whenever asked).
const MAX_COARSE: usize = 256;

/// Fraction ε of a patch's deepest interpenetration δ0 that it spreads over: the patch
/// covers the trace-line points that interpenetrate deeper than (1 − ε) δ0. For a
/// parabolic gap δ0 − A x² this is x² ≤ ε δ0 / A, and ε = 1/2 gives Hertz's half-width
/// (a² = δ0 / 2A for equal curvature sums): the "virtual penetration" of Piotrowski & Kik
/// (2008), who use ε ≈ 0.55.
const SPREAD: f64 = 0.5;

/// Profile points either side of a hit whose gaps [`ContactModel::spread`] keeps, so that
/// its two passes trace each point once (a wider patch traces the rest again).
const SPREAD_WINDOW: usize = 160;

/// How the Hertz contact constant G is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum HertzConstant {
    /// Zhai's empirical formula for the wheel's tread kind at the rolling radius.
    Zhai,
    /// Exact Hertz from the profile curvatures at the contact point.
    Exact,
}

/// Material, friction and track-geometry parameters of the contact.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactParams {
    /// Young's modulus of wheel and rail, Pa.
    pub e: f64,
    /// Poisson ratio.
    pub nu: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// Track gauge, m.
    pub gauge: f64,
    /// Rail cant (inclination towards the track centre), rad.
    pub cant: f64,
    /// Nominal wheel radius (at s = 0), m.
    pub r0: f64,
    /// Half distance between tape circles, m.
    pub b0: f64,
    /// Contact constant.
    pub constant: HertzConstant,
}

impl Default for ContactParams {
    /// E 2.06e11 Pa, ν 0.3, μ 0.3, gauge 1.435 m, cant 1/40, r0 0.42 m, b0 0.7465 m
    /// (VTCM's values), Zhai's constant.
    fn default() -> Self {
        ContactParams {
            e: 2.06e11,
            nu: 0.3,
            mu: 0.3,
            gauge: 1.435,
            cant: (1.0f64 / 40.0).atan(),
            r0: 0.42,
            b0: 0.7465,
            constant: HertzConstant::Zhai,
        }
    }
}

/// A contact model ready to evaluate: wheel and rail profiles prepared as tables.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct ContactModel {
    /// Parameters.
    pub params: ContactParams,
    kind: super::profile::TreadKind,
    // wheel: s, r, dr/ds, transverse curvature (convex positive)
    ws: Vec<f64>,
    wr: Vec<f64>,
    wd: Vec<f64>,
    wk: Vec<f64>,
    /// First wheel-point index of the tread region (points before it are the flange).
    split: usize,
    // left rail, canted, on a uniform lateral grid relative to the head reference point:
    // its first y, the reciprocal of the grid step, and (height, slope, transverse
    // curvature) at each grid point, side by side for one cache line a lookup
    y0: f64,
    per_dy: f64,
    rail_table: Vec<[f64; 3]>,
    /// Lateral position of the left rail's head reference point (the right one mirrors).
    pub rail_offset: f64,
    z_ref: f64,
    /// Rolling radius of the centred wheelset: the wheel spins at speed / this radius.
    pub r_roll: f64,
    /// Lever of a roll or yaw in [`Self::moved`]: b0 + the widest profile point + the
    /// largest radius, m.
    lever: f64,
}

/// Derivative and curvature of sampled y(x) by central differences over `half` points.
fn slope_curvature(x: &[f64], y: &[f64], i: usize, half: usize) -> (f64, f64) {
    let n = x.len();
    let a = i.saturating_sub(half);
    let b = (i + half).min(n - 1);
    let (a1, b1) = (i.saturating_sub(1), (i + 1).min(n - 1));
    let d1 = (y[b1] - y[a1]) / (x[b1] - x[a1]);
    // second derivative from the slopes of the two wider half-intervals
    let curv = if a < i && b > i {
        let sl = (y[i] - y[a]) / (x[i] - x[a]);
        let sr = (y[b] - y[i]) / (x[b] - x[i]);
        2.0 * (sr - sl) / (x[b] - x[a])
    } else {
        0.0
    };
    (d1, curv)
}

/// The pose terms of one wheel's trace line: side (+1 left), axle direction, wheelset
/// centre, rail head reference point and the sine and cosine of the rail's roll.
struct Frame {
    side: f64,
    l: [f64; 3],
    c: [f64; 3],
    origin: [f64; 2],
    rail_sc: [f64; 2],
}

/// A contact patch along the wheel profile ([`ContactModel::spread`]).
#[derive(Clone, Copy)]
struct Spread {
    /// Its deepest point.
    deepest: Hit,
    /// Fractional wheel-point index of its centroid.
    at: f64,
    /// First and last wheel points it covers.
    first: usize,
    last: usize,
    /// Mean transverse curvature sum of wheel and rail over it, 1/m.
    curvature: f64,
}

/// Where one contact search ended: fractional wheel-point index and its vertical gap.
#[derive(Clone, Copy)]
struct Hit {
    i: usize,
    gap: f64,
}

impl ContactModel {
    /// Prepare `wheel` on `rail` with `params`.
    pub fn new(wheel: &WheelProfile, rail: &RailProfile, params: ContactParams) -> Result<Self> {
        let p = params;
        for (name, v, ok) in [
            ("e", p.e, p.e > 0.0),
            ("nu", p.nu, (0.0..=0.5).contains(&p.nu)),
            ("mu", p.mu, p.mu >= 0.0),
            ("gauge", p.gauge, p.gauge > 0.0),
            ("cant", p.cant, p.cant.abs() < 0.2),
            ("r0", p.r0, p.r0 > 0.0),
            ("b0", p.b0, p.b0 > 0.0),
        ] {
            if !(v.is_finite() && ok) {
                return Err(Error::input(format!(
                    "contact: '{name}' is out of range: {v}"
                )));
            }
        }
        let n = wheel.s.len();
        let (mut wd, mut wk) = (vec![0.0; n], vec![0.0; n]);
        for i in 0..n {
            let (d, c) = slope_curvature(&wheel.s, &wheel.r, i, 5);
            wd[i] = d;
            wk[i] = -c / (1.0 + d * d).powf(1.5);
        }
        let split = wheel.s.partition_point(|&s| s < wheel.flange_split);
        // canted left rail: (Y, Z) = rot(+cant)(t, h)
        let (cg, sg) = (p.cant.cos(), p.cant.sin());
        let yy: Vec<f64> = rail
            .t
            .iter()
            .zip(&rail.h)
            .map(|(t, h)| t * cg - h * sg)
            .collect();
        let zz: Vec<f64> = rail
            .t
            .iter()
            .zip(&rail.h)
            .map(|(t, h)| t * sg + h * cg)
            .collect();
        if yy.windows(2).any(|w| w[1] <= w[0]) {
            return Err(Error::input(format!(
                "contact: rail profile '{}' turns back on itself after the cant (a side too steep)",
                rail.name
            )));
        }
        let dy = 5.0e-5;
        let y0 = yy[0];
        let m = ((yy[yy.len() - 1] - y0) / dy).floor() as usize;
        let mut table = Vec::with_capacity(m + 1);
        let mut sl = vec![0.0; yy.len()];
        let mut cu = vec![0.0; yy.len()];
        for j in 0..yy.len() {
            let (d, c) = slope_curvature(&yy, &zz, j, 5);
            sl[j] = d;
            cu[j] = -c / (1.0 + d * d).powf(1.5);
        }
        for k in 0..=m {
            let y = y0 + k as f64 * dy;
            table.push([
                super::table::interp(&yy, &zz, y),
                super::table::interp(&yy, &sl, y),
                super::table::interp(&yy, &cu, y),
            ]);
        }
        let (tg, hg) = rail.gauge_point;
        let rail_offset = p.gauge / 2.0 - (tg * cg - hg * sg);
        let mut model = ContactModel {
            params,
            kind: wheel.kind,
            ws: wheel.s.clone(),
            wr: wheel.r.clone(),
            wd,
            wk,
            split,
            y0,
            per_dy: 1.0 / dy,
            rail_table: table,
            rail_offset,
            z_ref: 0.0,
            r_roll: params.r0,
            lever: 0.0,
        };
        let steepest = |v: &[f64]| v.iter().fold(0.0f64, |a, d| a.max(d.abs()));
        model.lever = p.b0 + steepest(&model.ws) + steepest(&model.wr);
        // z_ref: the gap of the centred wheelset, so that z = 0 means just touching.
        let hit = model
            .search(1.0, &[0.0; 4], &RailState::default(), model.split, n)
            .filter(|h| Self::interior(h, model.split, n))
            .ok_or_else(|| {
                Error::input(format!(
                    "contact: wheel '{}' does not lie over rail '{}' when centred (gauge {} m, \
                     b0 {} m)",
                    wheel.name, rail.name, p.gauge, p.b0
                ))
            })?;
        model.z_ref = hit.gap;
        let mut c = WheelContact::default();
        model.wheel(
            1.0,
            &[0.0, -1e-6, 0.0, 0.0],
            &[0.0; 4],
            1.0,
            &RailState::default(),
            &mut c,
        );
        model.r_roll = c.patches[0].rolling_radius;
        if model.r_roll.is_nan() || model.r_roll <= 0.0 {
            return Err(Error::input(format!(
                "contact: the tread of wheel '{}' does not touch rail '{}' when centred",
                wheel.name, rail.name
            )));
        }
        Ok(model)
    }

    /// Rail height, slope and transverse curvature of the left rail table at lateral
    /// coordinate `y` (relative to the head reference point), if on the head.
    #[inline]
    fn rail_at(&self, y: f64) -> Option<(f64, f64, f64)> {
        let u = (y - self.y0) * self.per_dy;
        if u < 0.0 || u >= (self.rail_table.len() - 1) as f64 {
            return None;
        }
        let k = u as usize;
        let t = u - k as f64;
        let (a, b) = (&self.rail_table[k], &self.rail_table[k + 1]);
        Some((
            a[0] + t * (b[0] - a[0]),
            a[1] + t * (b[1] - a[1]),
            a[2] + t * (b[2] - a[2]),
        ))
    }

    /// The pose terms shared by every trace-line point of one wheel.
    fn frame(&self, side: f64, q: &[f64; 4], rail: &RailState) -> Frame {
        let (sp, cp) = q[2].sin_cos();
        let (sy, cy) = q[3].sin_cos();
        let (sr, cr) = rail.roll.sin_cos();
        Frame {
            side,
            l: [-cp * sy, cp * cy, sp],
            c: [0.0, q[0], self.params.r0 + q[1] - self.z_ref],
            origin: [side * self.rail_offset + rail.y, rail.z],
            rail_sc: [sr, cr],
        }
    }

    /// The trace-line point of a wheel profile point `(s, r, dr/ds)` and its gap.
    /// Returns (P in track axes relative to the wheelset centre's x, gap, rail-frame
    /// lateral coordinate mirrored to the left rail).
    fn trace(&self, f: &Frame, s: f64, r: f64, drds: f64) -> Option<([f64; 3], f64, f64)> {
        self.trace_rail(f, s, r, drds)
            .map(|(p, gap, ym, _)| (p, gap, ym))
    }

    /// [`Self::trace`], with the rail's transverse curvature under the point.
    #[inline]
    fn trace_rail(
        &self,
        f: &Frame,
        s: f64,
        r: f64,
        drds: f64,
    ) -> Option<([f64; 3], f64, f64, f64)> {
        let (p, zr, ym) = self.trace_point(f, s, r, drds)?;
        let (z, _, kr) = self.rail_at(ym)?;
        Some((p, zr - z, ym, kr))
    }

    /// The trace-line point of a wheel profile point in track axes, its height in the
    /// rail's frame and its rail-frame lateral coordinate mirrored to the left rail; None
    /// where the trace line has no point (a profile slope too steep for the yaw).
    #[inline]
    fn trace_point(&self, f: &Frame, s: f64, r: f64, drds: f64) -> Option<([f64; 3], f64, f64)> {
        let (side, l, c) = (f.side, f.l, f.c);
        let eta = side * (self.params.b0 + s);
        let rp = side * drds; // dR/dη
        let lx2 = l[0] * l[0];
        let m2 = 1.0 - lx2 * (1.0 + rp * rp);
        if m2 <= 0.0 {
            return None;
        }
        let m = m2.sqrt();
        let d = 1.0 - lx2;
        let u = [
            rp * l[0],
            (-rp * lx2 * l[1] + m * l[2]) / d,
            (-rp * lx2 * l[2] - m * l[1]) / d,
        ];
        let p = [
            c[0] + eta * l[0] + r * u[0],
            c[1] + eta * l[1] + r * u[1],
            c[2] + eta * l[2] + r * u[2],
        ];
        // into the rail's frame: translate to its head reference, rotate by −roll, mirror
        let dyv = p[1] - f.origin[0];
        let dzv = p[2] - f.origin[1];
        let [sr, cr] = f.rail_sc;
        let yr = dyv * cr + dzv * sr;
        let zr = -dyv * sr + dzv * cr;
        Some((p, zr, side * yr))
    }

    /// How far the trace line of wheel points `lo..hi` lies beyond the ends of the rail
    /// table at its nearest point, m (0 if a point is over the table or has no trace).
    fn off_rail(&self, side: f64, q: &[f64; 4], rail: &RailState, lo: usize, hi: usize) -> f64 {
        let fr = self.frame(side, q, rail);
        let ends = [
            self.y0,
            self.y0 + (self.rail_table.len() - 1) as f64 / self.per_dy,
        ];
        let mut margin = f64::INFINITY;
        for i in lo..hi {
            let Some((_, _, ym)) = self.trace_point(&fr, self.ws[i], self.wr[i], self.wd[i]) else {
                return 0.0;
            };
            margin = margin.min((ends[0] - ym).max(ym - ends[1]));
        }
        margin.max(0.0)
    }

    /// Smallest gap over wheel points `lo..hi`, walking downhill from `start` (the last
    /// contact point): the gap along a region's trace line has one minimum per valley, and
    /// a worn profile can have two valleys. With `reach` given, the whole trace line is
    /// scanned coarsely and every valley walked down; `alt` keeps the best other valley
    /// found, and without a scan only the two known valleys are walked (the vehicle step
    /// asks for a scan at its converged state and iterates on if a contact has moved to a
    /// new valley). Falls back to a full search when the start is off the rail. The
    /// minimum may lie on the region's edge (see [`Self::interior`]).
    ///
    /// A scan also writes into `reach` how far (in [`Self::moved`]) the wheel may move
    /// before another valley could undercut the two followed: for every coarse point away
    /// from them, its height above the lowest gap over the rate at which the two can
    /// close, each point's gap changing by at most (1 + its wheel slope + the rail's slope
    /// under it) per metre moved.
    #[allow(clippy::too_many_arguments)]
    fn search_from(
        &self,
        side: f64,
        q: &[f64; 4],
        rail: &RailState,
        (lo, hi): (usize, usize),
        start: usize,
        alt: &mut Option<usize>,
        reach: Option<&mut f64>,
    ) -> Option<Hit> {
        let fr = self.frame(side, q, rail);
        let g = |i: usize| {
            self.trace(&fr, self.ws[i], self.wr[i], self.wd[i])
                .map(|t| t.1)
        };
        let walk = |i0: usize, g0: f64| {
            let mut best = Hit { i: i0, gap: g0 };
            for dir in [1isize, -1] {
                let mut i = i0 as isize;
                loop {
                    let j = i + dir;
                    if j < lo as isize || j >= hi as isize {
                        break;
                    }
                    match g(j as usize) {
                        Some(gj) if gj < best.gap => {
                            best = Hit {
                                i: j as usize,
                                gap: gj,
                            };
                            i = j;
                        }
                        _ => break,
                    }
                }
                if best.i != i0 {
                    break;
                }
            }
            best
        };
        let i0 = start.clamp(lo + 1, hi - 2);
        let Some(g0) = g(i0) else {
            *alt = None;
            return self.search(side, q, rail, lo, hi);
        };
        let mut best = walk(i0, g0);
        let mut other: Option<Hit> = None;
        // a valley's minimum: the new best, the best other, or the best's own valley again
        let mut valley = |h: Hit, best: &mut Hit| {
            if h.i.abs_diff(best.i) <= 1 {
                return;
            }
            if h.gap < best.gap {
                other = Some(std::mem::replace(best, h));
            } else if other.is_none_or(|o| h.gap < o.gap) {
                other = Some(h);
            }
        };
        if let Some(reach) = reach {
            // a point's gap, and the rate (per metre moved) at which it can change
            let sample = |i: usize| match (i < hi)
                .then(|| self.trace(&fr, self.ws[i], self.wr[i], self.wd[i]))
            {
                Some(Some((_, gap, ym))) => {
                    let rail_slope = self.rail_at(ym).map_or(0.0, |r| r.1.abs());
                    (gap, 1.0 + rail_slope + self.wd[i].abs())
                }
                _ => (f64::INFINITY, 0.0),
            };
            // walk down from every local minimum of the coarse samples
            let mut coarse = [(f64::INFINITY, 0.0); MAX_COARSE];
            let (mut before, mut at) = (f64::INFINITY, sample(lo));
            let mut i = lo;
            while i < hi {
                if let Some(c) = coarse.get_mut((i - lo) / COARSE) {
                    *c = at;
                }
                let next = sample(i + COARSE);
                if at.0.is_finite() && at.0 <= before && at.0 <= next.0 {
                    valley(walk(i, at.0), &mut best);
                }
                (before, at) = (at.0, next);
                i += COARSE;
            }
            // how far the wheel may move before a coarse point away from both valleys
            // could come below the lowest
            let near = |i: usize, h: Option<Hit>| h.is_some_and(|h| i.abs_diff(h.i) <= 2 * COARSE);
            let best_rate = sample(best.i).1;
            *reach = if hi - lo > MAX_COARSE * COARSE {
                0.0
            } else {
                coarse
                    .iter()
                    .enumerate()
                    .map(|(j, &c)| (lo + j * COARSE, c))
                    .take_while(|&(i, _)| i < hi)
                    .filter(|&(i, _)| !near(i, Some(best)) && !near(i, other))
                    .map(|(_, (gap, rate))| (gap - best.gap) / (rate + best_rate))
                    .fold(REACH_CAP, f64::min)
            };
        } else if let Some(a) = *alt {
            let a = a.clamp(lo + 1, hi - 2);
            if let Some(ga) = g(a) {
                valley(walk(a, ga), &mut best);
            }
        }
        *alt = other.map(|o| o.i);
        Some(best)
    }

    /// How far a wheel has moved across its rail between two poses `[y − rail y, roll −
    /// rail roll, yaw]`: the lateral shift plus the lever times the turns, m (a gap's rate
    /// per metre of it is bounded in [`Self::search_from`]).
    fn moved(&self, from: &[f64; 3], to: &[f64; 3]) -> f64 {
        (to[0] - from[0]).abs() + self.lever * ((to[1] - from[1]).abs() + (to[2] - from[2]).abs())
    }

    /// Is `hit` inside `lo..hi`? A minimum on a region's edge belongs to the neighbouring
    /// region (or to none) and is not a contact of this one.
    fn interior(hit: &Hit, lo: usize, hi: usize) -> bool {
        hit.i > lo && hit.i + 1 < hi
    }

    /// Smallest gap over wheel points `lo..hi` (possibly on the edge).
    fn search(
        &self,
        side: f64,
        q: &[f64; 4],
        rail: &RailState,
        lo: usize,
        hi: usize,
    ) -> Option<Hit> {
        let fr = self.frame(side, q, rail);
        let mut best: Option<Hit> = None;
        for i in lo..hi {
            if let Some((_, gap, _)) = self.trace(&fr, self.ws[i], self.wr[i], self.wd[i]) {
                if best.is_none_or(|b| gap < b.gap) {
                    best = Some(Hit { i, gap });
                }
            }
        }
        best
    }

    /// Contacts of the wheel on `side` (+1 left, −1 right) for wheelset displacements
    /// `q = [y, z, roll, yaw]`, rates `qd`, forward `speed` (m/s) and the rail state.
    pub fn wheel(
        &self,
        side: f64,
        q: &[f64; 4],
        qd: &[f64; 4],
        speed: f64,
        rail: &RailState,
        out: &mut WheelContact,
    ) {
        let n = self.ws.len();
        let regions = [(self.split, n), (0, self.split)];
        let mut hits: [Option<Hit>; 2] = [None, None];
        let pose = [q[0] - rail.y, q[2] - rail.roll, q[3]];
        for (k, &(lo, hi)) in regions.iter().enumerate() {
            out.patches[k] = ContactPatch::default();
            if hi < lo + 3 {
                continue;
            }
            hits[k] = match out.hint[k] {
                Some(h) => {
                    // a scan only if the wheel may have moved far enough since the last
                    // for another valley to undercut the ones followed
                    let scan = out.rescan && self.moved(&out.scanned[k], &pose) >= out.reach[k];
                    let reach = scan.then_some(&mut out.reach[k]);
                    let hit = self.search_from(side, q, rail, (lo, hi), h, &mut out.alt[k], reach);
                    if scan {
                        out.scanned[k] = pose;
                    }
                    hit
                }
                None => {
                    out.alt[k] = None;
                    out.reach[k] = 0.0;
                    if self.moved(&out.scanned[k], &pose) < out.off_rail[k] {
                        None
                    } else {
                        let hit = self.search(side, q, rail, lo, hi);
                        if hit.is_none() {
                            // a point's lateral position moves by at most the distance
                            // moved; half the margin leaves room for the heave and roll
                            // terms of the rail's frame that `moved` leaves out
                            out.off_rail[k] = 0.5 * self.off_rail(side, q, rail, lo, hi);
                            out.scanned[k] = pose;
                        }
                        hit
                    }
                }
            };
            if hits[k].is_some() {
                out.off_rail[k] = 0.0;
            }
            out.hint[k] = hits[k].map(|h| h.i);
        }
        out.rescan = false;
        // A region's minimum on its own outer edge is off the profile: no contact. On the
        // tread/flange split it is the other region's contact passing over, unless that
        // region has no interior minimum, when it is one contact straddling the split.
        let interior =
            |k: usize| hits[k].is_some_and(|h| Self::interior(&h, regions[k].0, regions[k].1));
        let at_split = |k: usize| {
            hits[k].is_some_and(|h| {
                if k == 0 {
                    h.i == self.split
                } else {
                    h.i + 1 == self.split
                }
            })
        };
        let gap = |k: usize| hits[k].map_or(f64::INFINITY, |h| h.gap);
        // a flange minimum inside the tread's patch is that patch again
        let within =
            |sp: &Option<Spread>, i: usize| sp.is_some_and(|a| (a.first..=a.last).contains(&i));
        let mut spreads: [Option<Spread>; 2] = [None; 2];
        for (k, found) in hits.iter().enumerate() {
            let o = 1 - k;
            let straddles =
                at_split(k) && !interior(o) && (gap(k) < gap(o) || (k == 0 && gap(k) == gap(o)));
            if let Some(hit) = *found {
                if hit.gap < 0.0 && (interior(k) || straddles) && !within(&spreads[0], hit.i) {
                    let sp = self.patch(side, q, qd, speed, rail, hit, &mut out.patches[k]);
                    // the next search starts from the patch's deepest point, whichever
                    // ripple of a flat valley this one stopped in, if it is in the region
                    let (lo, hi) = regions[k];
                    if (lo..hi).contains(&sp.deepest.i) {
                        out.hint[k] = Some(sp.deepest.i);
                    }
                    spreads[k] = Some(sp);
                }
            }
        }
        // Two regions' minima in one patch (it spans the split): one contact, the deeper
        // (the tread's when they are the same point).
        if let [Some(a), Some(b)] = spreads {
            if a.first <= b.last && b.first <= a.last {
                let shallower = usize::from(b.deepest.gap >= a.deepest.gap);
                out.patches[shallower] = ContactPatch::default();
            }
        }
    }

    /// The patch of `hit` spread along the wheel profile. It covers the interpenetration
    /// around the hit (the points of the trace line with a negative gap, the gap linear
    /// between profile points), weighted by how far each point interpenetrates beyond
    /// (1 − [`SPREAD`]) of the deepest. Returns the deepest point, the weighted centroid
    /// (where the patch lies) and the weighted mean transverse curvature sum. The walk
    /// crosses the tread/flange split, which is a label of the profile and not an edge of
    /// the patch.
    ///
    /// Unlike the lowest point and the curvatures there, these move continuously with the
    /// pose: where wheel and rail are nearly conformal the gap is flat to within the
    /// profiles' sampling over a millimetre, and its lowest sample jumps between
    /// neighbouring ripples, from one arc of a profile to the next, or to a second valley
    /// that the weights bring in gradually as it deepens.
    fn spread(&self, fr: &Frame, hit: Hit) -> Spread {
        let n = self.ws.len();
        // a point's gap and transverse curvature sum
        let at_point = |j: usize| match self.trace_rail(fr, self.ws[j], self.wr[j], self.wd[j]) {
            Some((_, gap, _, kr)) => (gap, self.wk[j] + kr),
            None => (f64::INFINITY, 0.0),
        };
        // the points' values around the hit, each traced once
        let mut kept = [(f64::NAN, 0.0); 2 * SPREAD_WINDOW + 1];
        let origin = hit.i as isize - SPREAD_WINDOW as isize;
        let mut value = |j: usize| match kept.get_mut((j as isize - origin) as usize) {
            Some(v) if !v.0.is_nan() => *v,
            Some(v) => {
                *v = at_point(j);
                *v
            }
            None => at_point(j),
        };
        // the interpenetration's extent and its deepest point
        let mut deepest = hit;
        let mut ends = [hit.i; 2];
        for (e, dir) in [-1isize, 1].into_iter().enumerate() {
            let mut j = hit.i as isize + dir;
            while j >= 0 && j < n as isize {
                let g = value(j as usize).0;
                if g >= 0.0 {
                    break;
                }
                if g < deepest.gap {
                    deepest = Hit {
                        i: j as usize,
                        gap: g,
                    };
                }
                ends[e] = j as usize;
                j += dir;
            }
        }
        let tau = (1.0 - SPREAD) * deepest.gap;
        // ∫ max(0, w) and its first moment over one interval, w linear from a to b on
        // t ∈ [0, 1]
        let interval = |a: f64, b: f64| -> (f64, f64) {
            match (a > 0.0, b > 0.0) {
                (true, true) => (0.5 * (a + b), (a + 2.0 * b) / 6.0),
                (true, false) => {
                    let t0 = a / (a - b);
                    (0.5 * a * t0, a * t0 * t0 / 6.0)
                }
                (false, true) => {
                    let t0 = a / (a - b);
                    let area = 0.5 * b * (1.0 - t0);
                    (area, area * (t0 + 2.0 * (1.0 - t0) / 3.0))
                }
                (false, false) => (0.0, 0.0),
            }
        };
        // over the interpenetration and one point either side, where the gap turns positive
        let (from, to) = (ends[0].saturating_sub(1), (ends[1] + 1).min(n - 1));
        let (mut area, mut moment) = (0.0, 0.0);
        let (mut weight, mut curvature) = (0.0, 0.0);
        let mut before = f64::NEG_INFINITY;
        for j in from..=to {
            let (g, k) = value(j);
            let w = tau - g;
            if j > from {
                let (da, dm) = interval(before, w);
                area += da;
                moment += (j - 1) as f64 * da + dm;
            }
            if w > 0.0 {
                weight += w;
                curvature += w * k;
            }
            before = w;
        }
        // a neighbour off the rail table (an infinite gap) leaves the area NaN: the patch is
        // then at its deepest point
        let at = if area > 0.0 {
            moment / area
        } else {
            deepest.i as f64
        };
        Spread {
            deepest,
            at: at.clamp(0.0, (n - 1) as f64),
            first: ends[0],
            last: ends[1],
            curvature: if weight > 0.0 {
                curvature / weight
            } else {
                value(deepest.i).1
            },
        }
    }

    /// Spread a hit into its patch ([`Self::spread`]) and evaluate its forces. Returns the
    /// patch's spread.
    #[allow(clippy::too_many_arguments)]
    fn patch(
        &self,
        side: f64,
        q: &[f64; 4],
        qd: &[f64; 4],
        speed: f64,
        rail: &RailState,
        hit: Hit,
        out: &mut ContactPatch,
    ) -> Spread {
        let fr = self.frame(side, q, rail);
        let spread = self.spread(&fr, hit);
        let j = (spread.at.floor() as usize).min(self.ws.len() - 2);
        let t = spread.at - j as f64;
        let lerp = |v: &[f64]| v[j] + t * (v[j + 1] - v[j]);
        let (s, r, drds) = (lerp(&self.ws), lerp(&self.wr), lerp(&self.wd));
        let Some((p, _, ym)) = self.trace_point(&fr, s, r, drds) else {
            return spread;
        };
        let Some((_, slope_l, _)) = self.rail_at(ym) else {
            return spread;
        };
        let pr = &self.params;
        // rail-frame slope (mirrored back for the right rail) and normal, then to track axes
        let slope = side * slope_l;
        let hyp = (1.0 + slope * slope).sqrt();
        let (sr, cr) = rail.roll.sin_cos();
        let (nyr, nzr) = (-slope / hyp, 1.0 / hyp);
        let nrm = [0.0, nyr * cr - nzr * sr, nyr * sr + nzr * cr];
        let cos_d = 1.0 / hyp;
        // the deepest sample's gap: continuous in the pose, as the lowest of continuous
        // functions (a refined minimum between samples jumps where the lowest sample does)
        let compression = -spread.deepest.gap * cos_d;
        // Hertz: curvature sums (wheel in the rolling direction cos δ / r; rail straight;
        // transversely the patch's mean)
        let a_sum = 0.5 * cos_d / r;
        let b_sum = (0.5 * spread.curvature).max(0.1 * a_sum);
        let k = Curvatures { a_sum, b_sum };
        let gc = match pr.constant {
            HertzConstant::Zhai => hertz::zhai_constant(self.kind, r),
            HertzConstant::Exact => hertz::exact_constant(k, pr.e, pr.nu),
        };
        let nf = hertz::normal_force(compression, gc);
        let (a, b) = hertz::ellipse(k, nf, pr.e, pr.nu);
        // kinematics: wheel material velocity at P minus rail material velocity at P
        let rho = [p[0], p[1] - q[0], p[2] - (pr.r0 + q[1] - self.z_ref)];
        let (sp, cp) = q[2].sin_cos();
        let (sy, cy) = q[3].sin_cos();
        let l = [-cp * sy, cp * cy, sp];
        let spin = speed / self.r_roll;
        let om = [qd[2] + spin * l[0], spin * l[1], qd[3] + spin * l[2]];
        let cross = [
            om[1] * rho[2] - om[2] * rho[1],
            om[2] * rho[0] - om[0] * rho[2],
            om[0] * rho[1] - om[1] * rho[0],
        ];
        let dyv = p[1] - (side * self.rail_offset + rail.y);
        let dzv = p[2] - rail.z;
        let dv = [
            speed + cross[0],
            qd[0] + cross[1] - (rail.vy - rail.vroll * dzv),
            qd[1] + cross[2] - (rail.vz + rail.vroll * dyv),
        ];
        let e2 = [0.0, nrm[2], -nrm[1]];
        // A wheel at rest has no creepage (creep forces need rolling); standing trains.
        let xi = if speed > 0.0 {
            [
                dv[0] / speed,
                (dv[1] * e2[1] + dv[2] * e2[2]) / speed,
                ((om[0] - rail.vroll) * nrm[0] + om[1] * nrm[1] + om[2] * nrm[2]) / speed,
            ]
        } else {
            [0.0; 3]
        };
        let shear = pr.e / (2.0 * (1.0 + pr.nu));
        let f = creep_coefficients(a, b, shear, pr.nu);
        let (fx, fy, mz) = creep_forces(xi, f, nf, pr.mu);
        *out = ContactPatch {
            active: nf > 0.0,
            point: p,
            normal: nrm,
            compression,
            normal_force: nf,
            force: [fx, nf * nrm[1] + fy * e2[1], nf * nrm[2] + fy * e2[2]],
            spin_moment: mz,
            rolling_radius: r,
            angle: slope.atan(),
            creepage: xi,
            ellipse: [a, b],
        };
        spread
    }

    /// Contacts of both wheels (left, right) and the generalized forces they put on the
    /// wheelset DOFs `[y, z, roll, yaw]`.
    pub fn wheelset(
        &self,
        q: &[f64; 4],
        qd: &[f64; 4],
        speed: f64,
        rails: &[RailState; 2],
        out: &mut [WheelContact; 2],
    ) -> [f64; 4] {
        let mut gen = [0.0; 4];
        for (w, side) in [1.0, -1.0].into_iter().enumerate() {
            self.wheel(side, q, qd, speed, &rails[w], &mut out[w]);
            for p in out[w].patches.iter().filter(|p| p.active) {
                let rho = [
                    p.point[0],
                    p.point[1] - q[0],
                    p.point[2] - (self.params.r0 + q[1] - self.z_ref),
                ];
                let f = p.force;
                let m = [
                    rho[1] * f[2] - rho[2] * f[1] + p.spin_moment * p.normal[0],
                    rho[2] * f[0] - rho[0] * f[2] + p.spin_moment * p.normal[1],
                    rho[0] * f[1] - rho[1] * f[0] + p.spin_moment * p.normal[2],
                ];
                gen[0] += f[1];
                gen[1] += f[2];
                gen[2] += m[0];
                gen[3] += m[2];
            }
        }
        gen
    }

    /// Smallest vertical gap of the wheel on `side` over its whole profile.
    fn min_gap(&self, side: f64, q: &[f64; 4]) -> Option<f64> {
        let fr = self.frame(side, q, &RailState::default());
        (0..self.ws.len())
            .filter_map(|i| self.trace(&fr, self.ws[i], self.wr[i], self.wd[i]))
            .map(|t| t.1)
            .min_by(f64::total_cmp)
    }

    /// Contact geometry of the table method: for a wheelset displaced laterally by `y`
    /// with yaw `yaw`, find the height and roll at which both wheels touch (compression
    /// 1 µm), and return `(z, roll, [left, right])`, each wheel's
    /// `(rolling radius, contact angle, contact-point y)` of its most compressed patch.
    pub fn geometry_at(&self, y: f64, yaw: f64) -> Result<(f64, f64, [PointGeometry; 2])> {
        let mut q = [y, 0.0, 0.0, yaw];
        let eps = 1.0e-6;
        let gaps = |q: &[f64; 4]| -> Result<[f64; 2]> {
            match (self.min_gap(1.0, q), self.min_gap(-1.0, q)) {
                (Some(l), Some(r)) => Ok([l + eps, r + eps]),
                _ => Err(Error::input(format!(
                    "contact geometry: at y = {y} m a wheel runs off its rail"
                ))),
            }
        };
        // Newton on (z, roll) with a finite-difference Jacobian (a flange contact makes the
        // gap's roll derivative much larger than b0)
        for _ in 0..60 {
            let g = gaps(&q)?;
            if g[0].abs().max(g[1].abs()) < 1e-12 {
                break;
            }
            let h = 1e-7;
            let mut j = [[0.0; 2]; 2];
            for (c, k) in [1usize, 2].into_iter().enumerate() {
                let mut qh = q;
                qh[k] += h;
                let gh = gaps(&qh)?;
                j[0][c] = (gh[0] - g[0]) / h;
                j[1][c] = (gh[1] - g[1]) / h;
            }
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if det.abs() < 1e-12 {
                break;
            }
            q[1] -= (j[1][1] * g[0] - j[0][1] * g[1]) / det;
            q[2] -= (-j[1][0] * g[0] + j[0][0] * g[1]) / det;
        }
        let mut out = [(0.0, 0.0, 0.0); 2];
        for (w, side) in [1.0, -1.0].into_iter().enumerate() {
            let mut c = WheelContact::default();
            self.wheel(side, &q, &[0.0; 4], 1.0, &RailState::default(), &mut c);
            let best = c
                .patches
                .iter()
                .filter(|p| p.active)
                .max_by(|a, b| a.compression.total_cmp(&b.compression))
                .ok_or_else(|| {
                    Error::input(format!(
                        "contact geometry: at y = {y} m a wheel found no contact"
                    ))
                })?;
            out[w] = (best.rolling_radius, best.angle, best.point[1]);
        }
        Ok((q[1], q[2], out))
    }
}
