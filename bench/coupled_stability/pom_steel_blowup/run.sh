#!/usr/bin/env bash
# The paper-scale POM-steel run that goes unstable (outside ctest; issue 24, found 2026-12-22): the
# campaign's point (cases/paper_water_pom_steel.opts, the pressure solve at rtol 1e-10 as the campaign
# ran it) restarted from its checkpoint at t = 14.55 s (checkpoint_t14.55.h5.gz, 2 ranks), run to
# t = 14.7 s once as the case has it and once per experiment below; prints how each run ended (the
# unstable stop, or the largest grain Reynolds number of its rows) and writes results.md here.
#   bash bench/coupled_stability/pom_steel_blowup/run.sh [EXE]      (about 30 s a run on 2 cores)
# T_END=... runs each to another time (results.md then says so).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
exe=$(realpath "${1:-$root/build/tumbler}")
py=${PYTHON:-/usr/bin/python3}
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
gzip -dc "$here/checkpoint_t14.55.h5.gz" > "$d/checkpoint.h5"
rows=()
for e in "case" "solids_correction_off -coupling_solids_correction false" "cell_no_solids_correction -coupling_interpolation cell -coupling_solids_correction false" "deps_dt_off -fluid_deps_dt false" "explicit_drag -coupling_drag_implicit false" "whole_projection -fluid_ib_projection whole" \
         "cell_interpolation -coupling_interpolation cell" "voidfrac_min_0.2 -voidfrac_min 0.2" "smooth_1d -voidfrac_smooth_length 0.002"; do
  set -- $e
  n=$1
  shift
  mpiexec --allow-run-as-root -n 2 "$exe" -options_file "$root/cases/paper_water_pom_steel.opts" -pressure_ksp_rtol 1e-10 -species_density 7803,1382 \
    -fluid_density 1000 -monitor_interval 0.002 -output_dir "$d/$n" -t_end "${T_END:-14.7}" -checkpoint_interval 100 -output_snapshot_interval 0 \
    -progress_interval 600 -restart "$d/checkpoint.h5" "$@" > "$d/$n.log" 2>&1 || true
  row=$("$py" - "$d/$n" "$d/$n.log" "$n" "$*" <<'PY'
import csv, re, sys
d, log, name, opts = sys.argv[1:]
text = open(log).read()
stop = re.search(r"unstable run: (.*)", text)
rows = list(csv.DictReader(open(f"{d}/timeseries.csv"))) if __import__("os").path.isfile(f"{d}/timeseries.csv") else []
re_max = max((float(r["max_grain_reynolds"]) for r in rows[1:]), default=float("nan"))
last = rows[-1]["t"] if rows else "-"
end = ("stopped: " + stop.group(1)[:150].replace("|", "\\|")) if stop else f"reached t = {float(last):.3f} s"
print(f"| {name} | {opts or '(the case)'} | {end} | {re_max:.0f} |")
PY
)
  rows+=("$row")
  echo "$row"
done
{
  echo "# The paper-scale POM-steel blow-up, restarted at t = 14.55 s"
  echo
  echo "From \`bash bench/coupled_stability/pom_steel_blowup/run.sh\` ($(date -u +%Y-%m-%d)); each run from the same checkpoint to"
  echo "t = ${T_END:-14.7} s on 2 ranks. The largest grain Reynolds number over its rows (every 2 ms); steel's terminal value is 1,341,"
  echo "POM's 229, and the run before the blow-up stays at 130-160."
  echo
  echo "| run | options | how it ended | largest grain Re |"
  echo "|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
} > "$here/results.md"
