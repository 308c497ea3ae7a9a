// Problem: static wheel loads of a train of the three stdlib vehicles (locomotive half-unit,
// two C80-proxy wagons, a high-speed car) on a rigid track.
// Reference: statics: the wheel loads sum to the train's weight Σ (mc + 2 mt + 4 mw)·g, and
// each vehicle, symmetric about its centre and its centre line, puts an eighth of its
// weight on each wheel.
// Tolerance: 1e-9 relative on the sum and on every wheel.
import "vehicles" as lib;
let vs = [lib::ss4_half(), lib::c80(), lib::c80(), lib::hs_car()];
let tr = train(vs, #{ gaps: 0.5 });
let loads = tr.static_wheel_loads();
let g = 9.81;
let weight = 0.0;
for v in vs { let p = v.params(); weight += (p.mc + 2.0 * p.mt + 4.0 * p.mw) * g; }
let sum = 0.0;
let worst = 0.0;
for (l, i) in loads {
    let p = vs[i / 4].params();
    let eighth = (p.mc + 2.0 * p.mt + 4.0 * p.mw) * g / 8.0;
    for side in l {
        sum += side;
        let e = (side - eighth).abs() / eighth;
        if e > worst { worst = e; }
    }
}
let err = (sum - weight).abs() / weight;
let name = "train_static_wheel_loads";
if err <= 1e-9 && worst <= 1e-9 && (tr.weight() - weight).abs() / weight <= 1e-12 {
    print(`PASS ${name} sum ${sum} N vs weight ${weight} N (rel ${err}), worst wheel rel ${worst}`);
} else {
    print(`FAIL ${name} sum ${sum} N vs weight ${weight} N (rel ${err}), worst wheel rel ${worst}`);
}
