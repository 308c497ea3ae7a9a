// Natural modes of the quickstart cable-stayed bridge about its self-weight state:
// global (deck and pylon), cable (local stay vibration) and coupled modes.
//
//   cargo run --release -- run scripts/bridge_modes.rhai        (plots go to out/)

import "bridges" as bridges;

let b = bridges::cable_stayed(#{});
let m = b.model;
m.shape(#{ nodes: b.anchors, cables: b.stays, tol: 1e-4 });

let md = m.modes(60);
print(`${md}`);
let first = #{};
for i in 0..md.count() {
    let k = md.kind(i);
    if i < 12 {
        print(`mode ${i}: ${md.freq(i)} Hz, ${k}, cable fraction ${md.cable_fraction(i)}, z participation ${md.participation(i, "z")}`);
    }
    if !(k in first) { first[k] = i; }
}
print(`Sturm check: ${md.sturm()}`);
for k in first.keys() {
    let i = first[k];
    print(`first ${k} mode: mode ${i + 1} (index ${i}) at ${md.freq(i)} Hz`);
    plot_mode(m, md, i, #{ file: `mode_${k}.png` });
}
plot_mode(m, md, 0, #{ file: "mode0_plan.png", view: "plan" });
plot_mode(m, md, 0, #{ file: "mode0_3d.png", view: "oblique" });
md.export_vtk("modes.vtu");                      // every mode for ParaView
md.save_csv("modes.csv");
