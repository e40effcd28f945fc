#!/usr/bin/env bash
# The fluid in a liquid-filled bed moves only as the grains push it. The reduced study drum
# (cases/reduced_study_base.opts) with POM and glass grains in a liquid 30 times as viscous as
# water (the reduced viscosity sweep's last point) settles 0.3 s and turns 0.2 s. No grain can
# slip through the liquid faster than the largest settling (terminal) speed plus the wall speed
# omega R that the drum gives it, so the largest grain Reynolds number of the time series
# (max_grain_reynolds) must stay below Re_b = rho_f (v_t,max + omega R) d / mu_f (6.3 here;
# the terminal speeds are the start-up line's, summary.json). Checked:
#   - with the default void-fraction kernel (trilinear, continuous in the grain position) at
#     the study's CFD step 1e-3 s and at 2.5e-4 s (measured 3.9 and 3.9: the bound holds and the
#     slip does not grow as the step shrinks);
#   - the control: the divided kernel, which moves a part of a grain to the next cell at once
#     (d(eps)/dt ~ 1/dt_CFD in the continuity equation), at 2.5e-4 s exceeds the bound (measured
#     65; 12 at 1e-3 s) and its start-up says so in a warning. This is the defect that drove the
#     viscosity sweep's POM-glass point at 0.03 Pa s unstable (studies/NOTES.md), so the
#     check is known to catch it.
# Args: tumbler-executable source-dir python3
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1 src=$2 py=$3
scratch
run() { # name options...
  local n=$1
  shift
  "$exe" -options_file "$src/cases/reduced_study_base.opts" -species_density 2363,1382 -fluid_viscosity 0.03 -settle_time 0.3 -t_end 0.2 \
    -monitor_interval 0.02 -output_snapshot_interval 0 -checkpoint_interval 0 -progress_interval 1e9 -output_dir "$d/$n" "$@" > "$d/$n.log" 2>&1 ||
    { cat "$d/$n.log"; echo "FAIL: run $n ($*)"; exit 1; }
}
run default_1e-3
run default_2.5e-4 -fluid_dt 2.5e-4
run divided_2.5e-4 -fluid_dt 2.5e-4 -voidfrac_type divided
"$py" - "$d" "$src/tests/support" <<'PY'
import csv, json, math, sys
d = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from checks import check, status
def measure(n):
    s = json.load(open(f"{d}/{n}/summary.json"))
    p, c = s["inputs"], s["derived"]["coupling"]
    omega = abs(p["drum_rpm"]) * 2 * math.pi / 60
    dmax = max(p["species_diameter"])
    bound = p["fluid_density"] * (max(c["terminal_velocity"]) + omega * p["drum_radius"]) * dmax / p["fluid_viscosity"]
    rows = list(csv.DictReader(open(f"{d}/{n}/timeseries.csv")))
    re = max(float(r["max_grain_reynolds"]) for r in rows)
    return re, bound, p["voidfrac_type"], p["fluid_dt"]
for n in ("default_1e-3", "default_2.5e-4"):
    re, b, k, dt = measure(n)
    check(k == "trilinear", f"{n}: the default kernel is trilinear ({k})")
    check(re < b, f"{n}: largest grain Reynolds number {re:.2f} < {b:.2f} (settling plus wall speed), CFD step {dt:g} s")
re, b, k, dt = measure("divided_2.5e-4")
check(re > b, f"control, divided kernel at {dt:g} s: largest grain Reynolds number {re:.1f} > {b:.2f} (the defect the check is for)")
warned = "warning: -voidfrac_type divided" in open(f"{d}/divided_2.5e-4.log").read()
check(warned, "control: the start-up warns about the divided kernel with d(eps)/dt on")
check("warning" not in open(f"{d}/default_1e-3.log").read(), "the default run prints no warning")
sys.exit(status())
PY
