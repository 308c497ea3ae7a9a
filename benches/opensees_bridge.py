"""The OpenSees peer of benches/transient.rs.

Reads the bridge exported by the Rust benchmark (JSON) and runs the same analysis with
openseespy: elasticBeamColumn elements with the Corotational transformation (consistent
mass), corotTruss cable segments with their initial force (InitStrainMaterial around an
Elastic material), the same static nodal loads (self-weight as consistent nodal loads),
static solution in load steps, then Newmark average acceleration with Rayleigh damping
(stiffness part on the initial stiffness), SparseSYM and Newton, and the same train of
moving axle loads applied through the beams' Hermite shape functions (precomputed per
step into Path time series, so the domain does not change during the run).

Only the time of ops.analyze(1, dt) is measured. Prints `ms_per_step X`.

    python3 benches/opensees_bridge.py target/bench-transient/bridge-1.json
    python3 benches/opensees_bridge.py target/bench-transient/bridge-1.json --setup modified
    python3 benches/opensees_bridge.py target/bench-transient/bridge-1.json --no-rayleigh

`--setup` chooses among the set-ups an OpenSees user might pick:
- `faithful` (the default): Corotational beams, Newton, SparseSYM;
- `modified`: Corotational beams, ModifiedNewton (the tangent formed once a step), SparseSYM,
  the fastest set-up found that gives the same answer (KrylovNewton is as fast; UmfPack,
  Mumps, SparseSPD and ProfileSPD are slower; `ModifiedNewton -initial` diverges, the
  initial stiffness lacking the stays' geometric stiffness);
- `pdelta`: the PDelta transformation with ModifiedNewton, the usual choice for speed where
  rotations stay small; here it is faster but not the same analysis (the deck's
  dead-load deflection is over a metre, and its midspan deflection differs by 0.7 %).

`--no-rayleigh` leaves the Rayleigh damping out (a sensitivity check: OpenSees spends much
of its step forming the initial-stiffness damping of the corotational beams).
"""

import bisect
import json
import sys
import time

import openseespy.opensees as ops


def hermite_loads(seg, xi, p):
    """Nodal loads of a vertical point load -p at element coordinate xi (frame as built)."""
    r, l = seg["frame"], seg["length"]
    g = [0.0, 0.0, -p]
    loc = [sum(r[k][j] * g[k] for k in range(3)) for j in range(3)]
    x2, x3 = xi * xi, xi * xi * xi
    n1, n2 = 1 - 3 * x2 + 2 * x3, l * (xi - 2 * x2 + x3)
    n3, n4 = 3 * x2 - 2 * x3, l * (x3 - x2)
    f1 = [(1 - xi) * loc[0], n1 * loc[1], n1 * loc[2]]
    m1 = [0.0, -n2 * loc[2], n2 * loc[1]]
    f2 = [xi * loc[0], n3 * loc[1], n3 * loc[2]]
    m2 = [0.0, -n4 * loc[2], n4 * loc[1]]
    glob = lambda v: [sum(r[i][j] * v[j] for j in range(3)) for i in range(3)]
    return [(seg["nodes"][0], glob(f1) + glob(m1)), (seg["nodes"][1], glob(f2) + glob(m2))]


SETUPS = {
    "faithful": ("Corotational", "Newton"),
    "modified": ("Corotational", "ModifiedNewton"),
    "pdelta": ("PDelta", "ModifiedNewton"),
}


def main(path, no_rayleigh=False, setup="faithful"):
    transf, algorithm = SETUPS[setup]
    d = json.load(open(path))
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    nodes = d["nodes"]
    for i, x in enumerate(nodes):
        ops.node(i + 1, *x)
        if d["mass"][i] > 0:
            ops.mass(i + 1, d["mass"][i], d["mass"][i], d["mass"][i], 0.0, 0.0, 0.0)
    for i, f in enumerate(d["fixed"]):
        f = list(f)
        if not d["rotational"][i]:
            f[3:] = [1, 1, 1]  # cable-only nodes carry translations only
        if any(f):
            ops.fix(i + 1, *f)
    frames = {}
    for k, b in enumerate(d["beams"]):
        tag = k + 1
        ops.geomTransf(transf, tag, *b["vecxz"])
        a, c = b["nodes"]
        ops.element("elasticBeamColumn", tag, a + 1, c + 1, b["A"], b["E"], b["G"], b["J"],
                    b["Iy"], b["Iz"], tag, "-mass", b["mass"], "-cMass")
        frames[(a, c)] = b
    etag = len(d["beams"]) + 1
    mtag = 1
    for cb in d["cables"]:
        ops.uniaxialMaterial("Elastic", mtag, cb["E"])
        ops.uniaxialMaterial("InitStrainMaterial", mtag + 1, mtag, cb["P0"] / (cb["E"] * cb["A"]))
        a, c = cb["nodes"]
        ops.element("corotTruss", etag, a + 1, c + 1, cb["A"], mtag + 1, "-rho", cb["mass"])
        etag += 1
        mtag += 2
    # Static load (self-weight and nodal loads as consistent nodal loads).
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    for i, f in enumerate(d["fstatic"]):
        if any(abs(v) > 0 for v in f):
            ops.load(i + 1, *f)
    ops.system("SparseSYM")
    ops.numberer("RCM")
    ops.constraints("Plain")
    ops.test("NormDispIncr", d["tol_disp"], 40)
    ops.algorithm("Newton")
    n = d["static_steps"]
    ops.integrator("LoadControl", 1.0 / n)
    ops.analysis("Static")
    if ops.analyze(n) != 0:
        raise SystemExit("OpenSees statics did not converge")
    ops.loadConst("-time", 0.0)
    # Transient.
    ops.wipeAnalysis()
    a0, a1 = d["rayleigh"]
    if not no_rayleigh:
        ops.rayleigh(a0, 0.0, a1, 0.0)
    ops.system("SparseSYM")
    ops.numberer("RCM")
    ops.constraints("Plain")
    ops.test("NormDispIncr", d["tol_disp"], 25)
    ops.algorithm(algorithm)
    ops.integrator("Newmark", d["gamma"], d["beta"])
    ops.analysis("Transient")
    # Path segments with the element frames as built.
    segs, stations = [], [0.0]
    for p, q in zip(d["path"], d["path"][1:]):
        b = frames.get((p, q)) or frames.get((q, p))
        xp, xq = nodes[p], nodes[q]
        l = sum((xq[i] - xp[i]) ** 2 for i in range(3)) ** 0.5
        e1 = [(xq[i] - xp[i]) / l for i in range(3)]
        if frames.get((p, q)) is None:
            e1 = [-v for v in e1]
        z = b["vecxz"]
        y = [z[1] * e1[2] - z[2] * e1[1], z[2] * e1[0] - z[0] * e1[2], z[0] * e1[1] - z[1] * e1[0]]
        frame = [[e1[i], y[i], z[i]] for i in range(3)]
        segs.append({"nodes": b["nodes"], "reversed": frames.get((p, q)) is None,
                     "length": l, "frame": frame})
        stations.append(stations[-1] + l)
    total = stations[-1]
    dt, steps = d["dt"], d["steps"]
    # The equivalent nodal loads of the train at every step, as Path time series set up
    # before the analysis (so that the domain does not change during the run).
    series = {}
    for k in range(steps + 1):
        t = k * dt
        for p, off in zip(d["axles"], d["offsets"]):
            s = d["start"] + d["speed"] * t - off
            if s < 0 or s > total:
                continue
            j = min(bisect.bisect_right(stations, s) - 1, len(segs) - 1)
            seg = segs[j]
            xi = min(max((s - stations[j]) / seg["length"], 0.0), 1.0)
            if seg["reversed"]:
                xi = 1.0 - xi
            for node, f in hermite_loads(seg, xi, p):
                for i in range(6):
                    if f[i] != 0.0:
                        series.setdefault((node, i), [0.0] * (steps + 1))[k] += f[i]
    for tag, ((node, i), vals) in enumerate(sorted(series.items()), start=10):
        ops.timeSeries("Path", tag, "-dt", dt, "-values", *vals)
        ops.pattern("Plain", tag, tag)
        unit = [0.0] * 6
        unit[i] = 1.0
        ops.load(node + 1, *unit)
    elapsed, iters = 0.0, 0
    for k in range(1, steps + 1):
        t0 = time.perf_counter()
        ok = ops.analyze(1, dt)
        elapsed += time.perf_counter() - t0
        iters += ops.testIter()
        if ok != 0:
            raise SystemExit(f"OpenSees step {k} did not converge")
    mid = d["path"][len(d["path"]) // 2]
    print(f"uz_mid {ops.nodeDisp(mid + 1, 3)}")
    print(f"iterations_per_step {iters / steps}")
    print(f"ms_per_step {1e3 * elapsed / steps}")


if __name__ == "__main__":
    args = sys.argv[2:]
    setup = args[args.index("--setup") + 1] if "--setup" in args else "faithful"
    main(sys.argv[1], "--no-rayleigh" in args, setup)
