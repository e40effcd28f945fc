#!/usr/bin/env bash
# Every bad input stops before any work with a message that names the option (and the range).
# Args: tumbler-executable
set -uo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1
src=$(cd "$(dirname "$0")/../.." && pwd)
scratch
expect() { # expected-text option...
  local want=$1; shift
  if "$exe" -output_dir "$d/out" "$@" > "$d/log" 2>&1; then
    bad "'$*' was accepted"; return
  fi
  if grep -q -- "$want" "$d/log"; then ok; else echo "FAIL: '$*' did not say '$want':"; grep -m3 "ERROR" "$d/log"; fail=$((fail + 1)); fi
  if [ -e "$d/out/timeseries.csv" ]; then bad "'$*' wrote outputs before failing"; fi
}
expect "-drum_radius = -1. m is out of range: allowed (0, inf]" -drum_radius -1
expect "-dem_dt = 0.001 s is too large" -dem_dt 1e-3
expect "must lie in (0, 5.967e-05] s" -dem_dt 1e-3
expect "-species_density: species 1 has density -5" -species_density 7803,-5
expect "-species_diameter: species 0 has diameter 0" -species_diameter 0,0.002
expect "-species_count: species 1 has count -3" -species_count 10,-3
expect "more than random close packing" -species_count 100000,100000
expect "valid choices: cdt, none" -contact_rolling_type epsd
expect "-contact_restitution = 1.5" -contact_restitution 1.5
expect "either -t_end or -revolutions" -t_end 1 -revolutions 2
expect "-gravity needs 3 components" -gravity 0,-9.81
expect "-fluid: unknown fluid phase 'water'; valid choices: none, navier_stokes" -fluid water
expect "-particles: unknown particle phase 'sph'; valid choices: dem, none" -particles sph
expect "same number of species" -species_density 7803,1382,2363
expect "cannot open" -particles_init "$d/missing.csv"
printf 'id,species,radius,x,y,z,vx,vy,vz\n' > "$d/header_only.csv"
expect "-particles_init $d/header_only.csv: the file has a header and no grains" -particles_init "$d/header_only.csv"
printf 'id,species,radius,x,y,z,vx,vy,vz\n0,0,0.001,0,0,0.005,0,0,0\n1,2,0.001,0.01,0,0.005,0,0,0\n' > "$d/species2.csv"
expect "$d/species2.csv:3: species = 2 is out of range: this run defines 2 species (0 to 1, -species_density)" -particles_init "$d/species2.csv"
printf 'id,species,radius,x,y,z,vx,vy,vz\n0,0,0.001,0,0,0.005,0,0,0\n1,1,0.001,0.05,0,0.005,0,0,0\n' > "$d/outside.csv"
expect "grain in data row 2 has its centre outside the drum" -particles_init "$d/outside.csv"
# two light grains 15 % of a diameter into each other: as deep as a 5.9 m/s impact, where the
# default step gives 3.0 steps per collision (the check's 1.08 m/s: 4.2)
printf 'id,species,radius,x,y,z,vx,vy,vz\n0,1,0.001,0,-0.01,0.005,0,0,0\n1,1,0.001,0.0017,-0.01,0.005,0,0,0\n' > "$d/deep.csv"
expect "overlap by up to 0.0003 m (species 1 - species 1), as deep as an impact at 5.94 m/s reaches" -particles_init "$d/deep.csv"
expect "so -dem_dt must lie in (0, 4.247e-05] s" -particles_init "$d/deep.csv"
# an option nobody reads: a spelling mistake, or an option of a part the run does not build
expect "-drum_rmp 5: an option that no part of this run reads" -drum_rmp 5
expect "-fluid_viscosity 0.002: an option that no part of this run reads" -fluid_viscosity 0.002
# Submerged runs (-fluid navier_stokes, the default small drum): the coupling's options, read in
# src/coupling/coupling_params.cpp, and its start-up checks in Coupling::checks (src/coupling/coupling.cpp).
fl=(-fluid navier_stokes)
expect "-drag_type: unknown drag law 'stokes'; valid choices: gidaspow, gidaspow_cfdem, schiller_naumann, di_felice, beetstra" "${fl[@]}" -drag_type stokes
expect "-voidfrac_type: unknown void-fraction kernel 'gauss'; valid choices: centre, trilinear, divided" "${fl[@]}" -voidfrac_type gauss
expect "-coupling_interpolation: unknown interpolation 'spline'; valid choices: cell, trilinear" "${fl[@]}" -coupling_interpolation spline
expect "-fluid_dt = 0.00101 s is not an integer multiple of -dem_dt = 5e-05 s (ratio 20.2)" "${fl[@]}" -fluid_dt 1.01e-3
expect "use -fluid_dt = 20 x -dem_dt = 0.001 s" "${fl[@]}" -fluid_dt 1.01e-3
expect "-fluid_dt = 2e-05 s is not an integer multiple of -dem_dt = 5e-05 s" "${fl[@]}" -fluid_dt 2e-5
expect "-fluid_dt = 0.002 s is 2.44 times the smallest particle relaxation time in a packed bed" "${fl[@]}" -fluid_viscosity 0.03 -fluid_dt 2e-3 -coupling_solids_correction false
expect "use -fluid_dt <= 0.00123 s" "${fl[@]}" -fluid_viscosity 0.03 -fluid_dt 2e-3 -coupling_solids_correction false
expect "-fluid_dt = 0.016 s is 19.5 times the smallest particle relaxation time in a packed bed" "${fl[@]}" -fluid_viscosity 0.03 -fluid_dt 1.6e-2 -coupling_max_particle_cfl 1e9
expect "-fluid_cell: the CFD cell (0.00125 m along its shortest side) is smaller than the largest grain (d = 0.002 m)" "${fl[@]}" -fluid_cell 0.00125
expect "-fluid_pressure_pc_lag = 0. CFD steps is out of range: allowed \[1, 10000\]" "${fl[@]}" -fluid_pressure_pc_lag 0
expect "-voidfrac_smooth_length = -1. m is out of range: allowed \[0, inf\]" "${fl[@]}" -voidfrac_smooth_length -1
expect "-voidfrac_min = 0. - is out of range: allowed (0, 1)" "${fl[@]}" -voidfrac_min 0
expect "-voidfrac_min = 1. - is out of range: allowed (0, 1)" "${fl[@]}" -voidfrac_min 1
expect "-coupling_added_mass_coefficient = -0.5 - is out of range: allowed \[0, 10\]" "${fl[@]}" -coupling_added_mass true -coupling_added_mass_coefficient -0.5
# the DEM step check: dry, a grain falls across the paper drum (1.72 m/s: 5e-5 s is refused at E 5 MPa);
# in water, grains of about the water's density settle at most at their terminal speed (the check takes
# twice the wall speed, 0.0785 m/s, and accepts the step)
expect "-dem_dt = 5e-05 s is too large: the Hertz collision time of the stiffest pair (species 0 - species 0) at the largest expected impact speed 1.72 m/s" -options_file "$src/cases/paper_dry_steel_pom.opts" -species_density 1000,1001 -species_count 100,100 -dem_dt 5e-5 -settle_time 0 -t_end 0
if "$exe" -options_file "$src/cases/paper_water_pom_glass.opts" -species_density 1000,1001 -species_count 100,100 -dem_dt 5e-5 -settle_time 0 -t_end 0 -output_dir "$d/neutral" > "$d/neutral.log" 2>&1 &&
  grep -q "at 0.0785 m/s (twice the wall speed)" "$d/neutral.log"; then ok; else echo "FAIL: grains of the liquid's density in water: the step check did not take the wall speed:"; grep -m2 "DEM step\|error" "$d/neutral.log"; fail=$((fail + 1)); fi
# restarts from a checkpoint that does not fit: written without a model this run uses, damaged, cut short
"$exe" "${fl[@]}" -settle_time 0.01 -t_end 0.01 -checkpoint_interval 0.01 -output_snapshot_interval 0 -output_dir "$d/ck" > "$d/ck.log" 2>&1 || { echo "FAIL: the run writing a checkpoint"; tail -5 "$d/ck.log"; fail=$((fail + 1)); }
ck=$d/ck/checkpoint.h5
expect "the checkpoint was written with -fluid navier_stokes -coupling_added_mass false (per-grain fields: cpl_drag_impulse, cpl_drag_kdt, cpl_eps, cpl_fixed_force, cpl_fluid_velocity, cpl_frozen_at); this run has -fluid navier_stokes -coupling_added_mass true" "${fl[@]}" -t_end 0.02 -restart "$ck" -coupling_added_mass true
"$exe" "${fl[@]}" -settle_time 0.01 -t_end 0.01 -checkpoint_interval 0.01 -output_snapshot_interval 0 -coupling_added_mass true -output_dir "$d/ckam" > "$d/ckam.log" 2>&1 || { echo "FAIL: the run writing a checkpoint with added mass"; tail -5 "$d/ckam.log"; fail=$((fail + 1)); }
expect "the checkpoint was written with -fluid navier_stokes -coupling_added_mass true" "${fl[@]}" -t_end 0.02 -restart "$d/ckam/checkpoint.h5" -coupling_added_mass false
size=$(stat -c %s "$ck")
cp "$ck" "$d/flipped.h5"
# 256 bytes of junk at 70 % of the file: the grains' arrays fill most of it
head -c 256 /dev/urandom | dd of="$d/flipped.h5" bs=1 seek=$((size * 7 / 10)) conv=notrunc status=none
expect "is damaged" "${fl[@]}" -t_end 0.02 -restart "$d/flipped.h5"
head -c $((size / 2)) "$ck" > "$d/short.h5"
expect "damaged" "${fl[@]}" -t_end 0.02 -restart "$d/short.h5"
# an input error reads as a few lines (the problem and where to look), without PETSc's banner,
# configure line and traceback, and exits with status 2 (src/config/error.cpp)
"$exe" -output_dir "$d/out" -drum_radius -1 > "$d/log" 2>&1
rc=$?
if [ "$rc" -eq 2 ] && [ "$(wc -l < "$d/log")" -le 4 ] && ! grep -q "PETSC ERROR\|Configure options" "$d/log"; then
  ok
else
  echo "FAIL: an input error printed $(wc -l < "$d/log") lines with exit status $rc:"; head -5 "$d/log"; fail=$((fail + 1))
fi
finish
