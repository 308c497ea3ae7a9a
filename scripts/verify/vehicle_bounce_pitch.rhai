// Problem: car-body bounce and pitch frequencies of the stdlib high-speed car with its
// primary suspension made 1e4 times stiffer (the bogies then move with the held wheelsets).
// Reference: two-DOF body on four secondary springs (two per bogie, one per side):
// f_bounce = sqrt(4 ksz / mc)/(2π), f_pitch = sqrt(4 ksz lc² / jcy)/(2π).
// Tolerance: 1 % on each.
import "vehicles" as lib;
let p = lib::hs_car().params();
p.kpx *= 1e4; p.kpy *= 1e4; p.kpz *= 1e4;
let v = vehicle(p);
let pi = 3.141592653589793;
let fb = (4.0 * p.ksz / p.mc).sqrt() / (2.0 * pi);
let fp = (4.0 * p.ksz * p.lc * p.lc / p.jcy).sqrt() / (2.0 * pi);
let b = 0.0; let q = 0.0;
for m in v.frequencies() {
    if m.label == "body bounce" { b = m.f; }
    if m.label == "body pitch" { q = m.f; }
}
let eb = (b / fb - 1.0).abs();
let ep = (q / fp - 1.0).abs();
let name = "vehicle_bounce_pitch";
let msg = `bounce ${b} Hz vs ${fb} Hz (rel ${eb}), pitch ${q} Hz vs ${fp} Hz (rel ${ep})`;
if eb <= 0.01 && ep <= 0.01 { print(`PASS ${name} ${msg}`); } else { print(`FAIL ${name} ${msg}`); }
