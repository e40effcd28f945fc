#!/usr/bin/env bash
# What lagging the pressure preconditioner buys (outside ctest): the paper-scale submerged drum
# of run.sh (the shared bed, 28,548 grains, water, the trilinear void fraction the study runs
# with) for 0.1 s = 100 CFD steps on 1 rank, each -fluid_pressure_pc_lag N (5, 10, 20) paired
# with a run at lag 1 (GAMG built every step, the default) just before it: on a machine whose
# speed drifts, only the ratio within a pair means something.
#   bash bench/coupled_drum/pc_lag.sh [BED_CSV] [PAIRS]
# Per lag: the median over the pairs of wall time (summary.json total_seconds) and of the
# -log_view stage "Pressure solve" over lag 1's, the pressure iterations per CFD step
# (timeseries.csv every 5 ms) and the largest continuity residual (the solves converge to the
# same tolerance whatever the lag: the check that the lag costs no accuracy). Writes
# bench/coupled_drum/pc_lag.md.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
bed=${1:-$root/../shared/bench/lammps-drum/bed.csv}
pairs=${2:-3}
exe=${TUMBLER_EXE:-$root/build/tumbler}
[ -x "$exe" ] || { echo "build tumbler first ($exe)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
lags=(5 10 20)
opts=(-options_file "$root/bench/dem_drum/paper_drum.opts" -particles_init "$bed" -options_file "$here/water.opts"
      -voidfrac_type trilinear -t_end 0.1 -monitor_interval 0.005)
one() { # lag name
  local d=$out/$2
  "$exe" "${opts[@]}" -fluid_pressure_pc_lag "$1" -output_dir "$d" -log_view ascii:"$d.log_view" > "$d.out" 2>&1 ||
    { grep -m5 "ERROR" "$d.out" >&2; exit 1; }
}
for r in $(seq "$pairs"); do
  for lag in "${lags[@]}"; do
    one 1 "base${lag}_$r"
    one "$lag" "lag${lag}_$r"
  done
done
PYTHONPATH="$root/bench" python3 - "$out" "$here/pc_lag.md" "$pairs" "$(date -u +%Y-%m-%d)" "${lags[@]}" <<'PY'
import csv, json, statistics as st, sys
from benchtable import log_view_stages
out, path, pairs, day, *lags = sys.argv[1:]
pairs = int(pairs)
def run(d):
    wall = json.load(open(f"{d}/summary.json"))["timing"]["total_seconds"]
    ts = [x for x in csv.DictReader(open(f"{d}/timeseries.csv")) if float(x["t"]) > 0]
    return (wall, log_view_stages(f"{d}.log_view").get("Pressure solve", (float("nan"),))[0], [float(x["pressure_iterations"]) for x in ts],
            [abs(float(x["continuity_residual"])) for x in ts])
rows = []
base_its, base_res, base_wall, base_p = [], [], [], []
for lag in lags:
    rw, rp, its, res, walls = [], [], [], [], []
    for r in range(1, pairs + 1):
        b, a = run(f"{out}/base{lag}_{r}"), run(f"{out}/lag{lag}_{r}")
        rw.append(a[0] / b[0]); rp.append(a[1] / b[1]); its += a[2]; res += a[3]; walls.append(f"{b[0]:.1f}/{a[0]:.1f}")
        base_its += b[2]; base_res += b[3]; base_wall.append(b[0]); base_p.append(b[1])
    rows.append(f"| {lag} | {st.median(rw):.3f} ({min(rw):.3f}-{max(rw):.3f}) | {st.median(rp):.3f} ({min(rp):.3f}-{max(rp):.3f}) | "
                f"{st.mean(its):.1f} | {max(res):.2e} | {', '.join(walls)} |")
text = [
    "# Lagging the pressure preconditioner: the paper-scale submerged drum",
    "",
    f"Measured {day} on this machine with `bash bench/coupled_drum/pc_lag.sh` ({pairs} pairs per lag, each run at the lag",
    "right after one at lag 1). Scene: the shared bed (28,548 grains, steel-POM, R = 75 mm, 5 rpm) in water",
    "(bench/coupled_drum/water.opts with the trilinear void fraction), 0.1 s = 100 CFD steps of 38 x 38 x 8 cells, 1 rank.",
    "`-fluid_pressure_pc_lag N` builds GAMG every N-th CFD step; the CG solve still converges to rtol 1e-10.",
    "",
    f"Lag 1 (every step): wall {st.median(base_wall):.1f} s, pressure stage {st.median(base_p):.2f} s (medians of {len(base_wall)} runs),",
    f"{st.mean(base_its):.1f} pressure iterations per step, largest continuity residual {max(base_res):.2e} 1/s.",
    "",
    "| lag | wall / lag 1 (pairs' range) | pressure stage / lag 1 | pressure iterations per step | max continuity residual [1/s] | wall lag 1 / lag N per pair [s] |",
    "|---|---|---|---|---|---|",
] + rows
open(path, "w").write("\n".join(text) + "\n")
print("\n".join(text))
PY
