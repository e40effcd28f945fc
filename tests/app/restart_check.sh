#!/usr/bin/env bash
# Restart equality: a run of 2T equals a run of T then a restart for T, bit for bit, on
# the same rank count (1 or 2 ranks). Args: tumbler-executable ranks mpiexec [mpiexec flags...]
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1 ranks=$2; shift 2
launcher "$exe" "$ranks" "$@"
scratch
o=(-species_count 300,300 -drum_radius 0.02 -drum_length 0.008 -settle_time 0.03 -checkpoint_interval 0.03 -monitor_interval 0.01 -output_snapshot_interval 0 -options_left 0)
"${run[@]}" "${o[@]}" -t_end 0.06 -output_dir "$d/a" -particles_final_csv "$d/a.csv" > "$d/a.log"
"${run[@]}" "${o[@]}" -t_end 0.03 -output_dir "$d/b" > "$d/b1.log"
"${run[@]}" "${o[@]}" -t_end 0.06 -output_dir "$d/b" -restart "$d/b/checkpoint.h5" -particles_final_csv "$d/b.csv" > "$d/b2.log"
cmp "$d/a.csv" "$d/b.csv" || { echo "restart changed the final state"; exit 1; }
# the time series, less the wall-clock column, must agree too
diff <(cut -d, -f1-12 "$d/a/timeseries.csv") <(cut -d, -f1-12 "$d/b/timeseries.csv") || { echo "restart changed the time series"; exit 1; }
rows=$(wc -l < "$d/a.csv")
[ "$rows" -eq 601 ] || { echo "expected 600 grains, got $((rows-1))"; exit 1; }
echo "1 passed, 0 failed: restart bit-identical on $ranks rank(s)"
