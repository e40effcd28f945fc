#!/usr/bin/env bash
# Parallel efficiency on 2 ranks, paired (outside ctest, about 5 min): the paper drum benchmark
# (paper_drum.opts, the shared bed) on 1 rank and on 2 ranks in adjacent runs, PAIRS times per rpm,
# the order inside a pair alternating, so that a drift of a shared machine's speed hits the two
# runs of a pair alike. Each pair gives one efficiency, rate on 2 ranks / rate on 1 rank (both
# particle-steps/s/core of the timed steps, summary.json); the median and spread over the pairs
# are reported. run.sh's efficiency compares medians of runs minutes apart, which a machine
# whose speed wanders between them (this one: whole runs 0.86-1.39 times the median) can move by
# more than the effect measured.
#   bash bench/dem_drum/efficiency.sh [PAIRS] [BED_CSV]      # writes efficiency.md here
# RPMS (default "5 30"), NSTEPS timed steps after NWARM warm-up steps (default 2000 and 300).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
pairs=${1:-10}
bed=${2:-$root/../shared/bench/lammps-drum/bed.csv}
exe=${TUMBLER_EXE:-$root/build/tumbler}
rpms=${RPMS:-5 30}
nsteps=${NSTEPS:-2000}
nwarm=${NWARM:-300}
[ -x "$exe" ] || { echo "build tumbler first ($exe)" >&2; exit 2; }
[ -e "$bed" ] || { echo "no bed file $bed" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
t_end=$(python3 -c "print(($nwarm + $nsteps) * 5e-5)")
rate() { # ranks rpm -> particle-steps/s/core of the timed steps
  local d=$out/r$1_$2
  rm -rf "$d"
  mpiexec --allow-run-as-root --bind-to core -n "$1" "$exe" -options_file "$here/paper_drum.opts" -particles_init "$bed" -t_end "$t_end" -drum_rpm "$2" \
          -timing_warmup_steps "$nwarm" -output_dir "$d" > "$d.out" 2>&1 || { grep -m5 "ERROR\|error" "$d.out" >&2; exit 1; }
  python3 -c "import json; print(json.load(open('$d/summary.json'))['timing']['particle_steps_per_second_per_core'])"
}
args=()
for rpm in $rpms; do
  list=""
  for k in $(seq "$pairs"); do
    if (( k % 2 )); then one=$(rate 1 "$rpm"); two=$(rate 2 "$rpm"); else two=$(rate 2 "$rpm"); one=$(rate 1 "$rpm"); fi
    list+="$one:$two "
  done
  args+=("$rpm" "$list")
done
python3 - "$here/efficiency.md" "$(date -u +%Y-%m-%d)" "$(nproc)" "$pairs" "$nwarm" "$nsteps" "$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)" "${args[@]}" <<'PY'
import statistics as st, sys
path, day, cores, pairs, nwarm, nsteps, rev = sys.argv[1:8]
rest = sys.argv[8:]
lines = ["# Parallel efficiency on 2 ranks, paired", "",
         f"Produced by `bash bench/dem_drum/efficiency.sh {pairs}` on {day} ({cores} cores, build {rev}): the paper drum",
         f"benchmark (paper_drum.opts, the shared bed, 28,548 grains) on 1 rank and on 2 ranks in adjacent runs, {pairs} pairs per rpm,",
         f"the order inside a pair alternating; {nwarm} warm-up steps, then {nsteps} timed. Efficiency of a pair = its 2-rank",
         "particle-steps/s/core over its 1-rank one.", "",
         "| rpm | pairs | efficiency median | quartiles | min - max | 1 rank median [particle-steps/s/core] | 2 ranks median |",
         "|---|---|---|---|---|---|---|"]
detail = []
for i in range(0, len(rest), 2):
    rpm, runs = rest[i], [tuple(map(float, p.split(":"))) for p in rest[i + 1].split()]
    eff = sorted(b / a for a, b in runs)
    q = st.quantiles(eff, n=4) if len(eff) > 1 else [eff[0]] * 3
    lines.append(f"| {rpm} | {len(eff)} | {100 * st.median(eff):.0f} % | {100 * q[0]:.0f}-{100 * q[2]:.0f} % | {100 * eff[0]:.0f}-{100 * eff[-1]:.0f} % "
                 f"| {st.median(a for a, _ in runs):.3g} | {st.median(b for _, b in runs):.3g} |")
    detail.append(f"- {rpm} rpm (1 rank, 2 ranks): " + ", ".join(f"({a:.3g}, {b:.3g})" for a, b in runs))
lines += ["", "All pairs (particle-steps/s/core), in the order run:"] + detail
open(path, "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
