#!/usr/bin/env bash
# Cost of the coupling (outside ctest): the paper-scale drum from the shared bed
# (shared/bench/lammps-drum/bed.csv: 28,548 grains after 2 s at 5 rpm), dry and submerged in
# water (steel-POM, the paper's case and kernels), run alternately (dry, wet, dry, wet, ...) on 1
# and 2 ranks; with BASE_EXE=another/build/tumbler a second build's wet run joins each round
# (before / after in one go, the same machine state).
#   bash bench/coupled_drum/run.sh [BED_CSV] [REPEATS]
# Figure: wall seconds per DEM sub-step of the steps after a warm-up, the CFD steps included
# (summary.json: dem_seconds + cfd_seconds over dem_steps_timed), wet over dry; where the time of
# a wet CFD step goes (-log_view stages over the run's CFD steps); and the cost of a CFD step with
# each pressure recipe in options/ (1 rank). Writes bench/coupled_drum/results.md.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
bed=${1:-$root/../shared/bench/lammps-drum/bed.csv}
repeats=${2:-3}
exe=${TUMBLER_EXE:-$root/build/tumbler}
base=${BASE_EXE:-}
[ -x "$exe" ] || { echo "build tumbler first ($exe)" >&2; exit 2; }
[ -z "$base" ] || [ -x "$base" ] || { echo "BASE_EXE is not an executable: $base" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
MPI="mpiexec --allow-run-as-root --bind-to core"
nwarm=400 nbench=2000 dt=5e-5
total_t=$(python3 -c "print(($nwarm+$nbench)*$dt)")
dem_opts=(-options_file "$root/bench/dem_drum/paper_drum.opts" -particles_init "$bed" -t_end "$total_t" -timing_warmup_steps $nwarm)
wet_opts=(-options_file "$here/water.opts")
one() { # ranks dry|wet|base [extra options...] -> seconds per DEM sub-step; leaves $out/<kind><ranks>.log_view
  local n=$1 kind=$2 d=$out/$2$1 x=$exe
  shift 2
  local extra=("$@")
  [ "$kind" = dry ] || extra=("${wet_opts[@]}" "${extra[@]}")
  if [ "$kind" = base ]; then
    x=$base
    export LD_LIBRARY_PATH=$(dirname "$base")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH} # its own library, ahead of the runpath
  fi
  rm -rf "$d"
  $MPI -n "$n" "$x" "${dem_opts[@]}" "${extra[@]}" -output_dir "$d" -log_view ascii:"$d.log_view" >"$d.out" 2>&1 || { grep -m5 "ERROR\|error" "$d.out" >&2; exit 1; }
  [ "$kind" = base ] && export LD_LIBRARY_PATH=${LD_LIBRARY_PATH#*:}
  python3 -c "import json;t=json.load(open('$d/summary.json'))['timing'];print((t['dem_seconds']+t.get('cfd_seconds',0))/t['dem_steps_timed'])"
}
declare -A S
kinds=(dry wet)
[ -n "$base" ] && kinds+=(base)
for n in 1 2; do
  for k in "${kinds[@]}"; do S[$k$n]=""; done
  for r in $(seq "$repeats"); do
    for k in "${kinds[@]}"; do S[$k$n]+="$(one $n $k) "; done
  done
  cp "$out/wet$n.log_view" "$out/keep_wet$n.log_view"
  cp "$out/dry$n.log_view" "$out/keep_dry$n.log_view"
done
# the pressure recipes, 1 rank, one run each: the pressure stage per CFD step and its iterations
R=""
for f in "$root"/options/pressure_*.opts; do
  name=$(basename "$f" .opts)
  s=$(one 1 wet -options_file "$f")
  it=$(python3 -c "import csv;r=[float(x['pressure_iterations']) for x in csv.DictReader(open('$out/wet1/timeseries.csv')) if x['pressure_iterations']];print(sum(r)/len(r) if r else float('nan'))")
  R+="$name,$s,$it,$out/$name.log_view;"
  cp "$out/wet1.log_view" "$out/$name.log_view"
done
PYTHONPATH="$root/bench" python3 - "$here/results.md" "$(date -u +%Y-%m-%d)" "$repeats" "$nbench" "$nwarm" "$R" "$out" \
  "${S[dry1]}" "${S[wet1]}" "${S[base1]:-}" "${S[dry2]}" "${S[wet2]}" "${S[base2]:-}" <<'PY'
import statistics as st, sys
from benchtable import log_view_stages as stages
path, day, reps, nbench, nwarm, recipes, out, d1, w1, b1, d2, w2, b2 = sys.argv[1:]
nbench, nwarm = int(nbench), int(nwarm)
f = lambda s: [float(x) for x in s.split()]
d1, w1, b1, d2, w2, b2 = map(f, (d1, w1, b1, d2, w2, b2))
n_cfd = (nbench + nwarm) // 20  # CFD steps of a run (20 DEM sub-steps each)
ms = lambda v: 1e3 * st.median(v)
rows = ["# Cost of the coupling: the paper drum dry and submerged in water\n"]
rows.append(f"Measured {day} on this machine with `bash bench/coupled_drum/run.sh` (median of {reps} runs each, dry and wet")
rows.append("alternating" + (", with a base build's wet run in each round" if b1 else "") + "). Scene: the shared bed (28,548 grains of 2 mm, steel-POM, R = 75 mm, W = 30 mm, 5 rpm), DEM step 5e-5 s;")
rows.append("wet: water, CFD cell 4 mm (38 x 38 x 8 cells), CFD step 1e-3 s = 20 DEM sub-steps (bench/coupled_drum/water.opts: gidaspow_cfdem,")
rows.append(f"trilinear void fraction and interpolation, implicit drag, as the paper cases). Figure: wall seconds per DEM sub-step of {nbench} steps after a {nwarm}-step warm-up, CFD steps included.\n")
head = "| ranks | dry [ms/sub-step] | wet [ms/sub-step] | wet / dry |" + (" base wet [ms/sub-step] | base wet / dry | wet / base wet |" if b1 else "")
rows += [head, "|" + "---|" * (head.count("|") - 1)]
for n, d, w, b in ((1, d1, w1, b1), (2, d2, w2, b2)):
    r = f"| {n} | {ms(d):.3f} | {ms(w):.3f} | {st.median(w) / st.median(d):.3f} |"
    if b: r += f" {ms(b):.3f} | {st.median(b) / st.median(d):.3f} | {st.median(w) / st.median(b):.3f} |"
    rows.append(r)
runs = [("dry 1", d1), ("wet 1", w1), ("base wet 1", b1), ("dry 2", d2), ("wet 2", w2), ("base wet 2", b2)]
rows.append("\nRuns (ms per sub-step): " + "; ".join(f"{k}: " + ", ".join(f"{1e3 * x:.3f}" for x in v) for k, v in runs if v))
for title, p in (("wet, 1 rank", f"{out}/keep_wet1.log_view"), ("wet, 2 ranks", f"{out}/keep_wet2.log_view"), ("dry, 1 rank", f"{out}/keep_dry1.log_view")):
    s = stages(p)
    rows.append(f"\nWhere the time goes ({title}, -log_view stages of the last run, whole run incl. warm-up; per CFD step: over its {n_cfd} CFD steps):\n")
    rows.append("| stage | seconds | share | ms per CFD step |")
    rows.append("|---|---|---|---|")
    for k, (t, pc) in sorted(s.items(), key=lambda kv: -kv[1][0]):
        if t > 0: rows.append(f"| {k} | {t:.3f} | {pc:.1f} % | {1e3 * t / n_cfd:.2f} |")
rows.append("\nThe pressure recipes (options/, 1 rank, one run each): the pressure stage per CFD step, the pressure iterations per")
rows.append("CFD step (the time series' mean) and the whole wet sub-step.\n")
rows.append("| recipe | pressure stage [ms per CFD step] | iterations | wet [ms/sub-step] |")
rows.append("|---|---|---|---|")
for item in filter(None, recipes.split(";")):
    name, sec, it, lv = item.split(",")
    p = stages(lv).get("Pressure solve", (float("nan"), 0))[0]
    rows.append(f"| {name} | {1e3 * p / n_cfd:.2f} | {float(it):.1f} | {1e3 * float(sec):.3f} |")
open(path, "w").write("\n".join(rows) + "\n")
print("\n".join(rows))
PY
