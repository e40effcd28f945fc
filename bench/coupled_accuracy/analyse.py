"""The coupled accuracy benchmark's table and plot from its runs (see run.sh and paper_point.sh).
usage: analyse.py RUN_DIR OUT_DIR [reduced|paper|tolerance]
reduced (run.sh): results.csv, results.md, error_cost.png; paper (paper_point.sh): the same with the
prefix paper_, the paper-scale point's runs from its steady bed; tolerance (run.sh's pressure
tolerance runs alone, with the build that measured them): the prefix tolerance_."""
import csv, glob, json, math, os, sys

import h5py
import numpy as np

RUNS, OUT = sys.argv[1], sys.argv[2]
MODE = sys.argv[3] if len(sys.argv) > 3 else "reduced"
if MODE not in ("reduced", "paper", "tolerance"):
    sys.exit(f"analyse.py: mode '{MODE}': reduced, paper or tolerance")
PREFIX = {"reduced": "", "paper": "paper_", "tolerance": "tolerance_"}[MODE]
TITLE = {"reduced": ("the submerged reduced drum", "the last 2 of 4 revolutions", "1 rank"),
         "tolerance": ("the submerged reduced drum, the pressure solve's tolerance", "the last 2 of 4 revolutions", "1 rank"),
         "paper": ("the paper-scale steel-glass drum from its steady bed", "the last 2 of 3 revolutions", "2 ranks")}[MODE]
SCRIPT = "paper_point.sh RUN_DIR BED" if MODE == "paper" else "run.sh RUN_DIR"
ORDER = ["default", "seed2", "repeat", "cell_2.5d", "cell_3d", "cell_4d", "dt_0.5ms", "dt_2ms", "smooth_1d", "smooth_2d", "voidfrac_divided", "interp_cell", "ptol_1e-8", "ptol_1e-6"]
WHAT = {"default": "the case (cell 2 d, CFD step 1 ms, no smoothing, trilinear)", "seed2": "the case from another packing (-seed 2)",
        "cell_2.5d": "-fluid_cell 0.005", "cell_3d": "-fluid_cell 0.006", "cell_4d": "-fluid_cell 0.008", "dt_0.5ms": "-fluid_dt 5e-4",
        "dt_2ms": "-fluid_dt 2e-3", "smooth_1d": "-voidfrac_smooth_length 0.002", "smooth_2d": "-voidfrac_smooth_length 0.004",
        "voidfrac_divided": "-voidfrac_type divided", "interp_cell": "-coupling_interpolation cell", "ptol_1e-8": "-pressure_ksp_rtol 1e-8", "ptol_1e-6": "-pressure_ksp_rtol 1e-6", "repeat": "the case again from the same bed, the DEM cut in slabs (another summation order: the run-to-run spread)"}


def measure(d):
    s = json.load(open(f"{d}/summary.json"))
    rows = list(csv.DictReader(open(f"{d}/timeseries.csv")))
    rpm = s["inputs"]["drum_rpm"]
    revs = max(float(r["revolutions"]) for r in rows)
    win = [r for r in rows if float(r["revolutions"]) >= revs - 2.0 and float(r["t"]) > 0]
    m = {k: float(np.mean([float(r[k]) for r in win])) for k in ("lacey_visible", "lacey_3d", "z_hh", "z_ll", "z_hl")}
    m["lacey_visible_sd"] = float(np.std([float(r["lacey_visible"]) for r in win]))
    m["max_grain_reynolds"] = max((float(r["max_grain_reynolds"]) for r in win if r.get("max_grain_reynolds")), default=float("nan"))
    m["continuity_residual"] = max((float(r["continuity_residual"]) for r in win if r.get("continuity_residual")), default=float("nan"))
    its = [float(r["pressure_iterations"]) for r in win if r.get("pressure_iterations")]
    m["pressure_iterations"] = float(np.mean(its)) if its else float("nan")
    R = s["inputs"]["drum_radius"]
    t0 = max(float(r["t"]) for r in rows) - 2.0 * 60.0 / rpm
    angles, cx, cy = [], [], []
    for f in sorted(glob.glob(f"{d}/particles_*.h5")):
        h = h5py.File(f, "r")
        if float(h.attrs["time"]) < t0:
            continue
        x = h["position"][:, :2]
        sp = h["species"][:]
        c = x - x.mean(axis=0)
        w, v = np.linalg.eigh(c.T @ c)
        a = math.degrees(math.atan2(v[1, 1], v[0, 1]))  # the major axis
        a = (a + 90.0) % 180.0 - 90.0
        angles.append(abs(a))
        cx.append(x[sp == 0, 0].mean() / R)
        cy.append(x[sp == 0, 1].mean() / R)
    m["angle_deg"] = float(np.mean(angles)) if angles else float("nan")
    m["core_x"] = float(np.mean(cx)) if cx else float("nan")
    m["core_y"] = float(np.mean(cy)) if cy else float("nan")
    wall = [float(r["wall_seconds"]) for r in rows if float(r["t"]) > 0]
    m["s_per_rev"] = (wall[-1] - wall[0]) / max(revs - float(rows[[float(r["t"]) > 0 for r in rows].index(True)]["revolutions"]), 1e-9)
    m["revolutions"] = revs
    return m


res = {}
for n in ORDER:
    if os.path.exists(f"{RUNS}/{n}/summary.json"):
        res[n] = measure(f"{RUNS}/{n}")
if "default" not in res:
    sys.exit("no default run yet")
ref = res["default"]
keys = ["lacey_visible", "lacey_3d", "z_hh", "z_ll", "z_hl", "angle_deg", "core_x", "core_y"]
with open(f"{OUT}/{PREFIX}results.csv", "w") as f:
    w = csv.writer(f)
    w.writerow(["run", "setting"] + keys + ["lacey_visible_sd", "s_per_rev"])
    for n, m in res.items():
        w.writerow([n, WHAT[n]] + [f"{m[k]:.4g}" for k in keys] + [f"{m['lacey_visible_sd']:.3g}", f"{m['s_per_rev']:.4g}"])
other = "seed2" if "seed2" in res else ("repeat" if "repeat" in res else None)
spread = {k: abs(res[other][k] - ref[k]) for k in keys} if other else None
with open(f"{OUT}/{PREFIX}results.md", "w") as f:
    f.write(f"# Run time against error, {TITLE[0]} (bench/coupled_accuracy)\n\n")
    f.write(f"`bash bench/coupled_accuracy/{SCRIPT}` (the runs), `analyse.py RUN_DIR bench/coupled_accuracy {MODE}` (this page).\n")
    f.write(f"Means over {TITLE[1]}; differences against the case's defaults; the spread is the defaults from another packing or again from the same bed; cost on {TITLE[2]}.\n\n")
    f.write("| run | setting | M_vis | M_3d | z_hh | z_ll | z_hl | angle [deg] | core x/R | core y/R | s per revolution | max grain Re | max continuity residual [1/s] | pressure iterations |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    for n, m in res.items():
        f.write(f"| {n} | {WHAT[n]} | " + " | ".join(f"{m[k]:.3f}" for k in keys[:5]) + f" | {m['angle_deg']:.1f} | {m['core_x']:.3f} | {m['core_y']:.3f} | {m['s_per_rev']:.0f} | {m['max_grain_reynolds']:.0f} | {m['continuity_residual']:.2g} | {m['pressure_iterations']:.1f} |\n")
    f.write("\n| run | dM_vis | dM_3d | dz_hl | d angle [deg] | d core x/R | d core y/R | M_vis sd in the window |\n|---|---|---|---|---|---|---|---|\n")
    for n, m in res.items():
        if n == "default":
            continue
        d = {k: m[k] - ref[k] for k in keys}
        f.write(f"| {n} | {d['lacey_visible']:+.3f} | {d['lacey_3d']:+.3f} | {d['z_hl']:+.3f} | {d['angle_deg']:+.1f} | {d['core_x']:+.3f} | {d['core_y']:+.3f} | {m['lacey_visible_sd']:.3f} |\n")
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for n, m in res.items():
        e = abs(m["lacey_visible"] - ref["lacey_visible"])
        ax.scatter(m["s_per_rev"], e, s=20)
        ax.annotate(n, (m["s_per_rev"], e), fontsize=7)
    if spread:
        ax.axhline(spread["lacey_visible"], ls="--", c="grey", lw=0.8, label="packing spread")
        ax.legend(fontsize=7)
    ax.set_xlabel(f"wall seconds per revolution ({TITLE[2]})")
    ax.set_ylabel("|M_visible - defaults'|")
    fig.tight_layout()
    fig.savefig(f"{OUT}/{PREFIX}error_cost.png", dpi=120)
except ImportError:
    pass
print(f"wrote {OUT}/{PREFIX}results.csv, {PREFIX}results.md, {PREFIX}error_cost.png")
