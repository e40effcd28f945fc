#!/usr/bin/env bash
# The paper's three water experiments at paper scale (outside ctest; hours of work): POM-glass,
# steel-glass, POM-steel in water and the dry steel-POM drum, at 5 and 30 rpm, each for
# REVS revolutions from the same start (the shared bed, shared/bench/lammps-drum/bed.csv: 28,548
# grains after 2 s at 5 rpm; the fluid starts at rest). Resumable: a finished run (summary.json)
# (here or in runs/) is skipped, an interrupted one continues from its checkpoint (written every 2 s simulated),
# so the study can span several sittings. Runs JOBS at a time, one rank each.
#   bash bench/submerged_paper/run.sh [REVS] [JOBS]        # runs, then plots
#   bash bench/submerged_paper/run.sh plot                 # plots what has finished
# Runs live in $STUDY_DIR (default: build/study-submerged-paper); the time series and summaries
# are copied to runs/ beside this script, the figure is mixing.png, the table results.md.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
exe=${TUMBLER_EXE:-$root/build/tumbler}
bed=${BED_CSV:-$root/../shared/bench/lammps-drum/bed.csv}
study=${STUDY_DIR:-$root/build/study-submerged-paper}
mode=${1:-2}
jobs=${2:-2}
py=python3
$py -c "import matplotlib" 2>/dev/null || py=/usr/bin/python3
cases=("water_pom_steel:paper_water_pom_steel" "water_steel_glass:paper_water_steel_glass" "water_pom_glass:paper_water_pom_glass" "dry_steel_pom:paper_dry_steel_pom")
one() { # name case rpm revs
  local name=$1 case=$2 rpm=$3 revs=$4 d=$study/$1_rpm$3
  [ -e "$d/summary.json" ] && return 0
  [ -e "$here/runs/$1_rpm$3.json" ] && return 0   # finished in an earlier sitting, results committed
  mkdir -p "$d"
  local t_end
  t_end=$(python3 -c "print($revs * 60.0 / $rpm)")
  local o=(-options_file "$root/cases/$case.opts" -particles_init "$bed" -settle_time 0 -drum_rpm "$rpm" -t_end "$t_end"
           -monitor_interval 0.05 -output_snapshot_interval 0 -checkpoint_interval 2 -output_dir "$d" -progress_interval 120)
  # the bed lists steel (7803) as species 0 and POM (1382) as 1; a case's own densities replace them
  if [ -e "$d/checkpoint.h5" ]; then
    "$exe" "${o[@]}" -restart "$d/checkpoint.h5" >> "$d/log.txt" 2>&1
  else
    "$exe" "${o[@]}" > "$d/log.txt" 2>&1
  fi
  mkdir -p "$here/runs"
  cp "$d/timeseries.csv" "$here/runs/$1_rpm$3.csv"
  sed "s|$root/||g" "$d/summary.json" > "$here/runs/$1_rpm$3.json"   # no machine path in the committed copy
}
if [ "$mode" != plot ]; then
  [ -x "$exe" ] || { echo "build tumbler first ($exe)" >&2; exit 2; }
  n=0
  for rpm in 30 5; do
    for c in "${cases[@]}"; do
      one "${c%%:*}" "${c#*:}" "$rpm" "$mode" &
      n=$((n+1))
      if (( n % jobs == 0 )); then wait; fi
    done
  done
  wait
fi
# partial time series of unfinished runs are plotted too (marked), from their run folders
mkdir -p "$here/runs"
for d in "$study"/*_rpm*; do
  [ -e "$d/timeseries.csv" ] || continue
  b=$(basename "$d")
  [ -e "$here/runs/$b.json" ] || cp "$d/timeseries.csv" "$here/runs/$b.partial.csv"
done
$py - "$here" <<'PY'
import csv, glob, json, os, sys
here = sys.argv[1]
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
names = {"dry_steel_pom": "dry steel-POM", "water_pom_glass": "water POM-glass", "water_steel_glass": "water steel-glass", "water_pom_steel": "water POM-steel"}
fig, ax = plt.subplots(2, 3, figsize=(15, 8), sharex="col")
rows = []
for col, rpm in enumerate((5, 30)):
    for name, label in names.items():
        done = os.path.join(here, "runs", f"{name}_rpm{rpm}.csv")
        part = os.path.join(here, "runs", f"{name}_rpm{rpm}.partial.csv")
        path = done if os.path.exists(done) else part if os.path.exists(part) else None
        if not path: continue
        ts = [r for r in csv.DictReader(open(path)) if float(r["t"]) >= 0]
        if not ts: continue
        rev = [float(r["revolutions"]) for r in ts]
        tag = "" if path == done else " (running)"
        ax[0][col].plot(rev, [float(r["lacey_3d"]) for r in ts], label=label + tag)
        ax[1][col].plot(rev, [float(r["lacey_visible"]) for r in ts], label=label + tag)
        ax[0][2].plot(rev, [float(r["z_hh"]) for r in ts], label=f"{label}, {rpm} rpm{tag}")
        last = ts[-1]
        js = os.path.join(here, "runs", f"{name}_rpm{rpm}.json")
        info = json.load(open(js)) if path == done and os.path.exists(js) else {}
        ranks = info.get("inputs", {}).get("mpi_ranks", "")
        wall = info.get("timing", {}).get("total_seconds")
        rows.append((label, rpm, rev[-1], float(last["lacey_3d"]), float(last["lacey_visible"]), float(last["z_hh"]), float(last["z_ll"]), float(last["z_hl"]), path == done,
                     ranks, "" if wall is None else f"{wall / 60:.0f}"))
    ax[0][col].set_title(f"{rpm} rpm: Lacey M (3-D)")
    ax[1][col].set_title(f"{rpm} rpm: Lacey M (visible layer)")
    ax[1][col].set_xlabel("revolutions")
    for a in (ax[0][col], ax[1][col]):
        a.axhline(0.29, ls=":", c="grey")
        a.set_ylim(0, 1.05)
        a.legend(fontsize=8)
ax[0][2].set_title("z_hh (heavy-heavy contact ratio)")
ax[0][2].legend(fontsize=7)
ax[1][2].axis("off")
fig.tight_layout()
fig.savefig(os.path.join(here, "mixing.png"), dpi=90)
with open(os.path.join(here, "results.md"), "w") as f:
    f.write("# The paper's water experiments at paper scale\n\n")
    f.write("Produced by `bash bench/submerged_paper/run.sh` (see its header): R = 75 mm, W = 30 mm, 14,274 + 14,274 grains of 2 mm\n"
            "from the shared bed (28,548 grains after 2 s at 5 rpm, dry), water 1000 kg/m3 and 1 mPa s at rest at t = 0, CFD cell 4 mm,\n"
            "CFD step 1e-3 s, DEM step 5e-5 s, gidaspow_cfdem; the cases' options (cases/paper_*.opts) with -drum_rpm as listed.\n"
            "The dotted line in mixing.png is the paper's segregated bound M = 0.29. Ranks and wall time are those of the run's\n"
            "last sitting (a run continued from a checkpoint on another rank count reports that one); runs shared the machine's\n"
            "two cores with each other, so their wall times are not benchmarks (bench/coupled_drum is).\n\n")
    f.write("| case | rpm | revolutions run | M_3d (last row) | M_visible | z_hh | z_ll | z_hl | finished | ranks | wall [min] |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        f.write(f"| {r[0]} | {r[1]} | {r[2]:.2f} | {r[3]:.3f} | {r[4]:.3f} | {r[5]:.3f} | {r[6]:.3f} | {r[7]:.3f} | {'yes' if r[8] else 'no'} | {r[9]} | {r[10]} |\n")
print(open(os.path.join(here, "results.md")).read())
PY
