//! A ballasted two-layer track laid on a deck line (Zhu et al. 2019, Table 1): two rails as
//! beams on rail pads, half-sleepers as lumped masses, ballast springs from the
//! half-sleepers to the deck, and the same track continued on rigid ground for an approach
//! length before and after the bridge, so a train can enter in equilibrium.
//!
//! Choices, stated:
//! * Sleepers sit on deck nodes: the deck beams under the track are split at the sleeper
//!   positions (every `spacing` metres of deck line), so each ballast spring acts on a deck
//!   node. The split keeps the deck's element ids (the first piece of a beam keeps its id).
//! * Each rail seat is one half-sleeper node (3 DOFs, mass `sleeper_mass`), joined to its
//!   rail node by a pad and to the deck by a ballast spring. The ballast spring's deck end
//!   is a rigid-link slave of the deck node, offset to the rail's side and down to the deck
//!   line, so the deck's torsion is loaded as the rails' side is.
//! * Axes of the spring values: x along the track (longitudinal), y lateral, z vertical
//!   (global axes; the deck line is taken to run along +x).
//! * The ballast's mass (density × `ballast_area` × sleeper spacing) is lumped on the deck
//!   nodes under it, on the bridge only: the approach's ballast rests on the ground.
//! * The rails do not roll (rx fixed at every rail node): the pads carry translations only,
//!   so nothing else would hold the roll of a rail hundreds of metres long, whose torsion
//!   the usual two-layer model leaves out; the rails bend vertically and laterally.

use crate::model::element::beam::Beam;
use crate::model::{ElementDef, Material, Model, Section};
use crate::{Error, Result};

/// Most sleepers a rail may have: 600 km of track at 0.6 m, far beyond any bridge and its
/// approaches, so that a mistyped length fails at once instead of exhausting the memory.
const MAX_SLEEPERS: usize = 1_000_000;
/// Rail properties; the default is the CHN60 rail (the `RailParams` of the
/// VTCM_simulation repository, 2099193635/VTCM_simulation): 60.64 kg/m, E 2.059e11 Pa, Iy 3.217e-5 m⁴ (vertical bending),
/// Iz 5.24e-6 m⁴. The torsion constant 2.0e-6 m⁴ is an assumption (not in the reference).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailProps {
    /// Material of the rail steel.
    pub material: Material,
    /// Section of the rail (local z = global z: `iy` is vertical bending).
    pub section: Section,
}

impl Default for RailProps {
    fn default() -> Self {
        let rho = 7860.0;
        let a = 60.64 / rho;
        RailProps {
            material: Material {
                e: 2.059e11,
                nu: 0.3,
                rho,
            },
            section: Section {
                a,
                iy: 3.217e-5,
                iz: 5.24e-6,
                j: 2.0e-6,
                ip: 3.741e-5,
                extra_mass: 0.0,
            },
        }
    }
}

/// Spring–dashpot constants in x (longitudinal), y (lateral), z (vertical).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layer {
    /// Stiffness (N/m).
    pub k: [f64; 3],
    /// Damping (N·s/m).
    pub c: [f64; 3],
}

/// The track to lay.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackSpec {
    /// Deck line: node ids in order, consecutive ones joined by deck beams.
    pub deck: Vec<usize>,
    /// Distance between the rail centrelines (m).
    pub gauge: f64,
    /// Lateral distance of the track's centreline from the deck line (m, +y to the left):
    /// a track off the axis loads the deck eccentrically (through the rigid links from
    /// the deck line to the ballast), so a train twists it.
    pub offset: f64,
    /// Sleeper spacing (m).
    pub spacing: f64,
    /// Height of the rails above the deck line (m).
    pub height: f64,
    /// Length of track on rigid ground before and after the bridge (m).
    pub approach: f64,
    /// Rail properties.
    pub rail: RailProps,
    /// Rail pad per rail seat (Table 1: k 50/280/50 MN/m, c 10/50/10 kN·s/m in x/y/z).
    pub pad: Layer,
    /// Ballast per rail seat (Table 1: k 40/120/40 MN/m, c 52/70/52 kN·s/m in x/y/z).
    pub ballast: Layer,
    /// Mass of one half-sleeper (kg).
    pub sleeper_mass: f64,
    /// Ballast density (kg/m³).
    pub ballast_density: f64,
    /// Ballast cross-section carried by the deck (m²).
    pub ballast_area: f64,
}

impl TrackSpec {
    /// The paper's track (Table 1) on the given deck line, with the defaults above.
    pub fn new(deck: Vec<usize>) -> Self {
        TrackSpec {
            deck,
            gauge: 1.5,
            offset: 0.0,
            spacing: 0.6,
            height: 0.6,
            approach: 30.0,
            rail: RailProps::default(),
            pad: Layer {
                k: [50e6, 280e6, 50e6],
                c: [10e3, 50e3, 10e3],
            },
            ballast: Layer {
                k: [40e6, 120e6, 40e6],
                c: [52e3, 70e3, 52e3],
            },
            sleeper_mass: 125.5,
            ballast_density: 1800.0,
            ballast_area: 1.2,
        }
    }
}

/// The deck line through `deck`: each pair of consecutive nodes, or, where a track laid
/// before split the beam between them at its sleepers, the chain of beam pieces that now
/// joins them (so that a second track can be laid on the same deck nodes).
fn deck_line(model: &Model, deck: &[usize]) -> Vec<usize> {
    let mut beams_at: std::collections::HashMap<usize, Vec<usize>> = Default::default();
    for e in &model.elements {
        if let ElementDef::Beam(b) = e {
            beams_at.entry(b.nodes[0]).or_default().push(b.nodes[1]);
            beams_at.entry(b.nodes[1]).or_default().push(b.nodes[0]);
        }
    }
    let mut line = vec![deck[0]];
    for w in deck.windows(2) {
        let (b, xb) = (w[1], model.nodes[w[1]][0]);
        let mut cur = w[0];
        // follow the pieces towards b: the neighbour ahead along x, nearest first
        while cur != b {
            let xc = model.nodes[cur][0];
            let next = beams_at.get(&cur).and_then(|ns| {
                ns.iter()
                    .copied()
                    .filter(|&n| model.nodes[n][0] > xc && model.nodes[n][0] <= xb)
                    .min_by(|&p, &q| model.nodes[p][0].total_cmp(&model.nodes[q][0]))
            });
            // without a piece towards b, the pair is left for the check that names it
            cur = next.filter(|&n| n == b || !deck.contains(&n)).unwrap_or(b);
            line.push(cur);
        }
    }
    line
}

/// The track as laid: what a train runs on.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Rail nodes, left rail (y > 0) then right rail, in running order (+x).
    pub rail_nodes: [Vec<usize>; 2],
    /// Rail beam elements, left then right, in running order.
    pub rail_elements: [Vec<usize>; 2],
    /// Half-sleeper nodes under the left and right rail.
    pub sleepers: [Vec<usize>; 2],
    /// Track coordinate (x) of each rail node.
    pub x: Vec<f64>,
    /// Where the deck part of the track begins and ends (x).
    pub bridge: [f64; 2],
    /// The deck node under each sleeper station on the bridge, in running order.
    pub deck_nodes: Vec<usize>,
}

/// Lay `spec` on `model`; returns the track.
pub fn lay_track(model: &mut Model, spec: &TrackSpec) -> Result<Track> {
    let ctx = "track";
    if spec.deck.len() < 2 {
        return Err(Error::input(format!(
            "{ctx}: 'deck' needs at least two deck nodes, got {}",
            spec.deck.len()
        )));
    }
    for (k, v) in [
        ("gauge", spec.gauge),
        ("spacing", spec.spacing),
        ("sleeper_mass", spec.sleeper_mass),
    ] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(Error::input(format!("{ctx}: '{k}' must be > 0, got {v}")));
        }
    }
    if !spec.offset.is_finite() {
        return Err(Error::input(format!(
            "{ctx}: 'offset' must be a finite distance, got {}",
            spec.offset
        )));
    }
    for (k, v) in [
        ("approach", spec.approach),
        ("ballast_density", spec.ballast_density),
        ("ballast_area", spec.ballast_area),
    ] {
        if !(v >= 0.0 && v.is_finite()) {
            return Err(Error::input(format!("{ctx}: '{k}' must be >= 0, got {v}")));
        }
    }
    spec.rail.material.check()?;
    spec.rail.section.check()?;
    for &n in &spec.deck {
        model.check_node(ctx, n)?;
    }
    let deck_line = deck_line(model, &spec.deck);
    // The deck beams joining consecutive deck nodes, and the deck line's stations.
    let mut beams = Vec::with_capacity(deck_line.len() - 1);
    for w in deck_line.windows(2) {
        let e = model
            .elements
            .iter()
            .position(|e| {
                matches!(e, ElementDef::Beam(b)
                    if b.nodes == [w[0], w[1]] || b.nodes == [w[1], w[0]])
            })
            .ok_or_else(|| {
                Error::input(format!(
                    "{ctx}: deck nodes {} and {} are not joined by a beam",
                    w[0], w[1]
                ))
            })?;
        let (xa, xb) = (model.nodes[w[0]], model.nodes[w[1]]);
        if xb[0] <= xa[0] {
            return Err(Error::input(format!(
                "{ctx}: the deck line must run towards +x; node {} (x = {}) follows node {} (x = {})",
                w[1], xb[0], w[0], xa[0]
            )));
        }
        beams.push(e);
    }
    // Sleepers every `spacing` along x from the first deck node. A station within
    // `snap` of a deck node sits on that node (its ballast spring reaches it through the
    // rigid link's offset); the others split the deck beam there. Without the snap a split
    // could leave a deck piece of a micrometre, whose stiffness ruins the conditioning.
    let x0 = model.nodes[deck_line[0]][0];
    let x1 = model.nodes[*deck_line.last().expect("two nodes")][0];
    let snap = 0.1 * spec.spacing;
    let sleepers = ((x1 - x0) + 2.0 * spec.approach) / spec.spacing;
    if sleepers > MAX_SLEEPERS as f64 {
        return Err(Error::input(format!(
            "{ctx}: {:.3e} m of deck and approaches at a spacing of {} m would lay {sleepers:.3e} sleepers a rail, more than the {MAX_SLEEPERS} a model may hold; check 'approach' and 'spacing'",
            (x1 - x0) + 2.0 * spec.approach,
            spec.spacing
        )));
    }
    let nst = ((x1 - x0) / spec.spacing + 1e-9).floor() as usize;
    let mut stations_on_deck: Vec<(f64, usize)> = Vec::with_capacity(nst + 1);
    let mut splits: Vec<Vec<f64>> = vec![Vec::new(); beams.len()];
    let mut k = 0;
    for st in 0..=nst {
        let x = x0 + st as f64 * spec.spacing;
        while k + 1 < beams.len() && x >= model.nodes[deck_line[k + 1]][0] {
            k += 1;
        }
        let (a, b) = (deck_line[k], deck_line[k + 1]);
        let (xa, xb) = (model.nodes[a][0], model.nodes[b][0]);
        if x - xa < snap {
            stations_on_deck.push((x, a));
        } else if xb - x < snap {
            stations_on_deck.push((x, b));
        } else {
            splits[k].push(x);
        }
    }
    for (k, &e) in beams.iter().enumerate() {
        let xs = &splits[k];
        if xs.is_empty() {
            continue;
        }
        let (a, b) = (deck_line[k], deck_line[k + 1]);
        let (xa, xb) = (model.nodes[a][0], model.nodes[b][0]);
        // Fractions along the beam's own node order.
        let ElementDef::Beam(Beam { nodes, .. }) = model.elements[e] else {
            unreachable!("checked above");
        };
        let reversed = nodes[0] == b;
        let at: Vec<f64> = if reversed {
            xs.iter().rev().map(|x| (xb - x) / (xb - xa)).collect()
        } else {
            xs.iter().map(|x| (x - xa) / (xb - xa)).collect()
        };
        let mut chain = model.split_beam(e, &at)?;
        if reversed {
            chain.reverse();
        }
        stations_on_deck.extend(xs.iter().copied().zip(chain[1..].iter().copied()));
    }
    stations_on_deck.sort_by(|p, q| p.0.total_cmp(&q.0));
    let deck_at: Vec<usize> = stations_on_deck.iter().map(|p| p.1).collect();
    let mat = model.add_material(spec.rail.material)?;
    let sec = model.add_section(spec.rail.section)?;
    let napp = (spec.approach / spec.spacing).round() as usize;
    let half = spec.gauge / 2.0;
    let mut track = Track {
        rail_nodes: [Vec::new(), Vec::new()],
        rail_elements: [Vec::new(), Vec::new()],
        sleepers: [Vec::new(), Vec::new()],
        x: Vec::new(),
        bridge: [x0, x1],
        deck_nodes: deck_at.clone(),
    };
    // Stations: approach before, deck, approach after; each with its deck node (if any)
    // and the deck line's height.
    let z_in = model.nodes[deck_line[0]][2];
    let z_out = model.nodes[*deck_line.last().expect("two nodes")][2];
    let mut stations: Vec<(f64, Option<usize>, f64)> = Vec::new();
    for k in (1..=napp).rev() {
        stations.push((x0 - k as f64 * spec.spacing, None, z_in));
    }
    for &(x, d) in &stations_on_deck {
        stations.push((x, Some(d), model.nodes[d][2]));
    }
    let x_last = stations.last().map_or(x1, |s| s.0);
    for k in 1..=napp {
        stations.push((x_last + k as f64 * spec.spacing, None, z_out));
    }
    for &(x, deck, z) in &stations {
        track.x.push(x);
        for (side, y) in [(0, spec.offset + half), (1, spec.offset - half)] {
            let rail = model.add_node([x, y, z + spec.height])?;
            let sleeper = model.add_node([x, y, z + 0.5 * spec.height])?;
            model.add_mass(sleeper, spec.sleeper_mass)?;
            let pad = model.add_spring(rail, sleeper, spec.pad.k, spec.pad.c)?;
            let base = model.add_node([x, y, z])?;
            match deck {
                Some(d) => model.add_rigid(d, base)?,
                None => model.fix(base, "all")?,
            }
            let ballast = model.add_spring(sleeper, base, spec.ballast.k, spec.ballast.c)?;
            model.track_elements.extend([pad, ballast]);
            model.track_nodes.extend([rail, sleeper]);
            if let Some(&prev) = track.rail_nodes[side].last() {
                let e = model.add_beam(prev, rail, mat, sec, Some([0.0, 0.0, 1.0]))?;
                track.rail_elements[side].push(e);
                model.track_elements.push(e);
            }
            track.rail_nodes[side].push(rail);
            track.sleepers[side].push(sleeper);
        }
        if let Some(d) = deck {
            model.add_mass(d, spec.ballast_density * spec.ballast_area * spec.spacing)?;
        }
    }
    for r in &track.rail_nodes {
        for &n in r {
            model.fix(n, "rx")?;
        }
    }
    Ok(track)
}
