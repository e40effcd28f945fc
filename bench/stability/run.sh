#!/usr/bin/env bash
# Stability map of the dry paper drum (outside ctest; issue 10): the DEM step against Young's
# modulus and the rotation rate, from the shared bed (shared/bench/lammps-drum/bed.csv, the
# scene of bench/dem_drum/paper_drum.opts) relaxed at each modulus first
# (bench/dem_drum/relax_bed.sh). Each point is one 1-rank run with the start-up step
# check switched off (-dem_min_steps_per_collision 0.01) so that steps it would refuse are
# measured too; the step is a fraction of the check's collision time t_c(E) (the stiffest
# pair at the check's impact speed, read from the solver's own summary):
#   dt = t_c(E) / n_c,  n_c in NC (steps per collision; the check asks n_c >= 3.5).
# A point runs T seconds (5 rpm: 0.5 s from the flowing bed; 30 and 60 rpm: 0.75 s, the drum
# starting at the new rate, long enough for the bed to climb and avalanche; see README.md
# here) with a time-series row every 0.01 s, where the solver's guards (an overlap past
# -dem_max_overlap 0.2, a grain outside the drum or not finite) stop it.
# Beside the map, the start from the bed as it is (settled at 5 MPa) at the stiffer moduli
# (POP_E, POP_NC, POP_RPM: 5 and 30 rpm, 0.05 s): the overlaps of a softer bed released at once.
# analyse.py then classifies each point against the finest step of its (E, rpm) column.
#   bash bench/stability/run.sh RUN_DIR     JOBS=2 (runs at once), E, RPM, NC lists
# Resumable: a finished point (RUN_DIR/<point>/status) is not rerun. Writes
# bench/stability/points.csv, map.png and results.md.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
run_dir=$(realpath -m "${1:?give a run folder}")
bed=$(realpath "${BED:-$root/../shared/bench/lammps-drum/bed.csv}")
jobs=${JOBS:-2}
E_list=${E:-1e6 5e6 20e6 50e6}
rpm_list=${RPM:-5 30 60}
nc_list=${NC:-0.75 1 1.5 2 2.5 3.5 5}
pop_E=${POP_E:-20e6 50e6}
pop_nc=${POP_NC:-3.5 5 7 10}
pop_rpm=${POP_RPM:-5 30}
bin=${EXE_DIR:-$root/build}
opts=$root/bench/dem_drum/paper_drum.opts
mkdir -p "$run_dir"
# a copy of the executable (the checkout may be rebuilt while this runs)
[ -x "$run_dir/tumbler" ] || for f in tumbler libtumbler.so; do cp "$bin/$f" "$run_dir/$f.new" && mv -f "$run_dir/$f.new" "$run_dir/$f"; done
export LD_LIBRARY_PATH=$run_dir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}

# per modulus: the bed relaxed at E and t_c(E) (the check's own numbers, from a one-step run)
declare -A TC
for E in $E_list $pop_E; do
  bash "$root/bench/dem_drum/relax_bed.sh" "$run_dir/tumbler" "$E" "$run_dir/bed_$E" "$bed"
  TC[$E]=$(python3 -c "import json;print(json.load(open('$run_dir/bed_$E/tc.json'))['derived']['collision_time'])")
done

# the points, dearest first (so that the last to start are short); the list keeps the points
# of earlier sittings with other lists (E, RPM, NC), so that analyse.py sees them all
list=$run_dir/points.txt
new=$run_dir/points.new
: > "$new"
for E in $E_list; do for rpm in $rpm_list; do for nc in $nc_list; do
  T=0.75; [ "$rpm" = 5 ] && T=0.5
  dt=$(python3 -c "print('%.6g' % (${TC[$E]} / $nc))")
  cost=$(python3 -c "print(int($T / $dt))")
  echo "$cost E${E}_rpm${rpm}_nc${nc} $E $rpm $nc $dt $T $run_dir/bed_$E/bed.csv" >> "$new"
done; done; done
for E in $pop_E; do for rpm in $pop_rpm; do for nc in $pop_nc; do
  dt=$(python3 -c "print('%.6g' % (${TC[$E]} / $nc))")
  echo "$(python3 -c "print(int(0.05 / $dt))") P${E}_rpm${rpm}_nc${nc} $E $rpm $nc $dt 0.05 $bed" >> "$new"
done; done; done
touch "$list"
awk 'NR == FNR { seen[$2] = 1; next } !($2 in seen)' "$new" "$list" > "$new.kept"
sort -rn "$new" "$new.kept" > "$list"
rm -f "$new" "$new.kept"

run_point() { # name E rpm nc dt T bed
  local d=$run_dir/$1
  [ -f "$d/status" ] && return 0
  rm -rf "$d" && mkdir -p "$d"
  local start=$(date +%s.%N) rc=0
  "$run_dir/tumbler" -options_file "$opts" -particles_init "$7" -contact_young "$2" -drum_rpm "$3" -dem_dt "$5" -t_end "$6" \
    -dem_min_steps_per_collision 0.01 -monitor_interval 0.01 -progress_interval 1e9 -output_dir "$d/out" > "$d/run.log" 2>&1 || rc=$?
  python3 -c "import time;print('%.1f' % (time.time() - $start))" > "$d/wall_seconds"
  echo "$rc" > "$d/status"
  echo "$1: exit $rc ($(cat "$d/wall_seconds") s)"
}
export -f run_point
export run_dir opts
left=$(awk '{print $2}' "$list" | while read -r n; do [ -f "$run_dir/$n/status" ] || echo "$n"; done | wc -l)
echo "stability map: $(wc -l < "$list") points, $left to run, $jobs at once"
awk '{print $2, $3, $4, $5, $6, $7, $8}' "$list" | xargs -P "$jobs" -n 7 bash -c 'run_point "$@"' _
/usr/bin/python3 "$here/analyse.py" "$run_dir" "$here"
