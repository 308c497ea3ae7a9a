// Problem: the quickstart cable-stayed bridge (stdlib bridges::cable_stayed: H-shaped
// pylon, two cable planes, 10 stays per side per plane, 10 segments per stay) under
// self-weight, brought to its design shape by the zero-displacement method.
// Reference: (1) global equilibrium: the vertical support reactions sum to the total weight
// of the model (members, extra mass, cables); (2) the method's own requirement: every deck
// anchor's |uz| is below the tolerance it was given.
// Tolerance: (1) 1e-9 relative; (2) |uz| ≤ 1e-4 m.

import "bridges" as bridges;

let b = bridges::cable_stayed(#{});
let m = b.model;
let tol = 1e-4;
let r = m.shape(#{ nodes: b.anchors, cables: b.stays, tol: tol });
let worst = 0.0;
for a in b.anchors { worst = worst.max(m.disp(a)[2].abs()); }
// Re-solve from the self-weight state to read the reactions of that equilibrium.
let st = m.statics(#{ steps: 1 });
let fz = 0.0;
for s in b.supports { fz += st.reaction(s)[2]; }
let w = m.weight();
let err = (fz - w).abs() / w;
print(`  shape: ${r.iterations} iterations, largest anchor |uz| = ${worst} m (tol ${tol})`);
print(`  sum of vertical reactions ${fz} N, weight ${w} N, relative difference ${err}`);
if worst <= tol && err <= 1e-9 { print("PASS quickstart_bridge"); } else { print("FAIL quickstart_bridge"); }
