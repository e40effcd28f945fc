#!/usr/bin/env bash
# DEM performance benchmark (outside ctest): the paper-scale dry drum from the same bed
# state, tumbler and LAMMPS side by side on this machine, on 1 and 2 ranks, interleaved
# (A B A B ...) so that drift of a shared machine hits both alike.
#   bash tests/bench/dem_drum/run.sh [BED_CSV] [REPEATS]
# BED_CSV defaults to shared/bench/lammps-drum/bed.csv beside the checkout. Needs the
# Debian package lammps (installed if missing). Writes tests/bench/dem_drum/results.md.
# Figure: particle-steps/s/core = grains x timed steps / (wall time of the timed steps x ranks).
# tumbler times its steps itself (summary.json, after a warm-up of 500 steps); LAMMPS'
# "Loop time" of its second run (after the same warm-up) is used.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../../.." && pwd)
bed=${1:-$root/../shared/bench/lammps-drum/bed.csv}
repeats=${2:-3}
lmpdir=$(dirname "$bed")
nbench=3000
nwarm=500
exe=${TUMBLER_EXE:-$root/build/tumbler}
command -v lmp >/dev/null || { apt-get install -y -qq lammps >/dev/null; }
[ -x "$exe" ] || { echo "build tumbler first ($exe)" >&2; exit 2; }
out=$(mktemp -d)
python3 "$lmpdir/csv2data.py" "$bed" "$out/bed.data" 7803 1382 >/dev/null
MPI="mpiexec --allow-run-as-root --bind-to core"
dt=5e-5
warm_t=$(python3 -c "print($nwarm*$dt)")
total_t=$(python3 -c "print(($nwarm+$nbench)*$dt)")

tumbler_run() { # ranks -> particle-steps/s/core of the steps after the warm-up
  local n=$1 d=$out/t$1
  rm -rf "$d"
  $MPI -n "$n" "$exe" -options_file "$here/paper_drum.opts" -particles_init "$bed" -t_end "$total_t" \
       -timing_warmup_steps $nwarm -output_dir "$d" -log_view ascii:"$d/log_view.txt" >"$d.out" 2>&1 || { grep -m5 "ERROR" "$d.out" >&2; exit 1; }
  python3 -c "import json;t=json.load(open('$d/summary.json'))['timing'];print(t['particle_steps_per_second_per_core'])"
}
lammps_run() {
  local n=$1
  $MPI -n "$n" lmp -in "$lmpdir/drum.in" -var data "$out/bed.data" -var nbench $nbench -var nwarm $nwarm -log "$out/l$n.log" -screen none
  python3 - "$out/l$n.log" "$n" <<'PY'
import re,sys
loops=[float(m.group(1)) for m in re.finditer(r"Loop time of ([0-9.eE+-]+) on", open(sys.argv[1]).read())]
print(28548*3000/(loops[-1]*int(sys.argv[2])))
PY
}
# memory: peak resident size of a short 1-rank run on the bed, less that of a run with 20 grains
peak_kb() { /usr/bin/time -f "%M" "$@" 2>&1 >/dev/null | tail -n 1; }
mem_bed=$(peak_kb "$exe" -options_file "$here/paper_drum.opts" -particles_init "$bed" -t_end 0.005 -output_dir "$out/m1")
mem_base=$(peak_kb "$exe" -options_file "$here/paper_drum.opts" -species_count 10,10 -settle_time 0 -t_end 0.005 -output_dir "$out/m0")
declare -A T L
for n in 1 2; do
  T[$n]=""; L[$n]=""
  for r in $(seq "$repeats"); do
    T[$n]+="$(tumbler_run $n) "
    L[$n]+="$(lammps_run $n) "
  done
done
python3 - "$here/results.md" "${T[1]}" "${L[1]}" "${T[2]}" "${L[2]}" "$(date -u +%Y-%m-%d)" "$(nproc)" "$out/t1/log_view.txt" "$out/t2/log_view.txt" "$mem_bed" "$mem_base" <<'PY'
import statistics as st, sys, re
path, t1, l1, t2, l2, day, cores, lv1, lv2, mem_bed, mem_base = sys.argv[1:]
f = lambda s: [float(x) for x in s.split()]
t1, l1, t2, l2 = map(f, (t1, l1, t2, l2))
m = st.median
def events(p):
    rows = []
    for line in open(p):
        if line.startswith("DEM"):
            w = line.split()
            rows.append((w[0], float(w[3])))
    tot = sum(v for _, v in rows)
    return ", ".join(f"{k} {100*v/tot:.0f} %" for k, v in rows)
with open(path, "w") as o:
    o.write(f"""# DEM benchmark: paper-scale dry drum, tumbler vs LAMMPS

Produced by `bash tests/bench/dem_drum/run.sh` on {day} ({cores} cores, both codes in one go,
interleaved, {len(t1)} runs each; median shown, all runs listed). Scene: 28,548 grains (steel + POM,
2 mm) in R = 75 mm, W = 30 mm at 5 rpm, E = 5 MPa, e = 0.5, mu_s = 0.3, mu_r = 0.0002,
dt = 5e-5 s, skin 0.4 mm, from shared/bench/lammps-drum/bed.csv; 500 warm-up steps, then 3000 timed.

| ranks | tumbler particle-steps/s/core | LAMMPS particle-steps/s/core | ratio tumbler/LAMMPS |
|---|---|---|---|
| 1 | {m(t1):.3g} | {m(l1):.3g} | {m(t1)/m(l1):.2f} |
| 2 | {m(t2):.3g} | {m(l2):.3g} | {m(t2)/m(l2):.2f} |

Parallel efficiency on 2 ranks (per-core rate over the 1-rank rate): tumbler {m(t2)/m(t1)*100:.0f} %, LAMMPS {m(l2)/m(l1)*100:.0f} %.

Memory: peak resident size {int(mem_bed)/1024:.0f} MiB for the 28,548 grains against {int(mem_base)/1024:.0f} MiB for 20 grains (PETSc and MPI
themselves): {(int(mem_bed)-int(mem_base))*1024/28548:.0f} bytes per grain, 1 rank.

Where tumbler's DEM time goes (-log_view events, last run): 1 rank: {events(lv1)}; 2 ranks: {events(lv2)}.

All runs (particle-steps/s/core): tumbler 1 rank {t1}, LAMMPS 1 rank {l1}, tumbler 2 ranks {t2}, LAMMPS 2 ranks {l2}.

Notes: both codes run the same bed, drum, materials, step and skin, but not the same damping
and rolling laws: LAMMPS uses Tsuji damping with the input 0.367 (which returns e = 0.50 in its
own collision tests) and SDS rolling; tumbler uses Hertz + Tsuji-form damping calibrated to e
and constant-directional-torque rolling (README, Physics). LAMMPS checks its neighbour list
every step, as tumbler does (rebuilt only past half the skin).
""")
print(open(path).read())
PY
