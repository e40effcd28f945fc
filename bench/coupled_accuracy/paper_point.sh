#!/usr/bin/env bash
# The paper-scale point of the coupled accuracy benchmark (issue 24; outside ctest): does the steady
# answer at R = 75 mm move when the coupling's numerics change? The steel-glass drum in water (the
# paper's boundary case, D = 4.99: cases/paper_water_pom_steel.opts with -species_density 7803,2363,
# as the campaign's point), started from its steady bed (BED: a particle CSV, .csv.gz or a particle
# snapshot .h5 of a steady run; steel_glass_steady_bed.csv.gz here is the campaign's point 1 at the
# end of its 6 steady revolutions, t = 72 s, studies/paper_density_5rpm), the
# liquid from rest, 3 revolutions on 2 ranks, one setting changed at a time from the case's
# defaults (cell 4 mm = 2 d, CFD step 1 ms, no smoothing, trilinear):
#   cells 2.5, 3, 4 d; CFD steps 0.5 and 2 ms; smoothing 1 d; and the defaults again (repeat: a
#   run from the same bed with another rank split is the same physics, so the repeat differs only by
#   the decomposition's summation order: the floor every difference is read against, with the window sd).
# Means over the last 2 revolutions (the first lets the liquid spin up and the bed settle into the
# setting). From a steady bed rather than a packed one: the segregation is already there, so this
# asks whether a setting holds or moves it, at 3 instead of 6-12 revolutions per run.
# Cost: 3 revolutions at about 8 min each on a quiet machine, 8 runs: about 3.2 hours of the 2 cores.
#   bash bench/coupled_accuracy/paper_point.sh RUN_DIR BED [EXE]
# Resumable (a finished run is kept); analyse.py writes paper_results.csv, paper_results.md and
# paper_error_cost.png here.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
runs=$(realpath -m "${1:?usage: paper_point.sh RUN_DIR BED [EXE]}")
bed=$(realpath "${2:?usage: paper_point.sh RUN_DIR BED [EXE]}")
exe=$(realpath "${3:-$root/build/tumbler}")
py=${PYTHON:-/usr/bin/python3}
revs=${REVOLUTIONS:-3}
mkdir -p "$runs"
export LD_LIBRARY_PATH=$(dirname "$exe")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
if [ "${bed##*.}" = gz ]; then
  gzip -dc "$bed" > "$runs/bed.csv"
  bed=$runs/bed.csv
elif [ "${bed##*.}" = h5 ]; then # a snapshot: its grains as a particle CSV (positions, velocities, spins)
  "$py" - "$bed" "$runs/bed.csv" <<'PY'
import csv, sys
import h5py
h = h5py.File(sys.argv[1], "r")
with open(sys.argv[2], "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["id", "species", "radius", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"])
    for i, s, r, x, v, o in zip(h["id"][:], h["species"][:], h["radius"][:], h["position"][:], h["velocity"][:], h["omega"][:]):
        w.writerow([int(i), int(s), repr(float(r))] + [repr(float(a)) for a in (*x, *v, *o)])
PY
  bed=$runs/bed.csv
fi
t_end=$("$py" -c "print($revs * 60 / 5.0)")
launch=(mpiexec --allow-run-as-root -n 2 "$exe" -options_file "$root/cases/paper_water_pom_steel.opts" -species_density 7803,2363 -fluid_density 1000
        -particles_init "$bed" -settle_time 0 -t_end "$t_end" -monitor_interval 0.1 -output_snapshot_interval 1.0 -checkpoint_interval 0 -progress_interval 1e9)
source "$here/runs_lib.sh"
one default
one repeat -dem_decomposition slab
one cell_2.5d -fluid_cell 0.005
one cell_3d -fluid_cell 0.006
one cell_4d -fluid_cell 0.008
one dt_0.5ms -fluid_dt 5e-4
one dt_2ms -fluid_dt 2e-3
one smooth_1d -voidfrac_smooth_length 0.002
"$py" "$here/analyse.py" "$runs" "$here" paper
