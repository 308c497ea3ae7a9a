// Problem: RMS of FRA class 5 irregularity samples generated in the band 0.024-0.333
// cycles/m (wavelengths 3.0-41.7 m), averaged over 10 seeds, 2000 m each.
// Reference: the RMS equals the square root of the PSD integral over the band,
// sqrt(∫ S(f) df), S from the FRA formula (k = 0.25, A in cm² rad/m, one-sided,
// S_f(f) = 2π·1e-4·S_Ω(2πf)), integrated here by Simpson's rule; the published check values
// are 5.078 mm (profile) and 3.062 mm (alignment) (ORVD spectra document).
// Tolerance: 3 % on each.
let pi = 3.141592653589793;
let fa = 0.024; let fb = 0.333;
fn fra5(f, a, pi) {
    let om = 2.0 * pi * f; let oc = 0.8245;
    2.0 * pi * 1e-4 * 0.25 * a * oc * oc / (om * om * (om * om + oc * oc))
}
let n = 2000;
let h = (fb - fa) / n;
let iv = 0.0; let ia = 0.0;
for i in 0..=n {
    let f = fa + i * h;
    let w = if i == 0 || i == n { 1.0 } else if i % 2 == 1 { 4.0 } else { 2.0 };
    iv += w * fra5(f, 0.2095, pi);
    ia += w * fra5(f, 0.0762, pi);
}
let rv = (iv * h / 3.0).sqrt(); let ra = (ia * h / 3.0).sqrt();
let sv = 0.0; let sa = 0.0;
for seed in 0..10 {
    let irr = irregularity(#{ spectrum: "fra5", seed: seed, length: 2000.0, wavelengths: [1.0 / fb, 1.0 / fa] });
    let qv = 0.0; let qa = 0.0; let m = 0;
    let x = 0.0;
    while x <= 2000.0 { let c = irr.at(x); qv += c.profile * c.profile; qa += c.alignment * c.alignment; m += 1; x += 0.25; }
    sv += (qv / m).sqrt() / 10.0; sa += (qa / m).sqrt() / 10.0;
}
let ev = (sv / rv - 1.0).abs(); let ea = (sa / ra - 1.0).abs();
let name = "fra5_band_rms";
let msg = `profile ${sv * 1000.0} mm vs ${rv * 1000.0} mm (rel ${ev}), alignment ${sa * 1000.0} mm vs ${ra * 1000.0} mm (rel ${ea})`;
if ev <= 0.03 && ea <= 0.03 && (rv * 1000.0 - 5.078).abs() < 0.002 && (ra * 1000.0 - 3.062).abs() < 0.002 {
    print(`PASS ${name} ${msg}`);
} else { print(`FAIL ${name} ${msg}`); }
