// Problem: free vibration of a single-DOF oscillator (a 1000 kg mass on a spring of
// stiffness k, period T = 2π·sqrt(m/k)) integrated by Newmark's average-acceleration
// method (β = 1/4, γ = 1/2) at dt/T = 0.01, 0.05 and 0.1.
// Reference: the method's known period elongation: the numerical frequency is
// Ω̄ = (2/Δt)·atan(ωΔt/2), so T̄/T = ωΔt / (2·atan(ωΔt/2)) (Newmark 1959; e.g. Chopra,
// Dynamics of Structures, §5.5). The period is measured from the zero up-crossings.
// Tolerance: 0.5% of the elongation T̄/T − 1 (1e-4 relative on T̄ at dt/T = 0.01).

let ok = true;
for ratio in [0.01, 0.05, 0.1] {
    let m = model();
    let a = m.node(0, 0, 0);
    let b = m.node(0, 0, 1);
    m.fix(a, "all");
    let mass = 1000.0;
    let k = 4.0e5;
    m.mass(b, mass);
    m.spring(a, b, #{ kx: k, ky: k, kz: k });
    m.fix(b, "x y");
    let w = (k / mass).sqrt();
    let T = 2.0 * PI() / w;
    let dt = ratio * T;
    let h = m.transient(#{ dt: dt, duration: 20.0 * T, initial: #{ disp: [#{ node: b, dof: "uz", value: 0.01 }] },
                           record: #{ nodes: [b] } });
    let t = h.time();
    let u = h.disp(b, "uz");
    // Zero up-crossings, linearly interpolated.
    let ups = [];
    for i in 1..u.len() {
        if u[i - 1] < 0.0 && u[i] >= 0.0 {
            ups.push(t[i - 1] + (t[i] - t[i - 1]) * (-u[i - 1]) / (u[i] - u[i - 1]));
        }
    }
    let Tn = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1);
    let x = w * dt / 2.0;
    let ref_ratio = x / x.atan();
    let got = Tn / T;
    let err = (got - ref_ratio).abs() / (ref_ratio - 1.0);
    print(`  dt/T = ${ratio}: T̄/T = ${got} (ref ${ref_ratio}), error ${err * 100.0}% of the elongation`);
    if err > 0.005 { ok = false; }
}
if ok { print("PASS newmark_period_elongation"); } else { print("FAIL newmark_period_elongation"); }
