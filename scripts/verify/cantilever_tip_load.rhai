// Problem: a cantilever (length L, bending stiffness EI) under a small transverse tip load P,
// bent about each local axis in turn.
// Reference: Euler–Bernoulli beam theory, tip deflection P·L³/(3EI) and rotation P·L²/(2EI)
// (e.g. Timoshenko & Gere). The load is small (P·L²/EI = 1e-6), so the nonlinear solution
// must agree with the linear formula.
// Tolerance: relative error ≤ 1e-6 on both.

let L = 5.0;
let E = 2.0e11;
let iy = 3.0e-5;
let iz = 7.0e-5;
let tol = 1e-6;
let ok = true;
for dir in ["z", "y"] {
    let m = model();
    let steel = material(#{ e: E, nu: 0.3 });
    let s = section(#{ a: 0.01, iy: iy, iz: iz, j: 1e-5 });
    let n = 8;
    let nodes = [];
    for i in 0..=n { nodes.push(m.node(L * i / n, 0.0, 0.0)); }
    m.fix(nodes[0], "all");
    for i in 0..n { m.beam(nodes[i], nodes[i + 1], steel, s); }
    let ei = if dir == "z" { E * iy } else { E * iz };
    let P = 1e-6 * ei / (L * L);
    let tip = nodes[n];
    let k = if dir == "z" { 2 } else { 1 };
    let f = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    f[k] = -P;
    m.load(tip, f);
    let st = m.statics(#{ steps: 1 });
    let d = st.disp(tip);
    let w_ref = P * L ** 3 / (3.0 * ei);
    let th_ref = P * L ** 2 / (2.0 * ei);
    // Load in −z rotates the tip by +θy; load in −y rotates it by −θz.
    let th = if dir == "z" { d[4] } else { -d[5] };
    let ew = (-d[k] - w_ref).abs() / w_ref;
    let et = (th - th_ref).abs() / th_ref;
    print(`  bending in ${dir}: w = ${-d[k]} (ref ${w_ref}, err ${ew}), θ = ${th} (ref ${th_ref}, err ${et})`);
    if ew > tol || et > tol { ok = false; }
}
if ok { print("PASS cantilever_tip_load"); } else { print("FAIL cantilever_tip_load"); }
