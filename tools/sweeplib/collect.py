"""One table per sweep (CSV and JSON) from the finished points.

Per point: its parameters from the set-up summary (densities, viscosity, rpm, D, Re_g), the
revolutions run and why it stopped (steady or max_revolutions), the means and standard deviations
over the steady window of M_3d, M_visible, z_hh, z_ll, z_hl from its time series, and the vortices
of the steady window from tumbler-analyze (the grains' velocity averaged over the window's
snapshots in the drum frame, visible layer, Gamma2 cores: their number N and their areas over
pi d^2 / 4, largest first), the wall time and the rank count; then, from the same averaged
velocity, the local Stokes number St of the flowing layer, its shear rate gammadot, its mean
thickness and its number of grid cells (stokes.py). tumbler-analyze runs once per point (its
report vortices.json, its CSV folder window/), again only when a snapshot is newer or the window
or the drum changed. Beside the table, sections/ holds each point's last snapshot seen through the
front end cap (the grains of the visible layer: x, y, species, radius), for the gallery of
steady-state sections.
"""
import csv
import glob
import json
import math
import os
import re
import shutil
import subprocess
import tempfile

from . import steady, stokes
from .runner import FINISHED, read_timeseries

COLUMNS = ["index", "label", "status", "rho_h", "rho_l", "rho_f", "mu_f", "rpm", "D", "Re_g", "revolutions", "window_start", "M_visible", "M_visible_std",
           "M_visible_drift", "M_3d", "M_3d_std", "z_hh", "z_ll", "z_hl", "N", "areas", "A_V1", "A_V2", "A_V3", "wall_seconds", "ranks", "grains",
           "St", "gammadot", "layer_thickness", "layer_cells", "M_visible_segregated", "M_3d_segregated"]


def run_ranks(study, p, rec, setup):
    """The ranks the point ran on: the driver's record, else the run's own summary (its last
    sitting), else the dry set-up's (always 1: the set-up runs serial)."""
    if rec.get("ranks"):
        return int(rec["ranks"])
    summ = os.path.join(study.point_dir(p), "run", "summary.json")
    if os.path.isfile(summ):
        with open(summ) as f:
            return int(json.load(f).get("inputs", {}).get("mpi_ranks", 1))
    return int(setup["inputs"].get("mpi_ranks", 1))


def point_parameters(setup):
    inp, der = setup["inputs"], setup["derived"]
    dens = inp["species_density"]
    rho_h, rho_l = max(dens), min(dens)
    coupled = "coupling" in der
    rho_f = inp.get("fluid_density", 0.0) if coupled else 0.0
    return {
        "rho_h": rho_h, "rho_l": rho_l, "rho_f": rho_f, "mu_f": inp.get("fluid_viscosity", 0.0) if coupled else 0.0, "rpm": inp["drum_rpm"],
        "D": der["coupling"]["effective_density_ratio_D"] if coupled else der.get("density_ratio_D", rho_h / rho_l),
        "Re_g": der["coupling"]["Re_g"] if coupled else float("nan"), "grains": der.get("grains", 0),
    }


def _stale(report, folder, snaps, drum, t0):
    """True unless the report and its CSV folder are newer than every snapshot and were made for this drum and window."""
    if not os.path.isfile(report) or not os.path.isfile(os.path.join(folder, "velocity_all.csv")):
        return True
    if os.path.getmtime(report) < max(os.path.getmtime(s) for s in snaps):
        return True
    with open(report) as f:
        rep = json.load(f)
    if "lacey_visible_segregated" not in rep or "named_vortices" not in rep:
        return True  # made by a tumbler-analyze before the segregated reference or the paper's vortex names
    had = rep["inputs"]
    same = [(had.get("drum", {}).get(k), v) for k, v in drum.items()] + [(had.get("average_from"), t0)]
    return any(a is None or abs(a - b) > 1e-9 * max(1.0, abs(b)) for a, b in same)


def analyze_window(study, p, window_start, t_rev, setup):
    """tumbler-analyze on the snapshots of the steady window, once per point: the path of its report
    (vortices.json) and of its CSV folder (window/: velocity_all.csv, analysis.json, ...), or None
    without snapshots. Rerun when a snapshot is newer than the report, or the report's drum or window
    start is not the point's (the drum frame and the visible layer need the drum's R, W and omega)."""
    run = os.path.join(study.point_dir(p), "run")
    snaps = sorted(glob.glob(os.path.join(run, "particles_*.h5")))
    out, folder = os.path.join(study.point_dir(p), "vortices.json"), os.path.join(study.point_dir(p), "window")
    if not snaps and os.path.isfile(out) and os.path.isfile(os.path.join(folder, "velocity_all.csv")):
        return out, folder  # a finished point brought over without its snapshots: its window's report stands
    if not snaps or not os.path.isfile(study.analyze):
        return None
    inp = setup["inputs"]
    drum = {"radius": float(inp["drum_radius"]), "length": float(inp["drum_length"]), "rpm": float(inp["drum_rpm"])}
    t0 = window_start * t_rev
    if _stale(out, folder, snaps, drum, t0):
        # snapshot k is at t = k * interval - settle_time: pass those of the window (and say where the average starts)
        settle = float(inp.get("settle_time", 0.0))
        interval = t_rev / study.sweep.snapshots_per_revolution
        pick = []
        for s in snaps:
            m = re.search(r"particles_(\d+)\.h5$", s)
            if m and int(m.group(1)) * interval - settle >= t0 - 1e-6 * t_rev:
                pick.append(s)
        if len(pick) < 2:
            return None
        cmd = [study.analyze, "-drum_radius", repr(drum["radius"]), "-drum_length", repr(drum["length"]), "-drum_rpm", repr(drum["rpm"])]
        if float(inp.get("lacey_layer", 0.0)) > 0:
            cmd += ["-lacey_layer", repr(float(inp["lacey_layer"]))]  # the solver's visible layer
        cmd += ["-vortex_frame", "drum", "-vortex_depth", "visible", "-analysis_average_from", repr(t0), "-o", out, "-analyze_png_dir", folder] + pick
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"tumbler-analyze failed on point {p.index}: {r.stdout[-2000:]}")
    return out, folder


def vortices(rep):
    """(N, [area over pi d^2/4, ...]) of the window's report, or (nan, []) without one."""
    if rep is None:
        return float("nan"), []
    areas = sorted((v["area_over_grain"] for v in rep["vortices"]), reverse=True)
    return int(rep["n_vortices"]), areas


def named_areas(rep):
    """{A_V1, A_V2, A_V3}: the areas over pi d^2/4 of the cores the report names as the paper does
    (V1 heavy, V2 light, V3 light near the top centre of the bed; nan where there is none)."""
    named = (rep or {}).get("named_vortices") or {}
    out = {}
    for k in ("V1", "V2", "V3"):
        v = named.get(k)
        out["A_" + k] = float("nan") if not v else float(v["area_over_grain"])
    return out


def collect(study, with_window=True):
    rows = []
    for p in study.points:
        rec = study.record(p)
        if rec["status"] not in FINISHED:
            continue
        setup = study.setup_summary(p)
        par = point_parameters(setup)
        ts = read_timeseries(os.path.join(study.point_dir(p), "run", "timeseries.csv"))
        keep = [i for i, t in enumerate(ts["t"]) if t >= 0]
        rev = [ts["revolutions"][i] for i in keep]
        a = steady.assess(rev, [ts["lacey_visible"][i] for i in keep], study.sweep.steady_window, study.sweep.steady_tolerance, study.sweep.min_revolutions)
        row = {"index": p.index, "label": p.label, "status": rec["status"], **par, "revolutions": a["revolutions"], "window_start": a["window_start"],
               "M_visible": a["mean"], "M_visible_std": a["std"], "M_visible_drift": a["drift"]}
        for c in ("lacey_3d", "z_hh", "z_ll", "z_hl"):
            m, sd = steady.window_stats(rev, [ts[c][i] for i in keep], a["window_start"] - 1e-9)
            name = "M_3d" if c == "lacey_3d" else c
            row[name] = m
            if c == "lacey_3d":
                row["M_3d_std"] = sd
        win = analyze_window(study, p, a["window_start"], 60.0 / abs(par["rpm"]), setup) if with_window else None
        rep = None  # the window's tumbler-analyze report: vortices and the segregated reference
        if win:
            with open(win[0]) as f:
                rep = json.load(f)
        n, areas = vortices(rep)
        row["N"], row["areas"] = n, ";".join(f"{x:.4g}" for x in areas)
        row.update(named_areas(rep))
        row["wall_seconds"] = rec.get("wall_seconds", 0.0)
        row["ranks"] = run_ranks(study, p, rec, setup)
        sh = stokes.from_analysis(win[1], setup, par["mu_f"]) if win else {"St": float("nan"), "gammadot": float("nan"), "thickness": float("nan"), "cells": 0}
        row["St"], row["gammadot"], row["layer_thickness"], row["layer_cells"] = sh["St"], sh["gammadot"], sh["thickness"], sh["cells"]
        # the most segregated bed these positions allow, averaged over the window (tumbler-analyze's
        # lacey_*_segregated): the floor M reads at this scale, to put M_visible against
        for col, key in (("M_visible_segregated", "lacey_visible_segregated"), ("M_3d_segregated", "lacey_3d_segregated")):
            v = (rep or {}).get(key)
            row[col] = float("nan") if v is None else v
        rows.append(row)
    return rows


def write_table(rows, out_dir, name):
    os.makedirs(out_dir, exist_ok=True)
    csv_path, json_path = os.path.join(out_dir, f"{name}.csv"), os.path.join(out_dir, f"{name}.json")
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})
    with open(json_path, "w") as f:
        json.dump([{k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()} for r in rows], f, indent=1)
    return csv_path, json_path


def export_sections(study, out_dir):
    """sections/<index>_<label>.csv: the front layer of each finished point's last snapshot; a file
    there that names no point of the sweep is removed."""
    dest = os.path.join(out_dir, "sections")
    os.makedirs(dest, exist_ok=True)
    n = 0
    for p in study.points:
        if study.record(p)["status"] not in FINISHED:
            continue
        snaps = sorted(glob.glob(os.path.join(study.point_dir(p), "run", "particles_*.h5")))
        if not snaps or not os.path.isfile(study.analyze):
            continue
        tmp = tempfile.mkdtemp(prefix="sweep-section-")
        try:
            r = subprocess.run([study.analyze, "-analyze_png_dir", tmp, "-o", os.path.join(tmp, "report.json"), snaps[-1]], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
            if r.returncode != 0:
                raise RuntimeError(f"tumbler-analyze failed on {snaps[-1]}: {r.stdout[-1500:]}")
            with open(os.path.join(tmp, "analysis.json")) as f:
                layer = json.load(f)["inputs"].get("lacey_layer") or 0.0
            with open(os.path.join(tmp, "section.csv")) as f:
                rows = list(csv.DictReader(f))
            front = [r for r in rows if layer <= 0 or float(r["z"]) <= layer] or rows
            with open(os.path.join(dest, f"{p.index:03d}_{p.label}.csv"), "w", newline="") as f:
                w = csv.writer(f, lineterminator="\n")
                w.writerow(["x", "y", "species", "radius"])
                for r in front:
                    w.writerow([r["x"], r["y"], r["species"], r["radius"]])
            n += 1
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    # a section of a point the sweep no longer has (points added or removed since: the indices
    # moved) would otherwise stay in the gallery
    names = {f"{p.index:03d}_{p.label}.csv" for p in study.points}
    for f in glob.glob(os.path.join(dest, "*.csv")):
        if os.path.basename(f) not in names:
            os.remove(f)
    export_vortices(study, os.path.join(out_dir, "vortices"))
    export_timeseries(study, out_dir)
    return n


def export_vortices(study, dest):
    """vortices/<index>_<label>.json: the cores of each finished point's steady window
    (tumbler-analyze, drum frame, visible layer) with their names, for the point's picture."""
    for p in study.points:
        rep = os.path.join(study.point_dir(p), "vortices.json")
        if study.record(p)["status"] not in FINISHED or not os.path.isfile(rep):
            continue
        with open(rep) as f:
            r = json.load(f)
        cores = [{k: v.get(k) for k in ("name", "species", "x", "y", "area", "area_over_grain", "rotation")} for v in r.get("vortices", [])]
        os.makedirs(dest, exist_ok=True)
        with open(os.path.join(dest, f"{p.index:03d}_{p.label}.json"), "w") as f:
            json.dump({"drum": r.get("inputs", {}).get("drum"), "vortex_min_area": r.get("inputs", {}).get("vortex_min_area"), "cores": cores}, f, indent=1)


def export_timeseries(study, out_dir):
    """runs/<index>_<label>_timeseries.csv: each finished point's time series (the M(t) of its
    picture), runs/<index>_<label>_timeseries_in_progress.csv for a point still running."""
    dest = os.path.join(out_dir, "runs")
    for p in study.points:
        src = os.path.join(study.point_dir(p), "run", "timeseries.csv")
        status = study.record(p)["status"]
        if status == "new" or not os.path.isfile(src):
            continue
        os.makedirs(dest, exist_ok=True)
        done = status in FINISHED
        name = f"{p.index:03d}_{p.label}_timeseries{'' if done else '_in_progress'}.csv"
        shutil.copyfile(src, os.path.join(dest, name))
        other = os.path.join(dest, f"{p.index:03d}_{p.label}_timeseries{'_in_progress' if done else ''}.csv")
        if os.path.isfile(other):
            os.remove(other)
