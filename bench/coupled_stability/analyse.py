#!/usr/bin/env python3
"""Classify the points of the coupled stability map (run.sh) and draw it.

    analyse.py RUN_DIR OUT_DIR     -> OUT_DIR/points.csv, map.png, results.md

A point is
  unstable        the run stopped on one of the solver's guards (DEM: an overlap past
                  -dem_max_overlap, a grain outside the drum or not finite; fluid: CFL past 1,
                  a pressure solve that diverged); the reason and the time are kept;
  energy growth   it ran to the end, but the grains' or the liquid's mean kinetic energy over the
                  second half exceeds that of the finest CFD step of its (case, rpm, cell) column
                  by more than GROWTH;
  spurious slip   it ran to the end, but some grain slipped through the liquid faster than the
                  largest settling speed plus the wall speed (max_grain_reynolds above
                  Re_b = rho_f (v_t,max + omega R) d / mu_f: the bound of ctest
                  app_coupled_spurious_flow);
  stable          otherwise.
Beside each point: the start-up checks' values from its log (the wall CFL omega R dt_CFD / h,
refused above 0.5; the particle CFL
v_p dt_CFD / h with v_p the larger of the wall and the terminal speeds, refused above 0.5; the DEM
step over the packed-bed relaxation time, refused above 0.1; CFDEM's acceleration number) and the
CFD step over the smallest packed-bed relaxation time.
"""
import csv, json, math, os, re, sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from benchtable import write_csv  # noqa: E402

GROWTH = 0.5          # +50 % of mean kinetic energy against the finest CFD step
CFL_LIMIT = 0.5       # -coupling_max_particle_cfl default
RELAX_LIMIT = 0.1     # -coupling_max_dt_over_relaxation default
WALL_CFL_LIMIT = 0.5  # -fluid_cfl_max default (omega R dt_CFD / h)
CFD_RELAX_LIMIT = 1.5 # -coupling_max_cfd_dt_over_relaxation default (set from this map)

run_dir, out_dir = sys.argv[1:3]
CASE_OPTS = {}  # case -> {option: value} (cases.txt: "name -opt value -opt value ...")
for line in open(os.path.join(run_dir, "cases.txt")):
    w = line.split()
    CASE_OPTS[w[0]] = {w[k]: float(w[k + 1].split(",")[0]) for k in range(1, len(w) - 1, 2)}
points = []
for line in open(os.path.join(run_dir, "points.txt")):
    name, case, rpm, dt, h = line.split()
    d = os.path.join(run_dir, name)
    if not os.path.exists(os.path.join(d, "status")):
        continue
    p = dict(name=name, case=case, rpm=float(rpm), dt_cfd=float(dt), cell=float(h), exit=int(open(os.path.join(d, "status")).read()),
             wall_s=float(open(os.path.join(d, "wall_seconds")).read()))
    log = open(os.path.join(d, "run.log"), errors="replace").read()
    out = os.path.join(d, "out")
    rows = list(csv.DictReader(open(os.path.join(out, "timeseries.csv")))) if os.path.exists(os.path.join(out, "timeseries.csv")) else []
    # the start-up line: the coupling checks (summary.json is written at the end; read the log for stopped runs)
    m = re.search(r"particle CFL ([0-9.eE+-]+), DEM step / packed-bed relaxation time ([0-9.eE+-]+), (?:CFD step / packed-bed relaxation time [0-9.eE+-]+, )?"
                  r"acceleration number ([0-9.eE+-]+); D = ([0-9.eE+-]+|inf)", log)
    p["particle_cfl"], p["dem_dt_over_relax"], p["acceleration_number"], p["D"] = (float(m.group(i)) for i in range(1, 5)) if m else (math.nan,) * 4
    m = re.search(r"CFD step [0-9.eE+-]+ s = (\d+) DEM sub-steps", log)
    p["n_sub"] = int(m.group(1)) if m else 0
    m = re.search(r"fluid grid (\d+)x(\d+)x(\d+)", log)
    R, L, dmax = 0.030, 0.010, 0.002  # cases/reduced_study_base.opts
    hmin = min(2 * R / int(m.group(1)), 2 * R / int(m.group(2)), L / int(m.group(3))) if m else math.nan
    p["wall_cfl"] = p["rpm"] * 2 * math.pi / 60 * R * p["dt_cfd"] / hmin
    vt = [float(x) for x in re.findall(r"terminal velocity ([0-9.eE+-]+) m/s", log)]
    td = [float(x) for x in re.findall(r"packed-bed relaxation time ([0-9.eE+-]+) s,", log)]
    p["cfd_dt_over_relax"] = p["dt_cfd"] / min(td) if td else math.nan
    mu, rho_f = CASE_OPTS[case]["-fluid_viscosity"], CASE_OPTS[case]["-fluid_density"]
    p["re_bound"] = rho_f * (max(vt) + p["rpm"] * 2 * math.pi / 60 * R) * dmax / mu if vt else math.nan
    t = [float(r["t"]) for r in rows]
    T = max(t) if t else 0.0
    half = [r for r in rows if float(r["t"]) >= T / 2]
    p["t_end"] = T
    p["ke_mean"] = sum(float(r["kinetic_energy"]) for r in half) / len(half) if half else math.nan
    p["fke_mean"] = sum(float(r["fluid_kinetic_energy"]) for r in half) / len(half) if half else math.nan
    p["re_max"] = max((float(r["max_grain_reynolds"]) for r in rows), default=math.nan)
    p["overlap_max"] = max((float(r["max_overlap_ratio"]) for r in rows), default=math.nan)
    p["continuity_max"] = max((float(r["continuity_residual"]) for r in rows), default=math.nan)
    p["reason"] = ""
    if p["exit"] != 0:
        m = re.search(r"unstable run: (.*?)(?:; lower|$)", log, re.M) or re.search(r"(fluid \w+ solve .*? diverged[^\n]*)", log)
        p["reason"] = m.group(1).strip() if m else "exit %d" % p["exit"]
        r = p["reason"]
        p["reason_short"] = ("fluid CFL" if "fluid step" in r else "overlap" if "overlaps by" in r else "grain lost" if "outside the drum" in r
                             else "pressure solve" if "diverged" in r else r[:40])
        m = re.search(r"t = ([0-9.eE+-]+) s", r)
        s_ = re.search(r"DEM step (\d+)", r)
        p["t_stop"] = float(m.group(1)) if m else (int(s_.group(1)) * p["dt_cfd"] / max(p["n_sub"], 1) if s_ else math.nan)
    points.append(p)

# the finest CFD step of each column
finest = {}
for p in points:
    k = (p["case"], p["rpm"], p["cell"])
    if p["exit"] == 0 and (k not in finest or p["dt_cfd"] < finest[k]["dt_cfd"]):
        finest[k] = p
for p in points:
    f = finest.get((p["case"], p["rpm"], p["cell"]))
    p["ke_ratio"] = p["ke_mean"] / f["ke_mean"] if f and p["exit"] == 0 else math.nan
    p["fke_ratio"] = p["fke_mean"] / f["fke_mean"] if f and p["exit"] == 0 else math.nan
    refusing = [name for name, v, lim in (("wall CFL", p["wall_cfl"], WALL_CFL_LIMIT), ("particle CFL", p["particle_cfl"], CFL_LIMIT),
                                          ("DEM step", p["dem_dt_over_relax"], RELAX_LIMIT), ("CFD step", p["cfd_dt_over_relax"], CFD_RELAX_LIMIT)) if v > lim]
    p["checks_refusing"] = ", ".join(refusing) if refusing else "-"
    p["refused"] = int(bool(refusing))
    p["refused_before"] = int(bool([r for r in refusing if r != "CFD step"]))  # the checks before this map
    if p["exit"] != 0:
        p["class"] = "unstable"
    elif p["ke_ratio"] > 1 + GROWTH or p["fke_ratio"] > 1 + GROWTH:
        p["class"] = "energy growth"
    elif p["re_max"] > p["re_bound"]:
        p["class"] = "spurious slip"
    else:
        p["class"] = "stable"

cols = ["case", "D", "rpm", "cell", "dt_cfd", "n_sub", "class", "reason", "t_stop", "wall_cfl", "particle_cfl", "refused", "dem_dt_over_relax", "cfd_dt_over_relax", "acceleration_number",
        "checks_refusing", "ke_ratio", "fke_ratio", "re_max", "re_bound", "overlap_max", "continuity_max", "wall_s"]
points.sort(key=lambda p: (p["case"], p["cell"], p["rpm"], p["dt_cfd"]))
write_csv(os.path.join(out_dir, "points.csv"), cols, points, fmt="%.4g")

# results.md
cases = []
for p in points:
    if p["case"] not in cases:
        cases.append(p["case"])
lines = ["# Coupled stability map: results", "",
         "Generated by `analyse.py` from the runs of `run.sh` (do not edit; the method and the reading are in README.md).", ""]
n_by = {}
for p in points:
    n_by[p["class"]] = n_by.get(p["class"], 0) + 1
lines.append("%d points: %s; total run time %.0f s of one core." % (len(points), ", ".join("%d %s" % (v, k) for k, v in sorted(n_by.items())), sum(p["wall_s"] for p in points)))
lines.append("")
for key, what in (("refused_before", "The start-up checks before this map (wall CFL <= %g, particle CFL <= %g, DEM step / packed-bed relaxation time <= %g)" % (WALL_CFL_LIMIT, CFL_LIMIT, RELAX_LIMIT)),
                  ("refused", "With the CFD step / packed-bed relaxation time <= %g added, they" % CFD_RELAX_LIMIT)):
    wrong = [p for p in points if p["class"] != "stable" and not p[key]]
    over = [p for p in points if p["class"] == "stable" and p[key]]
    lines.append("%s accept %d points measured not stable and refuse %d points measured stable." % (what, len(wrong), len(over)))
    lines.append("")
st = [p["cfd_dt_over_relax"] for p in points if p["class"] == "stable"]
un = [p["cfd_dt_over_relax"] for p in points if p["class"] == "unstable" and p["wall_cfl"] <= WALL_CFL_LIMIT]
if st and un:
    lines.append("CFD step / packed-bed relaxation time: the largest measured stable %.3g, the smallest measured unstable %.3g (points within the wall CFL limit)." % (max(st), min(un)))
lines.append("")
for c in cases:
    ps = [p for p in points if p["case"] == c]
    lines.append("## %s (D = %.3g)" % (c, ps[0]["D"]))
    lines.append("")
    lines.append("| rpm | cell [mm] | CFD step [s] | sub-steps | class | wall CFL | particle CFL | dt_CFD / tau_packed | checks refusing | KE / finest | fluid KE / finest | max Re_p / bound | max overlap | stop |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for p in ps:
        stop = "%s at t = %.3g s" % (p["reason_short"], p["t_stop"]) if p["exit"] else ""
        lines.append("| %g | %g | %g | %d | %s | %.3g | %.3g | %.3g | %s | %.3g | %.3g | %.0f / %.0f | %.3g | %s |" % (
            p["rpm"], 1e3 * p["cell"], p["dt_cfd"], p["n_sub"], p["class"], p["wall_cfl"], p["particle_cfl"],
            p["cfd_dt_over_relax"], p["checks_refusing"], p["ke_ratio"], p["fke_ratio"], p["re_max"], p["re_bound"], p["overlap_max"], stop))
    lines.append("")
open(os.path.join(out_dir, "results.md"), "w").write("\n".join(lines) + "\n")

# map.png: per case, CFD step against rpm (4 mm cells) and against the cell (at the paper's rate)
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)
style = {"stable": ("o", "tab:green"), "unstable": ("x", "tab:red"), "energy growth": ("^", "tab:orange"), "spurious slip": ("s", "tab:purple")}
fig, axes = plt.subplots(len(cases), 2, figsize=(10, 2.6 * len(cases)), squeeze=False)
for i, c in enumerate(cases):
    for j, (sel, ykey, ylabel) in enumerate(((lambda p: abs(p["cell"] - 0.004) < 1e-9, "rpm", "rpm"), (lambda p: abs(p["rpm"] - 7.906) < 1e-6, "cell", "cell [m]"))):
        ax = axes[i][j]
        ps = [p for p in points if p["case"] == c and sel(p)]
        if len({p[ykey] for p in ps}) < 2:  # one value only (the cell is varied for CELL_CASES)
            ax.axis("off")
            ax.text(0.5, 0.5, "%s: %s not varied" % (c, ylabel.split()[0]), ha="center", va="center", transform=ax.transAxes, fontsize=9)
            continue
        for cl, (mk, col) in style.items():
            q = [p for p in ps if p["class"] == cl]
            if q:
                ax.scatter([p["dt_cfd"] for p in q], [p[ykey] for p in q], marker=mk, color=col, label=cl, s=50)
        # the points the start-up check refuses: ringed
        q = [p for p in ps if p["refused"]]
        ax.scatter([p["dt_cfd"] for p in q], [p[ykey] for p in q], marker="o", facecolors="none", edgecolors="k", s=150, label="check refuses")
        # the CFD-step check's limit: dt_CFD = CFD_RELAX_LIMIT x the packed-bed relaxation time
        if ps and ps[0]["cfd_dt_over_relax"] > 0:
            xl = CFD_RELAX_LIMIT * ps[0]["dt_cfd"] / ps[0]["cfd_dt_over_relax"]
            if xl < 2 * max(p["dt_cfd"] for p in ps):
                ax.axvline(xl, color="k", ls="--", lw=1, label="CFD-step check")
        ax.set_xscale("log")
        ax.set_xlabel("CFD step [s]")
        ax.set_ylabel(ylabel)
        ax.set_title("%s (D = %.3g)%s" % (c, ps[0]["D"] if ps else math.nan, ", 4 mm cells" if j == 0 else ", 7.906 rpm"), fontsize=9)
        if c == "viscous" and j == 0:
            ax.legend(fontsize=7, loc="best")
fig.tight_layout()
fig.savefig(os.path.join(out_dir, "map.png"), dpi=90)
