"""Checks of the soak (bench/soak/run.sh) and its results.md.

    compare.py RUN_DIR NICENESS NPROC TUMBLER_SHA BED_SHA

Run A is uninterrupted, run B was killed and restarted from its checkpoints. Checks: the final
particle CSVs are identical byte for byte; B's time series equals A's less the wall-clock column,
with no time twice (no row lost or doubled by the restarts); every snapshot of both opens and
B's equal A's bit for bit (arrays sorted by grain id); no temporary file left behind; the last
checkpoint opens with h5py at t_end and a 2-rank restart from it ends on A's final state; B was
killed as often as planned and each restart came from a checkpoint. Writes RUN_DIR/results.md;
exits 1 if a check fails. No absolute path goes into results.md.
"""
import csv
import datetime
import glob
import json
import os
import sys

import h5py
import numpy as np

run, niceness, nproc, exe_sha, bed_sha = sys.argv[1:6]
niceness, nproc = int(niceness), int(nproc)
P = json.load(open(f"{run}/params.json"))
checks = []  # (name, ok, detail)


def check(name, ok, detail=""):
    checks.append((name, bool(ok), detail))


def hms(s):
    s = int(round(s))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


def first_difference(fa, fb):
    """First differing row and column of two CSV files, and how many rows differ."""
    la, lb = open(fa).read().splitlines(), open(fb).read().splitlines()
    head = la[0].split(",")
    if lb[0] != la[0]:
        return f"the headers differ: {la[0]!r} / {lb[0]!r}"
    if len(la) != len(lb):
        return f"{len(la) - 1} rows in A, {len(lb) - 1} in B"
    rows = [i for i, (x, y) in enumerate(zip(la, lb)) if x != y]
    i = rows[0]
    va, vb = la[i].split(","), lb[i].split(",")
    j = next(k for k in range(len(va)) if va[k] != vb[k])
    out = f"{len(rows)} of {len(la) - 1} rows differ; the first is line {i + 1} (row {i}), column {j + 1} '{head[j]}': A {va[j]}, B {vb[j]}"
    try:
        a = np.array([[float(v) for v in l.split(",")] for l in la[1:]])
        b = np.array([[float(v) for v in l.split(",")] for l in lb[1:]])
        d = np.abs(a - b).max(axis=0)
        out += "; largest |A - B| per column: " + ", ".join(f"{h} {x:.3g}" for h, x in zip(head, d) if x > 0)
    except ValueError:
        pass
    return out


# ---- the runs
a_done, b_done = os.path.exists(f"{run}/a.done"), os.path.exists(f"{run}/b.done")
check("run A ended normally", a_done, "see a.log" if not a_done else "")
check("run B ended normally after its restarts", b_done, "see b_attempts.csv" if not b_done else "")
a0, a1, arc = open(f"{run}/a.times").read().split() if os.path.exists(f"{run}/a.times") else (0, 0, "-")
wall_a = float(a1) - float(a0)
att = list(csv.DictReader(open(f"{run}/b_attempts.csv"))) if os.path.exists(f"{run}/b_attempts.csv") else []
b_start = float(att[0]["start"]) if att else 0.0
b_end = float(att[-1]["end"]) if att else 0.0
b_busy = sum(float(r["end"]) - float(r["start"]) for r in att)
kills = [(i, r) for i, r in enumerate(att) if r["end_kind"] == "kill"]
interrupts = [r for r in att if r["end_kind"] == "script"]
check(f"B killed {P['kills']} times", len(kills) == P["kills"], f"{len(kills)} kills")
for i, r in kills + [(i, r) for i, r in enumerate(att) if r["end_kind"] == "script"]:
    nxt = att[i + 1] if i + 1 < len(att) else None
    ok = nxt is not None and 0 < float(nxt["restart_from_t"]) <= float(r["t_at_end"] or "nan")
    check(f"attempt {r['attempt']}: the next attempt restarted from a checkpoint at or before the kill", ok,
          f"restarted from t = {nxt['restart_from_t'] if nxt else '-'} s, killed at t = {r['t_at_end']} s")

# ---- final states
fa, fb = f"{run}/a.csv", f"{run}/b.csv"
if os.path.exists(fa) and os.path.exists(fb):
    same = open(fa, "rb").read() == open(fb, "rb").read()
    check("final particle CSVs identical byte for byte", same, "" if same else first_difference(fa, fb))
    n_grains = sum(1 for _ in open(fa)) - 1
else:
    check("final particle CSVs identical byte for byte", False, "a final CSV is missing")
    n_grains = 0

# ---- time series
def series(path):
    rows = list(csv.reader(open(path)))
    head = rows[0]
    keep = [k for k, h in enumerate(head) if h != "wall_seconds"]
    return [head[k] for k in keep], [[r[k] for k in keep] for r in rows[1:]]

ta, tb = f"{run}/a/timeseries.csv", f"{run}/b/timeseries.csv"
if os.path.exists(ta) and os.path.exists(tb):
    ha, ra = series(ta)
    hb, rb = series(tb)
    times_b = [float(r[0]) for r in rb]
    dup = [t for k, t in enumerate(times_b[1:]) if t <= times_b[k]]
    check("B's time series: times strictly increasing (no row twice)", not dup, f"{len(dup)} times not increasing, first {dup[:1]}")
    sa, sb = {r[0] for r in ra}, {r[0] for r in rb}
    missing, extra = sorted(sa - sb, key=float), sorted(sb - sa, key=float)
    check("B's time series: no row missing or extra against A", not missing and not extra,
          f"missing {missing[:3]}{'...' if len(missing) > 3 else ''}, extra {extra[:3]}")
    diff = next((k for k, (x, y) in enumerate(zip(ra, rb)) if x != y), None)
    det = ""
    if diff is not None:
        j = next(c for c in range(len(ra[diff])) if ra[diff][c] != rb[diff][c])
        det = f"first at t = {ra[diff][0]}, column '{ha[j]}': A {ra[diff][j]}, B {rb[diff][j]}"
    check("B's time series equals A's (less wall_seconds)", ha == hb and len(ra) == len(rb) and diff is None, det)
    ts_rows = len(ra)
else:
    check("time series present", False, "a timeseries.csv is missing")
    ts_rows = 0

# ---- snapshots
sa_ = sorted(os.path.basename(p) for p in glob.glob(f"{run}/a/particles_*.h5"))
sb_ = sorted(os.path.basename(p) for p in glob.glob(f"{run}/b/particles_*.h5"))
check("the same snapshots in A and B", sa_ == sb_ and sa_, f"{len(sa_)} in A, {len(sb_)} in B")
bad, unequal = [], []
for name in sorted(set(sa_) & set(sb_)):
    try:
        with h5py.File(f"{run}/a/{name}", "r") as ha_, h5py.File(f"{run}/b/{name}", "r") as hb_:
            oa, ob = np.argsort(ha_["id"][()], kind="stable"), np.argsort(hb_["id"][()], kind="stable")
            same = set(ha_.keys()) == set(hb_.keys()) and all(
                np.array_equal(ha_[k][()][oa].view(np.uint8), hb_[k][()][ob].view(np.uint8)) for k in ha_.keys()
            ) and ha_.attrs["time"] == hb_.attrs["time"] and ha_.attrs["step"] == hb_.attrs["step"]
            if not same:
                unequal.append(name)
    except (OSError, KeyError) as e:
        bad.append(f"{name}: {e}")
check("every snapshot opens", not bad, "; ".join(bad[:3]))
check("B's snapshots equal A's bit for bit (sorted by grain id)", not unequal, f"differ: {unequal[:5]}")
left = [p for d in ("a", "b") for p in glob.glob(f"{run}/{d}/.*")]
check("no temporary file left behind", not left, ", ".join(os.path.relpath(p, run) for p in left))
if os.path.exists(f"{run}/analyze.rc"):
    rc = open(f"{run}/analyze.rc").read().strip()
    check("tumbler-analyze reads B's whole snapshot series", rc == "0", f"status {rc}, see analyze.log")

# ---- the last checkpoint
try:
    with h5py.File(f"{run}/b/checkpoint.h5", "r") as h:
        t_ck = float(h["attributes"].attrs["run_time"])
        n_ck = h["arrays"]["dem_id"].shape[0]
    check("B's last checkpoint opens (h5py), at t_end, with every grain", abs(t_ck - P["t_end"]) < 1e-9 and n_ck == n_grains,
          f"t = {t_ck} s, {n_ck} grains")
except (OSError, KeyError) as e:
    check("B's last checkpoint opens (h5py)", False, str(e))
fc = f"{run}/c.csv"
check("a 2-rank restart from B's last checkpoint ends on A's final state byte for byte",
      os.path.exists(fc) and os.path.exists(fa) and open(fc, "rb").read() == open(fa, "rb").read(), "see c.log")

# ---- results.md
ok = all(c[1] for c in checks)
load = [float(l.split(",")[1]) for l in open(f"{run}/load.csv")] if os.path.exists(f"{run}/load.csv") else []
inv = open(f"{run}/invocations.txt").read().splitlines() if os.path.exists(f"{run}/invocations.txt") else []
redone = open(f"{run}/a.redone").read().splitlines() if os.path.exists(f"{run}/a.redone") else []
env = []
if os.environ.get("TUMBLER"):
    env.append("TUMBLER=<a frozen copy of build/tumbler and its libtumbler.so>")
for k in ("SOAK_WALL", "CKPT_WALL", "CONCURRENT", "KILLS", "SEED", "PROBE_T"):
    if os.environ.get(k):
        env.append(f"{k}={os.environ[k]}")
command = " ".join(env + ([f"nice -n {niceness}"] if niceness else []) + ["bash bench/soak/run.sh RUN_DIR"])
day = datetime.datetime.fromtimestamp(b_start or float(a0) or 0, datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
L = []
w = L.append
w("# Soak: the paper drum on 2 ranks, killed twice and restarted, against the uninterrupted run\n")
w(f"Produced by `{command}` (bench/soak/run.sh and compare.py), started {day}; "
  f"this file written {datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}. "
  f"tumbler binary sha256 {exe_sha}..., bed CSV sha256 {bed_sha}...\n")
w(f"**Verdict: {'PASS' if ok else 'FAIL'}**: " + (
    f"after {len(kills)} SIGKILLs of the whole 2-rank job and restarts from its last checkpoint, run B ends on run A's final state "
    f"bit for bit ({n_grains} grains, byte-identical particle CSV); its time series ({ts_rows} rows) has no row lost or twice; "
    f"all {len(sb_)} snapshots open and equal A's; the last checkpoint opens and restarts to the same state."
    if ok else "see the failed checks below."))
w("\n## Scene and choices\n")
w(f"Paper drum of bench/dem_drum/paper_drum.opts ({P['grains']} grains, R = 75 mm, W = 30 mm, 5 rpm, dt = {P['dem_dt']} s) "
  f"from shared/bench/lammps-drum/bed.csv, 2 ranks each run, time series every 0.05 s and snapshots every 0.5 s "
  f"(tumbler's defaults).\n")
w(f"- Probe: {P['probe_t']} s simulated on 2 ranks alone (load average {P['probe_load1']:.2f} at its start, niceness "
  f"{P['probe_niceness']}): {P['probe_steps_per_s']:.0f} steps/s = {P['probe_sim_per_wall']:.4f} simulated s per wall s.")
w(f"- Target: {P['soak_wall']:.0f} s of wall per run with {'A and B at the same time (the probe rate halved)' if P['share'] == 2 else 'A then B'}: "
  f"**t_end = {P['t_end']} s** ({P['t_end'] / 12:.2f} revolutions at 5 rpm).")
w(f"- Checkpoints every {P['checkpoint_interval']} s simulated (target {P['ckpt_wall']:.0f} s of wall), "
  f"{int(round(P['t_end'] / P['checkpoint_interval']))} in a run.")
w(f"- Kills (seed {P['seed']}): once B's time series passes t = {', '.join(map(str, P['kill_at_t']))} s, after a further "
  f"{', '.join(map(str, P['kill_jitter_s']))} s of wall, SIGKILL to the launcher's process group and every process of its session "
  f"(both ranks); then a 2-rank restart with `-restart checkpoint.h5`.\n")
w("## Runs\n")
w("| run | wall time | notes |\n|---|---|---|")
w(f"| A, uninterrupted | {hms(wall_a)} | status {arc}{'; restarted from scratch ' + str(len(redone)) + ' time(s) after interruptions of the script' if redone else ''} |")
w(f"| B, killed and restarted | {hms(b_end - b_start)} from its first start to its end ({hms(b_busy)} running) | {len(att)} attempts |")
w("\n| B attempt | started (wall s after B's start) | restarted from checkpoint at t [s] | ended | at t [s] (last time-series row) | ended (wall s after B's start) |\n|---|---|---|---|---|---|")
for r in att:
    st = float(r["start"]) - b_start
    en = float(r["end"]) - b_start
    kind = {"kill": "SIGKILL", "done": "t_end reached", "script": "script interrupted", "fail": "error"}.get(r["end_kind"], r["end_kind"])
    w(f"| {r['attempt']} | {st:.0f} | {r['restart_from_t'] if float(r['restart_from_t']) > 0 else '0 (fresh start)'} | {kind} | {r['t_at_end']} | {en:.0f} |")
if kills:
    w("\nKill moments: " + "; ".join(
        f"kill {k + 1} at {float(r['end']) - b_start:.0f} s of wall after B's start, at t = {r['t_at_end']} s, "
        f"restarted from the checkpoint at t = {att[i + 1]['restart_from_t'] if i + 1 < len(att) else '-'} s"
        for k, (i, r) in enumerate(kills)) + ".")
w("\n## Machine\n")
w(f"{nproc} cores. The runs were niced (niceness {niceness}) and shared the machine: "
  + ("A and B ran at the same time (4 ranks on these cores) " if P["share"] == 2 else "")
  + "alongside whatever else ran"
  + (f"; the load average, sampled each minute during B, was {np.mean(load):.2f} on average, {min(load):.2f} to {max(load):.2f} "
     f"({4 if P['share'] == 2 else 2} = the soak's ranks alone)" if load else "")
  + ". Their wall times are therefore longer than on a quiet machine and are no performance figure."
  + (" " + os.environ["SOAK_NOTE"] if os.environ.get("SOAK_NOTE") else ""))
if len(inv) > 1:
    w(f"\nThe script was started {len(inv)} times on this run folder (resumed): " + "; ".join(inv) + ".")
w("\n## Checks\n")
w("| check | result | detail |\n|---|---|---|")
for name, good, det in checks:
    w(f"| {name} | {'pass' if good else '**FAIL**'} | {det.replace('|', '/')} |")
w("")
text = "\n".join(L)
assert run not in text, "an absolute path in results.md"
open(f"{run}/results.md", "w").write(text)
print(text)
sys.exit(0 if ok else 1)
