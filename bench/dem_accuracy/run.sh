#!/usr/bin/env bash
# Run time against error for the DEM (outside ctest; issue 9): the dry paper drum (the scene
# of bench/dem_drum/paper_drum.opts, from the shared bed) at 30 rpm for 10 s with the
# softened Young's modulus E = 1, 5, 20 and 50 MPa, each at the step the start-up check allows
# (dt = t_c(E) / 3.5: the stiffest pair's Hertz collision time at the check's impact speed),
# and one variant: the discrete damping calibration (E = 1 MPa, the paper's step) against the default
# continuous one. Snapshots every 0.1 s; compare.py measures M(t), z, the dynamic angle of
# repose and the heavy species' centre of mass against the stiffest run, with each run's cost.
#   bash bench/dem_accuracy/run.sh RUN_DIR          RUNS="E50e6 E20e6 ..." (default all)
# Resumable (checkpoint every 0.5 s): a finished run is skipped, a stopped one continues from
# its checkpoint. Several instances may share RUN_DIR (a run in progress holds a lock on RUN_DIR/<run>/lock).
# Writes bench/dem_accuracy/runs.csv, results.md, error_vs_cost.png, series.png.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
run_dir=$(realpath -m "${1:?give a run folder (snapshots: ~200 MB per run)}")
bed=$(realpath "${BED:-$root/../shared/bench/lammps-drum/bed.csv}")
bin=${EXE_DIR:-$root/build}
opts=$root/bench/dem_drum/paper_drum.opts
runs=${RUNS:-E50e6 E20e6 E5e6 E1e6 E1e6_discrete}
T_END=${T_END:-10}
mkdir -p "$run_dir"
if [ ! -x "$run_dir/tumbler" ]; then for f in tumbler libtumbler.so; do cp "$bin/$f" "$run_dir/$f.new" && mv -f "$run_dir/$f.new" "$run_dir/$f"; done; fi
export LD_LIBRARY_PATH=$run_dir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
for name in $runs; do
  d=$run_dir/$name
  mkdir -p "$d"
  if [ -f "$d/done" ]; then echo "$name: done"; continue; fi
  exec 9> "$d/lock" # held while this instance runs the point; released when it ends or dies
  flock -n 9 || { echo "$name: running elsewhere"; exec 9>&-; continue; }
  E=${name#E}; E=${E%%_*}
  bash "$root/bench/dem_drum/relax_bed.sh" "$run_dir/tumbler" "$E" "$run_dir/bed_$E" "$bed"
  extra=()
  case $name in *_discrete) extra+=(-contact_damping_calibration discrete) ;; esac
  # the step the check allows for this modulus (t_c from a one-step run's summary), in full
  # precision: rounded to fewer digits it may land just past the limit and be refused
  if [ ! -f "$d/tc.json" ]; then
    "$run_dir/tumbler" -options_file "$opts" -particles_init "$bed" -drum_rpm 30 -contact_young "$E" -dem_dt 1e-8 -t_end 1e-8 -output_dir "$d/tc" > /dev/null
    cp "$d/tc/summary.json" "$d/tc.json"
  fi
  dt=$(python3 -c "import json;print('%.17g' % (json.load(open('$d/tc.json'))['derived']['collision_time'] / 3.5 * (1 - 1e-9)))")
  how="from the bed"
  [ -f "$d/out/checkpoint.h5" ] && extra+=(-restart "$d/out/checkpoint.h5") && how="resumed"
  echo "$name: dt $dt s, to t = $T_END s ($how)"
  start=$(date +%s)
  # CPU seconds (user + system) beside the wall time: the runs may share the machine
  /usr/bin/time -a -o "$d/cpu_seconds" -f "%U %S" "$run_dir/tumbler" -options_file "$opts" -particles_init "$run_dir/bed_$E/bed.csv" -drum_rpm 30 -contact_young "$E" -dem_dt "$dt" -t_end "$T_END" \
    -monitor_interval 0.02 -output_snapshot_interval 0.1 -checkpoint_interval 0.5 -output_dir "$d/out" "${extra[@]}" >> "$d/run.log" 2>&1
  echo $(( $(date +%s) - start )) >> "$d/wall_seconds"
  touch "$d/done"
  exec 9>&-
done
/usr/bin/python3 -c "import h5py" 2> /dev/null || apt-get install -y -qq python3-h5py > /dev/null
/usr/bin/python3 "$here/compare.py" "$run_dir" "$here"
