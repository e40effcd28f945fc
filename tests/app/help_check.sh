#!/usr/bin/env bash
# -help lists every option a run is driven by, with its default, and the physical ones with a unit.
# Args: tumbler-executable
set -uo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1
h=$("$exe" -help 2>&1)
with_unit="-drum_radius -drum_length -drum_rpm -gravity -t_end -settle_time -species_density -species_diameter
  -contact_young -contact_restitution -contact_friction -contact_rolling_friction -dem_dt -dem_skin
  -checkpoint_interval -monitor_interval -output_snapshot_interval -lacey_cell -lacey_layer -fluid_density
  -fluid_viscosity -fluid_cell -fluid_dt"
plain="-output_dir -revolutions -species_count -contact_poisson -contact_rolling_type -seed
  -particles_init -particles_final_csv -restart -lacey_min_count -fluid -particles"
for o in $with_unit; do
  if grep -qE -- "^  $o <[^>]*>: .*\[[^]]+\]" <<<"$h"; then ok; else bad "$o not listed with a default and a unit"; fi
done
for o in $plain; do
  if grep -qE -- "^  $o <" <<<"$h"; then ok; else bad "$o not listed with its default"; fi
done
finish
