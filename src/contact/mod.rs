//! Wheel–rail contact: profiles, contact geometry by the trace-line method (with the jump
//! to flange contact), Hertz normal force, Kalker creep forces saturated by
//! Shen–Hedrick–Elkins.
//!
//! The rail state under each wheel ([`RailState`]) is an input and the contact forces on
//! each wheel ([`WheelContact`]: force vector and point of application of every contact
//! patch) are the output, so the same code serves a rigid irregular track and the rails
//! of a bridge.

pub mod conicity;
pub mod creep;
pub mod geometry;
pub mod hertz;
pub mod profile;
pub(crate) mod table;

pub use geometry::{ContactModel, ContactParams, HertzConstant};

/// The state of the rail under one wheel, in track axes: displacement of the rail-head
/// reference point (crown centre) laterally and vertically, roll of the rail section about
/// +x, and their rates. On a rigid track it is the irregularity.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RailState {
    /// Lateral displacement, m (+y, to the left).
    pub y: f64,
    /// Vertical displacement, m (+z up).
    pub z: f64,
    /// Roll about +x, rad.
    pub roll: f64,
    /// Lateral velocity, m/s.
    pub vy: f64,
    /// Vertical velocity, m/s.
    pub vz: f64,
    /// Roll rate, rad/s.
    pub vroll: f64,
}

/// One contact patch: where it is and the force the rail applies to the wheel there.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactPatch {
    /// In contact (penetration > 0)?
    pub active: bool,
    /// Contact point in track axes: x relative to the wheelset centre, y lateral, z height
    /// relative to the nominal rail crown, m.
    pub point: [f64; 3],
    /// Unit normal (from the rail into the wheel).
    pub normal: [f64; 3],
    /// Normal compression, m.
    pub compression: f64,
    /// Normal force, N.
    pub normal_force: f64,
    /// Force on the wheel (normal plus creep), track axes, N. The rail receives −force.
    pub force: [f64; 3],
    /// Spin creep moment about the normal, N m (on the wheel).
    pub spin_moment: f64,
    /// Wheel rolling radius at the contact point, m.
    pub rolling_radius: f64,
    /// Contact angle (slope of the rail surface at the contact, track axes), rad.
    pub angle: f64,
    /// Creepages ξx, ξy (–) and spin ξsp (1/m).
    pub creepage: [f64; 3],
    /// Contact-ellipse semi-axes a (rolling direction), b, m.
    pub ellipse: [f64; 2],
}

/// The contact of one wheel: a tread patch and a flange patch (two-point contact when
/// both are active).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WheelContact {
    /// Tread patch, then flange patch.
    pub patches: [ContactPatch; 2],
    /// Where each region's contact point was last found (wheel-profile point index), to
    /// start the next search there.
    pub hint: [Option<usize>; 2],
    /// For each region, the lowest point of a second valley of the gap (a worn profile
    /// has two along a trace line), from the last coarse scan.
    pub alt: [Option<usize>; 2],
    /// Scan the whole trace line coarsely for valleys at the next evaluation (set for the
    /// converged state of each vehicle step; between scans only the known valleys are
    /// followed). The scan is skipped while the wheel has not moved far enough since the
    /// last one for another valley to have undercut the known ones.
    pub rescan: bool,
    /// For each region, how far (m, lateral shift plus lever times turns) the wheel may
    /// move from its pose at the last scan before another valley could undercut the known
    /// ones (0: no scan yet).
    pub reach: [f64; 2],
    /// For each region, the wheel's pose across its rail at the last scan: lateral
    /// position and roll relative to the rail's, and yaw.
    pub scanned: [[f64; 3]; 2],
    /// For each region whose trace line the last full search found wholly off the rail
    /// table, how far (as `reach`) the wheel may move from `scanned` before a point of it
    /// could reach the table: half its distance from the table's edge (0: on the rail).
    /// Until then the region has no contact and is not searched.
    pub off_rail: [f64; 2],
}

impl WheelContact {
    /// Force of the rail on the wheel, all patches summed (N, track axes); the rail
    /// receives its opposite.
    pub fn force(&self) -> [f64; 3] {
        let mut f = [0.0; 3];
        for p in self.patches.iter().filter(|p| p.active) {
            for (a, b) in f.iter_mut().zip(&p.force) {
                *a += b;
            }
        }
        f
    }

    /// Vertical wheel force P (N, upward on the wheel).
    pub fn vertical(&self) -> f64 {
        self.patches.iter().map(|p| p.force[2]).sum()
    }
    /// Lateral wheel force Q (N, +y on the wheel).
    pub fn lateral(&self) -> f64 {
        self.patches.iter().map(|p| p.force[1]).sum()
    }
}
