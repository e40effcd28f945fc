"""Table of bench/dem_accuracy/skin.sh: each skin's run of the paper drum against the
default skin's (0.4 mm), grain by grain, beside the one-ulp control and each run's rebuilds.
    python3 bench/dem_accuracy/skin_compare.py RUN_DIR      (RUN_DIR/s20, RUN_DIR/s100)
Writes RUN_DIR/skin_points.csv and bench/dem_accuracy/skin.md."""
import datetime
import json
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
from benchtable import write_csv  # noqa: E402

top = sys.argv[1]
runs = [20, 100]
dt, g = 5e-5, 9.81


def final(run, name):
    a = np.genfromtxt(os.path.join(run, name, "final.csv"), delimiter=",", names=True)
    return a[np.argsort(a["id"])]


def rebuilds(run, name):
    with open(os.path.join(run, name, "summary.json")) as f:
        s = json.load(f)
    return s["final"]["neighbor_rebuilds"]


def diff(a, b):
    assert len(a) == len(b) and np.all(a["id"] == b["id"]), "different grains"
    return float(max(np.abs(a[c] - b[c]).max() for c in ("x", "y", "z")))


rows = []
for steps in runs:
    run = os.path.join(top, "s%d" % steps)
    for rpm in (5, 30):
        ref = final(run, "rpm%d_skin0.0004" % rpm)
        ctrl = diff(final(run, "rpm%d_ulp" % rpm), ref)
        for skin in ("0.00015", "0.0002", "0.0004", "0.0008"):
            name = "rpm%d_skin%s" % (rpm, skin)
            rows.append({"steps": steps, "rpm": rpm, "skin_mm": float(skin) * 1e3, "max_dx_m": diff(final(run, name), ref), "ulp_control_m": ctrl,
                         "rebuilds": rebuilds(run, name)})
write_csv(os.path.join(top, "skin_points.csv"), ["steps", "rpm", "skin_mm", "max_dx_m", "ulp_control_m", "rebuilds"], rows)

bound = g * dt * dt
lines = [
    "# What the Verlet skin costs in accuracy",
    "",
    "Produced by `bash bench/dem_accuracy/skin.sh RUN_DIR` on %s: the paper drum (28,548 grains, the shared" % datetime.date.today().isoformat(),
    "bed) for 20 and 100 steps of 5e-5 s at each skin, against the run at the default 0.4 mm, grain by grain (largest",
    "difference of a coordinate); the control is the 0.4 mm run from the bed with every coordinate moved by one ulp.",
    "A contact missed for one step would move a grain by at least g dt^2 = %.1e m." % bound,
    "",
    "| steps | rpm | skin [mm] | largest position difference against 0.4 mm [m] | one-ulp control [m] | rebuilds |",
    "|---|---|---|---|---|---|",
]
for r in rows:
    lines.append("| %d | %d | %.2f | %.2e | %.2e | %s |" % (r["steps"], r["rpm"], r["skin_mm"], r["max_dx_m"], r["ulp_control_m"], r["rebuilds"]))
others = [r for r in rows if r["skin_mm"] != 0.4]
worst = max(r["max_dx_m"] / r["ulp_control_m"] for r in others)
# beyond round-off: above a missed contact's mark and above what round-off alone (the control) reached
lost = [r for r in others if r["max_dx_m"] >= bound and r["max_dx_m"] > r["ulp_control_m"]]
lines.append("")
if lost:
    lines.append("Beyond round-off (above both g dt^2 and the control): " + ", ".join("%.2f mm at %d rpm after %d steps" % (r["skin_mm"], r["rpm"], r["steps"]) for r in lost)
                 + ": those skins miss contacts at this step, so the skin is not a matter of cost alone there.")
else:
    lines.append("Every skin ends nearer the default skin's state than the one-ulp control does (at most %.2g times its" % worst)
    lines.append("distance) and, where the control is below it, below g dt^2: the skin changes the order of the force sums,")
    lines.append("not which contacts are computed, so its choice is a matter of cost alone (bench/dem_drum/skin.md).")
with open(os.path.join(here, "skin.md"), "w") as f:
    f.write("\n".join(lines) + "\n")
print("\n".join(lines))
