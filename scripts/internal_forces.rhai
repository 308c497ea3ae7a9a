// Internal forces of the quickstart cable-stayed bridge for a design report: the bending
// moment along the deck under its self-weight, the envelope of the deck moments and a
// pylon base's reaction while a freight train crosses at 80 km/h, the stays' stress check,
// and the bridge for ParaView (the model, its first mode, and the crossing as a series).
//
//   cargo run --release -- run scripts/internal_forces.rhai     (files go to out/)

import "bridges" as bridges;

let b = bridges::cable_stayed(#{});
let m = b.model;
m.shape(#{ nodes: b.anchors, cables: b.stays, tol: 1e-4 });

// The deck beams in order, and the x of each one's first node.
let deck_beams = [];
let x = [];
for i in 0..b.deck.len() - 1 {
    deck_beams.push(m.beam_between(b.deck[i], b.deck[i + 1]));
    x.push(m.coords(b.deck[i])[0]);
}

// Dead-load moments: my > 0 sags, my < 0 hogs (over the pylons and at the stay anchors).
let dead = [];
for e in deck_beams { dead.push(m.beam_forces(e).my[0] / MN(1)); }
let lo = dead.reduce(|a, v| min(a, v), 0.0);
let hi = dead.reduce(|a, v| max(a, v), 0.0);
print(`dead-load deck moment: ${fmt(lo, 4)} to ${fmt(hi, 4)} MN·m`);

// A locomotive and four wagons as moving axle loads, 80 km/h.
let loads = [];
let offsets = [];
for w in 0..5 {
    for o in [0.0, 1.83, 9.2, 11.03] {
        loads.push(kN(245));
        offsets.push(12.0 * w + o);
    }
}
let train = axle_loads(#{ loads: loads, offsets: offsets });
let v = kmh(80);
let span = m.coords(b.deck[b.deck.len() - 1])[0];
let mid_beam = m.beam_between(b.mid[0], b.deck[b.deck.index_of(b.mid[0]) + 1]);
let pylon = b.supports[2];
let h = m.transient(#{
    dt: 0.02, duration: (span + offsets[offsets.len() - 1]) / v,
    damping: #{ zeta: 0.02, f1: 0.3, f2: 3.0 },
    moving: #{ loads: train, path: b.deck, speed: v },
    record: #{ beams: [mid_beam], reactions: [pylon], cables: [b.longest], envelopes: "structure" },
    vtk: #{ file: "crossing.pvd", every: 1.0 },
});

// The envelope of the deck moments: dead load plus what the train adds.
let env = h.beam_envelope("my");
let low = [];
let high = [];
for e in deck_beams {
    let k = env.beams.index_of(e);
    low.push(env.min[k][0] / MN(1));
    high.push(env.max[k][0] / MN(1));
}
plot(#{ file: "deck_moment_envelope.png", title: "Deck bending moment, self-weight and train",
        x_label: "x (m)", y_label: "My (MN·m, sagging +)",
        series: [#{ name: "self-weight", x: x, y: dead }, #{ name: "max", x: x, y: high },
                 #{ name: "min", x: x, y: low }] });
let my = h.beam_force(mid_beam, "my", 1);
print(`midspan moment during the crossing: ${fmt(my.reduce(|a, v| min(a, v), 1e30) / MN(1), 4)} to ${fmt(my.reduce(|a, v| max(a, v), -1e30) / MN(1), 4)} MN·m`);
let rz = h.reaction(pylon, "fz");
print(`pylon base vertical reaction: ${fmt(rz.reduce(|a, v| min(a, v), 1e30) / MN(1), 4)} to ${fmt(rz.reduce(|a, v| max(a, v), -1e30) / MN(1), 4)} MN`);

// Stays against 1860 MPa strand: the least safety factor under dead load, and the longest
// stay's stress range (its fatigue amplitude) in the crossing.
let worst = 1e30;
for c in b.stays { worst = min(worst, m.cable_check(c).safety_factor); }
print(`least stay safety factor under self-weight: ${fmt(worst, 3)}`);
let k = h.cable_check(b.longest);
print(`longest stay: ${fmt(k.max_stress / MPa(1), 4)} MPa at most, range ${fmt((k.max_stress - k.min_stress) / MPa(1), 3)} MPa`);

// ParaView: open bridge.vtu (Warp By Vector on "displacement"), mode1.pvd, crossing.pvd.
m.export_vtk("bridge.vtu");
let md = m.modes(#{ count: 1 });
md.export_vtk("mode1.pvd", #{ mode: 0, frames: 16 });
print(`first mode ${fmt(md.freq(0), 4)} Hz; ParaView files: bridge.vtu, mode1.pvd, crossing.pvd`);
