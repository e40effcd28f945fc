#!/usr/bin/env bash
# The paper-scale POM-steel drum in water stays stable next to the wall (issue 24). From the state
# of bench/coupled_stability/pom_steel_blowup (28,548 grains at t = 14.55 s, 1.2 revolutions into the
# turning, written on 2 ranks) the case is run to t = 14.7 s on 2 ranks. On the build before the fix
# one cell one in from the wall (eps at the packing clamp, a POM grain at its centre) grew 1.3-1.7
# times every 2 ms and the run stopped at t = 14.618 s with the grain thrown out of the drum (grain
# Reynolds number 1,468; 130-160 before): that cell's faces took the wall band's beta into the
# pressure correction's weight and the band's d(eps)/dt into their continuity together. Checked:
#   - the run reaches t = 14.7 s (no unstable stop);
#   - no grain slips faster than the heavier species' terminal velocity: the largest grain Reynolds
#     number of every row below rho v_t d / mu of steel (start-up line's v_t, summary.json).
# Args: tumbler-executable source-dir python3 mpiexec [mpiexec flags...]
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1 src=$2 py=$3
shift 3
scratch
launcher "$exe" 2 "$@"
gzip -dc "$src/bench/coupled_stability/pom_steel_blowup/checkpoint_t14.55.h5.gz" > "$d/checkpoint.h5"
"${run[@]}" -options_file "$src/cases/paper_water_pom_steel.opts" -pressure_ksp_rtol 1e-10 -species_density 7803,1382 -fluid_density 1000 \
  -monitor_interval 0.002 -output_dir "$d/run" -t_end 14.7 -checkpoint_interval 100 -output_snapshot_interval 0 -progress_interval 1e9 \
  -restart "$d/checkpoint.h5" > "$d/run.log" 2>&1 || { grep -m1 "unstable run" "$d/run.log" || tail -5 "$d/run.log"; bad "the run stopped before t = 14.7 s"; }
"$py" - "$d/run" "$(dirname "$0")/../support" <<'PY'
import csv, json, os, sys
d = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from checks import check, status
rows = list(csv.DictReader(open(f"{d}/timeseries.csv"))) if os.path.isfile(f"{d}/timeseries.csv") else []
check(len(rows) > 1 and float(rows[-1]["t"]) >= 14.7 - 1e-9, f"the run reached t = 14.7 s (last row {rows[-1]['t'] if rows else '-'})")
if os.path.isfile(f"{d}/summary.json") and rows:
    s = json.load(open(f"{d}/summary.json"))
    inp = s["inputs"]
    k = max(range(len(inp["species_density"])), key=lambda i: inp["species_density"][i])
    v_t, dk = s["derived"]["coupling"]["terminal_velocity"][k], inp["species_diameter"][k]
    re_t = inp["fluid_density"] * v_t * dk / inp["fluid_viscosity"]
    re = max(float(r["max_grain_reynolds"]) for r in rows[1:])
    check(re < re_t, f"largest grain Reynolds number {re:.0f} below the heavier species' terminal value {re_t:.0f} (v_t {v_t:.4g} m/s)")
sys.exit(status())
PY
[ "$fail" -eq 0 ]
