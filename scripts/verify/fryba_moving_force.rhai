// Problem: a constant force P crossing a simply supported beam (L = 20 m, 40 elements) at
// speed c, undamped, with the speed parameter α = πc/(L·ω1) = 0.5.
// Reference: Frýba (1972, §1.3.2.2) series, summed here over 60 modes:
//   v(x,t) = v0 Σ_n [sin(nωt) − (α/n) sin(n²ω1 t)] sin(nπx/L) / [n²(n² − α²)],
//   v0 = 2PL³/(π⁴EI), ω = πc/L, ω1 = (π/L)²·sqrt(EI/μ),
// while the force is on the beam; the dynamic amplification is the largest midspan
// deflection over that time divided by PL³/(48EI). (For α = 0.5 the maximum occurs while
// the force is on the beam.)
// Tolerance: 1% on the amplification.

let L = 20.0;
let E = 2.1e11;
let I = 0.02;
let A = 0.5;
let rho = 7850.0;
let P = 1.0e5;
let alpha = 0.5;
let mu = rho * A;
let w1 = (PI() / L) ** 2 * (E * I / mu).sqrt();
let c = alpha * L * w1 / PI();

let m = model();
let steel = material(#{ e: E, nu: 0.3, rho: rho });
// Slender for the series' Euler–Bernoulli beam: negligible rotary inertia.
let s = section(#{ a: A, iy: I, iz: 10.0 * I, j: I, ip: 1e-8 });
let n = [];
for i in 0..=40 { n.push(m.node(L * i / 40, 0.0, 0.0)); }
for i in 0..40 { m.beam(n[i], n[i + 1], steel, s); }
m.fix(n[0], "x y z rx");
m.fix(n[40], "y z rx");
let T = L / c;
let dt = T / 1000.0;
let f = axle_loads(#{ loads: [P], offsets: [0.0] });
let h = m.transient(#{ dt: dt, duration: T, moving: #{ loads: f, path: n, speed: c },
                       record: #{ nodes: [n[20]] }, tol_force: 1e-9 });
let u = h.disp(n[20], "uz");
let peak = 0.0;
for x in u { peak = peak.max(-x); }
let st = P * L ** 3 / (48.0 * E * I);
let daf = peak / st;

// The series, sampled at the same instants.
let v0 = 2.0 * P * L ** 3 / (PI() ** 4 * E * I);
let w = PI() * c / L;
let ref_peak = 0.0;
for k in 0..=1000 {
    let t = k * dt;
    let v = 0.0;
    for j in 1..=60 {
        let nn = j * 1.0;
        let sx = (nn * PI() / 2.0).sin();
        if sx.abs() < 1e-12 { continue; }
        v += ((nn * w * t).sin() - alpha / nn * (nn * nn * w1 * t).sin()) * sx / (nn * nn * (nn * nn - alpha * alpha));
    }
    ref_peak = ref_peak.max(v0 * v);
}
let daf_ref = ref_peak / st;
let err = (daf - daf_ref).abs() / daf_ref;
print(`  α = ${alpha}: DAF ${daf} (series ${daf_ref}), error ${err}`);
if err <= 0.01 { print("PASS fryba_moving_force"); } else { print("FAIL fryba_moving_force"); }
