#!/usr/bin/env bash
# A submerged run whose fluid goes unstable mid-way (issue 10) stops with what, where and when,
# and the checkpoint it wrote before stays readable. The scene is a point of the coupled
# stability map (bench/coupled_stability): the reduced study drum settled 1 s in water,
# then POM and glass in a 0.03 Pa s liquid at 60 rpm with a CFD step of 8 ms (160 DEM sub-steps;
# the start-up coupling checks lifted) and the solids correction off (-coupling_solids_correction
# false: with it the pressure correction counts the grains' answer to it and this scene runs to
# t = 0.3 s), whose liquid reaches CFL 1.3 at t = 0.096 s. Checked:
#   - it stops with status 2 and one line naming the CFL, the velocity component, its value,
#     the face's position and t, after its first checkpoint (t = 0.04 s), without PETSc's report;
#   - the same on 2 ranks (one line, status 2) when an mpiexec is given;
#   - restarted from the checkpoint it left, it stops at the same t with the same line (the
#     checkpoint holds the whole state: grains and fluid, bit for bit);
#   - its time series has no row twice and every value finite up to the stop;
#   - a pressure solve held to one iteration (-pressure_ksp_max_it 1) stops with status 2 and one
#     line naming the solve, t, the solver, the reason and the iterations.
# Args: tumbler-executable source-dir [mpiexec [flags...]]
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1 src=$2
shift 2
mpi=("$@")
scratch
base=(-options_file "$src/cases/reduced_study_base.opts" -output_snapshot_interval 0 -progress_interval 1e9)
"$exe" "${base[@]}" -settle_time 1.0 -t_end 0 -checkpoint_interval 0 -output_dir "$d/bed" -particles_final_csv "$d/bed.csv" > "$d/bed.log" 2>&1
o=("${base[@]}" -particles_init "$d/bed.csv" -settle_time 0 -species_density 2363,1382 -fluid_viscosity 3e-2 -drum_rpm 60 -fluid_dt 8e-3 -t_end 0.3
   -coupling_max_particle_cfl 1e9 -coupling_max_dt_over_relaxation 1e9 -coupling_max_cfd_dt_over_relaxation 1e9 -coupling_solids_correction false -monitor_interval 0.008 -checkpoint_interval 0.04)
stop() { # log: sets $line to its one 'unstable run' line; fails the test otherwise (not in a subshell)
  local n
  n=$(grep -c "unstable run" "$1" || true)
  [ "$n" -eq 1 ] || { bad "$1: $n lines saying 'unstable run', expected 1"; }
  if grep -q "PETSC ERROR" "$1"; then bad "$1: PETSc's error report printed"; fi
  line=$(grep "unstable run" "$1" | head -1 | sed 's/^.*unstable run/unstable run/')
}
set +e
"$exe" "${o[@]}" -output_dir "$d/run" > "$d/run.log" 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "FAIL: the unstable run exited with status $rc, expected 2"; tail -5 "$d/run.log"; exit 1; }
stop "$d/run.log"
first=$line
echo "1 rank: $line"
echo "$line" | grep -Eq "the fluid step ending at t = [0-9.e-]+ s reached CFL \|u\| dt / h = [0-9.e+-]+ > 1: u_[xyz] = [0-9.e+-]+ m/s on the face at \([0-9.e+-]+, [0-9.e+-]+, [0-9.e+-]+\) m \(-fluid_dt = 0.008 s\)" ||
  { bad "the line does not name the CFL, the component, the speed, the face and t"; }
t_stop=$(echo "$first" | sed -E 's/.*ending at t = ([0-9.e-]+) s.*/\1/')
python3 - "$d/run/timeseries.csv" "$t_stop" <<'PY' || fail=1
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
t_stop = float(sys.argv[2])
ts = [float(r["t"]) for r in rows]
ok = t_stop > 0.04 and len(set(ts)) == len(ts) and all(math.isfinite(float(v)) for r in rows for v in r.values()) and ts[-1] < t_stop
print(("" if ok else "FAIL: ") + "stopped at t = %g s (after the checkpoint at 0.04 s); time series: %d rows to t = %g s, none twice, all finite" % (t_stop, len(rows), ts[-1]))
sys.exit(0 if ok else 1)
PY
[ -f "$d/run/checkpoint.h5" ] || { echo "FAIL: no checkpoint left"; exit 1; }
set +e
"$exe" "${o[@]}" -output_dir "$d/run" -restart "$d/run/checkpoint.h5" > "$d/restart.log" 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "FAIL: restarted from the checkpoint, the run exited with status $rc, expected 2 (the same stop)"; tail -5 "$d/restart.log"; fail=1; }
stop "$d/restart.log"
[ "$line" = "$first" ] && echo "restarted from its checkpoint: the same stop, the same line" ||
  { bad "restarted from the checkpoint, the stop differs: $line"; }
if [ "${#mpi[@]}" -gt 0 ]; then
  set +e
  "${mpi[@]}" -n 2 "$exe" "${o[@]}" -output_dir "$d/run2" > "$d/run2.log" 2>&1; rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "FAIL: on 2 ranks the unstable run exited with status $rc, expected 2"; tail -5 "$d/run2.log"; fail=1; }
  stop "$d/run2.log"
  echo "2 ranks: $line"
fi
# a pressure solve that diverges (held to one iteration) stops the same way: the solve, t, the
# solver, the reason and the iterations
set +e
"$exe" "${o[@]}" -pressure_ksp_max_it 1 -output_dir "$d/ksp" > "$d/ksp.log" 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "FAIL: the diverging pressure solve exited with status $rc, expected 2"; tail -5 "$d/ksp.log"; fail=1; }
stop "$d/ksp.log"
echo "pressure solve: $line"
echo "$line" | grep -Eq "the fluid pressure solve of the step ending at t = [0-9.e-]+ s \(KSP prefix pressure_, [a-z]+ \+ [a-z]+\) diverged: DIVERGED_ITS after 1 iterations" ||
  { bad "the line does not name the solve, t, the solver, the reason and the iterations"; }
finish_one "the fluid's unstable stops say what, where and when; the checkpoint restarts to the same stop"
