#!/usr/bin/env bash
# The paper-scale POM-steel drum in water stays stable next to the wall (issue 24). From the state
# of bench/coupled_stability/pom_steel_blowup (28,548 grains at t = 14.55 s, 1.2 revolutions into the
# turning, written on 2 ranks) the case is run to t = 14.7 s on 2 ranks, as the case has it and with
# -coupling_interpolation cell. On b60ce02 one cell one in from the wall (eps at the packing clamp, a
# POM grain at its centre) grew 1.3-1.7 times every 2 ms and the case stopped at t = 14.618 s with the
# grain thrown out of the drum (grain Reynolds number 1,468; 130-160 before); on 6d13daf (the wall
# band's beta out of the correction's weight) the case ran on but the cell interpolation still
# stopped at t = 14.57 s. The grains answered the pressure one CFD step late; with the solids
# correction (the projection counts their answer) both run on. Checked, for each run:
#   - it reaches t = 14.7 s (no unstable stop);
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
for e in "case" "cell -coupling_interpolation cell"; do
  set -- $e
  n=$1
  shift
  "${run[@]}" -options_file "$src/cases/paper_water_pom_steel.opts" -pressure_ksp_rtol 1e-10 -species_density 7803,1382 -fluid_density 1000 \
    -monitor_interval 0.002 -output_dir "$d/$n" -t_end 14.7 -checkpoint_interval 100 -output_snapshot_interval 0 -progress_interval 1e9 \
    -restart "$d/checkpoint.h5" "$@" > "$d/$n.log" 2>&1 || { grep -m1 "unstable run" "$d/$n.log" || tail -5 "$d/$n.log"; bad "$n: the run stopped before t = 14.7 s"; }
  "$py" - "$d/$n" "$(dirname "$0")/../support" "$n" <<'PY' || fail=$((fail + 1))
import csv, json, os, sys
d, name = sys.argv[1], sys.argv[3]
sys.path.insert(0, sys.argv[2])
from checks import check, status
rows = list(csv.DictReader(open(f"{d}/timeseries.csv"))) if os.path.isfile(f"{d}/timeseries.csv") else []
check(len(rows) > 1 and float(rows[-1]["t"]) >= 14.7 - 1e-9, f"{name}: the run reached t = 14.7 s (last row {rows[-1]['t'] if rows else '-'})")
if os.path.isfile(f"{d}/summary.json") and rows:
    s = json.load(open(f"{d}/summary.json"))
    inp = s["inputs"]
    k = max(range(len(inp["species_density"])), key=lambda i: inp["species_density"][i])
    v_t, dk = s["derived"]["coupling"]["terminal_velocity"][k], inp["species_diameter"][k]
    re_t = inp["fluid_density"] * v_t * dk / inp["fluid_viscosity"]
    re = max(float(r["max_grain_reynolds"]) for r in rows[1:])
    check(re < re_t, f"{name}: largest grain Reynolds number {re:.0f} below the heavier species' terminal value {re_t:.0f} (v_t {v_t:.4g} m/s)")
sys.exit(status())
PY
done
[ "$fail" -eq 0 ]
