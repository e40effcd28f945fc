#!/usr/bin/python3
"""The measured inputs of the scaling model (issue 9), from one run folder of run.sh.

    /usr/bin/python3 measure.py RUN_DIR BED_CSV OPTS_FILE [DEM_DRUM_RESULTS_MD] > RUN_DIR/measurements.json

RUN_DIR holds pingpong.csv (pingpong.c on 2 ranks) and the tumbler runs t1a, t1b (1 rank) and
t2a, t2b (2 ranks), each with summary.json and log.csv (-log_view :log.csv:ascii_csv). Reads:
  - the ping-pong: the fit t = alpha + beta * bytes over FIT_BYTES, the 8-byte latency, and the
    allreduce latencies on 2 ranks;
  - the 1-rank runs: the DEM cost per grain-step (the faster of the two: least disturbed; or
    the 1-rank figure of bench/dem_drum/results.md, DEM_DRUM_RESULTS_MD, 3000 timed steps,
    if that is faster still: on a busy machine the short runs here are slowed), the phase
    split, the neighbour-rebuild interval;
  - the 2-rank runs (the faster): the ghost count per rank from the bytes of the DEMGhosts event, the
    collectives per rebuild inside DMSwarmMigrate and per monitor row, the 2-rank rate;
  - the bed: its number density and, for the 2-rank split, the ghosts that the cut plane's
    area times density times ghost cut predicts, against the ghosts counted in the bed itself.
No absolute path is written: the bed and the options file are recorded by their base names.
"""
import csv
import json
import math
import os
import re
import sys

import numpy as np

FIT_MAX = 2 << 20  # the model's largest message: a 2 MiB histogram allreduce (1024 ranks); ghost messages ~100 B .. ~250 kB
GHOST_UPDATE_BYTES = 72      # x, v, w of one ghost per step (9 doubles, ghost_exchange.cpp update())
GHOST_RECORD_BYTES = 104     # GhostRecord: int64 id, PetscInt species (+4 padding), 11 doubles


def read_pingpong(path, run=None):
    """(size, median, min) per message size and {(kind, count): (median, min)} of the allreduces;
    over all runs of the file (the mean of the runs' medians, the least of their minima) or of one."""
    rows = [r for r in csv.DictReader(open(path)) if run is None or r["run"] == run]
    by = {}
    for r in rows:
        by.setdefault((r["kind"], int(r["size"])), []).append((float(r["median_s"]), float(r["min_s"])))
    red = {k: (float(np.mean([v[0] for v in vs])), min(v[1] for v in vs)) for k, vs in by.items()}
    pp = sorted((n, m, t) for (kind, n), (m, t) in red.items() if kind == "pingpong")
    ar = {k: v for k, v in red.items() if k[0] != "pingpong"}
    return pp, ar


def eager_limit(pp, run):
    """Where the transport's eager protocol ends: OpenMPI's btl_vader_eager_limit (bytes, header
    included), which run.sh reads with ompi_info into RUN_DIR/eager_limit.txt; without it, the
    size after which the median half round trip jumps most (between 512 B and 64 KiB)."""
    f = os.path.join(run, "eager_limit.txt")
    if os.path.exists(f) and open(f).read().strip().isdigit():
        return int(open(f).read().strip()), "btl_vader_eager_limit (ompi_info)"
    r = [(pp[k + 1][1] / pp[k][1], pp[k + 1][0]) for k in range(len(pp) - 1) if 512 <= pp[k][0] <= 65536]
    return max(r)[1], "the largest jump of the ping-pong medians"


def fit_alpha_beta(pp, col, lo, hi):
    """Least squares of t = alpha + beta b over lo <= b <= hi, in relative error (each size
    counts alike, not only the largest); col 1 = medians, 2 = minima."""
    b = np.array([r[0] for r in pp if lo <= r[0] <= hi], float)
    t = np.array([r[col] for r in pp if lo <= r[0] <= hi], float)
    A = np.stack([np.ones_like(b), b], axis=1) / t[:, None]
    (alpha, beta), *_ = np.linalg.lstsq(A, np.ones_like(t), rcond=None)
    rel = (alpha + beta * b) / t - 1.0
    return float(alpha), float(beta), float(np.sqrt(np.mean(rel**2))), float(np.max(np.abs(rel)))


def read_log_csv(path):
    """-log_view ascii_csv: {(stage, event, rank): {count, time, messages, length, reductions}}.
    PETSc counts a message at both ends (sends and receives, lengths of both)."""
    out = {}
    with open(path) as f:
        for r in csv.reader(f):
            if len(r) < 8 or r[0] == "Stage Name":
                continue
            try:
                out[(r[0], r[1], int(r[2]))] = dict(count=float(r[3]), time=float(r[4]), messages=float(r[5]), length=float(r[6]), reductions=float(r[7]))
            except ValueError:
                continue
    return out


def event(log, name, rank=None):
    """An event summed over stages (and over ranks unless one is named)."""
    keys = ("count", "time", "messages", "length", "reductions")
    tot = dict.fromkeys(keys, 0.0)
    for (st, ev, rk), v in log.items():
        if ev == name and (rank is None or rk == rank):
            for k in keys:
                tot[k] += v[k]
    return tot


def stage_event(log, stage, name):
    keys = ("count", "time", "messages", "length", "reductions")
    tot = dict.fromkeys(keys, 0.0)
    for (st, ev, rk), v in log.items():
        if st == stage and ev == name:
            for k in keys:
                tot[k] += v[k]
    return tot


def tumbler_run(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    return s, read_log_csv(os.path.join(d, "log.csv"))


def read_dem_drum(path):
    """bench/dem_drum/results.md: tumbler's 1-rank particle-steps/s/core and 2-rank efficiency."""
    out = {}
    if not path or not os.path.exists(path):
        return out
    txt = open(path).read()
    m = re.search(r"^\| 1 \| ([0-9.e+]+) \|", txt, re.M)
    if m:
        out["rate_1rank"] = float(m.group(1))
    m = re.search(r"Parallel efficiency on 2 ranks[^:]*: tumbler ([0-9.]+) %", txt)
    if m:
        out["efficiency_2ranks"] = float(m.group(1)) / 100
    m = re.search(r"2 ranks: [^;\n]*DEMGhosts ([0-9.]+) %", txt)
    if m:
        out["ghost_share_2ranks"] = float(m.group(1)) / 100
    m = re.search(r"Produced by .* on ([0-9-]+)", txt)
    if m:
        out["date"] = m.group(1)
    return out


def read_opts(path):
    o = {}
    for line in open(path):
        w = line.split("#")[0].split()
        if len(w) >= 2 and w[0].startswith("-"):
            o[w[0][1:]] = w[1]
    return o


# ------------------------------------------------------------------------------------------
# bed geometry
def hull2d(p):
    """Convex hull (counter-clockwise, Andrew's monotone chain) of 2-D points."""
    p = np.unique(p, axis=0)
    p = p[np.lexsort((p[:, 1], p[:, 0]))]

    def half(pts):
        h = []
        for q in pts:
            while len(h) >= 2 and np.cross(h[-1] - h[-2], q - h[-2]) <= 0:
                h.pop()
            h.append(q)
        return h
    lo, hi = half(p), half(p[::-1])
    return np.array(lo[:-1] + hi[:-1])


def poly_area(h):
    x, y = h[:, 0], h[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def inside_depth(h, q):
    """Signed distance of points q inside the convex CCW polygon h (> 0 inside)."""
    e = np.roll(h, -1, axis=0) - h
    n = np.stack([-e[:, 1], e[:, 0]], axis=1) / np.linalg.norm(e, axis=1)[:, None]  # inward normals
    out = np.empty(len(q))
    for k in range(0, len(q), 4096):  # in chunks: points x edges x 2
        out[k:k + 4096] = np.min(np.einsum("qkd,kd->qk", q[k:k + 4096, None, :] - h[None, :, :], n), axis=1)
    return out


def chord(h, x0):
    """y range of the convex polygon h on the line x = x0."""
    ys = []
    for a, b in zip(h, np.roll(h, -1, axis=0)):
        if (a[0] - x0) * (b[0] - x0) <= 0 and a[0] != b[0]:
            ys.append(a[1] + (x0 - a[0]) / (b[0] - a[0]) * (b[1] - a[1]))
    return min(ys), max(ys)


def bed_geometry(bed, cut):
    d = np.loadtxt(bed, delimiter=",", skiprows=1)
    r, x = d[:, 2], d[:, 3:6]
    n_grains = len(x)
    h = hull2d(x[:, :2])
    area = poly_area(h)
    z_lo, z_hi = x[:, 2].min(), x[:, 2].max()
    n_hull = n_grains / (area * (z_hi - z_lo))
    # the core: centres deeper than 3 diameters inside the section and from the end caps
    dmax = 2 * r.max()
    depth = inside_depth(h, x[:, :2])
    core = (depth > 3 * dmax) & (x[:, 2] > z_lo + 3 * dmax) & (x[:, 2] < z_hi - 3 * dmax)
    # area of the inset section by sampling it on a fine grid
    gx = np.linspace(h[:, 0].min(), h[:, 0].max(), 400)
    gy = np.linspace(h[:, 1].min(), h[:, 1].max(), 200)
    G = np.stack(np.meshgrid(gx, gy), axis=-1).reshape(-1, 2)
    inset_area = np.mean(inside_depth(h, G) > 3 * dmax) * (gx[-1] - gx[0]) * (gy[-1] - gy[0])
    n_core = core.sum() / (inset_area * (z_hi - z_lo - 6 * dmax))
    packing_hull = n_hull * np.mean(4.0 / 3.0 * math.pi * r**3)
    packing_core = n_core * np.mean(4.0 / 3.0 * math.pi * r**3)
    # two ranks: the cut plane across the longest extent (x here) at the grains' median; a
    # grain closer than `cut` to the other box is a ghost there (ghost_exchange.cpp)
    span = x.max(axis=0) - x.min(axis=0)
    ax = int(np.argmax(span))
    c = float(np.median(x[:, ax]))
    g_lo = int(np.sum((x[:, ax] < c) & (x[:, ax] >= c - cut)))  # rank 0's grains sent to rank 1
    g_hi = int(np.sum((x[:, ax] >= c) & (x[:, ax] < c + cut)))
    y0, y1 = chord(h, c) if ax == 0 else (np.nan, np.nan)
    face = (y1 - y0) * (z_hi - z_lo)
    bbox = [float(v) for v in (h[:, 0].min(), h[:, 0].max(), h[:, 1].min(), h[:, 1].max(), z_lo, z_hi)]
    return dict(grains=n_grains, radius_max=float(r.max()), hull_area_m2=float(area), hull_vertices=len(h), centre_bbox_m=bbox,
                centre_length_m=float(z_hi - z_lo), density_hull_per_m3=float(n_hull), density_core_per_m3=float(n_core),
                core_grains=int(core.sum()), packing_hull=float(packing_hull), packing_core=float(packing_core),
                split2=dict(axis="xyz"[ax], plane_m=c, face_m2=float(face), ghosts_counted_rank0_to_1=g_lo, ghosts_counted_rank1_to_0=g_hi,
                            ghosts_counted_mean=0.5 * (g_lo + g_hi), ghosts_predicted=float(n_hull * cut * face)))


# ------------------------------------------------------------------------------------------
def main():
    run, bed, opts_file = sys.argv[1:4]
    bench = read_dem_drum(sys.argv[4] if len(sys.argv) > 4 else None)
    opts = read_opts(opts_file)
    pp, ar = read_pingpong(os.path.join(run, "pingpong.csv"))
    eager, eager_src = eager_limit(pp, run)  # messages of eager bytes and more go the rendezvous way
    a_med, b_med, rms_med, max_med = fit_alpha_beta(pp, 1, eager, FIT_MAX)
    a_min, b_min, rms_min, max_min = fit_alpha_beta(pp, 2, eager, FIT_MAX)
    as_min, bs_min, rmss_min, maxs_min = fit_alpha_beta(pp, 2, 8, eager - 1)
    as_med, bs_med, rmss_med, maxs_med = fit_alpha_beta(pp, 1, 8, eager - 1)
    small = {r[0]: r for r in pp}
    per_run = {}
    for rn in sorted({r["run"] for r in csv.DictReader(open(os.path.join(run, "pingpong.csv")))}):
        p1, a1 = read_pingpong(os.path.join(run, "pingpong.csv"), rn)
        f1 = fit_alpha_beta(p1, 2, eager, FIT_MAX)
        s1_ = fit_alpha_beta(p1, 2, 8, eager - 1)
        per_run[rn] = dict(alpha_s=f1[0], beta_s_per_byte=f1[1], alpha_small_s=s1_[0], latency_8B_min_s=dict((r[0], r[2]) for r in p1)[8],
                           allreduce_1_min_s=a1[("allreduce", 1)][1])

    skin = float(opts["dem_skin"])
    r_max = 0.5 * max(float(v) for v in opts["species_diameter"].split(","))
    cut = 2 * r_max + skin
    dt = float(opts["dem_dt"])

    # 1 rank: the faster of the two runs
    ones = [tumbler_run(os.path.join(run, d)) for d in ("t1a", "t1b")]
    rates = [s["timing"]["particle_steps_per_second_per_core"] for s, _ in ones]
    s1, log1 = ones[int(np.argmax(rates))]
    ph = s1["timing"]["phase_seconds_max_over_ranks"]
    dem_phases = ["dem_neighbour_search", "dem_contacts", "dem_migration", "dem_ghosts", "dem_integration"]
    tot = sum(ph[k] for k in dem_phases)
    frac = {k: ph[k] / tot for k in dem_phases}
    steps1, rebuilds1 = s1["final"]["steps"], s1["final"]["neighbor_rebuilds"]
    rate, source = max(rates), "runs here"
    if bench.get("rate_1rank", 0) > rate:
        rate, source = bench["rate_1rank"], "bench/dem_drum/results.md"

    # 2 ranks: the faster of the two runs
    twos = [tumbler_run(os.path.join(run, d)) for d in ("t2a", "t2b")]
    rates2 = [s["timing"]["particle_steps_per_second_per_core"] for s, _ in twos]
    s2, log2 = twos[int(np.argmax(rates2))]
    gh = event(log2, "DEMGhosts")
    mig = event(log2, "DEMMigrate")
    sw = event(log2, "DMSwarmMigrate")
    mon = event(log2, "Monitor")
    nranks = 2
    rebuilds2 = mig["count"] / nranks
    ghost_events = gh["count"] / nranks
    updates = ghost_events - rebuilds2
    # every byte is counted once at its sender and once at its receiver: bytes sent = length / 2;
    # per step each rank sends 72 B per ghost it owns there, per rebuild 104 B (+ a count)
    sent = gh["length"] / 2
    ghosts_total = sent / (GHOST_UPDATE_BYTES * updates + GHOST_RECORD_BYTES * rebuilds2)
    # the global reductions of the whole run (PETSc's count; its summary row) and per step
    red_total = sum(v["reductions"] for (st, ev, rk), v in log2.items() if ev == "summary" and rk == 0)
    steps2 = s2["final"]["steps"]
    geom = bed_geometry(bed, cut)
    monitor_every = max(1, round(float(opts.get("monitor_interval", "1")) / dt))
    m = dict(
        machine=dict(cores=os.cpu_count()),
        scene=dict(opts=os.path.basename(opts_file), bed=os.path.basename(bed), drum_length_m=float(opts["drum_length"]), dt_s=dt, skin_m=skin, r_max_m=r_max, ghost_cut_m=cut,
                   monitor_every_steps=monitor_every),
        pingpong=dict(fit_bytes=[eager, FIT_MAX], eager_limit_bytes=eager, eager_limit_source=eager_src,
                      small_min=dict(alpha_s=as_min, beta_s_per_byte=bs_min, rms_rel=rmss_min, max_rel=maxs_min),
                      small_median=dict(alpha_s=as_med, beta_s_per_byte=bs_med, rms_rel=rmss_med, max_rel=maxs_med),
                      fit_min=dict(alpha_s=a_min, beta_s_per_byte=b_min, bandwidth_bytes_per_s=1.0 / b_min, rms_rel=rms_min, max_rel=max_min),
                      fit_median=dict(alpha_s=a_med, beta_s_per_byte=b_med, bandwidth_bytes_per_s=1.0 / b_med, rms_rel=rms_med, max_rel=max_med),
                      latency_8B_min_s=small[8][2], latency_8B_median_s=small[8][1], runs=per_run,
                      sizes=[dict(bytes=b, median_s=tm, min_s=tn) for b, tm, tn in pp]),
        allreduce=dict((f"{k}_{n}", dict(median_s=v[0], min_s=v[1])) for (k, n), v in ar.items()),
        compute=dict(runs_particle_steps_per_s=rates, dem_drum_benchmark=bench, source=source, particle_steps_per_s=rate, seconds_per_grain_step=1.0 / rate,
                     phase_fractions=frac, pair_fraction=frac["dem_contacts"] + frac["dem_neighbour_search"],
                     steps=steps1, rebuilds=rebuilds1, steps_per_rebuild=steps1 / rebuilds1, grains=s1["derived"]["grains"]),
        two_ranks=dict(runs_particle_steps_per_s_per_core=rates2, particle_steps_per_s_per_core=max(rates2),
                       efficiency=max(rates2) / max(rates),
                       steps=steps2, rebuilds=rebuilds2, ghost_updates=updates, ghost_bytes_sent=sent,
                       ghosts_per_rank_from_log=ghosts_total / nranks,
                       dmswarm_migrate_reductions_per_call=sw["reductions"] / max(1.0, sw["count"]),
                       rebuild_reductions_per_rebuild=mig["reductions"] / max(1.0, mig["count"]),
                       monitor_reductions_per_row=mon["reductions"] / max(1.0, mon["count"]),
                       reductions_total=red_total,
                       phase_seconds=s2["timing"]["phase_seconds_max_over_ranks"],
                       # the 2-rank step against the 1-rank one, phase by phase (all steps of each run)
                       ghost_phase_seconds_per_step=s2["timing"]["phase_seconds_max_over_ranks"]["dem_ghosts"] / steps2,
                       contact_time_per_grain_ratio=(s2["timing"]["phase_seconds_max_over_ranks"]["dem_contacts"] / (s2["derived"]["grains"] / 2))
                       / (ph["dem_contacts"] / s1["derived"]["grains"])),
        bed=geom,
    )
    json.dump(m, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
