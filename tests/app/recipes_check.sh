#!/usr/bin/env bash
# Every pressure-solver recipe in options/ runs a submerged drum, on 1 and 2 ranks: the design card
# promises solver experiments from the command line, and a recipe whose options the run refuses
# (block Jacobi reads -pressure_sub_* only when it is set up) or whose solve fails is a broken promise.
# The demo submerged drum (cases/demo_submerged_drum.opts) settles 0.02 s and turns 0.02 s with each
# recipe; checked: the run ends, the pressure solve iterated at every row after the first, and the
# continuity residual is within 1e-6 of omega R / h (the demo case solves to the built-in -pressure_ksp_rtol 1e-10; a recipe sets the solver and preconditioner, not the tolerance).
# Args: tumbler-executable source-dir python3 [mpiexec flags...]
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1 src=$2 py=$3
shift 3
mpi=("$@")
scratch
for o in "$src"/options/*.opts; do
  for n in 1 2; do
    name=$(basename "$o" .opts)_np$n
    cmd=("$exe")
    [ "$n" -gt 1 ] && cmd=("${mpi[@]}" -n "$n" "$exe")
    if ! "${cmd[@]}" -options_file "$src/cases/demo_submerged_drum.opts" -options_file "$o" -settle_time 0.02 -t_end 0.02 -monitor_interval 0.01 \
      -output_snapshot_interval 0 -checkpoint_interval 0 -progress_interval 1e9 -output_dir "$d/$name" > "$d/$name.log" 2>&1; then
      echo "FAIL $name: the run stopped: $(grep -m1 -i "error" "$d/$name.log" | cut -c1-300)"
      fail=1
      continue
    fi
    "$py" - "$d/$name" "$name" <<'PY' || fail=1
import csv, json, math, sys
d, name = sys.argv[1:]
rows = list(csv.DictReader(open(f"{d}/timeseries.csv")))
s = json.load(open(f"{d}/summary.json"))
p = s["inputs"]
omega = abs(p["drum_rpm"]) * 2 * math.pi / 60
bound = 1e-6 * omega * p["drum_radius"] / p["fluid_cell"]
its = [int(float(r["pressure_iterations"])) for r in rows[1:]]
res = max(float(r["continuity_residual"]) for r in rows[1:])
ok = all(i > 0 for i in its) and res <= bound
print(("ok   " if ok else "FAIL ") + f"{name}: pressure iterations {its}, largest continuity residual {res:.3g} 1/s (bound {bound:.3g})")
sys.exit(0 if ok else 1)
PY
  done
done
exit $fail
