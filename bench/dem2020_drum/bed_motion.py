#!/usr/bin/env python3
"""How the DEM2020 bed moves (beside the zone counts): per snapshot, the angle of the bed's centre
of mass and of the small grains' (M1) centre about the drum axis (degrees from straight down,
positive towards +x, the rising side), and the mean tangential speed of the grains touching the
barrel over the wall speed omega R (1: no slip at the wall).
  python3 bed_motion.py OUT_DIR [CSV]       OUT_DIR: a run's snapshots (particles_*.h5)
Needs python3-h5py and python3-numpy (bench/dem2020_drum/run.sh installs them)."""
import csv, glob, math, os, sys

import h5py
import numpy as np

OMEGA, R = 2.0, 0.100  # cases/dem2020_drum.opts
out_dir = sys.argv[1]
dst = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "bed_motion.csv")
rows = []
for fn in sorted(glob.glob(os.path.join(out_dir, "particles_*.h5"))):
    with h5py.File(fn, "r") as f:
        x, v, r, s = f["position"][:], f["velocity"][:], f["radius"][:], f["species"][:]
        t = float(f.attrs["time"]) if "time" in f.attrs else None
    m = r**3  # mass weights up to the density, equal within a species
    rho = np.where(s == 0, 2500.0, 2000.0)
    c = (x[:, :2] * (m * rho)[:, None]).sum(0) / (m * rho).sum()
    c1 = x[s == 0, :2].mean(0)
    rr = np.hypot(x[:, 0], x[:, 1])
    wall = rr > R - r - 0.1e-3  # touching the barrel, within 0.1 mm
    vt = (-x[wall, 1] * v[wall, 0] + x[wall, 0] * v[wall, 1]) / rr[wall]
    rows.append({"snapshot": os.path.basename(fn), "time": f"{t:.4g}" if t is not None else "",
                 "com_angle_deg": f"{math.degrees(math.atan2(c[0], -c[1])):.2f}",
                 "m1_angle_deg": f"{math.degrees(math.atan2(c1[0], -c1[1])):.2f}",
                 "wall_grains": int(wall.sum()),
                 "wall_speed_ratio": f"{vt.mean() / (OMEGA * R):.3f}" if wall.any() else ""})
with open(dst, "w", newline="") as f:
    w = csv.DictWriter(f, rows[0].keys())
    w.writeheader()
    w.writerows(rows)
print("wrote", dst, len(rows), "snapshots")
