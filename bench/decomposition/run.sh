#!/usr/bin/env bash
# The paper drum (bench/dem_drum, 28,548 grains from the shared bed) on many ranks
# (oversubscribed on this machine): does it end where the 1-rank run ends, to round-off, and how
# are the grains split (issue 9, "Many ranks")? Short runs of 20 and 100 steps from the same bed:
#   - 1 rank, and a control: 1 rank from the bed with every coordinate moved by one ulp (how far
#     round-off alone carries this scene in that time);
#   - P ranks with -dem_decomposition rcb (P from the list), and slab on the largest P.
# A wrong ghost, migration or carried history would show as a contact force times dt^2/m
# (>= 1e-9 m here) at once; round-off stays near the control.
#   bash bench/decomposition/run.sh RUN_DIR [P ...]     (default P: 2 8 32 96)
# Env: TUMBLER (default build/tumbler of this checkout), BED (default the shared bed).
# Resumable: a run whose summary.json exists is kept. Writes RUN_DIR/points.csv and
# bench/decomposition/results.md (python3 analyse.py RUN_DIR redoes the table alone).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=$1
shift
ranks=("$@")
[ ${#ranks[@]} -gt 0 ] || ranks=(2 8 32 96)
exe=${TUMBLER:-$here/../../build/tumbler}
bed=${BED:-$here/../../../shared/bench/lammps-drum/bed.csv}
opts=$here/../dem_drum/paper_drum.opts
mpi=(mpiexec --allow-run-as-root --oversubscribe --bind-to none --mca mpi_yield_when_idle 1)
py=/usr/bin/python3
mkdir -p "$out"
[ -f "$out/bed_ulp.csv" ] || $py "$here/../ulp_bed.py" "$bed" "$out/bed_ulp.csv"
one() { # name ranks bed t_end extra...
  local name=$1 n=$2 b=$3 t=$4
  shift 4
  local d="$out/$name"
  [ -f "$d/summary.json" ] && return 0
  rm -rf "$d"
  echo "$(date +%T) $name: $n ranks, t_end $t $*"
  local t0
  t0=$(date +%s.%N)
  "${mpi[@]}" -n "$n" "$exe" -options_file "$opts" -particles_init "$b" -t_end "$t" -monitor_interval 1 -progress_interval 1e9 \
    -output_dir "$d" -particles_final_csv "$d/final.csv" "$@" > "$out/$name.log" 2>&1
  $py -c "import sys; print('%.2f' % ($(date +%s.%N) - $t0))" > "$d/wall_seconds"
}
for t in 0.001 0.005; do
  one "t${t}_p1" 1 "$bed" $t
  one "t${t}_control" 1 "$out/bed_ulp.csv" $t
  for n in "${ranks[@]}"; do one "t${t}_p${n}_rcb" "$n" "$bed" $t -dem_decomposition rcb; done
  last=${ranks[${#ranks[@]} - 1]}
  one "t${t}_p${last}_slab" "$last" "$bed" $t -dem_decomposition slab
done
$py "$here/analyse.py" "$out"
