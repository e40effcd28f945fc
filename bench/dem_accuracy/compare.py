#!/usr/bin/env python3
"""Run time against error for the softened DEM (run.sh): each run's measures against the
stiffest run (E = 50 MPa), and what each run cost.

    compare.py RUN_DIR OUT_DIR    -> OUT_DIR/runs.csv, results.md, series_<run>.csv, series.png, error_vs_cost.png

Measures, per time-series row (every 0.02 s) and per snapshot (every 0.1 s):
  M        the Lacey index of the visible layer (the paper's measure) and of the whole bed
  z        the contact-number ratios z_hh, z_ll, z_hl
  beta     the dynamic angle of repose: the free surface fitted by a line over the middle half of
           its chord (|x'| < R/2 about the bed's centre line, bins 2 d wide; a bin's surface is
           the height below which all but one grain layer of the bin lies, so that grains in
           flight above the bed do not count), in degrees from the horizontal
  com      the angle of the bed's centre of mass past straight down (equal to beta for a flat
           surface: a check of the fit)
  r_h      the heavy species' (steel's) centre of mass: its distance from the bed's centre of
           mass in grain diameters (0 for a heavy core at the bed's centre)
Window values: means over t in [T_STEADY, t_end] (from 2.5 revolutions at 30 rpm on; the bed
is still segregating there, so these are means over the same stretch of one transient) with the
standard deviation of the series over it; the error of a run is the difference of its window
mean from the stiffest run's, against the standard error of the two means from
their series (blocks of 0.5 s, roughly independent at 30 rpm; see results.md).
"""
import csv, glob, json, math, os, sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from benchtable import write_csv  # noqa: E402

import numpy as np

R, W, D = 0.075, 0.030, 0.002      # bench/dem_drum/paper_drum.opts
HEAVY = 0                          # species 0: steel
T_STEADY = 5.0
BLOCK = 0.5
REFERENCE = "E50e6"

run_dir, out_dir = sys.argv[1:3]


def surface_angle(x, s):
    """Dynamic angle of repose [deg] and heavy-core offset [d] of one snapshot (x: n x 3)."""
    p = x[:, :2]
    c = p.mean(0)
    u = c / np.linalg.norm(c)                 # from the axis to the bed's centre (downwards)
    t = np.array([-u[1], u[0]])               # along the surface, towards the rising side
    xs, ys = p @ t, -(p @ u)                  # along the chord, height above the axis
    per_layer = max(1, int(round(0.6 * 2 * D * D * W / (math.pi * D**3 / 6))))  # grains in one layer of a bin
    xb, yb = [], []
    for lo in np.arange(-R / 2, R / 2, 2 * D):
        h = np.sort(ys[(xs >= lo) & (xs < lo + 2 * D)])
        if len(h) > 2 * per_layer:
            xb.append(lo + D)
            yb.append(h[-per_layer])
    b = np.polyfit(xb, yb, 1)[0]
    v = t + b * (-u)                          # the fitted surface's direction in the lab frame
    beta = math.degrees(math.atan2(v[1], v[0]))
    ch = p[s == HEAVY].mean(0)
    com = math.degrees(math.atan2(c[0], -c[1]))  # the bed's centre of mass past straight down: beta for a flat surface
    return beta, float(np.linalg.norm(ch - c) / D), com


def load(name):
    d = os.path.join(run_dir, name)
    ts = list(csv.DictReader(open(os.path.join(d, "out", "timeseries.csv"))))
    series = {k: np.array([float(r[k]) for r in ts]) for k in ("t", "lacey_visible", "lacey_3d", "z_hh", "z_ll", "z_hl", "kinetic_energy")}
    snaps = []
    import h5py
    cache = os.path.join(d, "snapshot_measures.csv")
    done = {}
    if os.path.exists(cache):
        done = {r["file"]: r for r in csv.DictReader(open(cache))}
    for fn in sorted(glob.glob(os.path.join(d, "out", "particles_*.h5"))):
        key = os.path.basename(fn)
        if key not in done or "com_deg" not in done[key]:
            with h5py.File(fn, "r") as f:
                x, s, t = f["position"][:], f["species"][:], float(f.attrs["time"])
            beta, rh, com = surface_angle(x, s)
            done[key] = {"file": key, "t": t, "beta": beta, "r_h": rh, "com_deg": com}
        snaps.append(done[key])
    with open(cache, "w", newline="") as f:
        w = csv.DictWriter(f, ["file", "t", "beta", "r_h", "com_deg"])
        w.writeheader()
        w.writerows(snaps)
    series["snap_t"] = np.array([float(r["t"]) for r in snaps])
    series["beta"] = np.array([float(r["beta"]) for r in snaps])
    series["r_h"] = np.array([float(r["r_h"]) for r in snaps])
    series["com_deg"] = np.array([float(r["com_deg"]) for r in snaps])
    summ = json.load(open(os.path.join(d, "out", "summary.json"))) if os.path.exists(os.path.join(d, "out", "summary.json")) else {}
    cpu_lines = [l.split() for l in open(os.path.join(d, "cpu_seconds"))] if os.path.exists(os.path.join(d, "cpu_seconds")) else []
    cpu_lines = [l for l in cpu_lines if len(l) == 2 and l[0][0].isdigit()]  # one line per sitting: user, system
    cpu = sum(float(a) + float(b) for a, b in cpu_lines) if cpu_lines else math.nan
    wall = sum(float(v) for v in open(os.path.join(d, "wall_seconds")).read().split()) if os.path.exists(os.path.join(d, "wall_seconds")) else math.nan
    tc = json.load(open(os.path.join(d, "tc.json")))["derived"]
    return dict(name=name, series=series, done=os.path.exists(os.path.join(d, "done")), cpu=cpu, wall=wall,
                E=float(tc["parameters"]["contact_young"]) if "parameters" in tc and "contact_young" in tc["parameters"] else float(name[1:].split("_")[0]),
                dt=tc["collision_time"] / 3.5, damping="discrete" if name.endswith("_discrete") else "continuous", summary=summ)


MEASURES = [("M_visible", "lacey_visible", "t"), ("M_3d", "lacey_3d", "t"), ("z_hh", "z_hh", "t"), ("z_ll", "z_ll", "t"), ("z_hl", "z_hl", "t"),
            ("beta_deg", "beta", "snap_t"), ("com_angle_deg", "com_deg", "snap_t"), ("r_h_d", "r_h", "snap_t")]


def steady(run, key, tkey):
    t, v = run["series"][tkey], run["series"][key]
    sel = t >= T_STEADY - 1e-9
    if sel.sum() < 2:
        return math.nan, math.nan, math.nan
    tb, vb = t[sel], v[sel]
    blocks = [vb[(tb >= a) & (tb < a + BLOCK)].mean() for a in np.arange(T_STEADY, tb.max() + 1e-9, BLOCK) if ((tb >= a) & (tb < a + BLOCK)).any()]
    se = np.std(blocks, ddof=1) / math.sqrt(len(blocks)) if len(blocks) > 1 else math.nan
    return float(vb.mean()), float(vb.std()), float(se)


names = [n for n in sorted(os.listdir(run_dir)) if n.startswith("E") and os.path.exists(os.path.join(run_dir, n, "out", "timeseries.csv"))]
runs = [load(n) for n in names]
ref = next((r for r in runs if r["name"] == REFERENCE), None)
rows = []
for r in runs:
    row = dict(run=r["name"], E_MPa=r["E"] / 1e6, damping=r["damping"], dt=r["dt"], t_end=float(r["series"]["t"][-1]), finished=r["done"],
               cpu_s=r["cpu"], wall_s=r["wall"])
    for m, key, tkey in MEASURES:
        mean, sd, se = steady(r, key, tkey)
        row[m], row[m + "_sd"], row[m + "_se"] = mean, sd, se
        if ref is not None:
            rm, _, rse = steady(ref, key, tkey)
            row[m + "_err"] = mean - rm
            row[m + "_err_se"] = math.hypot(se, rse) if r is not ref else 0.0
    # the M(t) trajectory against the stiffest run's over their common times
    if ref is not None:
        t0, t1 = r["series"]["t"], ref["series"]["t"]
        common = np.arange(0.0, min(t0[-1], t1[-1]) + 1e-9, 0.02)  # both series on one grid (rows every 0.02 s of each run's own steps)
        a = np.interp(common, t0, r["series"]["lacey_visible"]); b = np.interp(common, t1, ref["series"]["lacey_visible"])
        row["M_visible_rms_traj"] = float(np.sqrt(np.mean((a - b) ** 2))) if len(common) else math.nan
    rows.append(row)
    with open(os.path.join(out_dir, "series_%s.csv" % r["name"]), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "M_visible", "M_3d", "z_hh", "z_ll", "z_hl"])
        s = r["series"]
        for i in range(len(s["t"])):
            w.writerow(["%.4f" % s["t"][i]] + ["%.5f" % s[k][i] for k in ("lacey_visible", "lacey_3d", "z_hh", "z_ll", "z_hl")])
        w.writerow([])
        w.writerow(["snapshot_t", "beta_deg", "com_angle_deg", "r_h_d"])
        for i in range(len(s["snap_t"])):
            w.writerow(["%.4f" % s["snap_t"][i], "%.3f" % s["beta"][i], "%.3f" % s["com_deg"][i], "%.3f" % s["r_h"][i]])

cols = list(rows[0].keys()) if rows else []
for r in rows:
    for k in r:
        if k not in cols:
            cols.append(k)
write_csv(os.path.join(out_dir, "runs.csv"), cols, rows)

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
for r in runs:
    s = r["series"]
    ax[0].plot(s["t"], s["lacey_visible"], lw=0.8, label=r["name"])
    ax[1].plot(s["snap_t"], s["beta"], lw=0.8, label=r["name"])
    ax[2].plot(s["snap_t"], s["r_h"], lw=0.8, label=r["name"])
for a, yl in zip(ax, ("M (visible layer)", "dynamic angle of repose [deg]", "heavy COM from bed COM [d]")):
    a.set_xlabel("t [s]"); a.set_ylabel(yl); a.grid(alpha=0.3); a.axvline(T_STEADY, color="k", lw=0.5, ls=":")
ax[0].legend(fontsize=7)
fig.suptitle("Dry paper drum at 30 rpm: softened moduli (dt = t_c / 3.5 each)", fontsize=10)
fig.tight_layout(); fig.savefig(os.path.join(out_dir, "series.png"), dpi=110)

fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
for a, (m, unit) in zip(ax, (("M_visible", ""), ("beta_deg", " [deg]"), ("r_h_d", " [d]"))):
    for r in rows:
        if r["run"] == REFERENCE or not r.get("finished"):
            continue
        a.errorbar(r["cpu_s"], abs(r[m + "_err"]), yerr=r[m + "_err_se"], fmt="o" if r["damping"] == "continuous" else "s", capsize=3)
        a.annotate(r["run"], (r["cpu_s"], abs(r[m + "_err"])), fontsize=7, xytext=(4, 4), textcoords="offset points")
    a.set_xscale("log"); a.set_xlabel("cost: CPU seconds for 10 s of drum")
    a.set_ylabel("|%s - E=50 MPa|%s, t in [5, 10] s" % (m, unit)); a.grid(alpha=0.3, which="both")
fig.suptitle("Error against run time (error bars: standard error of the difference of the window means)", fontsize=10)
fig.tight_layout(); fig.savefig(os.path.join(out_dir, "error_vs_cost.png"), dpi=110)
# results.md: steady means (standard error) and differences from the stiffest run
fmt = lambda v, f: "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f % v
lines = ["# Run time against error: the dry paper drum at 30 rpm, softened moduli", "",
         "Produced by `bash bench/dem_accuracy/run.sh RUN_DIR` (compare.py); see README.md here. Means over t in [%g, t_end] s "
         "(standard error from %g s blocks; the bed is still segregating there); difference from the %s run (its standard error)." % (T_STEADY, BLOCK, REFERENCE), "",
         "| run | E [MPa] | damping | dt [s] | t_end [s] | CPU [s] | " + " | ".join(m for m, _, _ in MEASURES) + " |",
         "|---|---|---|---|---|---|" + "---|" * len(MEASURES)]
for r in rows:
    cells = ["%s (%s)" % (fmt(r[m], "%.4g"), fmt(r[m + "_se"], "%.2g")) for m, _, _ in MEASURES]
    lines.append("| %s | %g | %s | %.3g | %.2f | %s | %s |" % (r["run"], r["E_MPa"], r["damping"], r["dt"], r["t_end"], fmt(r["cpu_s"], "%.0f"), " | ".join(cells)))
lines += ["", "Differences from %s:" % REFERENCE, "",
          "| run | CPU / %s's | " % REFERENCE + " | ".join("d " + m for m, _, _ in MEASURES) + " | rms of M(t) - M_ref(t) |",
          "|---|---|" + "---|" * len(MEASURES) + "---|"]
ref_cpu = next((r["cpu_s"] for r in rows if r["run"] == REFERENCE), math.nan)
for r in rows:
    if r["run"] == REFERENCE:
        continue
    cells = ["%s (%s)" % (fmt(r.get(m + "_err"), "%+.3g"), fmt(r.get(m + "_err_se"), "%.2g")) for m, _, _ in MEASURES]
    lines.append("| %s | %s | %s | %s |" % (r["run"], fmt(r["cpu_s"] / ref_cpu, "%.2f"), " | ".join(cells), fmt(r.get("M_visible_rms_traj"), "%.3f")))
open(os.path.join(out_dir, "results.md"), "w").write("\n".join(lines) + "\n")
print("dem accuracy: %d runs -> %s" % (len(rows), out_dir))
