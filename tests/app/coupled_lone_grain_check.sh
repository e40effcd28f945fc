#!/usr/bin/env bash
# A lone grain settling in still water leaves the liquid quiet, on the grid that used to go unstable.
# One 2 mm grain of 2500 kg/m3, at rest at (0.01, 0.03, 0.02) m in R = 75 mm, W = 60 mm, drum at rest,
# Di Felice drag, 6 mm cells: a 25 x 25 section, where the closed projection's wall rows, built from
# the predicted velocity of their fluid partners, fed the pressure back to themselves and a mode grew
# until the CFL stop at t = 0.16 s (liquid kinetic energy 1.6e-10 J at 0.04 s, 1.9e-5 J at 0.14 s).
# Checked over 0.3 s:
#   - the run ends, and the liquid's kinetic energy stays below the grain's own at its terminal speed
#     (0.5 m v_t^2 with v_t the start-up line's, summary.json), at every monitor row;
#   - mass: the continuity residual (the projection's equation with the wall band's defect handed to
#     the liquid next to it) falls at least 100 times from -pressure_ksp_rtol 1e-6 to 1e-10 (before,
#     the band's defect was spread over the liquid and the residual did not move with the tolerance).
# Args: tumbler-executable python3
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1 py=$2
scratch
printf 'id,species,radius,x,y,z,vx,vy,vz,wx,wy,wz\n0,0,0.001,0.01,0.03,0.02,0,0,0,0,0,0\n' > "$d/one.csv"
run() { # name options...
  local n=$1
  shift
  "$exe" -particles_init "$d/one.csv" -species_density 2500 -species_diameter 0.002 -species_count 1 -fluid navier_stokes \
    -drag_type di_felice -drum_radius 0.075 -drum_length 0.06 -drum_rpm 0 -settle_time 0 -t_end 0.3 -fluid_cell 0.006 \
    -monitor_interval 0.01 -output_snapshot_interval 0 -checkpoint_interval 0 -progress_interval 1e9 -output_dir "$d/$n" "$@" > "$d/$n.log" 2>&1 ||
    { cat "$d/$n.log"; echo "FAIL: run $n ($*)"; exit 1; }
}
run loose -pressure_ksp_rtol 1e-6
run tight -pressure_ksp_rtol 1e-10
"$py" - "$d" "$(dirname "$0")/../support" <<'PY'
import csv, json, math, sys
d = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from checks import check, status
s = json.load(open(f"{d}/tight/summary.json"))
vt = s["derived"]["coupling"]["terminal_velocity"][0]
m = 2500 * math.pi * 0.002 ** 3 / 6
ke_grain = 0.5 * m * vt * vt
rows = {n: list(csv.DictReader(open(f"{d}/{n}/timeseries.csv"))) for n in ("loose", "tight")}
ke = max(float(r["fluid_kinetic_energy"]) for r in rows["tight"])
check(float(rows["tight"][-1]["t"]) >= 0.3 - 1e-9, f"the run reached t = 0.3 s (last row {rows['tight'][-1]['t']})")
check(ke < ke_grain, f"largest liquid kinetic energy {ke:.3g} J below the grain's at its terminal speed {vt:.4g} m/s, {ke_grain:.3g} J")
res = {n: max(float(r["continuity_residual"]) for r in rows[n][1:]) for n in rows}
check(res["loose"] >= 100 * res["tight"], f"largest continuity residual {res['loose']:.3g} 1/s at rtol 1e-6 and {res['tight']:.3g} 1/s at 1e-10: fell {res['loose'] / max(res['tight'], 1e-300):.0f} times (>= 100)")
sys.exit(status())
PY
