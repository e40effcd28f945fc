#!/usr/bin/env bash
# Stability map of the coupled drum (outside ctest; issue 10): the CFD step, the CFD cell and the
# rotation rate against the density ratio D, on the reduced study drum (cases/reduced_study_base.opts:
# R = 30 mm, W = 10 mm, 761 + 761 grains of 2 mm, DEM step 5e-5 s at E = 5 MPa, trilinear void
# fraction and interpolation, implicit drag). Every point starts from one bed, settled 1 s in
# water with the base case's grains and the drum at rest (RUN_DIR/bed.csv), and turns T = 3 s
# with the fluid starting at rest: the bed is set in motion and starts to climb, the liquid
# spins up, and at 30 and 60 rpm the bed avalanches (1.5 and 3 revolutions; 0.4 at 7.906 rpm). The start-up
# checks are lifted (-coupling_max_particle_cfl, -coupling_max_dt_over_relaxation and
# -coupling_max_cfd_dt_over_relaxation 1e9, the wall CFL -fluid_cfl_max from 0.5 to 1) so that points they would refuse are measured too; their
# values at each point come from the run's start-up lines, so analyse.py places the checks on
# the map.
#   cases (densities heavy,light; fluid density; viscosity):
#     pom_steel  7803,1382  1000  1e-3   D = 17.8  (the paper's POM-steel in water)
#     pom_glass  2363,1382  1000  1e-3   D = 3.57  (the paper's POM-glass in water)
#     neutral    2500,1050  1000  1e-3   D = 30    (light grains 5 % denser than the liquid)
#     light_fluid 9743,700   200  1e-3   D = 19.1  (the paper's lightest liquid, D above 17; DEM step
#                                                   2.5e-5 s: the light grains' collisions are shorter)
#     viscous    2363,1382  1000  3e-2   D = 3.57  (the viscosity sweep's last point)
#   CFD steps DT (default 5e-4 1e-3 2e-3 4e-3 8e-3 1.6e-2 s: 10 to 320 DEM sub-steps) x rpm RPM
#   (default 7.906 30 60; 7.906 is the paper's 5 rpm at this scale's Froude number) at the base
#   cell (4 mm, 2 d), and at 7.906 rpm the cells CELLS (default 3 and 6 mm: 1.5 and 3 d) for
#   the cases CELL_CASES (default pom_steel pom_glass viscous).
# A time-series row every 0.01 s; the solver's guards stop a point that goes unstable (an
# overlap past -dem_max_overlap, a grain outside the drum or not finite, the fluid CFL past 1, a
# pressure solve that diverges). analyse.py classifies the points.
#   bash bench/coupled_stability/run.sh RUN_DIR     (JOBS=2 runs at once)
# Resumable: a finished point (RUN_DIR/<point>/status) is not rerun. Writes points.csv, map.png
# and results.md beside this script.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
run_dir=$(realpath -m "${1:?give a run folder}")
jobs=${JOBS:-2}
dt_list=${DT:-5e-4 1e-3 2e-3 4e-3 8e-3 1.6e-2}
rpm_list=${RPM:-7.906 30 60}
cell_list=${CELLS:-0.003 0.006}
cell_cases=${CELL_CASES:-pom_steel pom_glass viscous}
T=${T:-3}
bin=${EXE_DIR:-$root/build}
opts=$root/cases/reduced_study_base.opts
mkdir -p "$run_dir"
# a copy of the executable (the checkout may be rebuilt while this runs)
[ -x "$run_dir/tumbler" ] || for f in tumbler libtumbler.so; do cp "$bin/$f" "$run_dir/$f.new" && mv -f "$run_dir/$f.new" "$run_dir/$f"; done
export LD_LIBRARY_PATH=$run_dir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
declare -A CASE=(
  [pom_steel]="-species_density 7803,1382 -fluid_density 1000 -fluid_viscosity 1e-3"
  [pom_glass]="-species_density 2363,1382 -fluid_density 1000 -fluid_viscosity 1e-3"
  [neutral]="-species_density 2500,1050 -fluid_density 1000 -fluid_viscosity 1e-3"
  [light_fluid]="-species_density 9743,700 -fluid_density 200 -fluid_viscosity 1e-3 -dem_dt 2.5e-5"
  [viscous]="-species_density 2363,1382 -fluid_density 1000 -fluid_viscosity 3e-2"
)
cases=${CASES:-pom_steel pom_glass neutral light_fluid viscous}

# the shared bed: the base case settled 1 s in water, the drum at rest
if [ ! -f "$run_dir/bed.csv" ]; then
  "$run_dir/tumbler" -options_file "$opts" -settle_time 1.0 -t_end 0 -output_snapshot_interval 0 -checkpoint_interval 0 -progress_interval 1e9 \
    -output_dir "$run_dir/bed" -particles_final_csv "$run_dir/bed.csv.new" > "$run_dir/bed.log" 2>&1
  mv -f "$run_dir/bed.csv.new" "$run_dir/bed.csv"
fi

# the points, smallest CFD step first (the dearest); the list keeps the points of earlier sittings
list=$run_dir/points.txt
new=$run_dir/points.new
: > "$new"
for c in $cases; do for rpm in $rpm_list; do for dt in $dt_list; do
  echo "${c}_rpm${rpm}_dt${dt}_h0.004 $c $rpm $dt 0.004" >> "$new"
done; done; done
for c in $cell_cases; do for h in $cell_list; do for dt in $dt_list; do
  echo "${c}_rpm7.906_dt${dt}_h${h} $c 7.906 $dt $h" >> "$new"
done; done; done
touch "$list"
awk 'NR == FNR { seen[$1] = 1; next } !($1 in seen)' "$new" "$list" > "$new.kept"
sort -g -k4 "$new" "$new.kept" > "$list"
rm -f "$new" "$new.kept"
for c in $(awk '{print $2}' "$list" | sort -u); do echo "$c ${CASE[$c]}"; done > "$run_dir/cases.txt"

run_point() { # name case rpm dt cell
  local d=$run_dir/$1
  [ -f "$d/status" ] && return 0
  rm -rf "$d" && mkdir -p "$d"
  local start=$(date +%s.%N) rc=0
  local case_opts
  case_opts=$(awk -v c="$2" '$1 == c { $1 = ""; print }' "$run_dir/cases.txt")
  # shellcheck disable=SC2086
  "$run_dir/tumbler" -options_file "$opts" -particles_init "$run_dir/bed.csv" -settle_time 0 $case_opts -drum_rpm "$3" -fluid_dt "$4" -fluid_cell "$5" \
    -t_end "$T" -coupling_max_particle_cfl 1e9 -coupling_max_dt_over_relaxation 1e9 \
    -coupling_max_cfd_dt_over_relaxation 1e9 -fluid_cfl_max 1 -monitor_interval 0.01 -output_snapshot_interval 0 \
    -checkpoint_interval 0 -progress_interval 1e9 -output_dir "$d/out" > "$d/run.log" 2>&1 || rc=$?
  python3 -c "import time;print('%.1f' % (time.time() - $start))" > "$d/wall_seconds"
  echo "$rc" > "$d/status"
  echo "$1: exit $rc ($(cat "$d/wall_seconds") s)"
}
export -f run_point
export run_dir opts T
left=$(awk '{print $1}' "$list" | while read -r n; do [ -f "$run_dir/$n/status" ] || echo "$n"; done | wc -l)
echo "coupled stability map: $(wc -l < "$list") points, $left to run, $jobs at once"
xargs -P "$jobs" -n 5 bash -c 'run_point "$@"' _ < "$list"
/usr/bin/python3 "$here/analyse.py" "$run_dir" "$here"
