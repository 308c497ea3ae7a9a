// Bridge generators. Each returns a map with the model and the ids a script needs.
//
// cable_stayed(o): a two-span cable-stayed bridge with one H-shaped pylon and two cable
// planes (a fishbone model: one deck spine beam, cable anchors tied to it by rigid links).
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
fn cable_stayed(o) {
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
