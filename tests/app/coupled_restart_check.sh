#!/usr/bin/env bash
# Restart equality of a submerged run: 2T equals T then a restart for T, bit for bit, on the same
# rank count (1 or 2 ranks), with the pressure preconditioner built every step and every 7th. The checkpoint falls inside a CFD step's sub-cycle (not on a multiple
# of the CFD step), so the grains' accumulated drag and frozen fluid fields must come back too.
# Args: tumbler-executable ranks mpiexec [mpiexec flags...]
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1 ranks=$2; shift 2
launcher "$exe" "$ranks" "$@"
scratch
o=(-species_count 200,200 -drum_radius 0.02 -drum_length 0.008 -drum_rpm 30 -settle_time 0.0301 -checkpoint_interval 0.0301 -monitor_interval 0.0301
   -output_snapshot_interval 0 -fluid navier_stokes -fluid_cell 0.004 -fluid_dt 1e-3 -drag_type gidaspow_cfdem -options_left 0)
# once as the defaults have it, once with the pressure preconditioner built every 7th CFD step:
# the checkpoint (step 31) is no multiple of 7, and the lag's count must restart with the solvers
for lag in 1 7; do
  l=(-fluid_pressure_pc_lag $lag)
  "${run[@]}" "${o[@]}" "${l[@]}" -t_end 0.0301 -output_dir "$d/a$lag" -particles_final_csv "$d/a$lag.csv" > "$d/a$lag.log"
  "${run[@]}" "${o[@]}" "${l[@]}" -t_end 0 -output_dir "$d/b$lag" > "$d/b1.log"
  "${run[@]}" "${o[@]}" "${l[@]}" -t_end 0.0301 -output_dir "$d/b$lag" -restart "$d/b$lag/checkpoint.h5" -particles_final_csv "$d/b$lag.csv" > "$d/b2.log"
  cmp "$d/a$lag.csv" "$d/b$lag.csv" || { echo "restart changed the final grains (pressure preconditioner lag $lag)"; exit 1; }
  # every column but the wall clock (13th) must agree, the fluid's included
  diff <(cut -d, -f1-12,14- "$d/a$lag/timeseries.csv") <(cut -d, -f1-12,14- "$d/b$lag/timeseries.csv") ||
    { echo "restart changed the time series (pressure preconditioner lag $lag)"; exit 1; }
done
# the lag is in force: other preconditioners give the pressure solves other round-off, and the
# grains carry it (the tiny bed keeps the same iteration counts)
if cmp -s "$d/a1.csv" "$d/a7.csv"; then
  echo "-fluid_pressure_pc_lag 7 left the final grains bit for bit as they were: the lag is not in force"; exit 1
fi
cp "$d/a1.csv" "$d/a.csv"
cp "$d/a1/timeseries.csv" "$d/a_timeseries.csv"
rows=$(wc -l < "$d/a.csv")
[ "$rows" -eq 401 ] || { echo "expected 400 grains, got $((rows-1))"; exit 1; }
cols=$(head -1 "$d/a_timeseries.csv" | tr ',' '\n' | grep -c fluid_kinetic_energy)
[ "$cols" -eq 1 ] || { echo "the time series has no fluid columns"; exit 1; }
echo "1 passed, 0 failed: submerged restart bit-identical on $ranks rank(s), pressure preconditioner lag 1 and 7"
