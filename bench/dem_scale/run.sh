#!/usr/bin/env bash
# The DEM at scale (issue 25; outside ctest): the paper drum made K times longer (K = 1, 4, 16, 64:
# 28,548 to 1,827,072 grains; tools/replicate_bed.py stacks the shared bed along the axis), tumbler
# and LAMMPS on the same beds, 1 and 2 ranks, in turn, in two pairings:
#   granular  tumbler as the paper case (Hertz-Mindlin, Tsuji damping, rolling cdt) against LAMMPS's
#             `granular` pair and wall (Hertz from the moduli, Tsuji damping, Mindlin, SDS rolling):
#             the same physics in LAMMPS's general granular framework (the shared deck's pairing)
#   classic   tumbler with -contact_rolling_type none against LAMMPS's `gran/hertz/history` pair and
#             wall/gran/region hertz/history (Kn = 4/3 E*, Kt = 8 G*, viscous damping matched to the
#             Tsuji dashpot at an overlap of 1e-5 m, no rolling): LAMMPS's fastest way to do this
#             scene, rolling off in both; the damping forms differ, so it compares cost, not bits
# and the memory per grain (peak resident size of the 1-rank run above that of a 20-grain run of
# the same code, over the grains).
#   bash bench/dem_scale/run.sh [K...]          (default 1 4 16 64; writes bench/dem_scale/results.md)
# Timed steps per K: 2000, 800, 300, 150 after 200, 200, 100, 50 of warm-up (STEPS_SCALE=0.5 halves
# them). tumbler times its steps itself (summary.json); LAMMPS's loop time of its second run is used.
# Figure: particle-steps/s/core = grains x timed steps / (seconds of them x ranks). Needs a quiet
# machine (about 25 min for the default set) and the Debian package lammps (installed if missing).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
ks=${*:-1 4 16 64}
exe=${TUMBLER_EXE:-$root/build/tumbler}
bed=$root/../shared/bench/lammps-drum/bed.csv
py=${PYTHON:-/usr/bin/python3}
scale=${STEPS_SCALE:-1}
[ -x "$exe" ] || { echo "build tumbler first ($exe)" >&2; exit 2; }
command -v lmp > /dev/null || apt-get install -y -qq lammps > /dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
MPI="mpiexec --allow-run-as-root --bind-to core"
opts=$root/bench/dem_drum/paper_drum.opts
n0=$(($(wc -l < "$bed") - 1))
peak() { /usr/bin/time -f %M -o "$out/rss" "$@"; } # runs a command; its peak resident size [KiB] is then in $out/rss

# a LAMMPS data file from a particle CSV, for a drum of length Lz (densities of species 0, 1)
to_data() { # csv data Lz
  "$py" - "$1" "$2" "$3" 7803 1382 <<'PY'
import csv, sys
src, dst, lz = sys.argv[1], sys.argv[2], float(sys.argv[3])
rho = [float(x) for x in sys.argv[4:]]
rows = list(csv.DictReader(open(src)))
with open(dst, "w") as f:
    f.write(f"tumbler bed {src}\n\n{len(rows)} atoms\n{len(rho)} atom types\n\n")
    f.write(f"-0.076 0.076 xlo xhi\n-0.076 0.076 ylo yhi\n-0.0005 {lz + 0.0005!r} zlo zhi\n\nAtoms # sphere\n\n")
    for r in rows:
        s = int(r["species"])
        f.write(f"{int(r['id']) + 1} {s + 1} {2 * float(r['radius']):.9g} {rho[s]:.9g} {r['x']} {r['y']} {r['z']}\n")
    f.write("\nVelocities\n\n")
    for r in rows:
        f.write(f"{int(r['id']) + 1} {r['vx']} {r['vy']} {r['vz']} {r['wx']} {r['wy']} {r['wz']}\n")
PY
}
# the classic pair's constants from the material (E 5 MPa, nu 0.3, e 0.5: tumbler's alpha) for the
# stiffest pair (steel-steel: m* of two steel grains, R* = 0.5 mm)
read -r kn kt gn gt < <("$py" - <<'PY'
import math
E, nu, alpha = 5e6, 0.3, 0.5708   # alpha(e = 0.5) of tumbler's calibration (its summary.json)
Es = E / (2 * (1 - nu * nu)); G = E / (2 * (1 + nu)); Gs = G / (2 * (2 - nu))
r = 1e-3; m = 7803 * 4 / 3 * math.pi * r ** 3; ms, Rs = m / 2, r / 2
kn, kt = 4 / 3 * Es, 8 * Gs
d0 = 1e-5                                   # matching overlap [m]
cn = alpha * math.sqrt(ms * kn * math.sqrt(Rs)) * d0 ** 0.25   # Tsuji dashpot at d0 [kg/s]
gn = cn / (ms * math.sqrt(d0 * Rs))         # LAMMPS: m* gamma_n sqrt(delta R*)
print(kn, kt, gn, 0.5 * gn)
PY
)
declare -A STEPS=([1]=2000 [4]=800 [16]=300 [64]=150) WARM=([1]=200 [4]=200 [16]=100 [64]=50)
steps_of() { # K -> timed steps and warm-up steps of that bed (both codes run the same)
  "$py" -c "print(max(50, int(${STEPS[$1]:-150} * $scale)), max(20, int(${WARM[$1]:-50} * $scale)))"
}
tumbler_run() { # K ranks pairing csv -> rate:peak
  local k=$1 n=$2 pairing=$3 csv=$4 ns nw extra=()
  read -r ns nw < <(steps_of "$k")
  [ "$pairing" = classic ] && extra=(-contact_rolling_type none)
  local d=$out/t_${k}_${n}_$pairing n_grains=$((n0 * k))
  rm -rf "$d"
  peak $MPI -n "$n" "$exe" -options_file "$opts" -particles_init "$csv" -drum_length "$("$py" -c "print(0.03 * $k)")" \
       -species_count "$((n_grains / 2)),$((n_grains / 2))" -t_end "$("$py" -c "print(($ns + $nw) * 5e-5)")" -timing_warmup_steps "$nw" \
       -monitor_interval 1 -output_snapshot_interval 0 -progress_interval 1e9 "${extra[@]}" -output_dir "$d" > "$d.log" 2>&1 ||
    { tail -5 "$d.log" >&2; exit 1; }
  "$py" -c "import json;t=json.load(open('$d/summary.json'))['timing'];print('%s:%s' % (t['particle_steps_per_second_per_core'], '$(cat "$out/rss")'))"
}
lammps_run() { # K ranks pairing data -> rate:peak
  local k=$1 n=$2 pairing=$3 data=$4 ns nw
  read -r ns nw < <(steps_of "$k")
  local log=$out/l_${k}_${n}_$pairing.log
  peak $MPI -n "$n" lmp -in "$here/drum.in" -var data "$data" -var Lz "$("$py" -c "print(0.03 * $k)")" -var style "$pairing" \
       -var kn "$kn" -var kt "$kt" -var gn "$gn" -var gt "$gt" -var nwarm "$nw" -var nbench "$ns" -log "$log" -screen none
  "$py" - "$log" "$n" "$ns" "$((n0 * k))" "$(cat "$out/rss")" <<'PY'
import re, sys
loops = [float(m.group(1)) for m in re.finditer(r"Loop time of ([0-9.eE+-]+) on", open(sys.argv[1]).read())]
print("%s:%s" % (int(sys.argv[4]) * int(sys.argv[3]) / (loops[-1] * int(sys.argv[2])), sys.argv[5]))
PY
}
# the 20-grain bases of the memory figure
"$py" -c "
import csv,sys
rs=list(csv.DictReader(open('$bed')))
sel=[r for r in rs if r['species']=='0'][:10]+[r for r in rs if r['species']=='1'][:10]
w=csv.DictWriter(open('$out/bed20.csv','w',newline=''),rs[0].keys());w.writeheader();w.writerows(sel)"
to_data "$out/bed20.csv" "$out/bed20.data" 0.03
peak "$exe" -options_file "$opts" -particles_init "$out/bed20.csv" -species_count 10,10 -t_end 0.005 -output_dir "$out/b" > /dev/null 2>&1
base_t=$(cat "$out/rss")
peak lmp -in "$here/drum.in" -var data "$out/bed20.data" -var nwarm 0 -var nbench 100 -log none -screen none
base_l=$(cat "$out/rss")
rows=()
for k in $ks; do
  csv=$bed
  if [ "$k" != 1 ]; then csv=$out/bed_x$k.csv; "$py" "$root/tools/replicate_bed.py" "$bed" "$k" 0.03 "$csv" > /dev/null; fi
  to_data "$csv" "$out/bed_x$k.data" "$("$py" -c "print(0.03 * $k)")"
  for pairing in granular classic; do
    for n in 1 2; do
      t=$(tumbler_run "$k" "$n" "$pairing" "$csv")
      l=$(lammps_run "$k" "$n" "$pairing" "$out/bed_x$k.data")
      rows+=("$k $n $pairing $t $l")
      echo "K $k, $n rank(s), $pairing: tumbler $t, LAMMPS $l (rate:peak KiB)"
    done
  done
done
"$py" - "$here/results.md" "$(date -u +%Y-%m-%d)" "$n0" "$base_t" "$base_l" "$(dpkg-query -W -f '${Version}' lammps 2> /dev/null || echo '?')" "$kn" "$kt" "$gn" "$scale" "${rows[@]}" <<'PY'
import sys
path, day, n0, base_t, base_l, lver, kn, kt, gn, scale = sys.argv[1:11]
n0, base_t, base_l = int(n0), int(base_t), int(base_l)
rows = [r.split() for r in sys.argv[11:]]
R = {}
for k, n, pairing, t, l in rows:
    tr, tk = t.split(":"); lr, lk = l.split(":")
    R[(int(k), int(n), pairing)] = (float(tr), int(tk), float(lr), int(lk))
ks = sorted({k for k, _, _ in R})
out = ["# The DEM at scale: tumbler and LAMMPS on the paper drum made longer", "",
       f"From `bash bench/dem_scale/run.sh` ({day}, this machine, LAMMPS {lver}; step counts x {scale}). The shared",
       f"bed ({n0} grains, R 75 mm, W 30 mm, 5 rpm) stacked K times along the axis in a drum K x 30 mm long; the same",
       "beds for both codes, each code's run then the other's. Rate: particle-steps/s per core over the timed steps",
       "(after a warm-up); memory: peak resident size of the 1-rank run above a 20-grain run of the same code",
       f"({base_t} KiB tumbler, {base_l} KiB LAMMPS), per grain.", "",
       "- **granular**: tumbler's paper case against LAMMPS's `granular` pair style (the same Hertz-Mindlin law with",
       "  Tsuji damping and rolling resistance): what tumbler's speed is against LAMMPS doing the same physics.",
       "- **classic**: tumbler with `-contact_rolling_type none` against LAMMPS's `gran/hertz/history` (Kn",
       f"  {float(kn):.4g} Pa, Kt {float(kt):.4g} Pa, gamma_n {float(gn):.4g} 1/(m s) matching tumbler's dashpot at an overlap",
       "  of 1e-5 m, no rolling): against LAMMPS's fastest pair for this scene; the damping forms differ, so this",
       "  ratio compares the cost of a step, not the same trajectory.", "",
       "| K | grains | ranks | pairing | tumbler [p-steps/s/core] | LAMMPS | ratio | tumbler rate / its K = 1 rate | tumbler B/grain | LAMMPS B/grain |",
       "|---|---|---|---|---|---|---|---|---|---|"]
for pairing in ("granular", "classic"):
    for n in (1, 2):
        for k in ks:
            if (k, n, pairing) not in R: continue
            tr, tk, lr, lk = R[(k, n, pairing)]
            ref = R.get((1, n, pairing), R[(k, n, pairing)])[0]
            mem_t = f"{(tk - base_t) * 1024 / (n0 * k):.0f}" if n == 1 else "-"
            mem_l = f"{(lk - base_l) * 1024 / (n0 * k):.0f}" if n == 1 else "-"
            out.append(f"| {k} | {n0 * k} | {n} | {pairing} | {tr:.3g} | {lr:.3g} | {tr / lr:.2f} | {tr / ref:.2f} | {mem_t} | {mem_l} |")
open(path, "w").write("\n".join(out) + "\n")
print("\n".join(out))
PY
