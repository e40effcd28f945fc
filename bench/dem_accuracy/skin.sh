#!/usr/bin/env bash
# What the Verlet skin costs in accuracy (issue 9, "Run time against error for the DEM"; outside
# ctest): the skin decides which pairs are listed, and a grain pair is computed only when listed,
# so a skin too thin for the step would drop contacts; otherwise it changes only the order in
# which the forces are summed (the cell size is 2 r + skin), which is round-off. Short runs of the
# paper drum (bench/dem_drum/paper_drum.opts, 28,548 grains, the shared bed) at 5 and
# 30 rpm with skins of 0.15 (about the least the contact ratios allow) to 0.8 mm, against the default 0.4 mm, grain by grain, with a
# one-ulp control (the bed with every coordinate moved by one ulp, at 0.4 mm): how far round-off
# alone carries the scene in the same time. A missed contact would move a grain by at least
# g dt^2 = 2.5e-8 m at once. The cost side of the skin is bench/dem_drum/skin.sh.
# Two lengths: 20 steps, where the control has not yet amplified round-off beyond a missed
# contact's mark, and 100.
#   bash bench/dem_accuracy/skin.sh RUN_DIR
# Writes RUN_DIR/skin_points.csv and bench/dem_accuracy/skin.md. Resumable (a run with its
# final.csv is kept).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=$1
exe=${TUMBLER:-$here/../../build/tumbler}
bed=${BED:-$here/../../../shared/bench/lammps-drum/bed.csv}
opts=$here/../dem_drum/paper_drum.opts
py=/usr/bin/python3
mkdir -p "$out"
[ -f "$out/bed_ulp.csv" ] || $py "$here/../ulp_bed.py" "$bed" "$out/bed_ulp.csv"
one() { # name rpm skin bed steps
  local d=$out/s$5/$1
  [ -f "$d/final.csv" ] && return 0
  mkdir -p "$d"
  "$exe" -options_file "$opts" -particles_init "$4" -settle_time 0 -t_end "$($py -c "print($5 * 5e-5)")" -drum_rpm "$2" -dem_skin "$3" \
    -monitor_interval 1 -output_dir "$d" -particles_final_csv "$d/final.csv" > "$d/log.txt" 2>&1
}
for steps in 20 100; do
  for rpm in 5 30; do
    for skin in 0.00015 0.0002 0.0004 0.0008; do one "rpm${rpm}_skin${skin}" "$rpm" "$skin" "$bed" $steps; done
    one "rpm${rpm}_ulp" "$rpm" 0.0004 "$out/bed_ulp.csv" $steps
  done
done
$py "$here/skin_compare.py" "$out"
