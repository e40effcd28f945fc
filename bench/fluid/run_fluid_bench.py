#!/usr/bin/env python3
"""Fluid benchmarks of issue 3 (outside ctest). Rerun with

    cmake --build BUILD --target bench_fluid
    python3 bench/fluid/run_fluid_bench.py --build BUILD [--only solvers,work,cost,water]

Writes bench/fluid/results/: solvers.csv/.md (iterations and time per pressure solve for
each recipe in options/ at three grids), work.csv/.md + work.png (run time against the spin-up
and annulus errors over grids and steps), cost.md (one CFD step at the paper grid against 20 DEM
sub-steps, timed here with tumbler on the paper bed of shared/bench/lammps-drum) and spinup_water.csv + spinup_water.png (the water-filled paper drum from
rest to 5 rpm). The plots need matplotlib (Debian: python3-matplotlib).
"""
import argparse
import csv
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
OUT = os.path.join(HERE, "results")


def run(exe, args):
    cmd = [exe] + args
    res = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    if res.returncode != 0:
        sys.exit("failed: %s\n%s%s" % (" ".join(cmd), res.stdout, res.stderr))
    for line in res.stdout.splitlines():
        if line.startswith("RESULT "):
            return dict(kv.split("=", 1) for kv in line.split()[1:])
    return {}


def md_table(rows, keys):
    s = "| " + " | ".join(keys) + " |\n|" + "---|" * len(keys) + "\n"
    for r in rows:
        s += "| " + " | ".join(str(r[k]) for k in keys) + " |\n"
    return s


def solvers(exe):
    rows = []
    for f in sorted(glob.glob(os.path.join(ROOT, "options", "pressure_*.opts"))):
        label = os.path.basename(f)[:-5]
        for cell in ("0.004", "0.002", "0.0013333"):
            r = run(exe, ["-bench_mode", "solver", "-options_file", f, "-bench_label", label, "-fluid_cell", cell])
            rows.append({"recipe": label, "grid": "%sx%sx%s" % (r["nx"], r["ny"], r["nz"]), "cells": r["cells"],
                         "its": r["its"], "t_solve_ms": "%.2f" % (1e3 * float(r["t_pressure"]))})
            print(rows[-1], flush=True)
    with open(os.path.join(OUT, "solvers.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(OUT, "solvers.md"), "w") as fh:
        fh.write("# Pressure solve per recipe (paper drum, water, 5 rpm from rest, mean of steps 2-4, 1 rank)\n\n")
        fh.write("t_solve includes the divergence, the solve and the projection.\n\n")
        fh.write(md_table(rows, ["recipe", "grid", "cells", "its", "t_solve_ms"]))


def work(exe):
    rows = []
    for cell in ("0.008", "0.004", "0.002"):
        for dt in ("0.01", "0.005"):
            r = run(exe, ["-bench_mode", "spinup", "-fluid_cell", cell, "-fluid_dt", dt, "-fluid_viscosity", "1.0", "-bench_t_end", "1.0"])
            rows.append({"case": "spinup", "grid": "%sx%sx%s" % (r["nx"], r["nx"], r["nz"]), "dt": dt, "err": r["err"], "wall_s": r["wall"]})
            print(rows[-1], flush=True)
    for n in ("24", "48", "96"):
        for cfl in ("0.4", "0.2"):
            r = run(exe, ["-bench_mode", "annulus", "-bench_n", n, "-bench_cfl", cfl])
            rows.append({"case": "annulus", "grid": "%sx%sx2" % (n, n), "dt": r["dt"], "err": r["err"], "wall_s": r["wall"]})
            print(rows[-1], flush=True)
    with open(os.path.join(OUT, "work.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(OUT, "work.md"), "w") as fh:
        fh.write("# Work against error (1 rank)\n\n")
        fh.write("spinup: paper drum, mu = 1 Pa s, L2 error against solid-body rotation / (omega R) after 1 s.\n")
        fh.write("annulus: Taylor-Couette, Ro = 1, Ri = 0.5, nu = 1, steady state at t = 1, L2 error / (omega Ro).\n\n")
        fh.write(md_table(rows, ["case", "grid", "dt", "err", "wall_s"]))
    plot_work()


def plot_work(exe=None):
    """work.png from work.csv (a rerun of the plot alone: --only plot_work)."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no work.png")
        return
    with open(os.path.join(OUT, "work.csv")) as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:  # annulus: dt = CFL h / (omega Ro) with h = 2 Ro / N
        n = int(r["grid"].split("x")[0])
        r["series"] = "dt = %s s" % r["dt"] if r["case"] == "spinup" else "CFL %.1f" % (float(r["dt"]) * n / 2)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for i, case in enumerate(("spinup", "annulus")):
        for series in sorted({r["series"] for r in rows if r["case"] == case}):
            sel = [r for r in rows if r["case"] == case and r["series"] == series]
            ax[i].loglog([float(r["wall_s"]) for r in sel], [float(r["err"]) for r in sel], "o-", label=series)
            for r in sel:
                ax[i].annotate(r["grid"], (float(r["wall_s"]), float(r["err"])), fontsize=7)
        ax[i].set_xlabel("run time [s] (1 rank)")
        ax[i].set_ylabel("L2 error / wall speed")
        ax[i].set_title({"spinup": "spin-up, paper drum, mu = 1 Pa s, t = 1 s", "annulus": "Taylor-Couette annulus, t = 1"}[case])
        ax[i].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "work.png"), dpi=120)


def annulus_steady(exe):
    """The annulus run to t = 16 (640 viscous times): the converged steady state and its order."""
    rows = []
    for n in ("24", "48", "96"):
        r = run(exe, ["-bench_mode", "annulus", "-bench_n", n, "-bench_t_end", "16"])
        rows.append({"grid": "%sx%sx2" % (n, n), "steps": r["steps"], "err": r["err"]})
        print(rows[-1], flush=True)
    import math
    with open(os.path.join(OUT, "annulus_steady.md"), "w") as fh:
        fh.write("# Taylor-Couette annulus at its converged steady state (t = 16, CFL 0.4, 1 rank)\n\n")
        fh.write(md_table(rows, ["grid", "steps", "err"]))
        e = [float(r["err"]) for r in rows]
        fh.write("\nobserved order log(e1/e2)/log 2: %.3f, %.3f; over the factor 4: %.3f\n" % (
            math.log(e[0] / e[1]) / math.log(2), math.log(e[1] / e[2]) / math.log(2), math.log(e[0] / e[2]) / math.log(4)))


def dem_step_seconds(exe):
    """Time of one DEM step of the paper-scale dry drum (28,548 grains, 1 rank), measured now."""
    import json
    tumbler = os.path.join(os.path.dirname(exe), "..", "..", "tumbler")  # BUILD/tests/fluid/bench_fluid -> BUILD/tumbler
    bed = os.path.join(ROOT, "..", "shared", "bench", "lammps-drum", "bed.csv")
    tmp = tempfile.mkdtemp(prefix="tumbler_dem_step_")
    subprocess.run([tumbler, "-options_file", os.path.join(ROOT, "tests", "bench", "dem_drum", "paper_drum.opts"), "-particles_init", bed,
                    "-t_end", "0.05", "-timing_warmup_steps", "200", "-output_dir", tmp], check=True, capture_output=True, cwd=ROOT)
    t = json.load(open(os.path.join(tmp, "summary.json")))["timing"]
    shutil.rmtree(tmp, ignore_errors=True)
    return t["dem_seconds"] / t["dem_steps_timed"]


def cost(exe):
    best = None
    dem_step = dem_step_seconds(exe)
    for _ in range(3):
        r = run(exe, ["-bench_mode", "cost", "-bench_dem_step_seconds", repr(dem_step)])
        if best is None or float(r["t_step"]) < float(best["t_step"]):
            best = r
    with open(os.path.join(OUT, "cost.md"), "w") as fh:
        fh.write("# One CFD step at the paper grid (38x38x8, water, 5 rpm, default solvers, 1 rank, best of 3 runs of 40 steps)\n\n")
        fh.write("| momentum [ms] | pressure + projection [ms] | step [ms] | pressure its | 20 DEM sub-steps [ms] | fraction |\n|---|---|---|---|---|---|\n")
        fh.write("| %.1f | %.1f | %.1f | %s | %.0f | %.3f |\n" % (1e3 * float(best["t_momentum"]), 1e3 * float(best["t_pressure"]), 1e3 * float(best["t_step"]), best["its"], 20e3 * dem_step, float(best["dem_fraction"])))
    print(best)


def water(exe):
    tmp = tempfile.mkdtemp(prefix="tumbler_fluid_water_")
    # the case at a 10 ms step (wall CFL 0.1): the spin-up takes ~100 s of simulated time
    run(exe, ["-bench_mode", "case", "-options_file", os.path.join(ROOT, "cases", "fluid_spinup_water.opts"), "-fluid_dt", "0.01", "-output_dir", tmp])
    shutil.copy(os.path.join(tmp, "fluid_timeseries.csv"), os.path.join(OUT, "spinup_water.csv"))
    shutil.rmtree(tmp)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    t, e = [], []
    with open(os.path.join(OUT, "spinup_water.csv")) as fh:
        for r in csv.DictReader(fh):
            t.append(float(r["t"]))
            e.append(float(r["err_solid_body"]))
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.semilogy(t, e)
    ax.axhline(0.01, color="k", lw=0.5, ls="--")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("L2 error / (omega R)")
    ax.set_title("water-filled paper drum, 0 -> 5 rpm")
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "spinup_water.png"), dpi=120)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--only", default="solvers,work,cost,water", help="any of solvers, work, plot_work, annulus_steady, cost, water")
    a = ap.parse_args()
    exe = os.path.abspath(os.path.join(a.build, "tests", "fluid", "bench_fluid"))
    os.makedirs(OUT, exist_ok=True)
    for step in a.only.split(","):
        globals()[step](exe)


if __name__ == "__main__":
    main()
