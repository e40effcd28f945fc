#!/usr/bin/env bash
# Memory per grain (issue 9; outside ctest): the peak resident size of a short run of the paper
# drum (bench/dem_drum/paper_drum.opts, the shared bed) above that of a 20-grain run of the
# same scene, divided by the grain count; the bed stacked 4 and 16 times along the axis in a drum
# 4 and 16 times as long (114 k and 457 k grains) to show it is flat; the DEM2020 bed (2:1 sizes);
# LAMMPS on the paper bed, measured the same way (Debian package lammps).
#   bash bench/memory/run.sh [STEPS]          writes bench/memory/results.md
# STEPS (default 200 at dt 5e-5 s) includes neighbour rebuilds, sorts and the monitor rows: the
# peak is that of a running solver, not of the set-up.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
steps=${1:-200}
exe=${TUMBLER_EXE:-$root/build/tumbler}
shared=$root/../shared/bench
[ -x "$exe" ] || { echo "build tumbler first ($exe)" >&2; exit 2; }
command -v lmp > /dev/null || apt-get install -y -qq lammps > /dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
opts=$root/bench/dem_drum/paper_drum.opts
T=$(/usr/bin/python3 -c "print($steps*5e-5)")

peak() { /usr/bin/time -f %M "$@" 2>&1 > /dev/null | tail -1; } # peak resident size [KiB] of one command
/usr/bin/python3 - "$shared/lammps-drum/bed.csv" "$shared/dem2020-drum/bed.csv" "$out" <<'PY'
import csv, sys
src, d20, out = sys.argv[1], sys.argv[2], sys.argv[3]
def write(name, rs):
    with open(f"{out}/{name}", "w", newline="") as f:
        w = csv.DictWriter(f, rs[0].keys()); w.writeheader(); w.writerows(rs)
def twenty(rs): # 10 grains of each species
    return [r for r in rs if r["species"] == "0"][:10] + [r for r in rs if r["species"] == "1"][:10]
rows = list(csv.DictReader(open(src)))
write("bed20.csv", twenty(rows))
write("d20.csv", twenty(list(csv.DictReader(open(d20)))))
# the bed stacked k times along the axis (W = 0.03 m each)
for k in (4, 16):
    rs = []
    for c in range(k):
        for r in rows:
            q = dict(r); q["id"] = str(c * len(rows) + int(r["id"])); q["z"] = repr(float(r["z"]) + 0.03 * c); rs.append(q)
    write(f"bed_x{k}.csv", rs)
PY
n0=$(($(wc -l < "$shared/lammps-drum/bed.csv") - 1))
per() { /usr/bin/python3 -c "print(f'{($1 - $2) * 1024 / $3:.0f}')"; }
base=$(peak "$exe" -options_file "$opts" -particles_init "$out/bed20.csv" -species_count 10,10 -t_end "$T" -output_dir "$out/o")
rows=()
for k in 1 4 16; do
  bed=$shared/lammps-drum/bed.csv
  [ "$k" = 1 ] || bed=$out/bed_x$k.csv
  n=$((n0 * k))
  kb=$(peak "$exe" -options_file "$opts" -particles_init "$bed" -drum_length "$(/usr/bin/python3 -c "print(0.03*$k)")" -species_count "$((n / 2)),$((n / 2))" -t_end "$T" -output_dir "$out/o")
  rows+=("| tumbler, paper drum, W = $k x 30 mm | $n | $kb | $(per "$kb" "$base" "$n") |")
  echo "${rows[-1]}"
done
# DEM2020: 30,000 grains of 2 mm and 8,000 of 4 mm (a 4 mm grain touches up to ~32 at once)
d20=$root/cases/dem2020_drum.opts
b20=$(peak "$exe" -options_file "$d20" -particles_init "$out/d20.csv" -species_count 10,10 -t_end 2e-4 -output_dir "$out/o")
k20=$(peak "$exe" -options_file "$d20" -particles_init "$shared/dem2020-drum/bed.csv" -t_end 2e-4 -output_dir "$out/o")
rows+=("| tumbler, DEM2020 drum (2:1 sizes), 80 steps | 38000 | $k20 | $(per "$k20" "$b20" 38000) |")
echo "${rows[-1]}"
# LAMMPS on the paper bed and on its 20 grains (the shared input; nbench steps after nwarm)
/usr/bin/python3 "$shared/lammps-drum/csv2data.py" "$shared/lammps-drum/bed.csv" "$out/bed.data" 7803 1382 > /dev/null
/usr/bin/python3 "$shared/lammps-drum/csv2data.py" "$out/bed20.csv" "$out/bed20.data" 7803 1382 > /dev/null
lrun() { peak lmp -in "$shared/lammps-drum/drum.in" -var data "$1" -var nwarm 0 -var nbench "$steps" -log none -screen none; }
l0=$(lrun "$out/bed20.data")
l1=$(lrun "$out/bed.data")
rows+=("| LAMMPS $(dpkg-query -W -f '${Version}' lammps 2> /dev/null || echo), paper drum | $n0 | $l1 | $(per "$l1" "$l0" "$n0") |")
echo "${rows[-1]}"
{
  echo "# Memory per grain"
  echo
  echo "From \`bash bench/memory/run.sh\` ($(date -u +%Y-%m-%d), 1 rank, $steps steps at 5e-5 s): peak resident size"
  echo "of the run above that of a 20-grain run of the same scene ($base KiB for tumbler's paper drum, $b20 KiB for"
  echo "its DEM2020 drum, $l0 KiB for LAMMPS), per grain. The goal (issue 9): at most 1.0 kB per grain on the paper drum,"
  echo "flat as the grain count grows."
  echo
  echo "| run | grains | peak RSS [KiB] | bytes per grain |"
  echo "|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
} > "$here/results.md"
echo "wrote $here/results.md"
