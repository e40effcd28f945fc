#!/usr/bin/env bash
# Restart equality of a submerged run: 2T equals T then a restart for T, bit for bit, on the same
# rank count (1 or 2 ranks). The checkpoint falls inside a CFD step's sub-cycle (not on a multiple
# of the CFD step), so the grains' accumulated drag and frozen fluid fields must come back too.
# Args: tumbler-executable ranks mpiexec [mpiexec flags...]
set -euo pipefail
exe=$1 ranks=$2; shift 2
run=("$exe")
[ "$ranks" -gt 1 ] && run=("$@" -n "$ranks" "$exe")
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
o=(-species_count 200,200 -drum_radius 0.02 -drum_length 0.008 -drum_rpm 30 -settle_time 0.0301 -checkpoint_interval 0.0301 -monitor_interval 0.0301
   -output_snapshot_interval 0 -fluid navier_stokes -fluid_cell 0.004 -fluid_dt 1e-3 -drag_type gidaspow_cfdem -options_left 0)
"${run[@]}" "${o[@]}" -t_end 0.0301 -output_dir "$d/a" -particles_final_csv "$d/a.csv" > "$d/a.log"
"${run[@]}" "${o[@]}" -t_end 0 -output_dir "$d/b" > "$d/b1.log"
"${run[@]}" "${o[@]}" -t_end 0.0301 -output_dir "$d/b" -restart "$d/b/checkpoint.h5" -particles_final_csv "$d/b.csv" > "$d/b2.log"
cmp "$d/a.csv" "$d/b.csv" || { echo "restart changed the final grains"; exit 1; }
# every column but the wall clock (13th) must agree, the fluid's included
diff <(cut -d, -f1-12,14- "$d/a/timeseries.csv") <(cut -d, -f1-12,14- "$d/b/timeseries.csv") || { echo "restart changed the time series"; exit 1; }
rows=$(wc -l < "$d/a.csv")
[ "$rows" -eq 401 ] || { echo "expected 400 grains, got $((rows-1))"; exit 1; }
cols=$(head -1 "$d/a/timeseries.csv" | tr ',' '\n' | grep -c fluid_kinetic_energy)
[ "$cols" -eq 1 ] || { echo "the time series has no fluid columns"; exit 1; }
echo "1 passed, 0 failed: submerged restart bit-identical on $ranks rank(s)"
