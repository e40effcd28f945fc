#!/usr/bin/env bash
# 1 vs 2 ranks, submerged: the demo submerged drum (cases/demo_submerged_drum.opts: 733 steel + 733
# POM grains in water, R = 30 mm, W = 10 mm, 20 rpm) for 0.01 s of settling and 0.01 s of rotation
# (400 DEM steps, 20 CFD steps) gives the same grains and the same time series on 1 and on 2 ranks.
#
# Why not bit for bit: on 2 ranks the DEM's contact sums run in another order (tests/dem/test_ranks.cpp),
# the coupling adds each rank's deposits to the fluid DMDA in another order, and the momentum and
# pressure KSPs (rtol 1e-10) converge to another iterate with the preconditioner built on 2 ranks.
# So the two runs differ by round-off and solver tolerance from the first step on, and the difference
# then grows with the chaotic dynamics of the falling grains and the forming bed, fast: the fluid
# carries a perturbation to every grain within one CFD step. Measured (max over grains, 1 vs 2 ranks /
# ksp control / ulp control, see below): 200 steps 1.5e-13 / 1.5e-13 / 3.4e-16 m; 400 steps
# 7.6e-11 / 7.6e-11 / 2.7e-14 m; 800 steps 4.8e-7 / 1.1e-6 / 4.2e-10 m; 2000 steps 2.6e-3 / 2.6e-3 /
# 2.2e-3 m, when the runs are decorrelated (a grain's diameter is 2e-3 m) and a comparison means
# nothing. Hence 400 steps, and bounds as in tests/dem/test_ranks.cpp, by controls that measure what
# this scene does to such differences by itself over the same 400 steps:
#   ksp:  the 1-rank run with both fluid KSPs solved to rtol 1e-12 instead of 1e-10: the solver
#         tolerance's share, grown by the scene; the 1-vs-2-rank difference follows it closely;
#   ulp:  the 1-rank run from positions moved by one ulp: round-off alone, ~1e3 times smaller.
# The grains' positions and velocities must agree within 100 times the larger control (+ 1e-12;
# measured ratio 1.0), the time series' last rows within 1e3 times the larger control's relative
# difference (+ 1e-9; measured ratio up to 12, fluid_kinetic_energy), the solid-volume error within
# 1e-12 on both. A wrong ghost, migration, deposit window or scatter shows as a difference of a
# contact or drag force times dt^2 / m (>= 1e-9 m in one step), above the bound within a few steps.
# Args: tumbler-executable source-dir python3 mpiexec [mpiexec flags...]
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1 src=$2 py=$3; shift 3
mpi=("$@")
scratch
o=(-options_file "$src/cases/demo_submerged_drum.opts" -monitor_interval 0.001 -output_snapshot_interval 0 -progress_interval 1e9 -options_left 0)
# the inserted grains, once, so that every run starts from the same file
"$exe" "${o[@]}" -settle_time 0 -t_end 0 -output_dir "$d/i" -particles_final_csv "$d/init.csv" > "$d/i.log"
"$py" - "$d/init.csv" "$d/ulp.csv" <<'PY'
import csv, math, sys
rows = list(csv.reader(open(sys.argv[1])))
h = rows[0]
for r in rows[1:]:
    for c in ("x", "y", "z"):
        k = h.index(c)
        r[k] = repr(math.nextafter(float(r[k]), math.inf))
csv.writer(open(sys.argv[2], "w", newline=""), lineterminator="\n").writerows(rows)
PY
r=(-particles_init "$d/init.csv" -settle_time 0.01 -t_end 0.01)
"$exe" "${o[@]}" "${r[@]}" -output_dir "$d/one" -particles_final_csv "$d/one.csv" > "$d/one.log"
"${mpi[@]}" -n 2 "$exe" "${o[@]}" "${r[@]}" -output_dir "$d/two" -particles_final_csv "$d/two.csv" > "$d/two.log"
"$exe" "${o[@]}" -particles_init "$d/ulp.csv" -settle_time 0.01 -t_end 0.01 -output_dir "$d/ulp" -particles_final_csv "$d/ulp_final.csv" > "$d/ulp.log"
"$exe" "${o[@]}" "${r[@]}" -pressure_ksp_rtol 1e-12 -momentum_ksp_rtol 1e-12 -output_dir "$d/ksp" -particles_final_csv "$d/ksp.csv" > "$d/ksp.log"
"$py" - "$d" <<'PY'
import csv, sys
d = sys.argv[1]

def grains(path):
    rows = list(csv.DictReader(open(path)))
    return {int(r["id"]): [float(r[c]) for c in ("x", "y", "z", "vx", "vy", "vz")] for r in rows}

def last_row(path):
    rows = list(csv.DictReader(open(path)))
    return rows[-1], len(rows)

def gdiff(a, b):
    if set(a) != set(b):
        return None
    dx = max(abs(a[k][c] - b[k][c]) for k in a for c in range(3))
    dv = max(abs(a[k][c] - b[k][c]) for k in a for c in range(3, 6))
    return dx, dv

# columns compared: the physics, not the clock, the step count or the solvers' iteration counts
cols = ["t", "revolutions", "lacey_3d", "lacey_visible", "z_hh", "z_ll", "z_hl", "kinetic_energy", "max_overlap_ratio",
        "fluid_kinetic_energy", "eps_min", "max_grain_reynolds"]

def tdiff(a, b):
    out = {}
    for c in cols:
        x, y = float(a[c]), float(b[c])
        s = max(abs(x), abs(y))
        out[c] = abs(x - y) / s if s > 0 else 0.0
    return out

one, two, ulp, ksp = (grains(f"{d}/{n}.csv") for n in ("one", "two", "ulp_final", "ksp"))
fails = []
if len(one) != 1466 or set(one) != set(two):
    fails.append(f"grains: {len(one)} on 1 rank, {len(two)} on 2 ranks, or not the same ids")
else:
    g2, gu, gk = gdiff(one, two), gdiff(one, ulp), gdiff(one, ksp)
    print(f"grains after 400 DEM steps (max over {len(one)} grains):")
    for name, g in (("1 vs 2 ranks", g2), ("control ulp ", gu), ("control ksp ", gk)):
        print(f"  {name}: |dx| = {g[0]:.3e} m, |dv| = {g[1]:.3e} m/s")
    for k, unit in ((0, "m"), (1, "m/s")):
        lim = 100 * max(gu[k], gk[k]) + 1e-12
        if g2[k] > lim:
            fails.append(f"grains: 1 vs 2 ranks {g2[k]:.3e} {unit} beyond {lim:.3e} {unit} (100 x the larger control)")
r1, n1 = last_row(f"{d}/one/timeseries.csv")
r2, n2 = last_row(f"{d}/two/timeseries.csv")
ru, _ = last_row(f"{d}/ulp/timeseries.csv")
rk, _ = last_row(f"{d}/ksp/timeseries.csv")
if n1 != n2:
    fails.append(f"time series: {n1} rows on 1 rank, {n2} on 2 ranks")
t2, tu, tk = tdiff(r1, r2), tdiff(r1, ru), tdiff(r1, rk)
print(f"time series, last row (t = {float(r1['t']):g} s), relative differences: 1 vs 2 ranks / control ulp / control ksp")
for c in cols:
    lim = 1e3 * max(tu[c], tk[c]) + 1e-9
    flag = "" if t2[c] <= lim else "   <-- beyond " + f"{lim:.3e}"
    print(f"  {c:22s} {t2[c]:.3e} / {tu[c]:.3e} / {tk[c]:.3e}   (1 rank: {float(r1[c]):.10g}){flag}")
    if t2[c] > lim:
        fails.append(f"time series: {c} differs by {t2[c]:.3e} (relative), beyond {lim:.3e}")
# the solid volume deposited equals the grains' volume to round-off on both (its error is round-off noise)
for name, row in (("1 rank", r1), ("2 ranks", r2)):
    e = float(row["solid_volume_error"])
    print(f"  solid_volume_error on {name}: {e:.3e}")
    if abs(e) > 1e-12:
        fails.append(f"time series: solid_volume_error {e:.3e} on {name}, beyond 1e-12")
for f in fails:
    print("FAIL:", f)
print(f"{0 if fails else 1} passed, {1 if fails else 0} failed: submerged run on 1 vs 2 ranks")
sys.exit(1 if fails else 0)
PY
