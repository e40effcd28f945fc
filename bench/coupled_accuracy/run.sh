#!/usr/bin/env bash
# Run time against error for the submerged drum: which coupling settings change the answer, and by how
# much against what they cost. The reduced study drum (cases/reduced_study_base.opts: R = 30 mm,
# W = 10 mm, 761 steel + 761 POM grains of 2 mm in water, 7.906 rpm, the paper's 5 rpm at this scale's
# Froude number), 1 s of settling then 4 revolutions, one setting changed at a time from the case's
# defaults (cell 4 mm = 2 d, CFD step 1 ms, no smoothing, trilinear void fraction and interpolation):
#   cells 2.5, 3, 4 d; CFD steps 0.5 and 2 ms; smoothing lengths 1 and 2 d; the divided void-fraction
#   kernel; cell interpolation; the pressure solve's relative tolerance 1e-8 and 1e-6 (the default
#   1e-10); and the defaults again from another packing (-seed 2: the run-to-run spread every
#   difference is read against).
# Measured over the last 2 revolutions (the steady window of the study's driver): M_visible and M_3d
# (time series), z_hh, z_ll, z_hl (time series), the bed's dynamic angle of repose (the inclination of
# the major axis of the grains' section, from the particle snapshots) and the heavy core's centre (the
# mean x, y of the heavy species, in units of R); the cost of a revolution (wall seconds, 1 rank).
# Each run is kept in RUN_DIR and not rerun (resumable); analyse.py writes results.csv, results.md and
# error_cost.png here.
#   bash bench/coupled_accuracy/run.sh RUN_DIR [EXE]     (about an hour of one core)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
runs=${1:?usage: run.sh RUN_DIR [EXE]}
exe=${2:-$root/build/tumbler}
py=${PYTHON:-/usr/bin/python3}
mkdir -p "$runs"
export LD_LIBRARY_PATH=$(dirname "$exe")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
revs=4
t_end=$("$py" -c "print($revs * 60 / 7.906)")
launch=("$exe" -options_file "$root/cases/reduced_study_base.opts" -t_end "$t_end" -output_snapshot_interval 0.5 -checkpoint_interval 0 -progress_interval 1e9)
source "$here/runs_lib.sh"
one default
one seed2 -seed 2
one cell_2.5d -fluid_cell 0.005
one cell_3d -fluid_cell 0.006
one cell_4d -fluid_cell 0.008
one dt_0.5ms -fluid_dt 5e-4
one dt_2ms -fluid_dt 2e-3
one smooth_1d -voidfrac_smooth_length 0.002
one smooth_2d -voidfrac_smooth_length 0.004
one voidfrac_divided -voidfrac_type divided
one interp_cell -coupling_interpolation cell
one ptol_1e-8 -pressure_ksp_rtol 1e-8
one ptol_1e-6 -pressure_ksp_rtol 1e-6
"$py" "$here/analyse.py" "$runs" "$here"
