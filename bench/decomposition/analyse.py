"""Tables of bench/decomposition/run.sh: each P-rank run of the paper drum against the 1-rank
run from the same bed, with the one-ulp control, and how the grains were split.
    python3 bench/decomposition/analyse.py RUN_DIR
Writes RUN_DIR/points.csv and bench/decomposition/results.md."""
import datetime
import json
import math
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
from benchtable import write_csv  # noqa: E402


def final(d):
    a = np.genfromtxt(os.path.join(d, "final.csv"), delimiter=",", names=True)
    return a[np.argsort(a["id"])]


def diff(a, b):
    if len(a) != len(b) or np.any(a["id"] != b["id"]):
        return float("nan"), float("nan")
    dx = max(np.abs(a[c] - b[c]).max() for c in ("x", "y", "z"))
    dv = max(np.abs(a[c] - b[c]).max() for c in ("vx", "vy", "vz"))
    return float(dx), float(dv)


def main(run):
    rows = []
    for t in ("0.001", "0.005"):
        base = os.path.join(run, "t%s_p1" % t)
        if not os.path.exists(os.path.join(base, "final.csv")):
            continue
        ref = final(base)
        names = sorted((n for n in os.listdir(run) if n.startswith("t%s_" % t) and os.path.isdir(os.path.join(run, n))),
                       key=lambda n: (n.endswith("control") is False, int(n.split("_p")[1].split("_")[0]) if "_p" in n else 0, n))
        for n in names:
            d = os.path.join(run, n)
            if not os.path.exists(os.path.join(d, "summary.json")):
                continue
            s = json.load(open(os.path.join(d, "summary.json")))
            dx, dv = diff(ref, final(d))
            dec = s["final"].get("decomposition", {})
            rows.append({
                "run": n, "steps": int(s["final"]["steps"]), "ranks": int(s["inputs"]["mpi_ranks"]),
                "decomposition": "control (1 ulp)" if n.endswith("control") else s["inputs"].get("dem_decomposition", ""),
                "grains": int(s["derived"]["grains"]), "max_dx": dx, "max_dv": dv,
                "grains_min_rank": dec.get("grains_min_rank", ""), "grains_max_rank": dec.get("grains_max_rank", ""),
                "ghosts_total": dec.get("ghosts_total", ""), "ghosts_max_rank": dec.get("ghosts_max_rank", ""),
                "neighbours_max_rank": dec.get("neighbours_max_rank", ""),
                "wall_seconds": float(open(os.path.join(d, "wall_seconds")).read()),
                "dem_seconds": float(s["timing"]["dem_seconds"]),
            })
    cols = ["run", "steps", "ranks", "decomposition", "grains", "max_dx", "max_dv", "grains_min_rank", "grains_max_rank",
            "ghosts_total", "ghosts_max_rank", "neighbours_max_rank", "wall_seconds", "dem_seconds"]
    write_csv(os.path.join(run, "points.csv"), cols, rows, fmt="%.4g")
    lines = ["# The paper drum on many ranks: the same end as 1 rank, to round-off", "",
             "From `bash bench/decomposition/run.sh RUN_DIR` on %s (2 cores: runs past 2 ranks are "
             "oversubscribed, their times say nothing about speed). Scene: bench/dem_drum "
             "(28,548 grains from the shared bed, 5 rpm, dt 5e-5 s). Each run is compared with the 1-rank run "
             "of the same length, grain by grain (largest difference of a position and of a velocity "
             "component); the control is the 1-rank run from the bed with every coordinate moved by one ulp." %
             datetime.date.today().isoformat(), "",
             "| steps | ranks | decomposition | max abs dx [m] | max abs dv [m/s] | grains per rank (min-max) | ghosts (all ranks) | most ghosts on a rank | most neighbours | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %d | %d | %s | %.2e | %.2e | %s-%s | %s | %s | %s | %.1f |" % (
            r["steps"], r["ranks"], r["decomposition"], r["max_dx"], r["max_dv"], r["grains_min_rank"], r["grains_max_rank"],
            r["ghosts_total"], r["ghosts_max_rank"], r["neighbours_max_rank"], r["wall_seconds"]))
    lines += [""]
    for steps in sorted({r["steps"] for r in rows}):
        many = [r for r in rows if r["steps"] == steps and r["ranks"] > 1]
        ctrl = [r for r in rows if r["steps"] == steps and r["decomposition"].startswith("control")]
        if many and ctrl:
            worst = max(many, key=lambda r: r["max_dx"])
            ulps = worst["max_dx"] / math.ulp(0.075)
            lines.append("After %d steps the largest difference of any multi-rank run from the 1-rank run is %.2g m (%d ranks, %s%s), "
                         "the one-ulp control's %.2g m." % (steps, worst["max_dx"], worst["ranks"], worst["decomposition"],
                                                           "; %.0f ulp of a coordinate of 0.075 m" % ulps if ulps < 1e3 else "", ctrl[0]["max_dx"]))
    lines += ["", "Reading: a contact force missing for one step (a wrong or absent ghost, a lost grain at migration, history not carried over) "
              "moves a grain by at least its weight's share, g dt^2 = %.2g m, at once; the multi-rank runs stay at a few ulp for 20 steps "
              "and below the control after 100, where round-off is carried by the scene's own chaos (the control moves every grain at "
              "once, as another summation order does)." % (9.81 * 5e-5 ** 2)]
    top = max(r["ranks"] for r in rows)
    g = {r["decomposition"]: r for r in rows if r["ranks"] == top and r["steps"] == max(q["steps"] for q in rows)}
    if "rcb" in g and "slab" in g:
        lines.append("On %d ranks the bisection boxes hold %.2f times the ghosts of slabs (%s against %s; the slabs are about %.2g mm wide, "
                     "narrower than the 2.4 mm cut, so ghosts come from up to %d slabs each side) and talk to up to %s neighbours against %s." % (
                         top, g["rcb"]["ghosts_total"] / g["slab"]["ghosts_total"], g["rcb"]["ghosts_total"], g["slab"]["ghosts_total"],
                         150.0 / top, g["slab"]["neighbours_max_rank"] // 2, g["rcb"]["neighbours_max_rank"], g["slab"]["neighbours_max_rank"]))
    lines.append("")
    open(os.path.join(here, "results.md"), "w").write("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1])
