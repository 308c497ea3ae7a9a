// The quickstart bridge with its stays modelled two ways: MECS (10 segments each, the
// stays' own sag and vibration) and OECS (one element each, Ernst's equivalent modulus).
// Both are brought to the same design shape; compared: stay tensions, the first modes, and
// the midspan deflection under a static train-like load.
//
//   cargo run --release -- run scripts/oecs_vs_mecs.rhai

import "bridges" as bridges;

let results = #{};
for segs in [10, 1] {
    let label = if segs == 1 { "OECS" } else { "MECS" };
    let b = bridges::cable_stayed(#{ segments: segs });
    let m = b.model;
    let r = m.shape(#{ nodes: b.anchors, cables: b.stays, tol: 1e-4 });
    let t = m.tension(b.longest);
    let md = m.modes(20);
    let kinds = #{ global: 0, cable: 0, coupled: 0 };
    for i in 0..md.count() { kinds[md.kind(i)] += 1; }
    // 80 kN/m over the west span, as nodal loads on the deck spine.
    let mid = b.mid[0];
    for node in b.deck {
        let x = m.coords(node)[0];
        if x > 0.0 && x < 200.0 { m.load(node, [0.0, 0.0, -80000.0 * b.dx, 0.0, 0.0, 0.0]); }
    }
    let before = m.disp(mid)[2];
    m.statics(#{ steps: 4 });
    let w = m.disp(mid)[2] - before;
    print(`${label}: shape in ${r.iterations} iterations; longest stay ${t[t.len() - 1] / 1000.0} kN; f1 = ${md.freq(0)} Hz; first 20 modes: ${kinds}; midspan deflection under 80 kN/m on the west span: ${w * 1000.0} mm`);
    results[label] = w;
}
print(`difference in midspan deflection, OECS vs MECS: ${(results.OECS / results.MECS - 1.0) * 100.0}%`);
