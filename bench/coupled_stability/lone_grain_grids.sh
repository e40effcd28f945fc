#!/usr/bin/env bash
# A lone settling grain on every grid size: does any section leave the liquid unstable?
# One 2 mm grain of 2500 kg/m3 at rest at (0.01, 0.03, 0.02) m in still water, drum at rest, Di Felice
# drag, 0.3 s (the issue-24 scene, where every 25 x 25 section went unstable). The cell is set so the
# section has N x N cells, N = 13..40, in three drums: R 75 mm x W 60 mm, R 65 mm x W 40 mm,
# R 87.5 mm x W 40 mm. Per run: the largest liquid kinetic energy against the grain's own at its
# terminal speed (0.5 m v_t^2: the bound of the issue), the largest continuity residual, and how the
# run ended. With OLD_EXE set, the same runs with that build beside them. Each executable runs with the
# libtumbler.so of its own folder (a frozen copy of a build keeps its own library).
# Writes lone_grain_grids.csv and lone_grain_grids.md beside this script; a run already in the CSV is not
# rerun (resumable; delete the CSV to start over). DRUMS="R,W R,W ..." and NS="13 14 ..." choose others;
# OLD_DRUMS limits the OLD_EXE runs (default: the first drum); REPORT_ONLY=1 writes the page from the CSV alone.
#   bash bench/coupled_stability/lone_grain_grids.sh [EXE]   (about an hour of one core; OLD_EXE adds half)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exe=${1:-$here/../../build/tumbler}
old=${OLD_EXE:-}
py=${PYTHON:-/usr/bin/python3}
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
printf 'id,species,radius,x,y,z,vx,vy,vz,wx,wy,wz\n0,0,0.001,0.01,0.03,0.02,0,0,0,0,0,0\n' > "$d/one.csv"
csv=$here/lone_grain_grids.csv
[ -f "$csv" ] || echo "build,R,W,N,cell,ended,t_end,ke_max,ke_grain,continuity_max" > "$csv"
drums=${DRUMS:-0.075,0.06 0.065,0.04 0.0875,0.04}
old_drums=${OLD_DRUMS:-${drums%% *}}
ns=${NS:-$(seq 13 40)}
one() { # build exe R W N
  local b=$1 x=$2 R=$3 W=$4 N=$5
  local cell out ended
  grep -q "^$b,$R,$W,$N," "$csv" && return 0
  cell=$("$py" -c "print(2 * $R / $N * (1 + 1e-9))")
  out=$d/${b}_${R}_${N}
  if LD_LIBRARY_PATH=$(dirname "$x")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH} "$x" -particles_init "$d/one.csv" -species_density 2500 -species_diameter 0.002 -species_count 1 -fluid navier_stokes -drag_type di_felice \
    -drum_radius "$R" -drum_length "$W" -drum_rpm 0 -settle_time 0 -t_end 0.3 -fluid_cell "$cell" -monitor_interval 0.01 \
    -output_snapshot_interval 0 -checkpoint_interval 0 -progress_interval 1e9 -output_dir "$out" > "$out.log" 2>&1; then ended=done
  elif grep -q "unstable run" "$out.log"; then ended=unstable; else ended=error; fi
  "$py" - "$out" "$b" "$R" "$W" "$N" "$cell" "$ended" >> "$csv" <<'PY'
import csv, json, math, sys
out, b, R, W, N, cell, ended = sys.argv[1:]
rows = list(csv.DictReader(open(f"{out}/timeseries.csv"))) if ended != "error" else []
vt = 0.2323  # Di Felice, 2 mm, 2500 kg/m3 in water (the start-up line's terminal velocity)
try:
    vt = json.load(open(f"{out}/summary.json"))["derived"]["coupling"]["terminal_velocity"][0]
except Exception:
    pass
keg = 0.5 * 2500 * math.pi * 0.002 ** 3 / 6 * vt * vt
ke = max((float(r["fluid_kinetic_energy"]) for r in rows), default=float("nan"))
cont = max((float(r["continuity_residual"]) for r in rows[1:]), default=float("nan"))
t = rows[-1]["t"] if rows else "nan"
print(f"{b},{R},{W},{N},{float(cell):.6g},{ended},{t},{ke:.4g},{keg:.4g},{cont:.4g}")
PY
}
[ -n "${REPORT_ONLY:-}" ] && drums=""   # REPORT_ONLY=1: only the page, from the CSV as it is
for drum in $drums; do
  R=${drum%,*} W=${drum#*,}
  for N in $ns; do
    one new "$exe" "$R" "$W" "$N"
    if [ -n "$old" ] && [[ " $old_drums " == *" $drum "* ]]; then one old "$old" "$R" "$W" "$N"; fi
  done
done
"$py" - "$csv" "$here/lone_grain_grids.md" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
out = open(sys.argv[2], "w")
out.write("# A lone settling grain on every section size (bench/coupled_stability/lone_grain_grids.sh)\n\n")
out.write("One 2 mm grain of 2500 kg/m3 settling from rest in still water, Di Felice drag, 0.3 s; N x N cells in the section.\n")
out.write("Bound: the liquid's kinetic energy below the grain's own at its terminal speed. Regenerate with the script.\n\n")
builds = sorted({r["build"] for r in rows})
for b in builds:
    sel = [r for r in rows if r["build"] == b]
    bad = [r for r in sel if r["ended"] != "done" or not float(r["ke_max"]) < float(r["ke_grain"])]
    out.write(f"## build `{b}`: {len(sel) - len(bad)} of {len(sel)} runs within the bound\n\n")
    out.write("| R [m] | W [m] | N | cell [m] | ended | t reached [s] | liquid KE max [J] | grain KE at v_t [J] | continuity residual max [1/s] |\n|---|---|---|---|---|---|---|---|---|\n")
    for r in sel:
        out.write(f"| {r['R']} | {r['W']} | {r['N']} | {r['cell']} | {r['ended']} | {r['t_end']} | {r['ke_max']} | {r['ke_grain']} | {r['continuity_max']} |\n")
    out.write("\n")
PY
echo "wrote $csv and $here/lone_grain_grids.md"
