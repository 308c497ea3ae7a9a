// Problem: a straight cantilever of length L rolled up by an end moment M = 2π·EI/L, about
// each local bending axis in turn.
// Reference: the exact solution is a circle of radius EI/M = L/(2π): the tip returns to the
// root with a rotation of 2π (a standard objectivity check of 3D corotational beams;
// e.g. Battini & Pacoste 2002).
// Tolerance: the tip returns to the root within 1% of L (20 elements, 20 load steps).

let L = 10.0;
let E = 2.0e11;
let n = 20;
let ok = true;
for axis in ["y", "z"] {
    let m = model();
    let steel = material(#{ e: E, nu: 0.3 });
    let s = section(#{ a: 0.02, iy: 2.0e-5, iz: 3.0e-5, j: 4.0e-5 });
    let nodes = [];
    for i in 0..=n { nodes.push(m.node(L * i / n, 0.0, 0.0)); }
    m.fix(nodes[0], "all");
    for i in 0..n { m.beam(nodes[i], nodes[i + 1], steel, s); }
    let ei = if axis == "y" { E * 2.0e-5 } else { E * 3.0e-5 };
    let M = 2.0 * PI() * ei / L;
    let f = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    if axis == "y" { f[4] = M; } else { f[5] = M; }
    m.load(nodes[n], f);
    // A fixed-direction end moment this large buckles a real beam out of its plane (the
    // circle has two negative pivots in 3D); the benchmark is the equilibrium itself.
    let st = m.statics(#{ steps: 20, allow_unstable: true });
    let d = st.disp(nodes[n]);
    // Tip position relative to the root.
    let x = L + d[0];
    let y = d[1];
    let z = d[2];
    let gap = (x * x + y * y + z * z).sqrt();
    // Halfway along, the beam has turned half a circle: node n/2 stands at 2R from the axis.
    let h = st.disp(nodes[n / 2]);
    let R = L / (2.0 * PI());
    let half = ((L / 2.0 + h[0]) ** 2 + h[1] ** 2 + h[2] ** 2).sqrt();
    print(`  about local ${axis}: tip gap ${gap / L} L, mid-length node at ${half / R} R (exact 2), ${st.iterations()} iterations`);
    if gap > 0.01 * L || (half / R - 2.0).abs() > 0.01 { ok = false; }
}
if ok { print("PASS cantilever_circle"); } else { print("FAIL cantilever_circle"); }
