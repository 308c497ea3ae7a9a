// The resonance-speed curve of a 32 m simply supported railway span: a train of ten 25 m
// cars (moving axle loads) at 150 to 400 km/h, the speeds run in parallel on all cores by
// `sweep`, each case's peak midspan acceleration in a table (out/speed_sweep.csv) and a
// plot (out/speed_sweep.png). A train of cars of length d excites the span's first mode
// (frequency f1) in resonance at v = f1 d / i (i = 1, 2, ...); the script checks that the
// largest response lies at one of them.
//
//   cargo run --release -- run scripts/speed_sweep.rhai
//   cargo run --release -- run scripts/speed_sweep.rhai --shard 0/2 --out out/s0   (one half)

let span = 32.0;
let m = model();
let concrete = material(#{ e: 3.5e10, rho: 2500 });
// a girder of 8 m² of concrete (20 t/m) and 8 m⁴
let girder = section(#{ a: 8.0, iy: 8.0, iz: 60.0, j: 16.0 });
let n = [];
for i in 0..=16 { n.push(m.node(i * span / 16.0, 0, 0)); }
for i in 0..16 { m.beam(n[i], n[i + 1], concrete, girder); }
m.fix(n[0], "x y z rx");
m.fix(n[16], "y z");
m.gravity(9.81);
m.statics();
let mid = n[8];

// f1 = (π / 2L²) √(EI / m) for a simply supported beam
let f1 = PI() / (2.0 * span * span) * (3.5e10 * 8.0 / (2500.0 * 8.0)).sqrt();
let md = m.modes(1);
print(`first vertical mode: ${md.freq(0)} Hz (closed form ${f1} Hz)`);

// ten cars of 25 m, four 170 kN axles each (bogie centres 17.5 m apart, wheelbase 2.5 m)
let d = 25.0;
let loads = [];
let offsets = [];
for car in 0..10 {
    for x in [0.0, 2.5, 17.5, 20.0] {
        loads.push(1.7e5);
        offsets.push(car * d + x);
    }
}
let tl = axle_loads(#{ loads: loads, offsets: offsets });

let cases = [];
for s in range(150, 410, 10) { cases.push(#{ speed_kmh: s }); }
let t = sweep(cases, |c| {
    let v = kmh(c.speed_kmh);
    let h = m.transient(#{ dt: 0.002, duration: (span + offsets[offsets.len() - 1]) / v,
                           damping: #{ zeta: 0.01, f1: f1, f2: 4.0 * f1 },
                           moving: #{ loads: tl, path: n, speed: v },
                           record: #{ nodes: [mid] }, file: `speed_sweep_${c.speed_kmh}.csv` });
    let a = 0.0;
    for x in h.acc(mid, "uz") { a = a.max(x.abs()); }
    #{ acc: a, uz: h.peak(mid, "uz") }
});
t.save_csv("speed_sweep.csv");
t.plot(#{ file: "speed_sweep.png", x: "speed_kmh", y: "acc", x_label: "speed (km/h)",
          y_label: "peak midspan acceleration (m/s²)", title: "32 m span, ten 25 m cars" });

// the resonances v_i = f1 d / i in range: i = 2 (about 257 km/h) and i = 3 (171 km/h);
// the cars' axle pattern cancels much of the second (a train's signature), so the largest
// response is at the third
let speeds = t.column("speed_kmh");
let acc = t.column("acc");
let best = 0;
for i in 0..acc.len() { if acc[i] > acc[best] { best = i; } }
let nearest = 0;
for i in 1..=4 {
    let v = md.freq(0) * d / i * 3.6;
    if (speeds[best] - v).abs() < (speeds[best] - nearest).abs() { nearest = v; }
}
print(`largest acceleration ${acc[best]} m/s² at ${speeds[best]} km/h; nearest resonance f1 d / i: ${nearest} km/h`);
if (speeds[best] - nearest).abs() > 10.0 { throw "the largest response is not at a resonance speed"; }
