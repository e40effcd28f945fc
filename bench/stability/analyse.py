#!/usr/bin/env python3
"""Classify the points of the stability map (run.sh) and draw it.

    analyse.py RUN_DIR OUT_DIR     -> OUT_DIR/points.csv, map.png, results.md

A point is
  unstable        the run stopped on one of the solver's guards (an overlap past
                  -dem_max_overlap, a grain outside the drum or not finite);
  energy growth   it ran to the end, but the bed's mean kinetic energy over the second half
                  of the run exceeds that of the finest step of its (E, rpm) column by more
                  than KE_GROWTH (collisions that return more energy than they take);
  stable          otherwise. The ratios of its mean kinetic energy and deepest overlap to the
                  finest step's are reported beside (accuracy, not stability: at 5 rpm the
                  bed's avalanches make both vary by tens of per cent between steps).
"""
import csv, json, math, os, re, sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from benchtable import write_csv  # noqa: E402

KE_GROWTH = 0.5       # +50 % of mean kinetic energy; every stable coarse step measured has less than the finest
CHECK_NC = 3.5        # the start-up check's default -dem_min_steps_per_collision

run_dir, out_dir = sys.argv[1:3]
points = []
for line in open(os.path.join(run_dir, "points.txt")):
    _, name, E, rpm, nc, dt, T, _bed = line.split()
    d = os.path.join(run_dir, name)
    if not os.path.exists(os.path.join(d, "status")):
        continue
    p = dict(name=name, start="as is" if name.startswith("P") else "relaxed", E=float(E), rpm=float(rpm), nc=float(nc), dt=float(dt), T=float(T),
             exit=int(open(os.path.join(d, "status")).read()), wall_s=float(open(os.path.join(d, "wall_seconds")).read()))
    log = open(os.path.join(d, "run.log"), errors="replace").read()
    m = re.search(r"e = [0-9.]+ returns ([0-9.eE+-]+|inf|nan) at this step .* and ([0-9.eE+-]+|inf|nan) at the wall speed", log)
    p["e_dt_impact"], p["e_dt_wall"] = (float(m.group(1)), float(m.group(2))) if m else (math.nan, math.nan)
    rows = list(csv.DictReader(open(os.path.join(d, "out", "timeseries.csv")))) if os.path.exists(os.path.join(d, "out", "timeseries.csv")) else []
    ts = [float(r["t"]) for r in rows]
    ke = [float(r["kinetic_energy"]) for r in rows]
    ov = [float(r["max_overlap_ratio"]) for r in rows]
    second = [k for t, k in zip(ts, ke) if t >= p["T"] / 2]
    p["ke_mean"] = sum(second) / len(second) if second else math.nan
    p["ke_max"] = max(ke) if ke else math.nan
    p["overlap_max"] = max(ov) if ov else math.nan
    p["rebuilds_per_1000"] = 1000 * float(rows[-1]["neighbor_rebuilds"]) / max(float(rows[-1]["step"]), 1) if rows else math.nan
    p["t_stop"] = math.nan
    p["reason"] = ""
    if p["exit"] != 0:
        m = re.search(r"unstable run: (.*?)(?:; lower|$)", log, re.M)
        p["reason"] = m.group(1).strip() if m else "exit %d" % p["exit"]
        s = re.search(r"DEM step (\d+)", m.group(1)) if m else None
        p["t_stop"] = int(s.group(1)) * p["dt"] if s else math.nan
        if "overlaps by" in p["reason"]:
            p["reason_short"] = "overlap past the bound"
        elif "outside the drum" in p["reason"]:
            p["reason_short"] = "grain outside the drum / not finite"
        else:
            p["reason_short"] = p["reason"][:40]
    points.append(p)

# the finest step of each (E, rpm) column that ran to the end is its reference
ref = {}
for p in points:
    k = (p["E"], p["rpm"], p["start"])
    if p["exit"] == 0 and (k not in ref or p["nc"] > ref[k]["nc"]):
        ref[k] = p
for p in points:
    r = ref.get((p["E"], p["rpm"], p["start"]))
    p["ke_ratio"] = p["ke_mean"] / r["ke_mean"] if r and p["exit"] == 0 else math.nan
    p["overlap_ratio"] = p["overlap_max"] / r["overlap_max"] if r and p["exit"] == 0 else math.nan
    if p["exit"] != 0:
        p["class"] = "unstable"
    elif r is None or r is p:
        p["class"] = "stable" if r is p else "?"
    elif p["ke_ratio"] > 1 + KE_GROWTH:
        p["class"] = "energy growth"
    else:
        p["class"] = "stable"

points.sort(key=lambda p: (p["start"] != "relaxed", p["rpm"], p["E"], p["nc"]))
cols = ["start", "E", "rpm", "nc", "dt", "T", "class", "exit", "t_stop", "reason_short", "e_dt_impact", "e_dt_wall", "ke_mean", "ke_ratio", "ke_max",
        "overlap_max", "overlap_ratio", "rebuilds_per_1000", "wall_s"]
write_csv(os.path.join(out_dir, "points.csv"), cols, points)

# the map
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
rpms = sorted({p["rpm"] for p in points})
Es = sorted({p["E"] for p in points})
tc = {float(x[4:]): json.load(open(os.path.join(run_dir, x, "tc.json")))["derived"]["collision_time"]
      for x in os.listdir(run_dir) if x.startswith("bed_") and os.path.exists(os.path.join(run_dir, x, "tc.json"))}
fig, axes = plt.subplots(1, len(rpms), figsize=(4.2 * len(rpms), 4.2), sharey=True, squeeze=False)
style = {"stable": dict(marker="o", color="tab:green"), "energy growth": dict(marker="^", color="tab:orange"), "unstable": dict(marker="x", color="tab:red"), "?": dict(marker="s", color="grey")}
for ax, rpm in zip(axes[0], rpms):
    for cl, st in style.items():
        sel = [p for p in points if p["rpm"] == rpm and p["class"] == cl and p["start"] == "relaxed"]
        if sel:
            ax.scatter([p["E"] / 1e6 for p in sel], [p["dt"] for p in sel], label=cl, s=40, **st)
        pop = [p for p in points if p["rpm"] == rpm and p["class"] == cl and p["start"] != "relaxed"]
        if pop:  # beside the relaxed column, hollow: the 5 MPa bed started as it is
            ax.scatter([p["E"] / 1e6 * 1.25 for p in pop], [p["dt"] for p in pop], s=40, facecolors="none", edgecolors=st["color"], marker="D",
                       label="%s, 5 MPa bed as is (0.05 s)" % cl)
    xs = sorted(tc)
    ax.plot([E / 1e6 for E in xs], [tc[E] / CHECK_NC for E in xs], "k-", lw=1.2, label="start-up check: dt = t_c / %.1f" % CHECK_NC)
    ax.plot([E / 1e6 for E in xs], [tc[E] for E in xs], "k:", lw=1, label="dt = t_c")
    ax.set_xscale("log"); ax.set_yscale("log")
    ax.set_xlabel("Young's modulus E [MPa]")
    ax.set_title("%g rpm" % rpm)
    ax.grid(True, which="both", alpha=0.3)
axes[0][0].set_ylabel("DEM step dt [s]")
axes[0][0].legend(fontsize=7, loc="lower left")
fig.suptitle("Dry paper drum (28,548 grains, from the shared bed): stability of the DEM step", fontsize=10)
fig.tight_layout()
fig.savefig(os.path.join(out_dir, "map.png"), dpi=110)

# results.md: the table, the boundary per column, how conservative the check is
lines = ["# Stability map of the dry paper drum: DEM step against E and rpm", "",
         "Produced by `bash bench/stability/run.sh RUN_DIR` (then `analyse.py`); see README.md here for the method.",
         "t_c(E): the start-up check's Hertz collision time of the stiffest pair (POM-POM) at its impact speed; n_c = t_c / dt.", "",
         "## Boundary per (rpm, E)", "",
         "| rpm | E [MPa] | t_c [s] | largest stable dt (n_c) | smallest unstable dt (n_c), how | check's limit dt (n_c = %.1f) | largest stable / check | smallest unstable / check |" % CHECK_NC,
         "|---|---|---|---|---|---|---|---|"]
for rpm in rpms:
    for E in Es:
        col = [p for p in points if p["rpm"] == rpm and p["E"] == E and p["start"] == "relaxed"]
        if not col:
            continue
        stable = [p for p in col if p["class"] == "stable"]
        bad = [p for p in col if p["class"] != "stable"]
        s = max(stable, key=lambda p: p["dt"]) if stable else None
        b = min(bad, key=lambda p: p["dt"]) if bad else None
        t = tc.get(E, math.nan)
        lines.append("| %g | %g | %.3g | %s | %s | %.3g | %s | %s |" % (
            rpm, E / 1e6, t, ("%.3g (%.2f)" % (s["dt"], s["nc"])) if s else "-",
            ("%.3g (%.2f), %s" % (b["dt"], b["nc"], b["class"] if b["class"] != "unstable" else b.get("reason_short", ""))) if b else "none measured",
            t / CHECK_NC, ("%.2f" % (s["dt"] / (t / CHECK_NC))) if s else "-", ("%.2f" % (b["dt"] / (t / CHECK_NC))) if b else "-"))
lines += ["", "## Every point", "",
          "| bed | rpm | E [MPa] | n_c | dt [s] | class | stopped at t [s], why | e at dt (impact / wall speed) | KE / finest | overlap max / finest | rebuilds per 1000 steps | wall [s] |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|"]
fmt = lambda v, f="%.3g": "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f % v
for p in points:
    lines.append("| %s | %g | %g | %g | %.3g | %s | %s | %s / %s | %s | %s | %s | %.0f |" % (
        p["start"], p["rpm"], p["E"] / 1e6, p["nc"], p["dt"], p["class"], (fmt(p["t_stop"]) + ", " + p.get("reason_short", "")) if p["exit"] else "-",
        fmt(p["e_dt_impact"]), fmt(p["e_dt_wall"]), fmt(p["ke_ratio"], "%.2f"), fmt(p["overlap_ratio"], "%.2f"), fmt(p["rebuilds_per_1000"], "%.0f"), p["wall_s"]))
open(os.path.join(out_dir, "results.md"), "w").write("\n".join(lines) + "\n")
print("stability map: %d points -> %s" % (len(points), out_dir))
