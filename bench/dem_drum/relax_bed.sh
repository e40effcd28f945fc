#!/usr/bin/env bash
# The shared bed (shared/bench/lammps-drum/bed.csv, settled and flowing at 5 rpm with E = 5 MPa)
# relaxed at another Young's modulus: 0.1 s of the paper drum at 5 rpm at a tenth of the
# collision time t_c(E), so that a run at E does not start with the overlaps of 5 MPa (a stiffer
# bed releases them as speeds far above the start-up check's impact speed: 2 m/s and more at
# 50 MPa; see bench/stability/README.md). Used by bench/stability and dem_accuracy.
#   bash bench/dem_drum/relax_bed.sh TUMBLER E OUT_DIR [BED_CSV]
# Writes OUT_DIR/tc.json (the summary of a one-step run: derived.collision_time is the check's
# t_c) and OUT_DIR/bed.csv. Does nothing if OUT_DIR/bed.csv exists.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
exe=$1 E=$2 out=$3
bed=${4:-$here/../../../shared/bench/lammps-drum/bed.csv}
[ -f "$out/bed.csv" ] && exit 0
mkdir -p "$out"
opts=$here/paper_drum.opts
"$exe" -options_file "$opts" -particles_init "$bed" -contact_young "$E" -dem_dt 1e-8 -t_end 1e-8 -output_dir "$out/tc" > /dev/null
cp "$out/tc/summary.json" "$out/tc.json"
dt=$(python3 -c "import json;print('%.6g' % (json.load(open('$out/tc.json'))['derived']['collision_time'] / 10))")
"$exe" -options_file "$opts" -particles_init "$bed" -contact_young "$E" -dem_dt "$dt" -t_end 0.1 -output_dir "$out/relax" \
  -particles_final_csv "$out/bed.csv.new" > "$out/relax.log"
mv -f "$out/bed.csv.new" "$out/bed.csv"
