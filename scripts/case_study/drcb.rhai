// The case study of Zhu, Wang, Davidson, Harik & Patil (2019): the Dongting Lake Railway
// Cable-Stayed Bridge (DRCB), MECS against OECS, written up as report.md in the output
// folder with its figures, the paper's values beside ours.
//
//   cargo run --release -- run scripts/case_study/drcb.rhai --out out/drcb [--set passage_seconds=0]
//
// The self-weight shape, the modes and the cable resonance check take about a minute.
// The passage of SS4 + 30 C80 at 120 km/h on an FRA class 5 track (75,188 equations with
// MECS) costs about 0.03 s a step while the train stands on the approach and 0.077 s on
// average over the whole crossing (2 cores; 7.5 coupling iterations a step, as the
// wagons' wheels lift), so a whole crossing (50,398 steps of 1 ms) takes about 65 minutes
// for MECS; `passage_seconds` (default 1; 0 for the whole crossing) sets how much of each
// passage is run. The report says how much was run.
import "bridges" as bridges;
import "vehicles" as lib;

let passage_seconds = arg("passage_seconds", 1.0);
if passage_seconds <= 0.0 { passage_seconds = (); }
let nl = "\n";

// The paper's values (Zhu et al. 2019: Table 2, Figs. 4-6 and 10-20, as quoted in the
// project's issue 14).
let paper = #{ lateral: 0.274, vertical: 0.432, torsional: 1.158, modes_below: 1000,
               cable_share: 0.85, acc_v: 2.257, acc_l: 0.737, speed: kmh(120),
               deflection: [4667.0, 4035.0, 1442.0] };

fn fmt(x, digits) {
    if type_of(x) == "()" { return "–"; }
    let p = 10.0 ** digits;
    `${(x * p).round() / p}`
}
fn pct(a, b) { `${fmt(100.0 * (a / b - 1.0), 1)} %` }
fn mean(xs) { let s = 0.0; for x in xs { s += x; } s / xs.len() }

let report = "# The Dongting Lake bridge (Zhu et al. 2019), reproduced with stayrail\n\n";
report += "Every number below was computed by `scripts/case_study/drcb.rhai` on the `bridges::drcb` preset. ";
report += "The paper publishes no section properties: the preset's are plausible ones tuned to the paper's first three global frequencies (see the comment above `drcb` in `stdlib/bridges.rhai`).\n\n";

// ---------------------------------------------------------------------------------------
// Self-weight shape, MECS and OECS
let built = #{};
for kind in ["mecs", "oecs"] {
    let t0 = timestamp();
    let b = bridges::drcb(#{ cables: kind });
    let r = b.model.shape(b.shape);
    b.shape_iterations = r.iterations;
    b.shape_time = t0.elapsed;
    built[kind] = b;
}
let mecs = built.mecs;
let oecs = built.oecs;
report += "## Self-weight shape (Figs. 4 and 5)\n\n";
report += `The zero-displacement method levels ${mecs.shape.nodes.len()} deck anchors and hanger points (to 0.1 mm): ${mecs.shape_iterations} static solutions for MECS (${fmt(mecs.shape_time, 1)} s), ${oecs.shape_iterations} for OECS. `;
report += "The stays over the auxiliary piers and the stabilising cables keep their initial force; the side towers are left free to lean.\n\n";
report += "| key point | MECS | OECS |\n|---|---|---|\n";
for (t, i) in mecs.tops {
    report += `| tower ${i + 1} top, along the bridge (mm) | ${fmt(1000.0 * mecs.model.disp(t)[0], 1)} | ${fmt(1000.0 * oecs.model.disp(oecs.tops[i])[0], 1)} |${nl}`;
    report += `| tower ${i + 1} top, vertical (mm) | ${fmt(1000.0 * mecs.model.disp(t)[2], 1)} | ${fmt(1000.0 * oecs.model.disp(oecs.tops[i])[2], 1)} |${nl}`;
}
// the dead-load sag of the longest stabilising cable at its midpoint (MECS only)
let s0 = mecs.stabilisers[0];
let sn = mecs.model.cable_nodes(s0);
report += `| stabilising cable 1, midpoint sag below its chord (m) | ${fmt(-mecs.model.disp(sn[sn.len() / 2])[2], 3)} | – |${nl}${nl}`;

report += "Dead-load tension, OECS against MECS (mean over each cable's segments):\n\n";
let worst = 0.0; let over5 = 0; let diffs = [];
for (c, i) in mecs.stays {
    let d = mean(oecs.model.tension(oecs.stays[i])) / mean(mecs.model.tension(c)) - 1.0;
    diffs.push(d);
    worst = max(worst, d.abs());
    if d.abs() > 0.05 { over5 += 1; }
}
let stab = [];
for (c, i) in mecs.stabilisers { stab.push(mean(oecs.model.tension(oecs.stabilisers[i])) / mean(mecs.model.tension(c)) - 1.0); }
let stab_worst = 0.0; for d in stab { stab_worst = max(stab_worst, d.abs()); }
report += "| | paper | ours |\n|---|---|---|\n";
report += `| stays, largest difference | within 5 % | ${fmt(100.0 * worst, 1)} % (${over5} of ${diffs.len()} beyond 5 %) |${nl}`;
report += `| stabilising cables, largest difference | up to 17 % | ${fmt(100.0 * stab_worst, 1)} % |${nl}${nl}`;
let x = []; for i in 0..diffs.len() { x.push(i); }
let ys = []; for d in diffs { ys.push(100.0 * d); }
plot(#{ file: "prestress_oecs_vs_mecs.png", title: "Dead-load stay tension, OECS against MECS", x_label: "stay", y_label: "difference (%)",
        series: [#{ name: "OECS / MECS - 1", x: x, y: ys, style: "points" }] });
report += "![prestress](prestress_oecs_vs_mecs.png)\n\n";

// ---------------------------------------------------------------------------------------
// Modes
report += "## Modes (Table 2, Fig. 6)\n\n";
let t0 = timestamp();
let md = mecs.model.modes(#{ below_hz: 1.5 });
let t_mecs = t0.elapsed;
let mo = oecs.model.modes(60);
let k = #{ global: 0, cable: 0, coupled: 0 };
for i in 0..md.count() { k[md.kind(i)] += 1; }
report += `MECS: ${md.count()} modes below 1.5 Hz in ${fmt(t_mecs, 1)} s (Sturm check ${if md.sturm().passed { "passed" } else { "FAILED" }}); ${k.global} global, ${k.coupled} coupled, ${k.cable} cable: ${fmt(100.0 * (k.cable + k.coupled) / md.count(), 1)} % cable or coupled (paper: more than ${paper.modes_below} modes, 85 %). `;
report += "A mode is global when the deck and towers carry at least 15 % of its kinetic energy, cable when they carry less than 3 %.\n\n";
report += "| first global mode | paper (MECS) | MECS | difference | OECS | OECS / MECS |\n|---|---|---|---|---|---|\n";
for d in ["lateral", "vertical", "torsional"] {
    let fm = md.freq(md.select("global", d)[0]);
    let fo = mo.freq(mo.select("global", d)[0]);
    report += `| ${d} (Hz) | ${paper[d]} | ${fmt(fm, 4)} | ${pct(fm, paper[d])} | ${fmt(fo, 4)} | ${pct(fo, fm)} |${nl}`;
}
report += "\nThe first 14 global OECS modes, each against the MECS global mode of the same direction nearest in frequency (paper: within 1.5 %; MECS splits a deck mode among stays that resonate with it, so one OECS mode can have several MECS partners):\n\n| # | OECS (Hz) | direction | MECS (Hz) | MECS mode | OECS / MECS |\n|---|---|---|---|---|---|\n";
let gm = md.select("global", "any");
let gs = mo.select("global", "any");
for j in 0..min(14, gs.len()) {
    let fo = mo.freq(gs[j]);
    let d = mo.direction(gs[j]);
    let best = -1;
    for i in md.select("global", d) { if best < 0 || (md.freq(i) - fo).abs() < (md.freq(best) - fo).abs() { best = i; } }
    if best < 0 {
        report += `| ${j + 1} | ${fmt(fo, 4)} | ${d} | – | – | – |${nl}`;
    } else {
        report += `| ${j + 1} | ${fmt(fo, 4)} | ${d} | ${fmt(md.freq(best), 4)} | ${best} | ${pct(fo, md.freq(best))} |${nl}`;
    }
}
report += "\n";
for j in 0..min(8, gm.len()) {
    let view = if md.direction(gm[j]) == "lateral" { "plan" } else { "elevation" };
    plot_mode(mecs.model, md, gm[j], #{ file: `mode_global_${j + 1}.png`, view: view });
    report += `![global mode ${j + 1}](mode_global_${j + 1}.png) `;
}
report += "\n\n";

// ---------------------------------------------------------------------------------------
// Cable resonance
report += "## Stays against the train's periodic loading\n\n";
let cars = [lib::ss4_half(), lib::ss4_half()];
for i in 0..30 { cars.push(lib::c80()); }
let tr = train(cars);
let res = cable_resonance(mecs.model, tr, paper.speed);
report += `Excitation: ${fmt(paper.speed, 2)} m/s over the ${fmt(lib::c80().params().length, 2)} m wagon, ${fmt(res[0].excitation, 3)} Hz (the paper: 13 m, 2.56 Hz). Stays within 10 % of a resonance:${nl}${nl}`;
report += "| stay | length (m) | tension (MN) | f1 (Hz) | excitation / f1 | near |\n|---|---|---|---|---|---|\n";
let near = 0;
for c in res {
    if c.near != () {
        near += 1;
        report += `| ${c.cable} | ${fmt(c.length, 1)} | ${fmt(c.tension / 1e6, 2)} | ${fmt(c.f1, 3)} | ${fmt(c.ratio, 2)} | ${c.near} |${nl}`;
    }
}
if near == 0 { report += "| none | | | | | |\n"; }
report += "\n";

// ---------------------------------------------------------------------------------------
// Passage
report += "## Passage: SS4 + 30 C80 at 120 km/h on FRA class 5 (Figs. 10-20)\n\n";
let irr = irregularity(#{ spectrum: "fra5", seed: 2019, length: 4000.0, wavelengths: [1.0, 150.0] });
let rows = [];
for kind in ["mecs", "oecs"] {
    let b = bridges::drcb(#{ cables: kind, track: true, approach: tr.length() + 5.0 });
    b.model.shape(b.shape);
    let o = #{ track: b.track, speed: paper.speed, dt: 0.001, irregularity: irr,
               damping: #{ zeta: 0.02, f1: 0.27, f2: 3.0 }, record: #{ nodes: b.mid, cables: [b.longest, b.stabilisers[0]] },
               accept_stalls: true };
    if passage_seconds != () { o.duration = passage_seconds; }
    let p = b.model.passage(tr, o);
    let s = p.stats();
    let spans = [];
    for (n, i) in b.mid { spans.push(#{ node: n, length: b.supports[i + 1] - b.supports[i] }); }
    let checks = code_check(p, #{ deck: b.mid, spans: spans, speed: paper.speed });
    rows.push(#{ kind: kind, stats: s, checks: checks, stopped: p.stopped(), qp: p.max("Q/P"), dp: p.max("dP/P"),
                 time: p.time() });
    plot_history(p.bridge(), #{ file: `passage_${kind}_mid.png`, series: [[b.mid[2], "uz"]] });
}
let covered = rows[0].time[rows[0].time.len() - 1];
report += `Run: ${fmt(covered, 3)} s of train time (${rows[0].stats.steps} steps) of each passage, from the train standing on the approach; ${if passage_seconds == () { "the whole crossing." } else { "**not the whole crossing**: run the script with `--set passage_seconds=0` for it." }}${nl}${nl}`;
report += "| | paper | MECS | OECS |\n|---|---|---|---|\n";
// the paper's MECS / OECS values: deck accelerations, then span / deflection of spans 1-3
let paper_col = ["2.257 / 2.248", "0.737 / 0.743", "4667", "4035", "1442"];
for (c, j) in rows[0].checks {
    let pv = if j < paper_col.len() { paper_col[j] } else { "" };
    report += `| ${c.check} (limit ${fmt(c.limit, 3)}) | ${pv} | ${fmt(c.value, 4)} | ${fmt(rows[1].checks[j].value, 4)} |${nl}`;
}
report += `| equations | | ${rows[0].stats.dofs} | ${rows[1].stats.dofs} |${nl}`;
report += `| ms per step | | ${fmt(1000.0 * rows[0].stats.wall_time / rows[0].stats.steps, 1)} | ${fmt(1000.0 * rows[1].stats.wall_time / rows[1].stats.steps, 1)} |${nl}`;
report += `| coupling iterations per step | | ${fmt(rows[0].stats.coupling_iterations.to_float() / rows[0].stats.steps, 2)} | ${fmt(rows[1].stats.coupling_iterations.to_float() / rows[1].stats.steps, 2)} |${nl}`;
report += `| largest Q/P, ΔP/P | | ${fmt(rows[0].qp, 3)}, ${fmt(rows[0].dp, 3)} | ${fmt(rows[1].qp, 3)}, ${fmt(rows[1].dp, 3)} |${nl}${nl}`;
for r in rows { if r.stopped != () { report += `**The ${r.kind} passage stopped early:** ${r.stopped.message}${nl}${nl}`; } }
report += "![MECS midspan](passage_mecs_mid.png) ![OECS midspan](passage_oecs_mid.png)\n\n";

// ---------------------------------------------------------------------------------------
report += "## What differs from the paper, and why\n\n";
report += "- Sections: not published; chosen to be plausible and tuned to the first three global frequencies.\n";
report += "- Deck: a fishbone spine beam with rigid arms to the anchors, not the paper's shells and beams; the deck hangs at each tower from stiff ties levelled by the shape iteration.\n";
report += "- Towers: the side towers lean under dead load (the table above): with the deck free along the bridge there, the stays over the auxiliary piers cannot hold them without a negative force.\n";
report += "- Modes: global, coupled and cable are classified by the share of kinetic energy in the stays' inner nodes, a rule of ours; the paper does not state its own.\n";
report += "- Wagon: the public C80 proxy is 12 m over couplers, the paper's figure 13 m.\n";
report += "- Train: the C80 proxy at 120 km/h on FRA class 5 exceeds the safety limits (Q/P, ΔP/P in the passage table) where the paper reports none; the freight-vehicle issue tracks it.\n";
save_text("report.md", report);
print(`report: ${covered} s of passage; written report.md`);
