// Problem: natural frequencies of a simply supported beam (L = 40 m, 40 elements) in
// vertical and lateral bending.
// Reference: Euler–Bernoulli theory, f_n = (n²π/(2L²))·sqrt(EI/(ρA)) (e.g. Clough &
// Penzien). The beam is slender (radius of gyration L/2800) because the element's
// consistent mass includes rotary inertia, which Euler–Bernoulli theory leaves out. Each
// direction is checked on a model made stiff in the other direction, so the lowest modes
// are those of the direction checked; the first 5 vertical and first 3 lateral frequencies
// are compared.
// Tolerance: 0.1% relative on each frequency.

let L = 40.0;
let E = 2.1e11;
let rho = 7850.0;
let A = 0.02;
let ok = true;
for dir in ["vertical", "lateral"] {
    let I = 4.0e-6;
    // The other bending axis 10⁴ times stiffer keeps its modes out of the way.
    let s = if dir == "vertical" {
        section(#{ a: A, iy: I, iz: 1.0e4 * I, j: 1.0, ip: 1e-6 })
    } else {
        section(#{ a: A, iy: 1.0e4 * I, iz: I, j: 1.0, ip: 1e-6 })
    };
    let m = model();
    let steel = material(#{ e: E, nu: 0.3, rho: rho });
    let n = [];
    for i in 0..=40 { n.push(m.node(L * i / 40, 0.0, 0.0)); }
    for i in 0..40 { m.beam(n[i], n[i + 1], steel, s); }
    m.fix(n[0], "x y z rx");
    m.fix(n[40], "y z rx");
    let count = if dir == "vertical" { 5 } else { 3 };
    let md = m.modes(count);
    for k in 1..=count {
        let f_ref = (k * k) * PI() / (2.0 * L * L) * (E * I / (rho * A)).sqrt();
        let f = md.freq(k - 1);
        let err = (f - f_ref).abs() / f_ref;
        print(`  ${dir} ${k}: ${f} Hz (ref ${f_ref}), error ${err}`);
        if err > 1e-3 { ok = false; }
    }
    if !md.sturm().passed { ok = false; }
}
if ok { print("PASS simply_supported_beam_modes"); } else { print("FAIL simply_supported_beam_modes"); }
