#!/usr/bin/env bash
# Weak-scaling family of the paper drum (issue 9): P ranks run a drum P times as long holding P
# copies of the shared settled bed end to end (tools/replicate_bed.py): 28,548 grains per rank,
# W = P x 30 mm, everything else as bench/dem_drum. Each point runs STEPS steps after 100
# warm-up steps and reports particle-steps/s/core from its summary.json, with how the grains
# and ghosts were split. On this 2-core machine only P <= 2 measures speed (larger P are
# oversubscribed: they check that the family runs); on a cluster set MPIEXEC (e.g. "srun").
#   bash bench/decomposition/weak.sh RUN_DIR [P ...]      (default P: 1 2 4)
# Env: TUMBLER, BED (as run.sh), STEPS (default 400), MPIEXEC (default mpiexec, oversubscribed).
# Resumable: a point with a summary.json is kept. Writes RUN_DIR/weak.csv and a copy here.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=$1
shift
ranks=("$@")
[ ${#ranks[@]} -gt 0 ] || ranks=(1 2 4)
exe=${TUMBLER:-$here/../../build/tumbler}
bed=${BED:-$here/../../../shared/bench/lammps-drum/bed.csv}
steps=${STEPS:-400}
read -r -a mpi <<< "${MPIEXEC:-mpiexec --allow-run-as-root --oversubscribe --bind-to none --mca mpi_yield_when_idle 1}"
py=/usr/bin/python3
mkdir -p "$out"
dt=5e-5
for p in "${ranks[@]}"; do
  d="$out/weak_p$p"
  [ -f "$d/summary.json" ] && continue
  [ -f "$out/bed_x$p.csv" ] || $py "$here/../../tools/replicate_bed.py" "$bed" "$p" 0.03 "$out/bed_x$p.csv"
  rm -rf "$d"
  t_end=$($py -c "print(($steps + 100) * $dt)")
  echo "$(date +%T) P = $p: $((p * 28548)) grains, W = $($py -c "print($p * 0.03)") m"
  "${mpi[@]}" -n "$p" "$exe" -options_file "$here/../dem_drum/paper_drum.opts" -particles_init "$out/bed_x$p.csv" \
    -drum_length "$($py -c "print(round($p * 0.03, 6))")" -species_count "$((p * 14274)),$((p * 14274))" -t_end "$t_end" \
    -timing_warmup_steps 100 -progress_interval 1e9 -output_dir "$d" > "$out/weak_p$p.log" 2>&1
done
HERE="$here" $py - "$out" "${ranks[@]}" <<'PY'
import json, os, sys
out, ranks = sys.argv[1], [int(p) for p in sys.argv[2:]]
rows = []
for p in ranks:
    s = json.load(open(os.path.join(out, "weak_p%d" % p, "summary.json")))
    dec, t = s["final"].get("decomposition", {}), s["timing"]
    rows.append((p, s["derived"]["grains"], t["particle_steps_per_second_per_core"], dec.get("ghosts_total"), dec.get("neighbours_max_rank"), t["phase_seconds_max_over_ranks"]["dem_ghosts"]))
base = rows[0][2]
with open(os.path.join(out, "weak.csv"), "w") as f:
    f.write("ranks,grains,particle_steps_per_s_per_core,efficiency_vs_first,ghosts_total,neighbours_max_rank,dem_ghosts_seconds_max\n")
    for r in rows:
        f.write("%d,%d,%.4g,%.3f,%s,%s,%.3g\n" % (r[0], r[1], r[2], r[2] / base, r[3], r[4], r[5]))
print(open(os.path.join(out, "weak.csv")).read())
import shutil
shutil.copy(os.path.join(out, "weak.csv"), os.path.join(os.environ["HERE"], "weak.csv"))
PY
