// Bridge generators. Each returns a map with the model and the ids a script needs.
//
// cable_stayed(o) without `spans` (the quickstart's bridge): a two-span cable-stayed bridge
// with one H-shaped pylon and two cable planes (a fishbone model: one deck spine beam,
// cable anchors tied to it by rigid links).
//
// Options (all optional; SI units):
//   span      length of each span (m), default 200
//   (the deck element length is span / (2·(stays + 1)); stays anchor at every 2nd deck node,
//   so that the anchors, the pylon and the abutments are equally spaced)
//   stays     stays per side per plane, default 10
//   segments  cable segments per stay (1 = OECS with Ernst's modulus), default 10
//   plane     half distance between the cable planes (m), default 12
//   tower     pylon height above the deck (m), default 100; foundation 40 m below the deck
//
// Returns #{ model, deck: [spine node ids, west to east], tower_left, tower_right,
//            stays: [cable ids], anchors: [deck anchor node of each stay],
//            mid: [midspan nodes], supports: [every supported node], longest: cable id }
// Properties are typical of a steel box-girder railway bridge with concrete pylons; they are
// illustrative, not those of a real bridge.
//
// cable_stayed(#{ spans: [...], ... }): multi-span, multi-tower cable-stayed bridges.
//
// A fishbone model: one deck spine beam on the bridge axis (z = 0), the cable anchors tied
// to it by rigid arms at y = ±plane; towers of beam-columns fixed at their foundation; the
// deck hung at each tower from a cross-beam by two stiff vertical ties (at y = ±plane, so
// that they also hold the deck's torsion), which m.shape levels like stays; lateral
// restraint at every tower and longitudinal restraint at one. Deck nodes fall on every
// support, anchor and midspan, and elements are at most `element` long.
//
// Options (SI units; all but spans optional):
//   spans         span lengths, west to east (m)
//   towers        support indices (0 = west end) that carry a tower; default every interior
//                 support for two or three spans, else required; other interior supports
//                 are auxiliary piers (vertical, lateral and torsional support)
//   fixed_tower   index into towers of the tower that holds the deck along the bridge
//                 (default the middle one)
//   height        tower height above the deck (m), default 100; base: foundation depth
//                 below the deck (m), default 40
//   tower_shape   "H" (two legs at ±plane, cable planes vertical) or "Y" (two legs that
//                 meet at `merge` above the deck, a single column above with the anchors
//                 at ±column); default "H"
//   merge         Y: height of the legs' junction above the deck (m), default 0.35 height;
//   column        Y: half width between the column's anchor points (m), default 1.5
//   leg_clear     Y: clearance of the legs outside the cable planes at deck level, default 4
//   planes        1 (on the axis; Y towers only) or 2 cable planes, default 2
//   plane         half distance between the cable planes (m), default 12
//   layout        "fan" (every stay at anchor_high), "semi-harp" (tower anchors spread
//                 evenly from anchor_low to anchor_high), "harp" (parallel stays, tower
//                 anchor height proportional to the deck anchor's distance); default
//                 "semi-harp"
//   anchor_low, anchor_high   tower anchorage heights above the deck (m), default 0.6 and
//                 0.96 of height
//   stays         stays per tower side per plane, default 10
//   spacing       deck anchor spacing (m), default 14; first: distance of the first deck
//                 anchor from the tower (m), default 2 spacing
//   back_spacing, back_first   the same on the side of an end tower that faces the end of
//                 the bridge (default spacing and first)
//   segments      cable segments per stay (1 = OECS with Ernst's modulus), default 10
//   cable         #{ e, rho, area: [shortest, longest] } stay steel: modulus (1.95e11 Pa),
//                 density with sheath (8900 kg/m³), metallic area growing linearly from
//                 the stay nearest the tower to the farthest (m², default [0.009, 0.0157])
//   stabilising   #{ tower, offsets, heights, tension, area, segments }: cables from the
//                 top of towers[tower] to the deck at each offset (m) from every other
//                 tower, on the side facing `tower`, anchored at heights above the deck
//                 (one per offset); initial force (N), area (m²), segments (default 20)
//   deck          section options of the spine (see section()); default a steel box
//                 girder, see box_girder(); material: #{ e, nu, rho } of the deck (steel)
//   tower_section section options of the column (an H tower's legs; up axis along the
//                 bridge: iy resists longitudinal bending); default hollow_box(10, 14,
//                 1.5, 1.75); leg_section: a Y tower's legs, cross_section: the cross-beams
//                 (both default tower_section);
//                 tower_material: #{ e, nu, rho }, default C50 (3.45e10 Pa, 2600 kg/m³)
//   tie_height    height of the cross-beam the deck hangs from (m), default 6
//   element       longest deck element (m), default spacing / 2; tower_element: longest
//                 tower element (m), default 4
//
// Returns #{ model, deck: [spine nodes, west to east], x: [their x], supports: [support
// x], towers: [#{ x, top, column: [nodes, bottom to top], legs: [[..], [..]] }], tops,
// stays, anchors (the deck arm node of each stay), tower_anchors, stay_tower (the tower
// index of each stay), stabilisers, stabiliser_anchors, ties, tie_nodes (the deck arm
// node of each tie), mid: [midspan spine node of each span], shape: #{ nodes, cables }
// for m.shape (every stay levels its deck anchor and each tie the deck at its tower; a
// stay anchored over a pier, where the deck cannot move, and the stabilising cables keep
// their initial force; add hold targets with cables of your own to hold tower tops),
// longest, shortest (stay ids) }.
fn cable_stayed(o) {
    if "spans" in o { return cable_stayed_spans(o); }
    check_keys(o, "bridges::cable_stayed", ["span", "stays", "segments", "plane", "tower", "spans"]);
    let span = if "span" in o { o.span } else { 200.0 };
    let nstay = if "stays" in o { o.stays } else { 10 };
    let dx = span / (2.0 * (nstay + 1));
    let segs = if "segments" in o { o.segments } else { 10 };
    let b = if "plane" in o { o.plane } else { 12.0 };
    let h = if "tower" in o { o.tower } else { 100.0 };

    let m = model();
    m.gravity(9.81);
    let steel = material(#{ e: 2.06e11, nu: 0.3, rho: 7850.0 });
    let concrete = material(#{ e: 3.45e10, nu: 0.2, rho: 2500.0 });
    // Steel box deck with ballasted track: 12 t/m of ballast, track and equipment.
    let deck = section(#{ a: 1.2, iy: 3.0, iz: 60.0, j: 8.0, extra_mass: 12000.0 });
    let leg = section(#{ a: 16.0, iy: 60.0, iz: 45.0, j: 80.0 });
    let cross = section(#{ a: 10.0, iy: 25.0, iz: 20.0, j: 30.0 });

    // Deck spine at z = 0, y = 0.
    let n = 4 * (nstay + 1);
    let mid_i = n / 2;
    let deck_nodes = [];
    for i in 0..=n { deck_nodes.push(m.node(i * dx, 0.0, 0.0)); }
    for i in 0..n { m.beam(deck_nodes[i], deck_nodes[i + 1], steel, deck); }
    // Abutments: pinned at the west end, sliding along x at the east end; torsion held.
    m.fix(deck_nodes[0], "x y z rx");
    m.fix(deck_nodes[n], "y z rx");

    // H-shaped pylon at midbridge: two legs at y = ±b, from −40 m to +h, two cross-beams.
    let xt = mid_i * dx;
    let legs = [];
    for side in [1.0, -1.0] {
        let ids = [];
        let z = -40.0;
        while z <= h + 1e-9 {
            ids.push(m.node(xt, side * b, z));
            z += 4.0;
        }
        m.fix(ids[0], "all");
        for i in 0..ids.len() - 1 { m.beam(ids[i], ids[i + 1], concrete, leg, #{ up: [1.0, 0.0, 0.0] }); }
        legs.push(ids);
    }
    // Leg node index at height z (legs have a node every 4 m from −40 m).
    let at = |z| ((z + 40.0) / 4.0).round().to_int();
    let lower = at.call(-4.0);
    let upper = at.call(h - 40.0);
    for k in [lower, upper] {
        m.beam(legs[0][k], legs[1][k], concrete, cross);
    }
    // The deck rests on the lower cross-beam through a bearing, free along the bridge.
    let bearing = m.node(xt, 0.0, -4.0);
    m.rigid(legs[0][lower], bearing);
    m.spring(deck_nodes[mid_i], bearing, #{ kx: 1.0e6, ky: 1.0e10, kz: 1.0e10 });

    // Stays: a semi-harp. On each side, stay k anchors 2(k+1) deck nodes from the pylon
    // and at the pylon between 60 m and h − 4 m.
    let stays = [];
    let anchors = [];
    let top = h - 4.0;
    let bottom = 60.0;
    for plane in [0, 1] {
        let y = if plane == 0 { b } else { -b };
        for dir in [-1, 1] {
            for k in 0..nstay {
                let di = mid_i + dir * (2 + 2 * k);
                let x = di * dx;
                let zt = bottom + (top - bottom) * k / (nstay - 1).max(1);
                let t_node = legs[plane][at.call(zt)];
                let a = m.node(x, y, 0.0);
                m.rigid(deck_nodes[di], a);
                // Initial force: the deck weight of one anchor spacing shared by the two
                // planes, along the stay; m.shape refines it.
                let len = ((x - xt) ** 2 + (m.coords(t_node)[2]) ** 2).sqrt();
                let w = (1.2 * 7850.0 + 12000.0) * 9.81 * 2.0 * dx / 2.0;
                let p0 = w * len / m.coords(t_node)[2];
                let area = if k < nstay / 2 { 0.009 } else { 0.0157 };
                stays.push(m.cable(t_node, a, #{ e: 1.95e11, area: area, rho: 8500.0,
                                                 tension: p0, segments: segs }));
                anchors.push(a);
            }
        }
    }
    let q = n / 4;
    #{ model: m, deck: deck_nodes, tower_left: legs[0], tower_right: legs[1],
       stays: stays, anchors: anchors, mid: [deck_nodes[q], deck_nodes[n - q]],
       supports: [deck_nodes[0], deck_nodes[n], legs[0][0], legs[1][0]],
       longest: stays[nstay - 1], dx: dx }
}

// The multi-span builder of cable_stayed(#{ spans, ... }); its options are listed there.
private fn cable_stayed_spans(o) {
    check_keys(o, "bridges::cable_stayed", ["spans", "towers", "fixed_tower", "height",
        "base", "tower_shape", "merge", "column", "leg_clear", "planes", "plane", "layout",
        "anchor_low", "anchor_high", "stays", "spacing", "first", "back_spacing",
        "back_first", "segments", "cable", "stabilising", "deck", "material",
        "tower_section", "leg_section", "cross_section", "tower_material", "tie_height",
        "element", "tower_element"]);
    let spans = o.spans;
    let ns = spans.len();
    if ns < 2 { throw "bridges::cable_stayed: 'spans' needs at least two spans"; }
    let xs = [0.0];
    for l in spans {
        if l <= 0.0 { throw `bridges::cable_stayed: span lengths must be > 0, got ${l}`; }
        xs.push(xs[xs.len() - 1] + l);
    }
    let total = xs[ns];
    let towers = if "towers" in o { o.towers } else if ns <= 3 {
        let t = []; for i in 1..ns { t.push(i); } t
    } else { throw "bridges::cable_stayed: give 'towers' (the support indices with a tower) for more than three spans"; };
    for i in towers {
        if i < 1 || i >= ns { throw `bridges::cable_stayed: tower at support ${i}: towers stand on interior supports 1..${ns - 1}`; }
    }
    let fixed = if "fixed_tower" in o { o.fixed_tower } else { towers.len() / 2 };
    let h = if "height" in o { o.height } else { 100.0 };
    let base = if "base" in o { o.base } else { 40.0 };
    let shape = if "tower_shape" in o { o.tower_shape } else { "H" };
    if shape != "H" && shape != "Y" { throw `bridges::cable_stayed: tower_shape must be "H" or "Y", got "${shape}"`; }
    let planes = if "planes" in o { o.planes } else { 2 };
    if planes != 1 && planes != 2 { throw "bridges::cable_stayed: planes must be 1 or 2"; }
    if planes == 1 && shape == "H" { throw "bridges::cable_stayed: one cable plane needs Y towers (tower_shape: \"Y\")"; }
    let b = if "plane" in o { o.plane } else { 12.0 };
    let zm = if "merge" in o { o.merge } else { 0.35 * h };
    let col = if "column" in o { o.column } else { 1.5 };
    let clear = if "leg_clear" in o { o.leg_clear } else { 4.0 };
    let layout = if "layout" in o { o.layout } else { "semi-harp" };
    if !(layout in ["fan", "semi-harp", "harp"]) { throw `bridges::cable_stayed: layout must be "fan", "semi-harp" or "harp", got "${layout}"`; }
    let z_lo = if "anchor_low" in o { o.anchor_low } else { 0.6 * h };
    let z_hi = if "anchor_high" in o { o.anchor_high } else { 0.96 * h };
    let nst = if "stays" in o { o.stays } else { 10 };
    let sp = if "spacing" in o { o.spacing } else { 14.0 };
    let first = if "first" in o { o.first } else { 2.0 * sp };
    let bsp = if "back_spacing" in o { o.back_spacing } else { sp };
    let bfirst = if "back_first" in o { o.back_first } else { first };
    let segs = if "segments" in o { o.segments } else { 10 };
    let cab = if "cable" in o { o.cable } else { #{} };
    check_keys(cab, "bridges::cable_stayed: cable", ["e", "rho", "area"]);
    let ce = if "e" in cab { cab.e } else { 1.95e11 };
    let crho = if "rho" in cab { cab.rho } else { 8900.0 };
    let carea = if "area" in cab { cab.area } else { [0.009, 0.0157] };
    let deck_opts = if "deck" in o { o.deck } else { box_girder(#{}) };
    let steel = material(if "material" in o { o.material } else { #{ e: 2.06e11, nu: 0.3, rho: 7850.0 } });
    let conc = material(if "tower_material" in o { o.tower_material } else { #{ e: 3.45e10, nu: 0.2, rho: 2600.0 } });
    let tsec_opts = if "tower_section" in o { o.tower_section } else { hollow_box(10.0, 14.0, 1.5, 1.75) };
    let tsec = section(tsec_opts);
    let lsec = section(if "leg_section" in o { o.leg_section } else { tsec_opts });
    let xsec = section(if "cross_section" in o { o.cross_section } else { tsec_opts });
    let dsec = section(deck_opts);
    let z_tie = if "tie_height" in o { o.tie_height } else { 6.0 };
    let el = if "element" in o { o.element } else { sp / 2.0 };
    let tel = if "tower_element" in o { o.tower_element } else { 4.0 };
    let rho_deck = if "material" in o && "rho" in o.material { o.material.rho } else { 7850.0 };
    let w_deck = (deck_opts.a * rho_deck + (if "extra_mass" in deck_opts { deck_opts.extra_mass } else { 0.0 })) * 9.81;

    // Stay layout: for every tower and side, the deck anchor x, the tower anchor height.
    let stays_at = [];        // #{ tower, x, z, k }
    for (s, ti) in towers {
        let xt = xs[s];
        for dir in [-1.0, 1.0] {
            let inner = if dir < 0.0 { ti > 0 } else { ti + 1 < towers.len() };
            let f0 = if inner { first } else { bfirst };
            let ds = if inner { sp } else { bsp };
            let dmax = f0 + (nst - 1) * ds;
            for k in 0..nst {
                let d = f0 + k * ds;
                let x = xt + dir * d;
                if x < -1e-9 || x > total + 1e-9 {
                    throw `bridges::cable_stayed: stay ${k} of the tower at x = ${xt} m would anchor at x = ${x} m, off the deck (fewer 'stays' or a smaller 'spacing')`;
                }
                let z = if layout == "fan" { z_hi }
                        else if layout == "harp" { z_hi * d / dmax }
                        else { z_lo + (z_hi - z_lo) * k / (nst - 1).max(1) };
                stays_at.push(#{ tower: ti, x: x, z: z, k: k, d: d, ds: ds });
            }
        }
    }
    let stab = if "stabilising" in o { o.stabilising } else { () };
    let stab_at = [];         // #{ x, z }
    if stab != () {
        check_keys(stab, "bridges::cable_stayed: stabilising", ["tower", "offsets", "heights", "tension", "area", "segments"]);
        let xc = xs[towers[stab.tower]];
        for (s, ti) in towers {
            if ti == stab.tower { continue; }
            let dir = if xc > xs[s] { 1.0 } else { -1.0 };
            for (off, j) in stab.offsets {
                stab_at.push(#{ x: xs[s] + dir * off, z: stab.heights[j] });
            }
        }
    }

    // Deck nodes at every key position, elements no longer than `el`.
    let keys = [];
    let mm = |x| (x * 1000.0).round().to_int();
    for x in xs { keys.push(mm.call(x)); }
    for i in 0..ns { keys.push(mm.call(0.5 * (xs[i] + xs[i + 1]))); }
    for a in stays_at { keys.push(mm.call(a.x)); }
    for a in stab_at { keys.push(mm.call(a.x)); }
    keys.sort();
    keys.dedup();
    let m = model();
    m.gravity(9.81);
    let deck = [];
    let deck_x = [];
    let at = #{};             // "x in mm" -> spine node
    for i in 0..keys.len() {
        let x1 = keys[i].to_float() / 1000.0;
        if i > 0 {
            let x0 = keys[i - 1].to_float() / 1000.0;
            let n = ((x1 - x0) / el - 1e-9).ceiling().to_int().max(1);
            for j in 1..n {
                let x = x0 + (x1 - x0) * j / n;
                deck.push(m.node(x, 0.0, 0.0));
                deck_x.push(x);
            }
        }
        let id = m.node(x1, 0.0, 0.0);
        at[`${keys[i]}`] = id;
        deck.push(id);
        deck_x.push(x1);
    }
    for i in 0..deck.len() - 1 { m.beam(deck[i], deck[i + 1], steel, dsec); }
    let spine = |x| at[`${(x * 1000.0).round().to_int()}`];
    // Rigid arms from the spine to the cable planes, one per position and side.
    let arms = #{};
    let arm = |x, y| {
        let k = `${(x * 1000.0).round().to_int()}:${y}`;
        if k in arms { return arms[k]; }
        let s = spine.call(x);
        let a = if y == 0.0 { s } else {
            let a = m.node(x, y, 0.0);
            m.rigid(s, a);
            a
        };
        arms[k] = a;
        a
    };
    let ys = if planes == 2 { [b, -b] } else { [0.0] };

    // Supports: the ends and auxiliary piers hold the deck vertically, laterally and in
    // torsion, free along the bridge.
    let piers = [];
    for (x, i) in xs {
        if i in towers { continue; }
        m.fix(spine.call(x), "y z rx");
        piers.push(x);
    }

    // Towers.
    let tw = [];
    let tops = [];
    for (s, ti) in towers {
        let xt = xs[s];
        let heights = [-base, z_tie, h];
        if shape == "Y" { heights.push(zm); }
        for a in stays_at { if a.tower == ti { heights.push(a.z); } }
        if stab != () && ti == stab.tower { for z in stab.heights { heights.push(z); } }
        let hk = [];
        for z in heights { hk.push((z * 1000.0).round().to_int()); }
        hk.sort();
        hk.dedup();
        let zs = [];          // tower node heights, bottom to top
        for i in 0..hk.len() {
            let z1 = hk[i].to_float() / 1000.0;
            if i > 0 {
                let z0 = hk[i - 1].to_float() / 1000.0;
                let n = ((z1 - z0) / tel - 1e-9).ceiling().to_int().max(1);
                for j in 1..n { zs.push(z0 + (z1 - z0) * j / n); }
            }
            zs.push(z1);
        }
        let node_at = #{};    // "z in mm:y" -> node
        let legs = [[], []];
        let column = [];
        let yb = if shape == "Y" { (b + clear) * (zm + base) / zm } else { b };
        for (side, li) in [1.0, -1.0] {
            for z in zs {
                if shape == "Y" && z > zm + 1e-9 { break; }
                let y = if shape == "Y" { side * yb * (zm - z) / (zm + base) } else { side * b };
                let id = if shape == "Y" && (z - zm).abs() < 1e-9 && li == 1 { legs[0][legs[0].len() - 1] } else { m.node(xt, y, z) };
                legs[li].push(id);
                node_at[`${(z * 1000.0).round().to_int()}:${li}`] = id;
            }
            m.fix(legs[li][0], "all");
            // an H tower's legs are its columns
            let sec = if shape == "Y" { lsec } else { tsec };
            for i in 0..legs[li].len() - 1 { m.beam(legs[li][i], legs[li][i + 1], conc, sec, #{ up: [1.0, 0.0, 0.0] }); }
        }
        if shape == "Y" {
            column.push(legs[0][legs[0].len() - 1]);
            for z in zs { if z > zm + 1e-9 { column.push(m.node(xt, 0.0, z)); node_at[`${(z * 1000.0).round().to_int()}:c`] = column[column.len() - 1]; } }
            node_at[`${(zm * 1000.0).round().to_int()}:c`] = column[0];
            for i in 0..column.len() - 1 { m.beam(column[i], column[i + 1], conc, tsec, #{ up: [1.0, 0.0, 0.0] }); }
        }
        // The tower anchor of a cable at height z in plane y.
        let anchor_of = |z, y| {
            let zk = `${(z * 1000.0).round().to_int()}`;
            if shape == "H" { return node_at[`${zk}:${if y > 0.0 { 0 } else { 1 }}`]; }
            let c = node_at[`${zk}:c`];
            if y == 0.0 { return c; }
            let key = `${zk}:${y}`;
            if key in node_at { return node_at[key]; }
            let a = m.node(xt, if y > 0.0 { col } else { -col }, z);
            m.rigid(c, a);
            node_at[key] = a;
            a
        };
        // Cross-beam at tie height; the deck hangs from it at ±plane (or ±column on one
        // plane), and is held laterally (and at fixed_tower along the bridge) at its middle.
        let zt = `${(z_tie * 1000.0).round().to_int()}`;
        let bt = if planes == 2 { b } else { b.max(col) };
        let yl = if shape == "Y" { yb * (zm - z_tie) / (zm + base) } else { b };
        if shape == "Y" && yl <= bt { throw `bridges::cable_stayed: the Y tower's legs are inside the deck hangers at tie_height ${z_tie} m (lower tie_height or raise leg_clear)`; }
        let cross = [node_at[`${zt}:0`]];
        if shape == "Y" { cross.push(m.node(xt, bt, z_tie)); }
        let mid = m.node(xt, 0.0, z_tie);
        cross.push(mid);
        if shape == "Y" { cross.push(m.node(xt, -bt, z_tie)); }
        cross.push(node_at[`${zt}:1`]);
        for i in 0..cross.len() - 1 { m.beam(cross[i], cross[i + 1], conc, xsec); }
        let hangers = if shape == "Y" { [cross[1], cross[3]] } else { [cross[0], cross[2]] };
        let sd = spine.call(xt);
        m.spring(sd, mid, #{ kx: if s == towers[fixed] { 1.0e10 } else { 0.0 }, ky: 1.0e10 });
        tw.push(#{ x: xt, top: if shape == "Y" { column[column.len() - 1] } else { legs[0][legs[0].len() - 1] },
                   column: column, legs: legs, hangers: hangers, hang: bt, anchor_of: anchor_of });
        tops.push(tw[tw.len() - 1].top);
    }
    // Upper cross-beam of an H tower at its top.
    if shape == "H" {
        for t in tw { m.beam(t.legs[0][t.legs[0].len() - 1], t.legs[1][t.legs[1].len() - 1], conc, xsec); }
    }

    // Stays, ties and stabilising cables.
    let stays = [];
    let lengths = [];
    let anchors = [];
    let tower_anchors = [];
    let stay_tower = [];
    let shape_nodes = [];
    let shape_cables = [];
    for a in stays_at {
        let area = carea[0] + (carea[1] - carea[0]) * a.k / (nst - 1).max(1);
        for y in ys {
            let top = tw[a.tower].anchor_of.call(a.z, y);
            let dn = arm.call(a.x, y);
            let len = ((a.x - tw[a.tower].x) ** 2 + a.z ** 2).sqrt();
            // the deck weight of one anchor spacing, shared by the planes, along the stay
            let p0 = w_deck * a.ds / planes * len / a.z;
            let c = m.cable(top, dn, #{ e: ce, area: area, rho: crho, tension: p0, segments: segs });
            stays.push(c);
            lengths.push(len);
            anchors.push(dn);
            tower_anchors.push(top);
            stay_tower.push(a.tower);
            // a stay anchored over a support keeps its initial force: the deck there cannot
            // move, so no level target can set it
            let over_pier = false;
            for x in xs { if (x - a.x).abs() < 1e-6 { over_pier = true; } }
            if !over_pier {
                shape_nodes.push(dn);
                shape_cables.push(c);
            }
        }
    }
    let ties = [];
    let tie_nodes = [];
    for t in tw {
        for (y, j) in [t.hang, -t.hang] {
            let dn = arm.call(t.x, y);
            let tie = m.cable(t.hangers[j], dn, #{ e: 2.06e11, area: 0.5, rho: 1.0, slack: false,
                                                   tension: w_deck * sp, segments: 1 });
            ties.push(tie);
            tie_nodes.push(dn);
        }
    }
    let stabilisers = [];
    let stab_anchors = [];
    if stab != () {
        let tc = tw[stab.tower];
        for a in stab_at {
            for y in ys {
                let top = tc.anchor_of.call(a.z, y);
                let dn = arm.call(a.x, y);
                stabilisers.push(m.cable(top, dn, #{ e: ce, area: stab.area, rho: crho, tension: stab.tension,
                                                     segments: if "segments" in stab { stab.segments } else { 20 } }));
                stab_anchors.push(dn);
            }
        }
    }
    let short_i = 0;
    let long_i = 0;
    for (l, i) in lengths {
        if l < lengths[short_i] { short_i = i; }
        if l > lengths[long_i] { long_i = i; }
    }
    let mids = [];
    for i in 0..ns { mids.push(spine.call(0.5 * (xs[i] + xs[i + 1]))); }
    let towers_out = [];
    for t in tw { towers_out.push(#{ x: t.x, top: t.top, column: t.column, legs: t.legs }); }
    #{ model: m, deck: deck, x: deck_x, supports: xs, piers: piers, towers: towers_out, tops: tops,
       stays: stays, anchors: anchors, tower_anchors: tower_anchors, stay_tower: stay_tower,
       stabilisers: stabilisers, stabiliser_anchors: stab_anchors, ties: ties, tie_nodes: tie_nodes,
       mid: mids,
       shape: #{ nodes: shape_nodes + tie_nodes, cables: shape_cables + ties },
       shortest: stays[short_i], longest: stays[long_i] }
}

// hollow_box(bx, by, t, factor): section options of a thin-walled rectangular hollow box,
// bx wide along the member's up axis and by across it, walls t thick (m); the bending
// inertias are multiplied by factor (for flared legs, solid zones and diaphragms that a
// prismatic box leaves out). iy: bending in the plane of the axis and up (along the bridge
// for a tower built with up = x); J by Bredt's formula 4 Am² t / perimeter.
fn hollow_box(bx, by, t, factor) {
    let a = bx * by - (bx - 2.0 * t) * (by - 2.0 * t);
    let iy = (by * bx ** 3 - (by - 2.0 * t) * (bx - 2.0 * t) ** 3) / 12.0 * factor;
    let iz = (bx * by ** 3 - (bx - 2.0 * t) * (by - 2.0 * t) ** 3) / 12.0 * factor;
    let am = (bx - t) * (by - t);
    let j = 4.0 * am ** 2 * t / (2.0 * (bx - t + by - t));
    #{ a: a, iy: iy, iz: iz, j: j }
}

// box_girder(#{ width, depth, top, bottom, web, webs, extra_mass, ip }): section options
// of a steel single-cell or multi-web box deck from its dimensions (m): deck plate and
// bottom flange thicknesses (with their stiffeners smeared in), web thickness and number
// of webs, the webs spread evenly over the width. A, Iy (vertical bending, about the
// centroid), Iz (lateral bending) and J (Bredt, outer cell) follow from thin-walled
// formulas; extra_mass (kg/m: ballast, track, equipment) and ip (m⁴, polar inertia for the
// rotary mass, default Iy + Iz) pass through. Defaults: 21 × 2.34 m, 40/30/20 mm, 4 webs,
// 11 500 kg/m.
fn box_girder(o) {
    check_keys(o, "bridges::box_girder", ["width", "depth", "top", "bottom", "web", "webs", "extra_mass", "ip"]);
    let w = if "width" in o { o.width } else { 21.0 };
    let d = if "depth" in o { o.depth } else { 2.34 };
    let tt = if "top" in o { o.top } else { 0.04 };
    let tb = if "bottom" in o { o.bottom } else { 0.03 };
    let tw = if "web" in o { o.web } else { 0.02 };
    let nw = if "webs" in o { o.webs } else { 4 };
    let at = w * tt;
    let ab = w * tb;
    let aw = nw * d * tw;
    let a = at + ab + aw;
    let zc = (at * d + aw * d / 2.0) / a;          // centroid above the bottom flange
    let iy = at * (d - zc) ** 2 + ab * zc ** 2 + aw * d ** 2 / 12.0 + aw * (d / 2.0 - zc) ** 2;
    let iz = (tt + tb) * w ** 3 / 12.0;
    for i in 0..nw {
        let y = if nw > 1 { -w / 2.0 + w * i / (nw - 1) } else { 0.0 };
        iz += d * tw * y ** 2;
    }
    let j = 4.0 * (w * d) ** 2 / (w / tt + w / tb + 2.0 * d / tw);
    let extra = if "extra_mass" in o { o.extra_mass } else { 11500.0 };
    let ip = if "ip" in o { o.ip } else { iy + iz };
    #{ a: a, iy: iy, iz: iz, j: j, ip: ip, extra_mass: extra }
}

// drcb(#{ cables, track, approach, element }): the Dongting Lake Railway Cable-Stayed
// Bridge of Zhu et al. (2019) as cable_stayed() builds it: spans 98 + 140 + 406 + 406 +
// 140 + 98 m; three Y-shaped C50 towers 157 m tall, 113.5 m above the deck, fixed at their
// base; a 21 m wide, 2.34 m deep steel box-truss composite deck as a fishbone spine; 156
// stays in two planes (13 per tower side and plane; main-span anchors every 14 m from 28 m,
// side-span anchors every 15 m from 35 m, one of them over the auxiliary pier; tower
// anchors from 72.3 to 110 m above the deck), 241 to 409 φ7 wires of 1860 MPa; 8
// stabilising cables from the central tower's top (113.5 and 112 m) to the deck 3.5 and
// 10.5 m from each side tower (418 and 411 m long, P0 5.5 MN); longitudinal restraint at
// the central tower only.
//   cables    "mecs" (10 segments a stay, 20 a stabilising cable; default) or "oecs" (one
//             element each, with Ernst's modulus)
//   track     true: lay the paper's two-layer ballasted track (Table 1) on the spine, with
//             `approach` m (default 600, a 31-vehicle train's length) of it on the ground
//             each side; its rails, sleepers and ballast then carry their own mass, which
//             the deck's dead load leaves out. Default false (the track's 2.7 t/m as dead
//             load on the deck)
//   element   longest deck element (m), default 7
// The paper publishes no section properties. These are chosen to be plausible and tuned
// so that the first lateral, vertical and torsional global frequencies (MECS) are within
// 3 % of the paper's 0.274, 0.432 and 1.158 Hz (tests/drcb.rs checks it):
//   deck (steel-equivalent): A 2.4 m² (the steel of a 21 m box-truss deck, 18.8 t/m), Iy
//     5.0 m⁴ (vertical bending of a 2.34 m deep girder), Iz 76 m⁴ (lateral: A spread over
//     the 21 m width gives about A·w²/12 = 88 m⁴), J 5.0 m⁴, polar inertia for the rotary
//     mass 230 m⁴ (the steel, ballast and track spread over the width: the torsional
//     frequency), 33.0 t/m in all (18.8 t steel, 11.5 t other dead load, 2.7 t track);
//   towers: C50 hollow boxes, the column 16 m along the bridge by 10 m across with 1.5 m
//     walls, the legs 16 × 8 m with 1.2 m walls, inertias × 2 (flared and solid zones a
//     prismatic box leaves out): the towers' stiffness along the bridge sets the first
//     vertical mode, in which the central tower sways;
//   cross-beams 5 × 6 m, 0.6 m walls; stay steel E 1.95e11 Pa, 8900 kg/m³ with its sheath.
// Returns what cable_stayed() returns, plus track (the laid track, when asked) and
// `shape` for m.shape: b.model.shape(b.shape).
fn drcb(o) {
    let b = cable_stayed_spans(drcb_options(o));
    if "track" in o && o.track {
        b.track = b.model.track(#{ deck: b.deck, approach: if "approach" in o { o.approach } else { 600.0 } });
    }
    b
}

// drcb_options(#{ cables, track, approach, element }): the options drcb() gives
// cable_stayed() (the same keys as drcb; track and approach only change the deck's dead
// load here), to start a variant from: let o = drcb_options(#{}); o.deck.iz = 60.0;
// let b = cable_stayed(o);
fn drcb_options(o) {
    check_keys(o, "bridges::drcb", ["cables", "track", "approach", "element"]);
    let kind = if "cables" in o { o.cables } else { "mecs" };
    if kind != "mecs" && kind != "oecs" { throw `bridges::drcb: cables must be "mecs" or "oecs", got "${kind}"`; }
    let mecs = kind == "mecs";
    let track = if "track" in o { o.track } else { false };
    // Table 1 track per metre: two 60.64 kg/m rails, two 125.5 kg half-sleepers every
    // 0.6 m, 1.2 m² of ballast at 1800 kg/m³ (2.70 t/m)
    let track_mass = 2.0 * 60.64 + 2.0 * 125.5 / 0.6 + 1800.0 * 1.2;
    let wire = 3.141592653589793 * 0.0035 ** 2;    // a φ7 wire (m²)
    #{
        spans: [98.0, 140.0, 406.0, 406.0, 140.0, 98.0], towers: [2, 3, 4], fixed_tower: 1,
        height: 113.5, base: 43.5, tower_shape: "Y", merge: 40.0, column: 1.5, plane: 10.5,
        stays: 13, spacing: 14.0, first: 28.0, back_spacing: 15.0, back_first: 35.0,
        anchor_low: 72.3, anchor_high: 110.0, segments: if mecs { 10 } else { 1 },
        cable: #{ e: 1.95e11, rho: 8900.0, area: [241.0 * wire, 409.0 * wire] },
        stabilising: #{ tower: 1, offsets: [3.5, 10.5], heights: [113.5, 112.0], tension: 5.5e6,
                        area: 409.0 * wire, segments: if mecs { 20 } else { 1 } },
        deck: #{ a: 2.4, iy: 5.0, iz: 76.0, j: 5.0, ip: 230.0,
                 extra_mass: 11500.0 + if track { 0.0 } else { track_mass } },
        tower_section: hollow_box(16.0, 10.0, 1.5, 2.0),
        leg_section: hollow_box(16.0, 8.0, 1.2, 2.0),
        cross_section: hollow_box(5.0, 6.0, 0.6, 1.0),
        element: if "element" in o { o.element } else { 7.0 },
    }
}
