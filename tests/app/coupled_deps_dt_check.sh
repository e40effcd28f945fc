#!/usr/bin/env bash
# The submerged drum runs stably with d(eps)/dt in the continuity equation and without it
# (-fluid_deps_dt true|false): the demo submerged drum (cases/demo_submerged_drum.opts, 1466 grains
# in water) settles 0.2 s from its inserted cloud (grains falling at up to 0.5 m/s through the
# liquid into a bed: the largest d(eps)/dt the drum sees) and turns 0.3 s at 20 rpm, each way.
# Checked per run, from its time series:
#   - it ends normally (a run that goes unstable stops with an error) and every value is finite;
#   - the continuity residual of the equation it solves (max over cells, reported every row) stays
#     below a tenth of the natural scale omega R / h (1.6 1/s here). It is not the pressure
#     solver's tolerance: the closed projection leaves the net flux through the wall's forcing rows
#     unbalanced and spreads it over the drum (independent of -pressure_ksp_rtol; measured at most
#     0.40 1/s with d(eps)/dt, 0.04 without, trilinear kernel); a run going unstable shows it growing past the bound;
#   - the grains' and the fluid's kinetic energies stay below the load's potential energy over one
#     radius, M g R and M_f g R (measured: 5.5e-3 and 3.5e-3 of it), the largest overlap below 5 % of a
#     diameter, the solid volume exact to 1e-12;
#   - the void fraction of the bed is the packing's (a random packing holds eps ~ 0.4, above the
#     -voidfrac_min clamp of 0.3): at most 3 cells clamped while turning. A bed whose grain volume is
#     misplaced (cells along the wall giving theirs inward) packs its cells to the clamp: 160 of the
#     reduced drum's cells were, and the clamp's moving d(eps)/dt drove the fluid unstable;
# and between the runs: the term changes the fluid (the fluid kinetic energies differ by more than
# 1 % during settling), so the option is not ignored.
# Args: tumbler-executable source-dir python3
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1 src=$2 py=$3
scratch
for v in true false; do
  "$exe" -options_file "$src/cases/demo_submerged_drum.opts" -settle_time 0.2 -t_end 0.3 -monitor_interval 0.01 -output_snapshot_interval 0 \
    -checkpoint_interval 0 -progress_interval 1e9 -fluid_deps_dt $v -output_dir "$d/$v" > "$d/$v.log" 2>&1 || { cat "$d/$v.log"; echo "FAIL: run with -fluid_deps_dt $v"; exit 1; }
done
"$py" - "$d" "$src/tests/support" <<'PY'
import csv, json, math, sys
d = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from checks import check, status
runs = {}
for v in ("true", "false"):
    rows = list(csv.DictReader(open(f"{d}/{v}/timeseries.csv")))
    s = json.load(open(f"{d}/{v}/summary.json"))
    p = s["inputs"]
    R, L, rho_f = p["drum_radius"], p["drum_length"], p["fluid_density"]
    omega, h, g = p["drum_rpm"] * 2 * math.pi / 60, p["fluid_cell"], math.sqrt(sum(x * x for x in p["gravity"]))
    mass = sum(n * r * math.pi * dd ** 3 / 6 for n, r, dd in zip(p["species_count"], p["species_density"], p["species_diameter"]))
    ke_ref, kef_ref = mass * g * R, rho_f * math.pi * R * R * L * g * R
    res_bound = 0.1 * omega * R / h
    vals = [float(x) for r in rows for x in r.values()]
    check(all(math.isfinite(x) for x in vals), f"deps_dt {v}: {len(rows)} rows, every value finite")
    res = max(float(r["continuity_residual"]) for r in rows)
    check(res < res_bound, f"deps_dt {v}: continuity residual at most {res:.3f} 1/s (< {res_bound:.2f}, omega R / (10 h))")
    turning = [r for r in rows if float(r["t"]) > 0]
    ke = max(float(r["kinetic_energy"]) for r in turning) / ke_ref
    kef = max(float(r["fluid_kinetic_energy"]) for r in turning) / kef_ref
    check(ke < 1.0 and kef < 1.0, f"deps_dt {v}: turning, grain KE at most {ke:.1e} of M g R and fluid KE at most {kef:.1e} of M_f g R (< 1)")
    ov = max(float(r["max_overlap_ratio"]) for r in rows)
    check(ov < 0.05, f"deps_dt {v}: largest overlap {ov:.4f} of a diameter (< 0.05)")
    sv = max(abs(float(r["solid_volume_error"])) for r in rows)
    check(sv < 1e-12, f"deps_dt {v}: solid volume error at most {sv:.1e} (< 1e-12)")
    cl = max(int(float(r["clamped_cells"])) for r in turning)
    check(cl <= 3, f"deps_dt {v}: turning, at most {cl} cells at the -voidfrac_min clamp (<= 3)")
    runs[v] = rows
settle = [i for i, r in enumerate(runs["true"]) if float(r["t"]) < 0]
diff = max(abs(float(runs["true"][i]["fluid_kinetic_energy"]) / float(runs["false"][i]["fluid_kinetic_energy"]) - 1) for i in settle[1:])
check(diff > 0.01, f"settling, the fluid kinetic energies with and without d(eps)/dt differ by up to {100 * diff:.1f} % (> 1 %)")
sys.exit(status())
PY
