#!/usr/bin/python3
"""A scaling model of the long drum on P ranks (issue 9): time per DEM step from measured costs.

    /usr/bin/python3 model.py MEASUREMENTS_JSON --bed BED_CSV --out DIR [--alpha S --beta S_PER_B --ar-stage S]
        [--ib-alpha S --ib-beta S_PER_B --ib-ar-stage S] [--build-fraction F] [--copies K] [--weak-grains N]

Writes DIR/model.csv, DIR/scaling.png and DIR/results.md (README.md beside this file says what
the model assumes and leaves out). MEASUREMENTS_JSON comes from measure.py; --alpha, --beta and
--ar-stage replace the measured message latency, inverse bandwidth and allreduce stage.

Scene: the long drum is the paper drum's bed (BED_CSV, 28,548 grains in W = 30 mm) stacked
--copies times along the axis (default 10: W = 0.3 m, 285,480 grains). Two geometries:
  box    the model proper: the bed as a box of its own number density (the section of the
         grains' centres, a convex polygon, replaced by a rectangle of the same area and of
         the aspect ratio of its bounding box), cut by recursive bisection of the longest side
         in the ratio of the ranks (the Decomposition of src/dem/decomposition.cpp on a uniform
         bed); ghosts = density x volume of a neighbour's box within the ghost cut of a box
         (Euclidean, as ghost_exchange.cpp selects them).
  grains the check: the same bisection of the real stacked bed's grains (median cuts along the
         longest extent of each node's grains), ghosts counted grain by grain.
Per step on rank i (the step's time is the slowest rank's):
  compute   t_g (N_i + c_g G_i)             t_g measured per grain-step at 1 rank (all DEM phases),
                                             G_i ghosts; c_g = 3/8 of the pair share of t_g (README)
  update    sum_j msg(72 s_ij)              one message per neighbour j, s_ij ghosts sent there
  vote      AR(P, 4 B)                      the rebuild vote, MPI_LOR every step (dem_solver.cpp step())
  rebuild   (every k_rb steps, measured):   ghost exchange (2 rounds per neighbour, 104 B per ghost),
            migration messages (s_ij skin/(4 cut) grains of 512 B per neighbour), DMSwarmMigrate's own
            collectives (measured count x AR), the contact history's MPI_Alltoall (Bruck) and
            MPI_Alltoallv (OpenMPI 4.1's fixed choice: pairwise = P-1 latencies at P < 4, 64..127 and
            256..1023, else only the partners), check_state and the rebalance test (3 AR) and, for a
            fraction F of the rebuilds (--build-fraction, default 1), new cuts: per tree level one AR of
            6 doubles and one of 64-512 int64 per node of the level (about 16 grains a bin)
  monitor   (every monitor_every steps): the measured reductions per monitor row x AR
msg(b) = alpha_s + beta_s b up to the eager limit, alpha + beta b beyond (the ping-pong's two regimes;
one regime for the InfiniBand set); AR(P, b) = min(ceil(log2 P) (a + beta b), 2 ceil(log2 P) a + 2 beta b),
a the allreduce stage.
"""
import argparse
import csv
import json
import math
import os

import numpy as np

UPDATE_B, RECORD_B, COUNT_B, MIGRANT_B = 72, 104, 4, 512
HIST_MAX_BINS, HIST_MIN_BINS, HIST_GRAINS_PER_BIN = 512, 64, 16  # decomposition.cpp: bins per node at a tree depth
P_GRID = sorted({1} | {2**k for k in range(11)} | {3 * 2**k for k in range(9)})
P_TABLE = [1, 2, 8, 32, 128, 512, 1024]
K_BINS = 24  # resolution of the Euclidean ghost volume (per dimension, over the cut)


# ------------------------------------------------------------------------------------------
# geometry
def rcb_boxes(lo, hi, P):
    """Recursive bisection of a uniform box: the longest side, in the ratio of the ranks."""
    out = []

    def rec(lo, hi, n):
        if n == 1:
            out.append((lo.copy(), hi.copy()))
            return
        a = int(np.argmax(hi - lo))
        c = lo[a] + (n // 2) / n * (hi[a] - lo[a])
        h1 = hi.copy(); h1[a] = c
        l2 = lo.copy(); l2[a] = c
        rec(lo, h1, n // 2)
        rec(l2, hi, n - n // 2)
    rec(np.asarray(lo, float), np.asarray(hi, float), P)
    return np.array([b[0] for b in out]), np.array([b[1] for b in out])


def neighbour_pairs(lo, hi, cut):
    """Ordered pairs (i, j), i != j, whose boxes come closer than cut."""
    gap = np.maximum(0.0, np.maximum(lo[:, None, :] - hi[None, :, :], lo[None, :, :] - hi[:, None, :]))
    d2 = np.sum(gap**2, axis=2)
    np.fill_diagonal(d2, np.inf)
    i, j = np.nonzero(d2 < cut * cut)
    return i, j


def ghost_volume(lo, hi, src, dst, cut):
    """Volume of box src within Euclidean distance cut of box dst, per pair (histogram in the
    distance along each axis: a point mass at 0 for the overlap, K_BINS bins over (0, cut))."""
    e = np.linspace(0.0, cut, K_BINS + 1)
    w = np.zeros((len(src), 3, K_BINS + 1))
    for d in range(3):
        jl, jh, il, ih = lo[src, d], hi[src, d], lo[dst, d], hi[dst, d]
        w[:, d, 0] = np.maximum(0.0, np.minimum(jh, ih) - np.maximum(jl, il))
        for ga, gb in ((il - np.minimum(jh, il), il - np.maximum(jl, il - cut)), (np.maximum(jl, ih) - ih, np.minimum(jh, ih + cut) - ih)):
            ok = gb > ga
            seg = np.clip(np.minimum(gb[:, None], e[None, 1:]) - np.maximum(ga[:, None], e[None, :-1]), 0.0, None)
            w[:, d, 1:] += np.where(ok[:, None], seg, 0.0)
    g = np.concatenate([[0.0], 0.5 * (e[1:] + e[:-1])])
    rem = cut**2 - g[:, None] ** 2 - g[None, :] ** 2  # (a, b): room left for the third axis
    m = np.where(rem > 0, 1 + np.searchsorted(g[1:], np.sqrt(np.maximum(rem, 0.0)), side="left"), 0)
    cum = np.concatenate([np.zeros((len(src), 1)), np.cumsum(w[:, 2, :], axis=1)], axis=1)
    vol = np.zeros(len(src))
    for k in range(0, len(src), 2000):
        sl = slice(k, k + 2000)
        vol[sl] = np.einsum("pa,pb,pab->p", w[sl, 0, :], w[sl, 1, :], cum[sl][:, m])
    return vol


def box_geometry(section, length, density, P, cut):
    """The bed as a box (section = (width x, height y), length z); per rank: own grains, ghost
    pairs (src, dst, grains sent)."""
    lo, hi = rcb_boxes([0.0, 0.0, 0.0], [section[0], section[1], length], P)
    own = density * np.prod(hi - lo, axis=1)
    if P == 1:
        return dict(own=own, src=np.zeros(0, int), dst=np.zeros(0, int), sent=np.zeros(0))
    dst, src = neighbour_pairs(lo, hi, cut)  # dst's box within the cut of src's
    sent = density * ghost_volume(lo, hi, src, dst, cut)
    return dict(own=own, src=src, dst=dst, sent=sent)


def grain_geometry(x, P, cut):
    """Recursive bisection of the grains themselves (exact quantiles, unit weights) and the
    ghosts counted grain by grain; boxes reach to infinity outside, as the code's do."""
    n = len(x)
    owner = np.zeros(n, int)
    lo = np.full((P, 3), -np.inf)
    hi = np.full((P, 3), np.inf)
    stack = [(np.arange(n), 0, P, np.full(3, -np.inf), np.full(3, np.inf))]
    while stack:
        idx, r0, m, blo, bhi = stack.pop()
        if m == 1:
            owner[idx] = r0
            lo[r0], hi[r0] = blo, bhi
            continue
        p = x[idx]
        a = int(np.argmax(p.max(axis=0) - p.min(axis=0)))
        k = int(round(len(idx) * (m // 2) / m))
        order = np.argpartition(p[:, a], k)
        c = p[order[k], a]
        low, high = idx[order[:k]], idx[order[k:]]
        h1 = bhi.copy(); h1[a] = c
        l2 = blo.copy(); l2[a] = c
        stack.append((low, r0, m // 2, blo, h1))
        stack.append((high, r0 + m // 2, m - m // 2, l2, bhi))
    own = np.bincount(owner, minlength=P).astype(float)
    if P == 1:
        return dict(own=own, src=np.zeros(0, int), dst=np.zeros(0, int), sent=np.zeros(0))
    zs = np.argsort(x[:, 2])
    zsorted = x[zs, 2]
    pairs = {}
    for r in range(P):
        a, b = np.searchsorted(zsorted, [lo[r, 2] - cut, hi[r, 2] + cut])
        cand = zs[a:b]
        cand = cand[owner[cand] != r]
        gap = np.maximum(0.0, np.maximum(lo[r] - x[cand], x[cand] - hi[r]))
        g = cand[np.sum(gap**2, axis=1) < cut * cut]
        cnt = np.bincount(owner[g], minlength=P)
        for s in np.nonzero(cnt)[0]:
            pairs[(s, r)] = cnt[s]
    # messages go to every box within the cut, empty or not (Decomposition::neighbours)
    dst, src = neighbour_pairs(lo, hi, cut)
    sent = np.array([pairs.get((s, d), 0) for s, d in zip(src, dst)], float)
    return dict(own=own, src=src, dst=dst, sent=sent)


# ------------------------------------------------------------------------------------------
# time per step
def tree_levels(P):
    """Internal nodes per depth of the bisection tree of P ranks."""
    levels, nodes = [], [P]
    while any(n > 1 for n in nodes):
        inner = [n for n in nodes if n > 1]
        levels.append(len(inner))
        nodes = [h for n in inner for h in (n // 2, n - n // 2)]
    return levels


def msg(nbytes, prm):
    """One point-to-point message: the eager regime below prm["eager"] bytes, then alpha + beta b."""
    b = np.asarray(nbytes, float)
    return np.where(b < prm["eager"], prm["alpha_s"] + prm["beta_s"] * b, prm["alpha"] + prm["beta"] * b)


def allreduce(P, nbytes, prm):
    """Recursive doubling or Rabenseifner's reduce-scatter + allgather, the cheaper."""
    if P == 1:
        return 0.0
    s = math.ceil(math.log2(P))
    beta = prm["beta_s"] if nbytes < prm["eager"] else prm["beta"]
    return min(s * (prm["ar_stage"] + beta * nbytes), 2 * s * prm["ar_stage"] + 2 * beta * nbytes)


def alltoallv_pairwise(P):
    """OpenMPI 4.1 coll/tuned fixed decision for MPI_Alltoallv: pairwise (P-1 exchanges, empty
    ones included) or basic linear (the non-empty partners only)."""
    return P < 4 or 64 <= P < 128 or 256 <= P < 1024


def step_time(geo, P, prm, c, build_fraction):
    """Per-rank components of the time per step [s]; returns those of the slowest rank."""
    t_g, c_g, k_rb = c["t_g"], c["c_g"], c["steps_per_rebuild"]
    own, src, dst, sent = geo["own"], geo["src"], geo["dst"], geo["sent"]
    recv = np.bincount(dst, weights=sent, minlength=P)
    deg = np.bincount(src, minlength=P).astype(float)
    comp = t_g * (own + c_g * recv)
    per_pair = lambda t: np.bincount(src, weights=t, minlength=P)  # noqa: E731  (sum over a rank's messages)
    update = per_pair(msg(UPDATE_B * sent, prm))
    vote = allreduce(P, 4, prm)
    exch = per_pair(msg(COUNT_B, prm) * np.ones(len(src)) + msg(RECORD_B * sent, prm))
    migr = per_pair(msg(MIGRANT_B * sent * c["skin"] / (4 * c["cut"]), prm))
    hist = 0.0
    if P > 1:
        hist = math.ceil(math.log2(P)) * float(msg(4 * math.ceil(P / 2), prm))  # MPI_Alltoall of counts (Bruck)
    histv = (P - 1) * float(msg(0, prm)) * np.ones(P) if alltoallv_pairwise(P) else deg * float(msg(0, prm))  # MPI_Alltoallv of the history
    colls = (c["dmswarm_reductions"] + 3) * allreduce(P, 8, prm)  # DMSwarmMigrate's own, check_state, rebalance test
    build = 0.0
    if P > 1:
        n_all = int(own.sum())
        bins = lambda depth: min(HIST_MAX_BINS, max(HIST_MIN_BINS, (n_all >> depth) // HIST_GRAINS_PER_BIN))  # noqa: E731
        build = allreduce(P, 48, prm) + sum(allreduce(P, 48 * g, prm) + allreduce(P, 8 * bins(d) * g, prm) for d, g in enumerate(tree_levels(P)))
    rebuild = (exch + migr + hist + histv + colls) / k_rb if P > 1 else np.zeros(P)
    build_s = build_fraction * build / k_rb
    monitor = c["monitor_reductions"] * allreduce(P, 8, prm) / c["monitor_every"]
    comm = update + vote + rebuild + build_s + monitor
    total = comp + comm
    i = int(np.argmax(total))
    return dict(grains_per_rank=own[i], ghosts_max=recv.max(), ghosts_mean=recv.mean(), ghosts_rank=recv[i], neighbours_max=deg.max(),
                neighbours_rank=deg[i], t_compute=comp[i], t_update=update[i], t_vote=vote, t_rebuild=rebuild[i], t_build=build_s,
                t_monitor=monitor, t_comm=comm[i], t_step=total[i])


def crossover(Ps, ratio):
    """First P where comm/compute passes 1, interpolated in log P; None if it never does."""
    for k in range(1, len(Ps)):
        if ratio[k] > 1.0 >= ratio[k - 1]:
            f = math.log(ratio[k - 1]) - math.log(ratio[k])
            t = math.log(ratio[k - 1]) / f if f != 0 else 0
            return math.exp(math.log(Ps[k - 1]) + t * (math.log(Ps[k]) - math.log(Ps[k - 1])))
    return None


# ------------------------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("measurements")
    ap.add_argument("--bed", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--alpha", type=float, help="message latency [s] (default: the ping-pong fit)")
    ap.add_argument("--beta", type=float, help="inverse bandwidth [s/B] (default: the ping-pong fit)")
    ap.add_argument("--ar-stage", type=float, help="one allreduce stage [s] (default: the 2-rank allreduce)")
    ap.add_argument("--ib-alpha", type=float, default=1.5e-6, help="assumed InfiniBand latency [s]")
    ap.add_argument("--ib-beta", type=float, default=1e-10, help="assumed InfiniBand inverse bandwidth [s/B] (10 GB/s)")
    ap.add_argument("--ib-ar-stage", type=float, default=2.0e-6, help="assumed InfiniBand allreduce stage [s]")
    ap.add_argument("--build-fraction", type=float, default=1.0, help="share of the rebuilds that cut new boxes")
    ap.add_argument("--copies", type=int, default=10, help="the paper bed stacked this many times: the long drum")
    ap.add_argument("--weak-grains", type=int, default=0, help="grains per rank of the weak scaling (default: the paper bed's)")
    ap.add_argument("--run-info", default="", help="a line for results.md (how and where it ran)")
    args = ap.parse_args()
    M = json.load(open(args.measurements))
    pp, bed = M["pingpong"]["fit_min"], M["bed"]
    ps = M["pingpong"]["small_min"]
    sets = {
        "measured": dict(alpha=args.alpha if args.alpha is not None else pp["alpha_s"], beta=args.beta if args.beta is not None else pp["beta_s_per_byte"],
                         alpha_s=args.alpha if args.alpha is not None else ps["alpha_s"], beta_s=args.beta if args.beta is not None else ps["beta_s_per_byte"],
                         eager=0 if args.alpha is not None or args.beta is not None else M["pingpong"]["eager_limit_bytes"],
                         ar_stage=args.ar_stage if args.ar_stage is not None else M["allreduce"]["allreduce_1"]["min_s"]),
        "infiniband": dict(alpha=args.ib_alpha, beta=args.ib_beta, alpha_s=args.ib_alpha, beta_s=args.ib_beta, eager=0, ar_stage=args.ib_ar_stage),
    }
    cut, skin = M["scene"]["ghost_cut_m"], M["scene"]["skin_m"]
    C = dict(t_g=M["compute"]["seconds_per_grain_step"], c_g=3.0 / 8.0 * M["compute"]["pair_fraction"], steps_per_rebuild=M["compute"]["steps_per_rebuild"],
             dmswarm_reductions=M["two_ranks"]["dmswarm_migrate_reductions_per_call"], monitor_reductions=M["two_ranks"]["monitor_reductions_per_row"],
             monitor_every=M["scene"]["monitor_every_steps"], skin=skin, cut=cut)
    n = bed["density_hull_per_m3"]
    bx = bed["centre_bbox_m"]
    w0, h0 = bx[1] - bx[0], bx[3] - bx[2]
    sc = math.sqrt(bed["hull_area_m2"] / (w0 * h0))
    section = (w0 * sc, h0 * sc)
    N1 = bed["grains"]
    N_long = args.copies * N1
    L_long = N_long / (n * bed["hull_area_m2"])
    weak_n = args.weak_grains or N1

    # the long bed's grains: the paper bed stacked along the axis (as bench/memory does)
    d = np.loadtxt(args.bed, delimiter=",", skiprows=1)
    W = M["scene"]["drum_length_m"]
    xg = np.concatenate([d[:, 3:6] + np.array([0.0, 0.0, W * k]) for k in range(args.copies)])

    rows = []
    for name, prm in sets.items():
        for bf_name, bf in (("", args.build_fraction), ("_keep", 0.0)):
            for P in P_GRID:
                g = box_geometry(section, L_long, n, P, cut)
                r = step_time(g, P, prm, C, bf)
                rows.append(dict(scaling="strong" + bf_name, geometry="box", params=name, P=P, **r))
                g = box_geometry(section, P * weak_n / (n * bed["hull_area_m2"]), n, P, cut)
                r = step_time(g, P, prm, C, bf)
                rows.append(dict(scaling="weak" + bf_name, geometry="box", params=name, P=P, **r))
    grain_geo = {P: grain_geometry(xg, P, cut) for P in P_GRID if P & (P - 1) == 0}
    for name, prm in sets.items():
        for P, g in grain_geo.items():
            r = step_time(g, P, prm, C, args.build_fraction)
            rows.append(dict(scaling="strong", geometry="grains", params=name, P=P, **r))
    # speed-up and efficiency against 1 rank of the same series
    for row in rows:
        base = next(q for q in rows if q["scaling"] == row["scaling"] and q["geometry"] == row["geometry"] and q["params"] == row["params"] and q["P"] == 1)
        if row["scaling"].startswith("strong"):
            row["speedup"] = base["t_step"] / row["t_step"]
        else:
            row["speedup"] = row["P"] * base["t_step"] / row["t_step"]
        row["efficiency"] = row["speedup"] / row["P"]
        row["comm_over_compute"] = row["t_comm"] / row["t_compute"]

    os.makedirs(args.out, exist_ok=True)
    keys = list(rows[0].keys())
    with open(os.path.join(args.out, "model.csv"), "w", newline="") as f:
        wr = csv.DictWriter(f, keys)
        wr.writeheader()
        for row in rows:
            wr.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})

    def series(scaling, geometry, params):
        s = [q for q in rows if q["scaling"] == scaling and q["geometry"] == geometry and q["params"] == params]
        return sorted(s, key=lambda q: q["P"])
    cross = {}
    for sc_ in ("strong", "weak", "strong_keep", "weak_keep"):
        for p in sets:
            s = series(sc_, "box", p)
            cross[(sc_, p)] = crossover([q["P"] for q in s], [q["comm_over_compute"] for q in s])
    for p in sets:
        s = series("strong", "grains", p)
        cross[("strong_grains", p)] = crossover([q["P"] for q in s], [q["comm_over_compute"] for q in s])

    plot(rows, series, cross, sets, args.out, N_long, weak_n)
    # the paper drum on 2 ranks, by the same model: against the measured 2-rank run
    g2 = box_geometry(section, N1 / (n * bed["hull_area_m2"]), n, 2, cut)
    r1 = step_time(box_geometry(section, N1 / (n * bed["hull_area_m2"]), n, 1, cut), 1, sets["measured"], C, args.build_fraction)
    r2 = step_time(g2, 2, sets["measured"], C, args.build_fraction)
    check2 = dict(ghosts_model=r2["ghosts_rank"], efficiency_model=r1["t_step"] / (2 * r2["t_step"]), comm_share=r2["t_comm"] / r2["t_step"], t_update=r2["t_update"])
    write_results(M, rows, series, cross, sets, C, args, section, L_long, N_long, weak_n, check2)


def plot(rows, series, cross, sets, out, N_long, weak_n):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    col = {"measured": "tab:blue", "infiniband": "tab:red"}
    lab = {"measured": "measured here (shared memory)", "infiniband": "assumed InfiniBand"}
    fig, ax = plt.subplots(2, 2, figsize=(12, 9))
    a = ax[0, 0]
    P = np.array(P_GRID)
    a.loglog(P, P, "k:", label="ideal")
    for p in sets:
        s = series("strong", "box", p)
        a.loglog([q["P"] for q in s], [q["speedup"] for q in s], "-", color=col[p], label=f"{lab[p]}")
        s = series("strong_keep", "box", p)
        a.loglog([q["P"] for q in s], [q["speedup"] for q in s], "--", color=col[p], lw=0.8, label=f"{lab[p]}, boxes kept")
        s = series("strong", "grains", p)
        a.loglog([q["P"] for q in s], [q["speedup"] for q in s], "o", color=col[p], ms=4, mfc="none", label=f"{lab[p]}, bisection of the real bed")
    a.set_title(f"strong scaling, long drum ({N_long:,} grains)")
    a.set_xlabel("ranks P"); a.set_ylabel("speed-up"); a.legend(fontsize=7); a.grid(True, which="both", alpha=0.3)
    a = ax[0, 1]
    s = series("strong", "box", "measured")
    Ps = [q["P"] for q in s]
    a.loglog(Ps, [q["t_compute"] for q in s], "k-", lw=2, label="compute (own + ghost grains)")
    s = s[1:]  # no communication on 1 rank
    for k, st, name in (("t_update", "-", "ghost update"), ("t_vote", "--", "rebuild vote (allreduce)"), ("t_rebuild", "-.", "rebuild: exchange, migration, history"),
                        ("t_build", ":", "rebuild: new cuts")):
        a.loglog([q["P"] for q in s], [q[k] for q in s], st, color=col["measured"], lw=0.9, label=f"measured: {name}")
    for p in sets:
        s = series("strong", "box", p)[1:]
        a.loglog([q["P"] for q in s], [q["t_comm"] for q in s], "-", color=col[p], lw=2, label=f"{lab[p]}: all communication")
        x = cross[("strong", p)]
        if x:
            a.axvline(x, color=col[p], lw=0.8, alpha=0.6)
            a.annotate(f"comm > compute\nfrom P = {x:.0f}", (x, 4e-7 if p == "measured" else 1.2e-6), color=col[p], fontsize=8, ha="right")
    a.set_title("strong scaling: time per step of the slowest rank")
    a.set_xlabel("ranks P"); a.set_ylabel("seconds per step"); a.legend(fontsize=7, loc="upper right"); a.grid(True, which="both", alpha=0.3)
    a = ax[1, 0]
    for p in sets:
        for sc, st, w in (("strong", "-", 1.5), ("weak", "--", 1.5)):
            s = series(sc, "box", p)
            a.semilogx([q["P"] for q in s], [q["efficiency"] for q in s], st, color=col[p], lw=w, label=f"{sc}, {lab[p]}")
    a.set_ylim(0, 1.05)
    a.set_title(f"parallel efficiency (weak: {weak_n:,} grains per rank, drum lengthened)")
    a.set_xlabel("ranks P"); a.set_ylabel("efficiency"); a.legend(fontsize=7); a.grid(True, which="both", alpha=0.3)
    a = ax[1, 1]
    s = series("strong", "box", "measured")
    a.loglog(Ps, [q["grains_per_rank"] for q in s], "k-", label="own grains per rank")
    a.loglog(Ps[1:], [q["ghosts_max"] for q in s[1:]], "-", color="tab:green", label="ghosts per rank (box model, max)")
    s = series("strong", "grains", "measured")[1:]
    a.loglog([q["P"] for q in s], [q["ghosts_max"] for q in s], "o", color="tab:green", mfc="none", label="ghosts per rank (real bed, max)")
    a.loglog([q["P"] for q in s], [q["ghosts_mean"] for q in s], "x", color="tab:green", label="ghosts per rank (real bed, mean)")
    a2 = a.twinx()
    a2.semilogx([q["P"] for q in s], [q["neighbours_max"] for q in s], "s", color="tab:purple", ms=3)
    s = series("strong", "box", "measured")[1:]
    a2.semilogx([q["P"] for q in s], [q["neighbours_max"] for q in s], "-", color="tab:purple", lw=0.8)
    a2.set_ylabel("neighbours per rank, max (purple)")
    a.set_title("strong scaling: grains, ghosts and neighbours per rank")
    a.set_xlabel("ranks P"); a.set_ylabel("grains"); a.legend(fontsize=7, loc="lower left"); a.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "scaling.png"), dpi=110)


def fmt_p(x):
    return "beyond 1024" if x is None else f"{x:.0f}"


def write_results(M, rows, series, cross, sets, C, args, section, L_long, N_long, weak_n, check2):
    pp, bed, c, t2 = M["pingpong"], M["bed"], M["compute"], M["two_ranks"]
    ar = M["allreduce"]
    s2 = bed["split2"]
    L = []
    w = L.append
    w("# Scaling model of the long drum (issue 9)\n")
    w(f"Produced by `bash bench/scaling/run.sh RUN_DIR` ({args.run_info}). Every number below comes")
    w("from that run: the ping-pong (`pingpong.c`), two 1-rank and two 2-rank runs of tumbler on the paper")
    w("drum (`bench/dem_drum/paper_drum.opts`, the shared bed), the bed file itself, and `model.py`.")
    w("README.md says what the model assumes and leaves out. Files here: `pingpong.csv`, `measurements.json`,")
    w("`model.csv`, `scaling.png`.\n")
    w("## Measured on this machine\n")
    fm, fd = pp["fit_min"], pp["fit_median"]
    w("| quantity | value | how |")
    w("|---|---|---|")
    w(f"| message latency alpha | {fm['alpha_s']*1e6:.2f} us | fit t = alpha + beta b of the ping-pong's half round trips, {pp['fit_bytes'][0] >> 10} KiB .. {pp['fit_bytes'][1] >> 20} MiB (the rendezvous protocol, from the eager limit on), least disturbed of 40 batches (medians: {fd['alpha_s']*1e6:.2f} us) |")
    w(f"| inverse bandwidth beta | {fm['beta_s_per_byte']*1e12:.1f} ps/B ({fm['bandwidth_bytes_per_s']/1e9:.2f} GB/s) | same fit (medians: {fd['bandwidth_bytes_per_s']/1e9:.2f} GB/s); rms misfit {fm['rms_rel']*100:.0f} %, worst {fm['max_rel']*100:.0f} % |")
    sm_, smd = pp["small_min"], pp["small_median"]
    w(f"| eager regime, below {pp['eager_limit_bytes']} B | alpha_s = {sm_['alpha_s']*1e6:.2f} us, beta_s = {sm_['beta_s_per_byte']*1e12:.0f} ps/B | the same fit over 8 B .. {pp['eager_limit_bytes'] // 2} B (medians: {smd['alpha_s']*1e6:.2f} us); rms misfit {sm_['rms_rel']*100:.0f} %; the limit: {pp['eager_limit_source']} |")
    w(f"| latency of an 8-byte message | {pp['latency_8B_min_s']*1e6:.2f} us (median {pp['latency_8B_median_s']*1e6:.2f} us) | half round trip |")
    runs_txt = "; ".join(f"run {k}: alpha {v['alpha_s']*1e6:.2f} us, {1/v['beta_s_per_byte']/1e9:.1f} GB/s, alpha_s {v['alpha_small_s']*1e6:.2f} us, 8 B {v['latency_8B_min_s']*1e6:.2f} us, allreduce {v['allreduce_1_min_s']*1e6:.2f} us"
                         for k, v in pp["runs"].items())
    w(f"| the ping-pong run by run | {runs_txt} | before and after the DEM runs: the spread is the machine's state; the rows above take the least of the runs' minima, per size (the medians: the mean of the runs') |")
    w(f"| MPI_Allreduce, 2 ranks | 1 double {ar['allreduce_1']['min_s']*1e6:.2f} us, 4 doubles {ar['allreduce_4']['min_s']*1e6:.2f} us, 16 doubles {ar['allreduce_16']['min_s']*1e6:.2f} us, LOR of 1 int {ar['allreduce_lor_int_1']['min_s']*1e6:.2f} us | least disturbed batch (medians {ar['allreduce_1']['median_s']*1e6:.2f}, {ar['allreduce_4']['median_s']*1e6:.2f}, {ar['allreduce_16']['median_s']*1e6:.2f}, {ar['allreduce_lor_int_1']['median_s']*1e6:.2f} us) |")
    bm_ = c["dem_drum_benchmark"]
    bench_txt = f"; bench/dem_drum/results.md ({bm_.get('date', '?')}, 3000 timed steps): {bm_['rate_1rank']:.3g}" if "rate_1rank" in bm_ else ""
    w(f"| DEM cost per grain-step, 1 rank | {c['seconds_per_grain_step']*1e9:.0f} ns ({c['particle_steps_per_s']:.3g} particle-steps/s, from {c['source']}) | the fastest of: 2 runs here ({', '.join(f'{r:.3g}' for r in c['runs_particle_steps_per_s'])}, {c['steps']} steps, all DEM phases){bench_txt} |")
    ph = c["phase_fractions"]
    w(f"| phase split, 1 rank | contacts {ph['dem_contacts']*100:.0f} %, neighbour search {ph['dem_neighbour_search']*100:.0f} %, migration/sort {ph['dem_migration']*100:.0f} %, integration {ph['dem_integration']*100:.0f} % | summary.json |")
    w(f"| steps per neighbour rebuild | {c['steps_per_rebuild']:.1f} | {c['steps']} steps, {c['rebuilds']} rebuilds (5 rpm) |")
    w(f"| bed number density | {bed['density_hull_per_m3']:.4g} grains/m3 (packing {bed['packing_hull']:.3f}); core {bed['density_core_per_m3']:.4g} (packing {bed['packing_core']:.3f}) | grains over the convex hull of their centres (section {bed['hull_area_m2']*1e4:.1f} cm2 x {bed['centre_length_m']*1e3:.1f} mm); core: centres deeper than 3 d |")
    w(f"| ghosts per m2 of internal face | {bed['density_hull_per_m3']*M['scene']['ghost_cut_m']:.4g} | density x ghost cut {M['scene']['ghost_cut_m']*1e3:.1f} mm |")
    w(f"| ghosts per rank, paper drum on 2 ranks | {t2['ghosts_per_rank_from_log']:.0f} (run's log); {s2['ghosts_counted_mean']:.0f} counted in the bed at the median plane; {s2['ghosts_predicted']:.0f} = density x cut x face ({s2['face_m2']*1e4:.1f} cm2) | bytes of the DEMGhosts event (-log_view csv) / (72 B x {t2['ghost_updates']:.0f} updates + 104 B x {t2['rebuilds']:.0f} exchanges) |")
    w(f"| collectives | {t2['dmswarm_migrate_reductions_per_call']:.0f} per DMSwarmMigrate, {t2['rebuild_reductions_per_rebuild']:.0f} per rebuild in all, {t2['monitor_reductions_per_row']:.0f} per monitor row (every {M['scene']['monitor_every_steps']} steps), 1 per step (the rebuild vote) | PETSc's reduction counts, the faster 2-rank run |")
    eff_b = f"; bench/dem_drum/results.md: {bm_['efficiency_2ranks']*100:.0f} %" if "efficiency_2ranks" in bm_ else ""
    w(f"| paper drum, 2 ranks | {t2['particle_steps_per_s_per_core']:.3g} particle-steps/s/core (runs {', '.join(f'{r:.3g}' for r in t2['runs_particle_steps_per_s_per_core'])}): efficiency {t2['efficiency']*100:.0f} % of the faster 1-rank run here{eff_b} | the model says {check2['efficiency_model']*100:.0f} % ({check2['ghosts_model']:.0f} ghosts per rank, communication {check2['comm_share']*100:.1f} % of the step) |")
    ghost_b = f"; bench/dem_drum/results.md: the ghost phase {bm_['ghost_share_2ranks']*100:.0f} % of the 2-rank DEM time" if "ghost_share_2ranks" in bm_ else ""
    w(f"| paper drum, 2 ranks, phase by phase | ghost phase {t2['ghost_phase_seconds_per_step']*1e6:.0f} us per step (the model's update: {check2['t_update']*1e6:.1f} us); contacts per grain {t2['contact_time_per_grain_ratio']:.2f} times the 1-rank time | the measured ghost phase includes the wait for the other rank (imbalance, and scheduling on a shared machine){ghost_b}; a contact ratio above 1 is the two cores slowing each other (other jobs, memory): neither is in the model |")
    w("")
    w("The transport measured here is OpenMPI's shared memory between two cores of one machine (a copy")
    w("through memory, no network), on a machine that other jobs may share (hence the least disturbed of 40")
    w("batches, and the benchmark's rate if it beats the short runs). Between nodes a cluster's network")
    w("has a higher small-message latency than this eager regime, its own protocol switch, and a bandwidth")
    w("that the ranks of a node share; so the second parameter set is an assumed InfiniBand (EDR/HDR class),")
    w(f"**assumptions, not measurements**: alpha = {sets['infiniband']['alpha']*1e6:.1f} us, beta = {sets['infiniband']['beta']*1e12:.0f} ps/B ({1/sets['infiniband']['beta']/1e9:.0f} GB/s per rank),")
    w(f"allreduce stage {sets['infiniband']['ar_stage']*1e6:.1f} us, one regime for all sizes. Measured set: alpha = {sets['measured']['alpha']*1e6:.2f} us,")
    w(f"beta = {sets['measured']['beta']*1e12:.1f} ps/B from {sets['measured']['eager']} B on, alpha_s = {sets['measured']['alpha_s']*1e6:.2f} us, beta_s = {sets['measured']['beta_s']*1e12:.0f} ps/B up to it, allreduce stage {sets['measured']['ar_stage']*1e6:.2f} us.\n")
    w("## The long drum\n")
    w(f"{args.copies} paper beds stacked along the axis: {N_long:,} grains, W = {args.copies * M['scene']['drum_length_m']:.2f} m. Box model: section")
    w(f"{section[0]*1e3:.1f} x {section[1]*1e3:.1f} mm (the centres' hull, {bed['hull_area_m2']*1e4:.1f} cm2, as a rectangle of its bounding box's aspect), length {L_long:.3f} m,")
    w(f"density as measured; ghost cut {M['scene']['ghost_cut_m']*1e3:.1f} mm; compute {C['t_g']*1e9:.0f} ns per grain-step, each ghost {C['c_g']:.2f} of that; a rebuild every")
    w(f"{C['steps_per_rebuild']:.1f} steps, new boxes at {args.build_fraction:.0%} of them ('boxes kept': at none). Weak scaling: {weak_n:,} grains per rank, the drum")
    w("lengthened with P (same section and fill), so the bed stays a long prism.\n")
    for sc, title in (("strong", f"Strong scaling ({N_long:,} grains)"), ("weak", f"Weak scaling ({weak_n:,} grains per rank)")):
        w(f"### {title}\n")
        w("| P | grains/rank | ghosts/rank (max) | neighbours | compute [us] | comm, measured [us] | speed-up, measured | efficiency, measured | comm, InfiniBand [us] | speed-up, InfiniBand | efficiency, InfiniBand |")
        w("|---|---|---|---|---|---|---|---|---|---|---|")
        sm = {q["P"]: q for q in series(sc, "box", "measured")}
        si = {q["P"]: q for q in series(sc, "box", "infiniband")}
        for P in P_TABLE:
            a, b = sm[P], si[P]
            w(f"| {P} | {a['grains_per_rank']:.0f} | {a['ghosts_max']:.0f} | {a['neighbours_max']:.0f} | {a['t_compute']*1e6:.1f} | {a['t_comm']*1e6:.1f} | {a['speedup']:.3g} | {a['efficiency']*100:.0f} % | {b['t_comm']*1e6:.1f} | {b['speedup']:.3g} | {b['efficiency']*100:.0f} % |")
        w("")
    w("### Where communication overtakes computation (slowest rank, per step)\n")
    r1024 = lambda sc, geo, p: next(q for q in series(sc, geo, p) if q["P"] == 1024)["comm_over_compute"]  # noqa: E731
    w("| series | measured set | InfiniBand set | comm/compute at 1024, measured | comm/compute at 1024, InfiniBand |")
    w("|---|---|---|---|---|")
    w(f"| strong, box model | P = {fmt_p(cross[('strong', 'measured')])} | P = {fmt_p(cross[('strong', 'infiniband')])} | {r1024('strong', 'box', 'measured'):.2f} | {r1024('strong', 'box', 'infiniband'):.2f} |")
    w(f"| strong, box model, boxes kept (no new cuts) | P = {fmt_p(cross[('strong_keep', 'measured')])} | P = {fmt_p(cross[('strong_keep', 'infiniband')])} | {r1024('strong_keep', 'box', 'measured'):.2f} | {r1024('strong_keep', 'box', 'infiniband'):.2f} |")
    w(f"| strong, bisection of the real bed | P = {fmt_p(cross[('strong_grains', 'measured')])} | P = {fmt_p(cross[('strong_grains', 'infiniband')])} | {r1024('strong', 'grains', 'measured'):.2f} | {r1024('strong', 'grains', 'infiniband'):.2f} |")
    w(f"| weak, box model | P = {fmt_p(cross[('weak', 'measured')])} | P = {fmt_p(cross[('weak', 'infiniband')])} | {r1024('weak', 'box', 'measured'):.2f} | {r1024('weak', 'box', 'infiniband'):.2f} |")
    w(f"| weak, box model, boxes kept | P = {fmt_p(cross[('weak_keep', 'measured')])} | P = {fmt_p(cross[('weak_keep', 'infiniband')])} | {r1024('weak_keep', 'box', 'measured'):.2f} | {r1024('weak_keep', 'box', 'infiniband'):.2f} |")
    w("")
    w("(The crossover is interpolated in log P between the points of the grid, the first crossing; compute includes the ghosts'")
    w("own pair work. The curves are not monotonic: OpenMPI 4.1 runs the contact history's MPI_Alltoallv pairwise, P - 1")
    w("exchanges, from 256 to 1023 ranks and linearly, the partners only, at 1024.)\n")
    w("### What the slowest rank's communication is made of at P = 1024 (strong, box model)\n")
    w("| term | measured [us/step] | InfiniBand [us/step] |")
    w("|---|---|---|")
    a = {q["P"]: q for q in series("strong", "box", "measured")}[1024]
    b = {q["P"]: q for q in series("strong", "box", "infiniband")}[1024]
    for k, name in (("t_update", "ghost update (every step, per neighbour)"), ("t_vote", "rebuild vote (MPI_LOR, every step)"),
                    ("t_rebuild", "rebuild: ghost exchange, migration, DMSwarm and history collectives (amortised)"),
                    ("t_build", "rebuild: new cuts, 2 allreduces per tree level (amortised)"), ("t_monitor", "monitor rows (amortised)")):
        w(f"| {name} | {a[k]*1e6:.2f} | {b[k]*1e6:.2f} |")
    w(f"| compute, for comparison | {a['t_compute']*1e6:.2f} | {b['t_compute']*1e6:.2f} |")
    w("")
    w("### The box model against the bisection of the real bed (strong, ghosts per rank)\n")
    w("| P | box model: max | real bed: mean | real bed: max | neighbours, box | neighbours, real bed (max) |")
    w("|---|---|---|---|---|---|")
    bm = {q["P"]: q for q in series("strong", "box", "measured")}
    gm = {q["P"]: q for q in series("strong", "grains", "measured")}
    for P in sorted(gm):
        if P == 1:
            continue
        w(f"| {P} | {bm[P]['ghosts_max']:.0f} | {gm[P]['ghosts_mean']:.0f} | {gm[P]['ghosts_max']:.0f} | {bm[P]['neighbours_max']:.0f} | {gm[P]['neighbours_max']:.0f} |")
    w("")
    open(os.path.join(args.out, "results.md"), "w").write("\n".join(L) + "\n")


if __name__ == "__main__":
    main()
