#!/usr/bin/env bash
# DEM performance benchmark (outside ctest): the paper-scale dry drum from the same bed
# state, tumbler and LAMMPS side by side on this machine, on 1 and 2 ranks, interleaved
# (A B A B ...) so that drift of a shared machine hits both alike.
#   bash bench/dem_drum/run.sh [BED_CSV] [REPEATS]
# BED_CSV defaults to shared/bench/lammps-drum/bed.csv beside the checkout. Needs the
# Debian package lammps (installed if missing). Writes bench/dem_drum/results.md.
# At 5 and 30 rpm (RPMS="5 30"; the faster drum has more collisions and rebuilds). With
# TUMBLER_EXE_NATIVE set (a build configured with -DTUMBLER_MARCH=native) that build is timed
# in the same rounds too.
# Figure: particle-steps/s/core = grains x timed steps / (wall time of the timed steps x ranks).
# tumbler times its steps itself (summary.json, after a warm-up of 500 steps); LAMMPS'
# "Loop time" of its second run (after the same warm-up) is used.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
bed=${1:-$root/../shared/bench/lammps-drum/bed.csv}
repeats=${2:-3}
lmpdir=$(dirname "$bed")
nbench=${NBENCH:-3000}
nwarm=${NWARM:-500}
exe=${TUMBLER_EXE:-$root/build/tumbler}
command -v lmp >/dev/null || { apt-get install -y -qq lammps >/dev/null; }
[ -x "$exe" ] || { echo "build tumbler first ($exe)" >&2; exit 2; }
out=$(mktemp -d)
python3 "$lmpdir/csv2data.py" "$bed" "$out/bed.data" 7803 1382 >/dev/null
MPI="mpiexec --allow-run-as-root --bind-to core"
dt=5e-5
warm_t=$(python3 -c "print($nwarm*$dt)")
total_t=$(python3 -c "print(($nwarm+$nbench)*$dt)")

rpms=${RPMS:-5 30}
native=${TUMBLER_EXE_NATIVE:-}
tumbler_run() { # ranks rpm [exe] -> particle-steps/s/core of the steps after the warm-up, rebuilds per 1000 steps
  local n=$1 rpm=$2 x=${3:-$exe} d=$out/t$1_$2
  rm -rf "$d"
  $MPI -n "$n" "$x" -options_file "$here/paper_drum.opts" -particles_init "$bed" -t_end "$total_t" -drum_rpm "$rpm" \
       -timing_warmup_steps $nwarm -output_dir "$d" -log_view ascii:"$d/log_view.txt" >"$d.out" 2>&1 || { grep -m5 "ERROR" "$d.out" >&2; exit 1; }
  python3 -c "import json;s=json.load(open('$d/summary.json'));t=s['timing'];f=s['final'];print('%s:%.1f' % (t['particle_steps_per_second_per_core'], 1000.0*f['neighbor_rebuilds']/f['steps']))"
}
lammps_run() {
  local n=$1 rpm=$2
  $MPI -n "$n" lmp -in "$lmpdir/drum.in" -var data "$out/bed.data" -var nbench $nbench -var nwarm $nwarm -var rpm "$rpm" -log "$out/l$n.log" -screen none
  python3 - "$out/l$n.log" "$n" "$nbench" <<'PY'
import re,sys
loops=[float(m.group(1)) for m in re.finditer(r"Loop time of ([0-9.eE+-]+) on", open(sys.argv[1]).read())]
print(28548*int(sys.argv[3])/(loops[-1]*int(sys.argv[2])))
PY
}
# memory: peak resident size of a short 1-rank run on the bed, less that of a run with 20 grains
peak_kb() { /usr/bin/time -f "%M" "$@" 2>&1 >/dev/null | tail -n 1; }
mem_bed=$(peak_kb "$exe" -options_file "$here/paper_drum.opts" -particles_init "$bed" -t_end 0.005 -output_dir "$out/m1")
mem_base=$(peak_kb "$exe" -options_file "$here/paper_drum.opts" -species_count 10,10 -settle_time 0 -t_end 0.005 -output_dir "$out/m0")
declare -A T L N
for rpm in $rpms; do
  for n in 1 2; do
    T[$rpm,$n]=""; L[$rpm,$n]=""; N[$rpm,$n]=""
    for r in $(seq "$repeats"); do
      T[$rpm,$n]+="$(tumbler_run $n $rpm) "
      L[$rpm,$n]+="$(lammps_run $n $rpm) "
      [ -z "$native" ] || N[$rpm,$n]+="$(tumbler_run $n $rpm "$native") "
    done
    cp "$out/t${n}_$rpm/log_view.txt" "$out/lv_${rpm}_$n.txt"
  done
done
args=()
for rpm in $rpms; do args+=("$rpm" "${T[$rpm,1]}" "${L[$rpm,1]}" "${T[$rpm,2]}" "${L[$rpm,2]}" "${N[$rpm,1]}" "${N[$rpm,2]}" "$out/lv_${rpm}_1.txt" "$out/lv_${rpm}_2.txt"); done
python3 - "$here/results.md" "$(date -u +%Y-%m-%d)" "$(nproc)" "$mem_bed" "$mem_base" "$repeats" "$nwarm" "$nbench" "${args[@]}" <<'PY'
import statistics as st, sys
path, day, cores, mem_bed, mem_base, repeats, nwarm, nbench = sys.argv[1:9]
rest = sys.argv[9:]
m = st.median
def runs(s):  # "rate:rebuilds ..." or "rate ..."
    return [float(x.split(":")[0]) for x in s.split()], [float(x.split(":")[1]) for x in s.split() if ":" in x]
def events(p):
    rows = []
    for line in open(p):
        if line.startswith("DEM"):
            w = line.split()
            rows.append((w[0], float(w[3])))
    tot = sum(v for _, v in rows)
    return ", ".join(f"{k} {100*v/tot:.0f} %" for k, v in rows)
table, split, listing = [], [], []
native = False
for k in range(0, len(rest), 9):
    rpm, t1, l1, t2, l2, n1, n2, lv1, lv2 = rest[k:k + 9]
    (t1, b1), (t2, b2) = runs(t1), runs(t2)
    l1, l2 = [float(x) for x in l1.split()], [float(x) for x in l2.split()]
    n1, n2 = runs(n1)[0], runs(n2)[0]
    native = native or bool(n1)
    for n, t, l, b, nat in ((1, t1, l1, b1, n1), (2, t2, l2, b2, n2)):
        cells = f"| {rpm} | {n} | {m(t):.3g} | {m(l):.3g} | {m(t)/m(l):.2f} | {m(b):.1f} |"
        if nat:
            cells += f" {m(nat):.3g} | {m(nat)/m(l):.2f} |"
        table.append(cells)
    table.append(f"| {rpm} | efficiency on 2 ranks | tumbler {m(t2)/m(t1)*100:.0f} % | LAMMPS {m(l2)/m(l1)*100:.0f} % | | |" + (f" {m(n2)/m(n1)*100:.0f} % | |" if n1 else ""))
    split.append(f"- {rpm} rpm, 1 rank: {events(lv1)}; 2 ranks: {events(lv2)}.")
    listing.append(f"- {rpm} rpm: tumbler 1 rank {t1}, LAMMPS 1 rank {l1}, tumbler 2 ranks {t2}, LAMMPS 2 ranks {l2}" + (f", tumbler -march=native 1 rank {n1}, 2 ranks {n2}" if n1 else "") + ".")
head = "| rpm | ranks | tumbler particle-steps/s/core | LAMMPS particle-steps/s/core | ratio tumbler/LAMMPS | tumbler rebuilds per 1000 steps |"
rule = "|---|---|---|---|---|---|"
if native:
    head += " tumbler -march=native | ratio native/LAMMPS |"
    rule += "---|---|"
nl = "\n"
with open(path, "w") as o:
    o.write(f"""# DEM benchmark: paper-scale dry drum, tumbler vs LAMMPS

Produced by `bash bench/dem_drum/run.sh` on {day} ({cores} cores, both codes in one go,
interleaved, {repeats} runs each; median shown, all runs listed). Scene: 28,548 grains (steel + POM,
2 mm) in R = 75 mm, W = 30 mm, E = 5 MPa, e = 0.5, mu_s = 0.3, mu_r = 0.0002,
dt = 5e-5 s, skin 0.4 mm, from shared/bench/lammps-drum/bed.csv (settled at 5 rpm; the 30 rpm runs
start from it, the bed accelerating); {nwarm} warm-up steps, then {nbench} timed.{" The -march=native column is a build configured with -DTUMBLER_MARCH=native, timed in the same rounds." if native else ""}

{head}
{rule}
{nl.join(table)}

Memory: peak resident size {int(mem_bed)/1024:.0f} MiB for the 28,548 grains against {int(mem_base)/1024:.0f} MiB for 20 grains (PETSc and MPI
themselves): {(int(mem_bed)-int(mem_base))*1024/28548:.0f} bytes per grain, 1 rank.

Where tumbler's DEM time goes (-log_view events, last run of each):
{nl.join(split)}

All runs (particle-steps/s/core):
{nl.join(listing)}

Notes: both codes run the same bed, drum, materials, step and skin, but not the same damping
and rolling laws: LAMMPS uses Tsuji damping with the input 0.367 (which returns e = 0.50 in its
own collision tests) and SDS rolling; tumbler uses Hertz + Tsuji-form damping calibrated to e
and constant-directional-torque rolling (README, Physics). LAMMPS checks its neighbour list
every step, as tumbler does (rebuilt only past half the skin).
""")
print(open(path).read())
PY
