// Does a 2 ms step keep the DRCB passage's answers within 1 % of the 1 ms step's?
// SS4 + 30 C80 at 120 km/h on FRA class 5 onto the MECS bridge (bridges::drcb with its
// track) for the first `seconds` of the crossing (the train enters the bridge at t = 0),
// once with dt = 1 ms and once with 2 ms; prints the peaks that design uses and their
// differences. For 6 s the 1 ms run takes about 16 minutes; the 2 ms run longer still
// (about an hour: its coupled steps are cut), so set `seconds` lower for a first look.
//
//   cargo run --release -- run scripts/long/drcb_time_step.rhai
import "bridges" as bridges;
import "vehicles" as lib;

let seconds = 6.0;
let cars = [lib::ss4_half(), lib::ss4_half()];
for i in 0..30 { cars.push(lib::c80()); }
let tr = train(cars);
let irr = irregularity(#{ spectrum: "fra5", seed: 2019, length: 4000.0, wavelengths: [1.0, 150.0] });
let b = bridges::drcb(#{ cables: "mecs", track: true });
b.model.shape(b.shape);
// the deck over the first two spans, where the train is in these seconds
let watch = [b.mid[0], b.mid[1]];
let out = #{};
for dt in [0.001, 0.002] {
    let p = b.model.passage(tr, #{ track: b.track, speed: kmh(120), dt: dt, duration: seconds,
                                   irregularity: irr, damping: #{ zeta: 0.02, f1: 0.27, f2: 3.0 },
                                   record: #{ nodes: watch }, record_dt: 0.002, accept_stalls: true });
    let r = #{ stats: p.stats(), qp: p.max("Q/P"), dp: p.max("dP/P") };
    for (n, i) in watch {
        let a = 0.0; for x in p.acc(n, "uz") { a = max(a, x.abs()); }
        let w = 0.0; for x in p.disp(n, "uz") { w = max(w, x.abs()); }
        r[`acc${i}`] = a;
        r[`w${i}`] = w;
    }
    let pk = 0.0; for x in p.history("P", 8) { pk = max(pk, x); }
    r.p_wagon = pk;
    out[`${dt}`] = r;
    print(`dt ${dt}: ${r.stats.steps} steps, ${1000.0 * r.stats.wall_time / r.stats.steps} ms/step, ${r.stats.coupling_iterations.to_float() / r.stats.steps} coupling iterations/step`);
}
let a = out["0.001"];
let c = out["0.002"];
for k in ["acc0", "acc1", "w0", "w1", "p_wagon", "qp", "dp"] {
    print(`${k}: 1 ms ${a[k]}, 2 ms ${c[k]}, difference ${100.0 * (c[k] / a[k] - 1.0)} %`);
}
