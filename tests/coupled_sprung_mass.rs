//! Verification of the train–bridge coupling (`m.passage`): a sprung mass crossing a
//! simply supported beam (Biggs 1964, §8.5; parameters attributed to Yang & Yau 1997): L = 25 m, E = 2.87e9 Pa, I = 2.90 m⁴, m = 2303 kg/m; a mass
//! Mv = 5750 kg on a spring kv = 1595 kN/m at 100 km/h, no damping.
//!
//! stayrail's vehicle is a 31-DOF car with Hertz wheel–rail contact; here it is reduced to
//! a sprung mass: the car body is Mv, the four secondary springs sum to kv, the primary
//! suspension is nearly rigid, the bogies and wheelsets weigh a few kilograms and all four
//! axles lie within 6 cm. The reference is computed in this file: the beam by its first
//! N sine modes φn = sin(nπx/L) (Euler–Bernoulli), the body by its bounce, and the few
//! kilograms of bogies and wheelsets as unsprung masses that ride on the beam at their
//! axles (their inertia included exactly, with the convective terms of a moving contact),
//! integrated by RK4 with a small step from the vehicle at rest in static equilibrium with
//! its front axle at x = 0 until the last axle leaves the beam at x = L.
//!
//! What the reference leaves out: the primary springs and the Hertz contacts in series
//! with kv (kv −5e-4 relative), the body's pitch, the rotary inertia of the beam section
//! (ρI = μ I/A with I/A = 0.029 m²: f1 −2.3e-4 relative) and the modes above N (10 instead
//! of 20 modes changes the histories by less than 0.1 % of their peaks). The body
//! acceleration is kv/Mv (≈ 277 s⁻²) times the spring's stretch, so 1 µm of rail
//! deflection under the wheels is 0.19 % of its peak: the acceleration is the more
//! sensitive check. [`Reference::refined`] adds the series springs and the rotary inertia;
//! when this was written the largest differences (deflection, acceleration, % of the peak)
//! were 0.15, 0.78 against the benchmark and 0.07, 0.41 against the refined reference at
//! dt = 1 ms, and 0.10, 0.52 and 0.02, 0.14 at dt = 0.5 ms: what remains is the time
//! step (Newmark, second order).
//!
//! The passage starts from the bridge's displaced state and the rails follow it: on the
//! beam under its own weight the wheels ride a 13.8 mm sag with a 1.77e-3 rad kink at
//! each support, which takes the body acceleration peak from 0.148 to 1.06 m/s². The
//! benchmark is therefore run on a beam without self-weight (rails straight at the start,
//! as for a beam cambered for its dead load), and a third test runs it under self-weight
//! against a reference that has the sag as the rail profile.

use rhai::{Dynamic, Map, Scope};
use stayrail::script::{create_engine, ScriptEnv};
use std::f64::consts::PI;
use std::time::Instant;

// Beam (Yang & Yau 1997, as attributed).
const L: f64 = 25.0;
const E: f64 = 2.87e9;
const I: f64 = 2.90;
const MU: f64 = 2303.0;
/// Section area, large so that the rotary inertia ρI = μ I/A is small; ρ = μ/A.
const A: f64 = 100.0;
const NEL: usize = 50;

// Vehicle.
const MV: f64 = 5750.0;
const KV: f64 = 1595.0e3;
const SPEED: f64 = 100.0 / 3.6;
/// Bogie and wheelset masses (kg): 2 mt + 4 mw = 12 kg of unsprung mass, 0.2 % of Mv.
const MT: f64 = 2.0;
const MW: f64 = 2.0;
/// Half bogie spacing and half wheelbase (m): axles at 0, 2, 4, 6 cm behind the front one.
const LC: f64 = 0.02;
const LT: f64 = 0.01;

const G: f64 = stayrail::train::GRAVITY;

/// The sprung-mass vehicle as a `vehicle(#{...})` map.
fn vehicle_map() -> Map {
    let mut m = Map::new();
    m.insert("name".into(), Dynamic::from("sprung mass"));
    let vals: [(&str, f64); 33] = [
        // car body: Mv, inertias that give roll/pitch/yaw frequencies of the order of the
        // bounce one
        ("mc", MV),
        ("jcx", MV * 1.0),
        ("jcy", MV * LC * LC),
        ("jcz", MV * 1.0),
        // bogies and wheelsets: a few kilograms
        ("mt", MT),
        ("jtx", 0.5),
        ("jty", 0.01),
        ("jtz", 0.5),
        ("mw", MW),
        ("jwx", 0.5),
        ("jwz", 0.5),
        // primary: nearly rigid
        ("kpx", 1.0e8),
        ("kpy", 1.0e8),
        ("kpz", 1.0e9),
        ("cpx", 0.0),
        ("cpy", 0.0),
        ("cpz", 0.0),
        // secondary: four vertical springs in parallel make kv; lateral ones hold the body
        ("ksx", 1.0e5),
        ("ksy", 1.0e5),
        ("ksz", KV / 4.0),
        ("csx", 0.0),
        ("csy", 0.0),
        ("csz", 0.0),
        ("lc", LC),
        ("lt", LT),
        ("dw", 1.0),
        ("ds", 1.0),
        ("hcb", 0.5),
        ("hbt", 0.0),
        ("htw", 0.0),
        ("r0", 0.42),
        ("b0", 0.7465),
        ("length", 1.0),
    ];
    for (k, v) in vals {
        m.insert(k.into(), Dynamic::from_float(v));
    }
    m
}

/// What a passage gave: time, train-induced midspan deflection (m, downwards positive,
/// from the state at t = 0), car-body vertical acceleration (m/s², upwards positive).
struct Run {
    t: Vec<f64>,
    w_mid: Vec<f64>,
    az: Vec<f64>,
    /// Car-body lateral acceleration (m/s²).
    ay: Vec<f64>,
    /// Midspan deflection at t = 0 (m, downwards): the self-weight state.
    w0: f64,
    stats: Map,
    wall: f64,
}

fn floats(d: &Dynamic, what: &str) -> Vec<f64> {
    d.clone()
        .into_array()
        .unwrap_or_else(|_| panic!("{what}: not an array"))
        .iter()
        .map(|x| {
            x.as_float()
                .unwrap_or_else(|_| panic!("{what}: not a float"))
        })
        .collect()
}

/// Build the beam (with its self-weight when `self_weight`), run the vehicle over it with
/// step `dt` and return the histories.
fn run_passage(dt: f64, self_weight: bool) -> Run {
    let out = std::env::temp_dir().join(format!(
        "stayrail-test-sprung-{}-{}-{}",
        std::process::id(),
        (dt * 1e6).round() as u64,
        if self_weight { "sw" } else { "bare" }
    ));
    std::fs::create_dir_all(&out).unwrap();
    let (engine, _) = create_engine(ScriptEnv::new(&out, None));
    let mut scope = Scope::new();
    scope.push("VEH", vehicle_map());
    scope.push("L", L);
    scope.push("E", E);
    scope.push("I", I);
    scope.push("A", A);
    scope.push("RHO", MU / A);
    scope.push("NEL", NEL as i64);
    scope.push("V", SPEED);
    scope.push("DT", dt);
    scope.push("SW", self_weight);
    scope.push("G", G);
    let src = r#"
        let m = model();
        let c = material(#{ e: E, rho: RHO, nu: 0.2 });
        let s = section(#{ a: A, iy: I, iz: 10.0, j: 5.0 });
        let n = [];
        for i in 0..=NEL { n.push(m.node(L * i / NEL, 0.0, 0.0)); }
        for i in 0..NEL { m.beam(n[i], n[i + 1], c, s); }
        m.fix(n[0], "x y z rx");
        m.fix(n[NEL], "y z");
        if SW { m.gravity(G); m.statics(); }
        let tr = train([vehicle(VEH)]);
        let mid = n[NEL / 2];
        let p = m.passage(tr, #{ rails: [n, n], speed: V, dt: DT,
                                record: #{ nodes: [mid], reference: "as built" },
                                file: "sprung.csv" });
        #{ t: p.time(), uz: p.disp(mid, "uz"), az: p.history("az", 0), ay: p.history("ay", 0),
           stats: p.stats() }
    "#;
    let wall = Instant::now();
    let r: Map = engine
        .eval_with_scope(&mut scope, src)
        .unwrap_or_else(|e| panic!("passage script failed: {e}"));
    let wall = wall.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&out);
    let t = floats(&r["t"], "time");
    let uz = floats(&r["uz"], "uz");
    let az = floats(&r["az"], "az");
    let ay = floats(&r["ay"], "ay");
    assert_eq!(t.len(), uz.len());
    assert_eq!(t.len(), az.len());
    let w0 = -uz[0];
    Run {
        t,
        w_mid: uz.iter().map(|u| -(u - uz[0])).collect(),
        az,
        ay,
        w0,
        stats: r["stats"].clone().cast::<Map>(),
        wall,
    }
}

/// The modal semi-analytical model.
struct Reference {
    /// Number of sine modes.
    modes: usize,
    /// Distance of each axle behind the front one (m).
    axles: Vec<f64>,
    /// Unsprung mass riding at each axle (kg).
    unsprung: Vec<f64>,
    /// Rail profile on the beam before the vehicle arrives (downwards, m): value and
    /// second derivative as functions of x (the self-weight sag, or none).
    rail: fn(f64) -> (f64, f64),
    /// Stiffness between the body and the axles (N/m).
    kv: f64,
    /// Rotary inertia of the beam section ρI (kg m; 0: Euler–Bernoulli).
    rotary: f64,
}

/// Reference histories at the times `k·dt`, k = 0..=steps.
struct RefOut {
    w_mid: Vec<f64>,
    /// Body acceleration, upwards positive.
    az: Vec<f64>,
}

fn no_rail(_: f64) -> (f64, f64) {
    (0.0, 0.0)
}

/// The self-weight deflection of the simply supported beam (downwards) and its curvature.
fn sag(x: f64) -> (f64, f64) {
    let c = MU * G / (24.0 * E * I);
    (
        c * x * (L.powi(3) - 2.0 * L * x * x + x.powi(3)),
        -MU * G * x * (L - x) / (2.0 * E * I),
    )
}

impl Reference {
    /// The sprung mass as a point: one axle, no unsprung mass (the textbook model).
    fn point(modes: usize) -> Self {
        Reference {
            modes,
            axles: vec![0.0],
            unsprung: vec![0.0],
            rail: no_rail,
            kv: KV,
            rotary: 0.0,
        }
    }

    /// The vehicle of [`vehicle_map`]: four axles, each carrying a quarter of the body
    /// through kv/4 and a wheelset and half a bogie as unsprung mass.
    fn vehicle(modes: usize, rail: fn(f64) -> (f64, f64)) -> Self {
        Reference {
            modes,
            axles: vec![0.0, 2.0 * LT, 2.0 * LC, 2.0 * (LC + LT)],
            unsprung: vec![MW + MT / 2.0; 4],
            rail,
            kv: KV,
            rotary: 0.0,
        }
    }

    /// [`Reference::vehicle`] with two effects of stayrail's model that the benchmark
    /// leaves out, for the printout only: the rotary inertia ρI of the beam section, and kv
    /// in series with the eight primary springs and the eight Hertz contacts linearised at
    /// the static wheel load (Zhai's constant for a worn tread).
    fn refined(modes: usize) -> Self {
        let wheel_load = (MV + 2.0 * MT + 4.0 * MW) * G / 8.0;
        let k_hertz = 1.5 * wheel_load.cbrt() / (3.86e-8 * 0.42f64.powf(-0.115));
        Reference {
            kv: 1.0 / (1.0 / KV + 1.0 / (8.0 * 1.0e9) + 1.0 / (8.0 * k_hertz)),
            rotary: MU / A * I,
            ..Self::vehicle(modes, no_rail)
        }
    }

    /// Time at which the last axle leaves the beam.
    fn end(&self) -> f64 {
        (L + self.axles[self.axles.len() - 1]) / SPEED
    }

    /// Derivative of the state y = [q (N), q̇ (N), z, ż] (z: body displacement downwards
    /// from its rest on rigid ground) at time t. Returns also the body acceleration.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
        let n = self.modes;
        let (q, qd) = (&y[..n], &y[n..2 * n]);
        let (z, zd) = (y[2 * n], y[2 * n + 1]);
        let na = self.axles.len();
        let share = 1.0 / na as f64;
        let half = MU * L / 2.0;
        // per axle: mode shapes and their derivatives at the axle, rail profile
        let mut mass = vec![0.0; n * n];
        for i in 0..n {
            let k = (i + 1) as f64 * PI / L;
            mass[i * n + i] = half + self.rotary * k * k * L / 2.0;
        }
        let mut rhs = vec![0.0; n];
        for (i, r) in rhs.iter_mut().enumerate() {
            let k = (i + 1) as f64 * PI / L;
            *r = -half * k.powi(4) * (E * I / MU) * q[i];
        }
        let mut wbar = 0.0;
        let mut phi = vec![0.0; n];
        let mut contacts = Vec::with_capacity(na);
        for (a, &d) in self.axles.iter().enumerate() {
            let x = SPEED * t - d;
            if !(0.0..=L).contains(&x) {
                continue; // on rigid ground: rail at rest at 0
            }
            let (r0, r2) = (self.rail)(x);
            let (mut w, mut wd_conv, mut w2) = (r0, 0.0, r2);
            for j in 0..n {
                let k = (j + 1) as f64 * PI / L;
                let (s, c) = (k * x).sin_cos();
                phi[j] = s;
                w += q[j] * s;
                wd_conv += qd[j] * k * c; // ∂²w/∂x∂t
                w2 -= q[j] * k * k * s; // ∂²w/∂x²
            }
            wbar += share * w;
            contacts.push((a, phi.clone(), wd_conv, w2));
        }
        let spring = MV * G + self.kv * (z - wbar);
        for (a, ph, wxt, wxx) in &contacts {
            let mu = self.unsprung[*a];
            // force of axle a on the beam, less the inertia of its unsprung mass that
            // belongs to q̈ (moved to the left-hand side)
            let f = share * spring + mu * G - mu * (2.0 * SPEED * wxt + SPEED * SPEED * wxx);
            for i in 0..n {
                rhs[i] += ph[i] * f;
                for j in 0..n {
                    mass[i * n + j] += mu * ph[i] * ph[j];
                }
            }
        }
        let qdd = solve(&mut mass, &mut rhs, n);
        let zdd = -(self.kv / MV) * (z - wbar);
        dy[..n].copy_from_slice(qd);
        dy[n..2 * n].copy_from_slice(&qdd);
        dy[2 * n] = zd;
        dy[2 * n + 1] = zdd;
        zdd
    }

    /// Integrate by RK4 with `sub` steps per output interval `dt` until the last axle has
    /// left the beam (`steps` outputs after t = 0).
    fn solve(&self, dt: f64, steps: usize, sub: usize) -> RefOut {
        let n = self.modes;
        let dim = 2 * n + 2;
        let mut y = vec![0.0; dim];
        let h = dt / sub as f64;
        let (mut k1, mut k2, mut k3, mut k4) = (
            vec![0.0; dim],
            vec![0.0; dim],
            vec![0.0; dim],
            vec![0.0; dim],
        );
        let mut tmp = vec![0.0; dim];
        let mid: Vec<f64> = (1..=n).map(|j| (j as f64 * PI / 2.0).sin()).collect();
        let w_of = |y: &[f64]| (0..n).map(|j| y[j] * mid[j]).sum::<f64>();
        let mut out = RefOut {
            w_mid: vec![0.0],
            az: vec![0.0],
        };
        let mut scratch = vec![0.0; dim];
        for s in 0..steps * sub {
            let t = s as f64 * h;
            self.rhs(t, &y, &mut k1);
            for i in 0..dim {
                tmp[i] = y[i] + 0.5 * h * k1[i];
            }
            self.rhs(t + 0.5 * h, &tmp, &mut k2);
            for i in 0..dim {
                tmp[i] = y[i] + 0.5 * h * k2[i];
            }
            self.rhs(t + 0.5 * h, &tmp, &mut k3);
            for i in 0..dim {
                tmp[i] = y[i] + h * k3[i];
            }
            self.rhs(t + h, &tmp, &mut k4);
            for i in 0..dim {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            if (s + 1) % sub == 0 {
                let zdd = self.rhs(t + h, &y, &mut scratch);
                out.w_mid.push(w_of(&y));
                out.az.push(-zdd);
            }
        }
        out
    }
}

/// Solve the symmetric positive definite system `a x = b` (n×n, row-major) by Gaussian
/// elimination; `a` and `b` are overwritten.
fn solve(a: &mut [f64], b: &mut [f64], n: usize) -> Vec<f64> {
    for p in 0..n {
        let d = a[p * n + p];
        for r in p + 1..n {
            let f = a[r * n + p] / d;
            if f != 0.0 {
                for c in p..n {
                    a[r * n + c] -= f * a[p * n + c];
                }
                b[r] -= f * b[p];
            }
        }
    }
    let mut x = vec![0.0; n];
    for p in (0..n).rev() {
        let s: f64 = (p + 1..n).map(|c| a[p * n + c] * x[c]).sum();
        x[p] = (b[p] - s) / a[p * n + p];
    }
    x
}

fn peak(v: &[f64]) -> (usize, f64) {
    v.iter().enumerate().fold(
        (0, 0.0),
        |acc, (i, &x)| if x.abs() > acc.1.abs() { (i, x) } else { acc },
    )
}

/// Largest |a − b| over the samples and its sample index.
fn max_diff(a: &[f64], b: &[f64]) -> (usize, f64) {
    a.iter()
        .zip(b)
        .enumerate()
        .fold((0, 0.0), |acc, (i, (x, y))| {
            if (x - y).abs() > acc.1 {
                (i, (x - y).abs())
            } else {
                acc
            }
        })
}

/// Errors of a run against the reference sampled at the same instants, relative to the
/// reference peak: `[midspan peak, midspan history, acceleration peak, acceleration
/// history]`.
fn compare(label: &str, run: &Run, r: &RefOut, dt: f64) -> [f64; 4] {
    assert_eq!(
        run.t.len(),
        r.w_mid.len(),
        "{label}: {} recorded samples, {} reference samples",
        run.t.len(),
        r.w_mid.len()
    );
    for (k, &t) in run.t.iter().enumerate() {
        assert!(
            (t - k as f64 * dt).abs() < 1e-9,
            "{label}: sample {k} at t = {t}"
        );
    }
    let mut errors = [0.0; 4];
    for (j, (what, unit, scale, got, want)) in [
        ("midspan deflection", "mm", 1e3, &run.w_mid, &r.w_mid),
        ("body acceleration", "m/s²", 1.0, &run.az, &r.az),
    ]
    .into_iter()
    .enumerate()
    {
        let (ir, pr) = peak(want);
        let (ig, pg) = peak(got);
        let (id, d) = max_diff(got, want);
        let ep = (pg.abs() - pr.abs()).abs() / pr.abs();
        let eh = d / pr.abs();
        eprintln!(
            "{label}: {what}: peak {:.5} {unit} at t = {:.3} s (reference {:.5} {unit} at {:.3} s), peak error {:.3} %; largest history difference {:.5} {unit} at t = {:.3} s = {:.3} % of the reference peak",
            pg * scale,
            run.t[ig],
            pr * scale,
            ir as f64 * dt,
            100.0 * ep,
            d * scale,
            run.t[id],
            100.0 * eh
        );
        errors[2 * j] = ep;
        errors[2 * j + 1] = eh;
    }
    let (_, ay) = peak(&run.ay);
    eprintln!("{label}: largest car-body lateral acceleration {ay:.3e} m/s²");
    errors
}

fn print_stats(label: &str, run: &Run) {
    let s = &run.stats;
    let g = |k: &str| s[k].to_string();
    eprintln!(
        "{label}: {} steps, {} coupling iterations (at most {} in a step), {} vehicle Newton iterations, {} factorisations, force balance {:.2e}, passage {:.2} s (script {:.2} s)",
        g("steps"),
        g("coupling_iterations"),
        g("coupling_max"),
        g("vehicle_iterations"),
        g("factorizations"),
        s["force_balance"].as_float().unwrap(),
        s["wall_time"].as_float().unwrap(),
        run.wall
    );
}

fn assert_within_2_percent(label: &str, e: [f64; 4]) {
    let names = [
        "midspan peak",
        "midspan history",
        "body acceleration peak",
        "body acceleration history",
    ];
    for (name, x) in names.iter().zip(e) {
        assert!(
            x <= 0.02,
            "{label}: {name} differs from the reference by {:.3} % of its peak (limit 2 %)",
            100.0 * x
        );
    }
}

/// Requirement: the train–bridge passage reproduces the moving sprung mass on a simply
/// supported beam (Biggs 1964; parameters attributed to Yang & Yau 1997; beam
/// without self-weight, so the rails are straight at the start): at every step of
/// dt = 1 ms the train-induced midspan deflection and the car-body vertical acceleration
/// differ from a modal semi-analytical solution computed here (20 modes, RK4 with
/// h = dt/20) by at most 2 % of the reference peak, and both peaks are within 2 %.
#[test]
fn sprung_mass_on_simply_supported_beam_matches_modal_solution() {
    let dt = 1.0e-3;
    let run = run_passage(dt, false);
    print_stats("dt 1 ms", &run);
    let steps = run.t.len() - 1;
    let reference = Reference::vehicle(20, no_rail);
    eprintln!(
        "run lasts {:.4} s (the last axle leaves the beam at {:.4} s)",
        run.t[steps],
        reference.end()
    );
    let wall = Instant::now();
    let r = reference.solve(dt, steps, 20);
    eprintln!(
        "reference (20 modes, RK4, h = dt/20): {:.2} s",
        wall.elapsed().as_secs_f64()
    );
    let e = compare("dt 1 ms", &run, &r, dt);

    // Sanity, printed only: the textbook point model with 10 modes against the values a
    // first-mode Biggs solution gives (code-to-code targets).
    let w1 = (PI / L).powi(2) * (E * I / MU).sqrt();
    eprintln!(
        "f1 {:.4} Hz, vehicle {:.4} Hz, static midspan {:.4} mm (targets: 4.7779, 2.6507, 2.2062)",
        w1 / (2.0 * PI),
        (KV / MV).sqrt() / (2.0 * PI),
        MV * G * L.powi(3) / (48.0 * E * I) * 1e3
    );
    let p10 = Reference::point(10).solve(dt, steps, 20);
    let (i, w) = peak(&p10.w_mid);
    let (_, a) = peak(&p10.az);
    eprintln!(
        "point sprung mass, 10 modes: max midspan {:.4} mm at t = {:.3} s, max |body acceleration| {:.4} m/s² (targets: 2.4076 mm at 0.3711 s, 0.1480 m/s²)",
        w * 1e3,
        i as f64 * dt,
        a.abs()
    );
    // How much each refinement of the reference matters.
    let (_, pw) = peak(&r.w_mid);
    let (_, pa) = peak(&r.az);
    let rel = |x: &RefOut| {
        [
            100.0 * max_diff(&x.w_mid, &r.w_mid).1 / pw.abs(),
            100.0 * max_diff(&x.az, &r.az).1 / pa.abs(),
        ]
    };
    let mut bare = Reference::vehicle(20, no_rail);
    bare.unsprung = vec![0.0; 4];
    let mut centre = Reference::point(20);
    centre.axles = vec![LC + LT];
    compare(
        "dt 1 ms vs the refined reference",
        &run,
        &Reference::refined(20).solve(dt, steps, 20),
        dt,
    );
    eprintln!(
        "reference variants, largest history difference from the reference in % of its peak [deflection, acceleration]: 10 modes {:.3?}; no unsprung mass {:.3?}; one point at the vehicle centre, no unsprung mass {:.3?}; one point at the front axle {:.3?}",
        rel(&Reference::vehicle(10, no_rail).solve(dt, steps, 20)),
        rel(&bare.solve(dt, steps, 20)),
        rel(&centre.solve(dt, steps, 20)),
        rel(&Reference::point(20).solve(dt, steps, 20)),
    );
    assert_within_2_percent("dt 1 ms", e);
}

/// Requirement: the conclusion of the sprung-mass benchmark does not depend on the step:
/// with dt = 0.5 ms the midspan deflection and car-body acceleration histories are also
/// within 2 % of the reference peak (the errors are printed for both steps).
#[test]
fn sprung_mass_on_simply_supported_beam_with_half_the_step() {
    let dt = 0.5e-3;
    let run = run_passage(dt, false);
    print_stats("dt 0.5 ms", &run);
    let steps = run.t.len() - 1;
    let r = Reference::vehicle(20, no_rail).solve(dt, steps, 10);
    let e = compare("dt 0.5 ms", &run, &r, dt);
    compare(
        "dt 0.5 ms vs the refined reference",
        &run,
        &Reference::refined(20).solve(dt, steps, 10),
        dt,
    );
    assert_within_2_percent("dt 0.5 ms", e);
}

/// Requirement: a passage that starts from the self-weight state (m.gravity, m.statics)
/// lays the rails straight on the deflected beam: the start state's midspan deflection is
/// the Euler–Bernoulli 5μgL⁴/(384EI) (to 1e-4), and the train-induced midspan deflection
/// and the car-body acceleration histories are within 2 % of the reference peak of the
/// straight-rail modal solution, not of the one riding over the dead-load sag (printed).
#[test]
fn sprung_mass_on_beam_under_self_weight_sees_straight_rails() {
    let dt = 1.0e-3;
    let run = run_passage(dt, true);
    print_stats("self-weight", &run);
    let sag_mid = 5.0 * MU * G * L.powi(4) / (384.0 * E * I);
    eprintln!(
        "self-weight: start midspan deflection {:.5} mm (Euler–Bernoulli {:.5} mm)",
        run.w0 * 1e3,
        sag_mid * 1e3,
    );
    assert!((run.w0 - sag_mid).abs() <= 1e-4 * sag_mid);
    let steps = run.t.len() - 1;
    let straight = Reference::vehicle(20, no_rail).solve(dt, steps, 20);
    let e = compare("self-weight vs straight rails", &run, &straight, dt);
    let r = Reference::vehicle(20, sag).solve(dt, steps, 20);
    compare("self-weight run vs riding over the sag", &run, &r, dt);
    assert_within_2_percent("self-weight", e);
}
