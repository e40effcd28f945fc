#!/usr/bin/env bash
# Cost of the coupling (outside ctest): the paper-scale drum from the shared bed
# (shared/bench/lammps-drum/bed.csv: 28,548 grains after 2 s at 5 rpm), dry and submerged in
# water (steel-POM, the paper's case), run alternately (dry, wet, dry, wet, ...) on 1 and 2 ranks.
#   bash tests/bench/coupled_drum/run.sh [BED_CSV] [REPEATS]
# Figure: wall seconds per DEM sub-step of the steps after a warm-up, the CFD steps included
# (summary.json: dem_seconds + cfd_seconds over dem_steps_timed), wet over dry; and where the
# time of the wet run goes (-log_view stages). Writes tests/bench/coupled_drum/results.md.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../../.." && pwd)
bed=${1:-$root/../shared/bench/lammps-drum/bed.csv}
repeats=${2:-3}
exe=${TUMBLER_EXE:-$root/build/tumbler}
[ -x "$exe" ] || { echo "build tumbler first ($exe)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
MPI="mpiexec --allow-run-as-root --bind-to core"
nwarm=400 nbench=2000 dt=5e-5
total_t=$(python3 -c "print(($nwarm+$nbench)*$dt)")
dem_opts=(-options_file "$root/tests/bench/dem_drum/paper_drum.opts" -particles_init "$bed" -t_end "$total_t" -timing_warmup_steps $nwarm)
wet_opts=(-options_file "$here/water.opts")
one() { # ranks dry|wet -> seconds per DEM sub-step
  local n=$1 kind=$2 d=$out/$2$1
  local extra=()
  [ "$kind" = wet ] && extra=("${wet_opts[@]}")
  rm -rf "$d"
  $MPI -n "$n" "$exe" "${dem_opts[@]}" "${extra[@]}" -output_dir "$d" -log_view ascii:"$d.log_view" >"$d.out" 2>&1 || { grep -m5 "ERROR" "$d.out" >&2; exit 1; }
  python3 -c "import json;t=json.load(open('$d/summary.json'))['timing'];print((t['dem_seconds']+t.get('cfd_seconds',0))/t['dem_steps_timed'])"
}
declare -A S
for n in 1 2; do
  S[dry$n]="" S[wet$n]=""
  for r in $(seq "$repeats"); do
    S[dry$n]+="$(one $n dry) "
    S[wet$n]+="$(one $n wet) "
  done
done
PYTHONPATH="$root/tests/bench" python3 - "$here/results.md" "${S[dry1]}" "${S[wet1]}" "${S[dry2]}" "${S[wet2]}" "$out/wet1.log_view" "$out/wet2.log_view" "$out/dry1.log_view" "$(date -u +%Y-%m-%d)" "$repeats" <<'PY'
import statistics as st, sys
from benchtable import log_view_stages as stages
path, d1, w1, d2, w2, lv1, lv2, lvd, day, reps = sys.argv[1:]
f = lambda s: [float(x) for x in s.split()]
d1, w1, d2, w2 = map(f, (d1, w1, d2, w2))
rows = []
rows.append("# Cost of the coupling: the paper drum dry and submerged in water\n")
rows.append(f"Measured {day} on this machine with `bash tests/bench/coupled_drum/run.sh` (median of {reps} runs each, dry and wet")
rows.append("alternating). Scene: the shared bed (28,548 grains of 2 mm, steel-POM, R = 75 mm, W = 30 mm, 5 rpm), DEM step 5e-5 s;")
rows.append("wet: water, CFD cell 4 mm (38 x 38 x 8 cells), CFD step 1e-3 s = 20 DEM sub-steps (tests/bench/coupled_drum/water.opts: gidaspow_cfdem,")
rows.append("divided void fraction, trilinear interpolation, implicit drag). Figure: wall seconds per DEM sub-step of 2,000 steps after a 400-step warm-up, CFD steps included.\n")
rows.append("| ranks | dry [ms/sub-step] | wet [ms/sub-step] | wet / dry |")
rows.append("|---|---|---|---|")
for n, d, w in ((1, d1, w1), (2, d2, w2)):
    rows.append(f"| {n} | {1e3*st.median(d):.3f} | {1e3*st.median(w):.3f} | {st.median(w)/st.median(d):.3f} |")
rows.append("\nRuns (ms per sub-step): " + "; ".join(f"{k}: " + ", ".join(f"{1e3*x:.3f}" for x in v) for k, v in (("dry 1", d1), ("wet 1", w1), ("dry 2", d2), ("wet 2", w2))))
for title, p in (("wet, 1 rank", lv1), ("wet, 2 ranks", lv2), ("dry, 1 rank", lvd)):
    s = stages(p)
    rows.append(f"\nWhere the time goes ({title}, -log_view stages of the last run, whole run incl. warm-up):\n")
    rows.append("| stage | seconds | share |")
    rows.append("|---|---|---|")
    for k, (t, pc) in sorted(s.items(), key=lambda kv: -kv[1][0]):
        if t > 0: rows.append(f"| {k} | {t:.3f} | {pc:.1f} % |")
open(path, "w").write("\n".join(rows) + "\n")
print("\n".join(rows))
PY
