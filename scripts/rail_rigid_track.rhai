// Two high-speed cars at 120 km/h on a rigid track with an FRA class 5 irregularity
// (wavelengths 1-150 m): running-safety and ride indices, histories to CSV and plots.
import "vehicles" as lib;
let car = lib::hs_car();
for m in car.frequencies() { if m.f < 2.0 { print(`${m.label}: ${m.f} Hz`); } }
let tr = train([car, car]);
print(`train: ${tr.length()} m, ${tr.weight() / 1000.0} kN, axles at ${tr.axle_positions()}`);
let irr = irregularity(#{ spectrum: "fra5", seed: 7, length: 400.0, wavelengths: [1.0, 150.0] });
plot_psd(irr, #{ file: "rail_psd_profile.png", component: "profile" });
let r = tr.run(#{ speed: kmh(120), distance: 150.0, dt: 0.0005, irregularity: irr });
print(`max Q/P ${r.max("Q/P")}, max dP/P ${r.max("dP/P")}, max |H| ${r.max("H") / 1000.0} kN`);
print(`max body acceleration: vertical ${r.max("az")} m/s², lateral ${r.max("ay")} m/s²`);
print(`Sperling (car 0): vertical ${r.sperling(0, "vertical")}, lateral ${r.sperling(0, "lateral")}`);
r.save_csv("rail_run.csv");
r.plot("P", 0, #{ file: "rail_P0.png", against: "x" });
r.plot("az", 0, #{ file: "rail_az0.png" });
