/// @file
/// @brief Parameters of the DEM: species, contact material and models, stepping.
#pragma once
#include "tumbler/dem/contact_rolling.hpp"
#include "tumbler/dem/decomposition.hpp"
#include "tumbler/dem/material.hpp"

#include <petscsys.h>
#include <string>
#include <utility>
#include <vector>

namespace tumbler::dem {

/// One grain species (mono-sized).
struct Species {
  double   density  = 2500; ///< [kg/m3]
  double   diameter = 2e-3; ///< [m]
  PetscInt count    = 0;    ///< grains to insert [-]
};

struct DemParams {
  std::vector<Species> species;
  Material             material;                         ///< -contact_*: every species, pair and the wall unless overridden
  MaterialOverrides    overrides;                        ///< -species_young, per-pair -contact_* lists, -wall_*
  RollingModel         rolling      = RollingModel::cdt; ///< -contact_rolling_type (the law itself is Hertz-Mindlin: contact_kernel.hpp)
  std::string          rolling_name = "cdt";
  /// continuous: alpha(e) of the resolved impact (dt-independent); discrete: alpha that makes
  /// this run's integrator return e for the stiffest pair at calibration_speed
  bool   damping_discrete  = false;
  double calibration_speed = 0.0;               ///< [m/s]; 0 = the wall speed omega R
  double dt                = 5e-5;              ///< DEM step [s]
  double skin              = 0.4e-3;            ///< Verlet skin [m]
  double gravity[3]        = {0.0, -9.81, 0.0}; ///< [m/s2]
  /// A liquid fills the drum (set by the app for a submerged run, not an option): a grain then moves
  /// relative to the wall at most at terminal_speed, the largest lone-grain settling speed of the
  /// species in that liquid [m/s], which the step check takes when it is below free fall.
  bool   liquid         = false;
  double terminal_speed = 0.0;
  /// Fewest DEM steps per Hertz collision (stiffest pair, largest expected impact speed).
  double            min_steps_per_collision = 3.5;
  PetscInt          sort_every              = 10;                     ///< sort grains by cell every this many neighbour rebuilds (memory locality)
  DecompositionType decomposition           = DecompositionType::rcb; ///< -dem_decomposition
  std::string       decomposition_name      = "rcb";
  std::string       simd                    = "auto"; ///< -dem_simd: instruction set of the contact kernel (contact_block_isas())
  double            rebalance_tolerance     = 1.05;   ///< cut anew when max/mean work per rank exceeds this
  /// Extra real per-grain fields (name, components) kept for another module (the fluid
  /// coupling's frozen fluid data): they migrate, sort and checkpoint with their grain.
  std::vector<std::pair<std::string, PetscInt>> extra_fields;
  /// The options of that module that decide which extra fields there are, with their values, as a
  /// user would type them (checkpointed: a restart with another set names both).
  std::string extra_fields_setting = "-fluid none";

  double max_radius() const
  {
    double r = 0;
    for (const auto &s : species) r = s.diameter / 2 > r ? s.diameter / 2 : r;
    return r;
  }
};

/// Reads -species_*, -contact_*, -dem_* (the one options block of the DEM) into @p p and
/// checks each value (the error names the option, the value and the allowed range).
PetscErrorCode dem_params_from_options(DemParams *p);

} // namespace tumbler::dem
