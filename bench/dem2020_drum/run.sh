#!/usr/bin/env bash
# The DEM2020 drum benchmark (outside ctest; shared/bench/dem2020-drum/README.md): the case
# cases/dem2020_drum.opts from the benchmark's settled bed, at our step (2.5e-6 s, 1/10 of the
# stiffest collision) and at half of it, each to 5 s; then the benchmark's measure, the grains
# of each species in zone 1 (x > 0, y > 0) and zone 2 (x < 0, y < 0) every 0.1 s, from the
# snapshots (tumbler-analyze -analysis_zones "q1;q3"), and the largest difference between the
# two steps. Resumable: each run continues from its last checkpoint (written every 0.1 s), so
# the study may span sittings; repeat the command.
#   bash bench/dem2020_drum/run.sh RUN_DIR [BED_CSV]      RANKS=2 (default), STEPS="2.5e-6 1.25e-6"
#   COLLECT_ONLY=1 bash bench/dem2020_drum/run.sh RUN_DIR  the tables of what the runs have so far
#   T_END=1.0 ...   stop this sitting's runs at that time (resumable later without it)
# Writes bench/dem2020_drum/zones_dt*.csv, bed_motion_dt*.csv (bed_motion.py: the bed's
# centre-of-mass angle, the small grains' and the slip at the wall), compare.md and zones.png.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
run_dir=$(realpath -m "${1:?give a run folder (large: snapshots and checkpoints)}")
bed=$(realpath "${2:-$root/../shared/bench/dem2020-drum/bed.csv}")
ranks=${RANKS:-2}
steps=${STEPS:-2.5e-6 1.25e-6}
bin=${EXE_DIR:-$root/build}
mkdir -p "$run_dir"
if [ -n "${COLLECT_ONLY:-}" ]; then steps_run=""; else steps_run=$steps; fi
# a copy of the executables (the checkout may be rebuilt while this runs)
[ -z "${COLLECT_ONLY:-}" ] || [ ! -x "$run_dir/tumbler" ] && for f in tumbler tumbler-analyze libtumbler.so; do cp "$bin/$f" "$run_dir/$f.new" && mv -f "$run_dir/$f.new" "$run_dir/$f"; done
export LD_LIBRARY_PATH=$run_dir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
MPI="mpiexec --allow-run-as-root -n $ranks"
for dt in $steps_run; do
  d=$run_dir/dt$dt
  mkdir -p "$d"
  if [ -f "$d/done" ]; then echo "dt $dt: done"; continue; fi
  extra=()
  how="from the bed"
  [ -f "$d/out/checkpoint.h5" ] && extra=(-restart "$d/out/checkpoint.h5") && how="resumed from its checkpoint"
  [ -n "${T_END:-}" ] && extra+=(-t_end "$T_END") && how="$how, to t = $T_END s"
  echo "dt $dt: running on $ranks ranks ($how)"
  start=$(date +%s)
  (cd "$d" && $MPI "$run_dir/tumbler" -options_file "$root/cases/dem2020_drum.opts" -particles_init "$bed" -dem_dt "$dt" -output_dir out "${extra[@]}" >> run.log 2>&1)
  echo $(( $(date +%s) - start )) >> "$d/wall_seconds"
  [ -n "${T_END:-}" ] || touch "$d/done"
done
# the zone counts of every finished or partial run (of either step, whichever this sitting ran)
all_steps="2.5e-6 1.25e-6"
for dt in $all_steps; do
  d=$run_dir/dt$dt
  ls "$d"/out/particles_*.h5 > /dev/null 2>&1 || continue
  "$run_dir/tumbler-analyze" -drum_radius 0.1 -drum_length 0.06 -drum_rpm 19.098593171 -species_density 2500,2000 -analysis_zones "q1;q3" -analysis_zones_csv "$here/zones_dt$dt.csv" \
    -o "$d/analysis.json" "$d"/out/particles_*.h5 2> /dev/null
  /usr/bin/python3 -c "import h5py" 2> /dev/null || apt-get install -y -qq python3-h5py > /dev/null
  /usr/bin/python3 "$here/bed_motion.py" "$d/out" "$here/bed_motion_dt$dt.csv"
done
/usr/bin/python3 - "$here" $all_steps <<'PY'
import csv, json, os, sys
here, steps = sys.argv[1], sys.argv[2:]
tabs = {}
for dt in steps:
    p = os.path.join(here, f"zones_dt{dt}.csv")
    if os.path.exists(p):
        tabs[dt] = {round(float(r["time"]), 6): r for r in csv.DictReader(open(p))}
cols = ["q1_s0", "q1_s1", "q3_s0", "q3_s1"]
out = ["# DEM2020 drum: grains per zone (zone 1 = q1: x > 0, y > 0; zone 2 = q3: x < 0, y < 0)", "",
       "From `bash bench/dem2020_drum/run.sh RUN_DIR` (cases/dem2020_drum.opts, the benchmark's bed).",
       "s0 = M1 (2 mm), s1 = M2 (4 mm). The benchmark's t = 0: zone 1 empty, zone 2 15,047 M1 and 3,963 M2.", ""]
for dt, t in tabs.items():
    out.append(f"- dt {dt} s: {len(t)} snapshots, up to t = {max(t):.1f} s")
out.append("")
if len(tabs) >= 2:
    a, b = list(tabs)[:2]
    common = sorted(set(tabs[a]) & set(tabs[b]))
    out += [f"| t [s] | " + " | ".join(f"{c} dt {a}" for c in cols) + " | " + " | ".join(f"{c} dt {b}" for c in cols) + " |",
            "|" + "---|" * (1 + 2 * len(cols))]
    worst = {c: 0 for c in cols}
    for t in sorted(set(tabs[a]) | set(tabs[b])):
        ra, rb = tabs[a].get(t), tabs[b].get(t)
        if ra and rb:
            for c in cols:
                worst[c] = max(worst[c], abs(int(ra[c]) - int(rb[c])))
        out.append(f"| {t:.1f} | " + " | ".join(ra[c] if ra else "" for c in cols) + " | " + " | ".join(rb[c] if rb else "" for c in cols) + " |")
    # the difference against the size of the swing itself (the largest count of that column)
    span = {c: max(max(int(tabs[a][t][c]), int(tabs[b][t][c])) for t in common) for c in cols}
    out += ["", f"Largest difference between the two steps over their {len(common)} common times (t <= {max(common):.1f} s), "
            "and as a share of the largest count of that column: "
            + ", ".join(f"{c} {worst[c]} ({100.0 * worst[c] / max(span[c], 1):.1f} %)" for c in cols)]
    motion = {}
    for dt in (a, b):
        p = os.path.join(here, f"bed_motion_dt{dt}.csv")
        if os.path.exists(p):
            motion[dt] = {round(float(r["time"]), 6): r for r in csv.DictReader(open(p))}
    if len(motion) == 2:
        both = sorted(set(motion[a]) & set(motion[b]))
        for key, what in (("com_angle_deg", "the bed's centre-of-mass angle"), ("m1_angle_deg", "the small grains' centre angle")):
            d = max(abs(float(motion[a][t][key]) - float(motion[b][t][key])) for t in both)
            out.append(f"Largest difference of {what} between the steps: {d:.2f} degrees.")
elif tabs:
    dt, t = next(iter(tabs.items()))
    out += ["| t [s] | " + " | ".join(cols) + " |", "|" + "---|" * (1 + len(cols))]
    out += [f"| {k:.1f} | " + " | ".join(t[k][c] for c in cols) + " |" for k in sorted(t)]
open(os.path.join(here, "compare.md"), "w").write("\n".join(out) + "\n")
print("wrote", os.path.join(here, "compare.md"))
# the four counts against time, each step its own line style
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, ax = plt.subplots(figsize=(8, 4.5))
names = {"q1_s0": "zone 1, M1 (2 mm)", "q1_s1": "zone 1, M2 (4 mm)", "q3_s0": "zone 2, M1 (2 mm)", "q3_s1": "zone 2, M2 (4 mm)"}
colours = {"q1_s0": "tab:blue", "q1_s1": "tab:orange", "q3_s0": "tab:green", "q3_s1": "tab:red"}
for (dt, t), style in zip(tabs.items(), ["-", "--"]):
    ts = sorted(t)
    for c in cols:
        ax.plot(ts, [int(t[k][c]) for k in ts], style, color=colours[c], label=f"{names[c]}, dt {dt} s")
ax.set_xlabel("t [s]")
ax.set_ylabel("grains in the zone")
ax.set_title("DEM2020 drum (case 2): grains per zone")
ax.legend(fontsize=7, ncol=2)
fig.tight_layout()
fig.savefig(os.path.join(here, "zones.png"), dpi=120)
print("wrote", os.path.join(here, "zones.png"))
PY
