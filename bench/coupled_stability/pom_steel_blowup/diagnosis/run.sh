#!/usr/bin/env bash
# The diagnosis of the POM-steel blow-up (issue 24): the build the campaign ran (b60ce02) with one
# rule of the closed projection put back as it was before, or one use of the wall band's beta
# taken out, each switched by an environment variable of a patch made for this diagnosis only
# (diag_rules.diff, diag_weight.diff; never part of the product). Each variant restarts
# ../checkpoint_t14.55.h5.gz to t = 16 s on 2 ranks and prints how it ended and the largest grain
# Reynolds number. Builds two trees in a scratch folder (some minutes each on 2 cores).
#   bash bench/coupled_stability/pom_steel_blowup/diagnosis/run.sh
# Variables of diag_rules.diff: X_SRC (the drag reaction as before the issue-24 fix: half to each
# fluid face of a cell, the rest dropped), X_DEF (the wall band's continuity defect spread over the
# liquid as before), X_NODONOR (no cell hands its share to the nearest fluid faces), X_HALF (a cell
# with one fluid face gives it half). diag_weight.diff (the band hands its force over explicitly,
# without beta): X_V=1 the band's beta in the momentum rows only, X_V=2 in the pressure
# correction's weight only.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../../.." && pwd)
py=${PYTHON:-/usr/bin/python3}
d=$(mktemp -d)
trap 'git -C "$root" worktree remove --force "$d/rules" 2>/dev/null || true; git -C "$root" worktree remove --force "$d/weight" 2>/dev/null || true; rm -rf "$d"' EXIT
gzip -dc "$here/../checkpoint_t14.55.h5.gz" > "$d/checkpoint.h5"
for p in rules weight; do
  git -C "$root" worktree add --detach "$d/$p" b60ce02 > /dev/null
  git -C "$d/$p" apply "$here/diag_$p.diff"
  cmake -S "$d/$p" -B "$d/$p/build" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF > /dev/null
  cmake --build "$d/$p/build" -j2 --target tumbler > /dev/null
done
variant() { # tree name VAR=value...
  local tree=$1 n=$2
  shift 2
  env "$@" LD_LIBRARY_PATH="$d/$tree/build" mpiexec --allow-run-as-root -n 2 "$d/$tree/build/tumbler" \
    -options_file "$root/cases/paper_water_pom_steel.opts" -pressure_ksp_rtol 1e-10 -species_density 7803,1382 -fluid_density 1000 \
    -monitor_interval 0.002 -output_dir "$d/$n" -t_end 16 -checkpoint_interval 100 -output_snapshot_interval 0 -progress_interval 600 \
    -restart "$d/checkpoint.h5" > "$d/$n.log" 2>&1 || true
  "$py" - "$d/$n" "$d/$n.log" "$n" "$*" <<'PY'
import csv, os, re, sys
d, log, name, env = sys.argv[1:]
stop = re.search(r"unstable run: (.{0,120})", open(log).read())
rows = list(csv.DictReader(open(f"{d}/timeseries.csv"))) if os.path.isfile(f"{d}/timeseries.csv") else []
re_max = max((float(r["max_grain_reynolds"]) for r in rows[1:]), default=float("nan"))
end = ("stopped at t = " + rows[-1]["t"][:6] + " s: " + stop.group(1)) if stop else f"reached t = {float(rows[-1]['t']):.3f} s"
print(f"| {name} | {env or '-'} | {end} | {re_max:.0f} |")
PY
}
echo "| variant | switch | how it ended | largest grain Re |"
echo "|---|---|---|---|"
variant rules as_run
for v in X_SRC X_DEF X_NODONOR X_HALF; do variant rules "$v" "$v=1"; done
variant weight band_beta_momentum_only X_V=1
variant weight band_beta_correction_only X_V=2
variant weight band_explicit X_V=0
