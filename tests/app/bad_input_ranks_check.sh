#!/usr/bin/env bash
# Bad input on several ranks (issues 9 and 10): every rank fails the same check, and the run must
#   - say it once (one "input error:" line, from rank 0, and no PETSc report),
#   - exit with status 2, all ranks together, within seconds (no rank left waiting),
# for an option out of range, a step the start-up check refuses, a missing and a damaged particle
# file (read on rank 0 alone, its failure told to every rank: no 5 s wait), and an unknown
# decomposition. More ranks than grains is not an error: the ranks without grains step with
# the others; the run says so once and ends normally, in seconds (checked last).
# Args: tumbler-executable mpiexec [mpiexec flags...]
set -uo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1
shift
mpi=("$@")
scratch
expect() { # ranks expected-text option...
  local n=$1 want=$2
  shift 2
  rm -rf "$d/out"
  local t0=$SECONDS
  timeout 60 "${mpi[@]}" -n "$n" "$exe" -output_dir "$d/out" -progress_interval 1e9 "$@" > "$d/log" 2>&1
  local rc=$? took=$((SECONDS - t0)) said
  said=$(grep -c "input error" "$d/log")
  if [ "$rc" -ne 2 ]; then bad "$n ranks, '$*': exit status $rc, expected 2"; return; fi
  if [ "$said" -ne 1 ] || ! grep -q -- "input error: .*$want" "$d/log"; then
    echo "FAIL: $n ranks, '$*': $said input-error lines, expected one saying '$want':"; grep -v "^-\|^ *$" "$d/log" | head -5; fail=$((fail + 1)); return
  fi
  if grep -q "PETSC ERROR" "$d/log"; then bad "$n ranks, '$*': PETSc's error report printed"; return; fi
  # every rank fails the same check at once: none waits out the 5 s meeting in finish() (measured
  # against the first case, an option check every rank makes, so that a slow start does not count)
  [ -n "${base:-}" ] || base=$took
  if [ "$took" -ge $((base + 4)) ]; then bad "$n ranks, '$*': took $took s, the option check $base s (a rank waited for the others)"; return; fi
  echo "$n ranks, $*: exit 2 after ${took} s: $(grep -o 'input error: .*' "$d/log" | cut -c1-110)"
  ok
}
small=(-drum_radius 0.006 -drum_length 0.01 -species_count 20,20 -t_end 0.01)
expect 2 "-drum_radius = -1. m is out of range" -drum_radius -1
expect 2 "-dem_dt = 0.001 s is too large" -dem_dt 1e-3
expect 2 "cannot open" -particles_init "$d/missing.csv"
printf 'id,species,radius,x,y,z,vx,vy,vz\n0,0,0.001,0,-0.01,0.005,0,0,0\n1,1,abc,0.0017,-0.01,0.005,0,0,0\n' > "$d/bad.csv"
expect 2 "bad.csv:3: column 'radius': cannot read 'abc' as a number" -particles_init "$d/bad.csv"
expect 2 "-dem_decomposition: unknown decomposition 'cubes'; valid choices: rcb, slab" -dem_decomposition cubes "${small[@]}"
# 2 grains on 3 ranks, 40 steps (3 ranks on 2 cores under a loaded ctest: a few seconds each
# step at worst; a rank left waiting for work would hang to the timeout)
t0=$SECONDS
timeout 120 "${mpi[@]}" -n 3 "$exe" -output_dir "$d/few" -progress_interval 1e9 "${small[@]}" -species_count 1,1 -t_end 0.002 > "$d/few.log" 2>&1
rc=$? took=$((SECONDS - t0))
notes=$(grep -c "2 grains on 3 ranks: 1 of the ranks hold no grain" "$d/few.log")
if [ "$rc" -eq 0 ] && [ "$notes" -eq 1 ]; then
  echo "3 ranks, 2 grains: exit 0 after ${took} s, said once: $(grep -o 'note: .*' "$d/few.log")"; ok
else
  echo "FAIL: 3 ranks, 2 grains: exit $rc after $took s, $notes notes:"; grep -v "^ *$" "$d/few.log" | head -5; fail=$((fail + 1))
fi
finish
