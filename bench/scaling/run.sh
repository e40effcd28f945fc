#!/usr/bin/env bash
# Scaling model of the long drum (issue 9; outside ctest): measures here what the model needs and
# runs it.
#   bash bench/scaling/run.sh RUN_DIR [BED_CSV]
# 1. builds pingpong.c with mpicc into RUN_DIR (not into the repo's build) and runs it on 2 ranks,
#    before and after the DEM runs: half round trips 8 B .. 4 MiB and MPI_Allreduce latencies
#    (a few seconds each);
# 2. runs tumbler (TUMBLER_EXE, default build/tumbler) on the paper drum
#    (bench/dem_drum/paper_drum.opts, BED_CSV = shared/bench/lammps-drum/bed.csv beside the
#    checkout by default) for 600 steps with -log_view as CSV, twice on 1 and twice on 2 ranks,
#    interleaved (the faster run of each counts: the least disturbed on a shared machine): the cost
#    per grain-step, the phase split, the rebuild interval (1 rank); ghosts per rank from the bytes
#    sent, collectives per rebuild and per monitor row, the 2-rank rate (2 ranks); about 25 s;
#    (the cost per grain-step is the faster of these runs and of the 1-rank figure of
#    bench/dem_drum/results.md, a longer benchmark: short runs on a busy machine are slowed);
# 3. measure.py reads all that and the bed (density, ghosts at the 2-rank cut) into
#    RUN_DIR/measurements.json; model.py writes model.csv, scaling.png and results.md here, and
#    the measurements (pingpong.csv, measurements.json) are copied here beside them.
# Extra model options (e.g. --alpha 2e-6 --beta 2e-10, --build-fraction 0) go in MODEL_ARGS.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
run=${1:?usage: run.sh RUN_DIR [BED_CSV]}
bed=${2:-$root/../shared/bench/lammps-drum/bed.csv}
exe=${TUMBLER_EXE:-$root/build/tumbler}
opts=$root/bench/dem_drum/paper_drum.opts
PY=/usr/bin/python3
MPI="mpiexec --allow-run-as-root --bind-to core"
[ -x "$exe" ] || { echo "build tumbler first ($exe)" >&2; exit 2; }
[ -r "$bed" ] || { echo "no bed file $bed" >&2; exit 2; }
mkdir -p "$run"
run=$(cd "$run" && pwd)
load0=$(cut -d' ' -f1 /proc/loadavg)

mpicc -O2 -Wall -o "$run/pingpong" "$here/pingpong.c"
# where OpenMPI's shared-memory transport switches from eager to rendezvous (the model's two regimes)
ompi_info --param btl vader --level 9 2> /dev/null | sed -n 's/.*"btl_vader_eager_limit" (current value: "\([0-9]*\)".*/\1/p' > "$run/eager_limit.txt" || true
pingpong() { $MPI -n 2 "$run/pingpong" | awk -v r="$1" 'NR == 1 {print "run," $0; next} {print r "," $0}'; }
pingpong 1 > "$run/pingpong.csv"

nsteps=600
nwarm=100
T=$($PY -c "print($nsteps*5e-5)")
tumbler_run() { # NAME RANKS
  local d=$run/$1
  rm -rf "$d"
  mkdir -p "$d"
  $MPI -n "$2" "$exe" -options_file "$opts" -particles_init "$bed" -t_end "$T" -timing_warmup_steps $nwarm \
    -output_dir "$d" -log_view ":$d/log.csv:ascii_csv" > "$d.out" 2>&1 || { grep -m5 ERROR "$d.out" >&2; exit 1; }
}
tumbler_run t1a 1
tumbler_run t2a 2
tumbler_run t1b 1
tumbler_run t2b 2
pingpong 2 | tail -n +2 >> "$run/pingpong.csv" # once more after the DEM runs: how much the machine's state moves it
load1=$(cut -d' ' -f1 /proc/loadavg)

$PY "$here/measure.py" "$run" "$bed" "$opts" "$root/bench/dem_drum/results.md" > "$run/measurements.json"
info="$(date -u +%Y-%m-%d), $(nproc) cores, OpenMPI $(mpiexec --version 2>/dev/null | head -1 | awk '{print $NF}'), load average $load0 before and $load1 after the measurements"
$PY "$here/model.py" "$run/measurements.json" --bed "$bed" --out "$here" --run-info "$info" ${MODEL_ARGS:-}
cp "$run/pingpong.csv" "$run/measurements.json" "$here/"
echo "wrote $here/results.md, model.csv, scaling.png (run folder $run)"
