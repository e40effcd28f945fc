#!/usr/bin/env bash
# valgrind memcheck on a short run of each executable (issue 10), outside ctest (minutes):
#   tumbler dry (insertion, settling, turning, snapshots, checkpoints), a restart from its
#   checkpoint, the same two on 2 ranks, a submerged run (the fluid, the coupling), and tumbler-analyze on the snapshots,
#   a particle CSV and a velocity field. Each must report 0 errors (Open MPI's own suppression
#   file hides its known false positives). Writes tests/valgrind/output.txt.
#   bash tests/valgrind/run.sh [BUILD_DIR]
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(realpath "${1:-$root/build}")
command -v valgrind > /dev/null || apt-get install -y -qq valgrind > /dev/null
supp=/usr/share/openmpi/openmpi-valgrind.supp
vg=(valgrind --tool=memcheck --error-exitcode=9 --track-origins=yes --leak-check=no)
[ -f "$supp" ] && vg+=(--suppressions="$supp")
vg+=(--suppressions="$here/pmix.supp")
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
out=$here/output.txt
: > "$out"
dry=(-species_count 60,60 -drum_radius 0.015 -drum_length 0.006 -settle_time 0.01 -monitor_interval 0.005 -output_snapshot_interval 0.005 -checkpoint_interval 0.005)
fail=0
check() { # name command...
  local name=$1
  shift
  (cd "$d" && "${vg[@]}" "$@" > "$d/$name.log" 2>&1)
  local rc=$?
  local summary
  summary=$(grep -h "ERROR SUMMARY" "$d/$name.log" | tail -1 | sed 's/^==[0-9]*== //')
  echo "$name: exit $rc; $summary" | tee -a "$out"
  [ "$rc" -eq 0 ] || { fail=1; grep -v "Configure options" "$d/$name.log" | grep -A12 "Invalid\|uninitialised\|Mismatched" | head -40 >> "$out"; }
}
check_np2() { # name command... : on 2 ranks (migration, ghosts, the contact history moving between ranks)
  local name=$1
  shift
  (cd "$d" && mpiexec --allow-run-as-root --oversubscribe -n 2 "${vg[@]}" --log-file="$d/$name.%p.log" "$@" > "$d/$name.out" 2>&1)
  local rc=$?
  local summary
  summary=$(grep -h "ERROR SUMMARY" "$d/$name".*.log | sed 's/^==[0-9]*== //' | sort | uniq -c | sed 's/^ *//' | paste -sd ';')
  echo "$name: exit $rc; per rank: $summary" | tee -a "$out"
  [ "$rc" -eq 0 ] || { fail=1; cat "$d/$name".*.log | grep -A12 "Invalid\|uninitialised\|Mismatched" | head -40 >> "$out"; }
}
check tumbler_dry "$build/tumbler" "${dry[@]}" -t_end 0.01 -output_dir dry -particles_final_csv dry.csv
check tumbler_restart "$build/tumbler" "${dry[@]}" -t_end 0.02 -output_dir dry -restart dry/checkpoint.h5
check_np2 tumbler_dry_np2 "$build/tumbler" "${dry[@]}" -t_end 0.01 -drum_rpm 60 -output_dir dry2
check_np2 tumbler_restart_np2 "$build/tumbler" "${dry[@]}" -t_end 0.02 -drum_rpm 60 -output_dir dry2 -restart dry2/checkpoint.h5
check tumbler_submerged "$build/tumbler" "${dry[@]}" -t_end 0.005 -fluid navier_stokes -fluid_density 1000 -fluid_viscosity 1e-3 -output_dir wet
check analyze_snapshots "$build/tumbler-analyze" -drum_radius 0.015 -drum_length 0.006 -o snap.json dry/particles_000000.h5 dry/particles_000001.h5
check analyze_csv "$build/tumbler-analyze" -drum_radius 0.015 -drum_length 0.006 -analysis_zones "q1;q3" -o csv.json dry.csv
awk 'BEGIN{print "x,y,u,v"; for(i=0;i<12;i++) for(j=0;j<12;j++) {x=(i-5.5)*1e-3; y=(j-5.5)*1e-3; print x "," y "," (0 - y) "," x}}' > "$d/field.csv"
check analyze_field "$build/tumbler-analyze" -velocity_field field.csv -o field.json
echo "(valgrind $(valgrind --version | sed 's/valgrind-//'), $(date -u +%Y-%m-%d))" >> "$out"
exit "$fail"
