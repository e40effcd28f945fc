/// @file
/// @brief What a run does: scene, phases, outputs, monitors. Read in one options block.
#pragma once
#include "tumbler/analysis/analysis_options.hpp"
#include "tumbler/config/drum.hpp"
#include "tumbler/config/registry.hpp"

#include <petscsys.h>
#include <string>

namespace tumbler::app {

/// The phases a run builds (-particles, -fluid): a dry run builds no fluid objects, a run of
/// the fluid alone no swarm.
enum class ParticlePhase { dem, none };
enum class FluidPhase { none, navier_stokes };

/// Name -> phase registries of -particles and -fluid (their valid choices in an input error).
const Registry<ParticlePhase> &particle_phases();
const Registry<FluidPhase>    &fluid_phases();

/// Defaults are the built-in scene: a small dry binary drum (R = 30 mm, W = 10 mm,
/// 733 steel + 733 POM grains of 2 mm, 20 rpm, one revolution after 0.3 s of settling)
/// that runs in well under 2 minutes on one core. cases/ holds the paper's scenes.
struct RunParams {
  RunParams()
  {
    drum.radius = 0.03;
    drum.length = 0.01;
    drum.rpm    = 20.0;
  }
  DrumGeometry                drum;
  double                      gravity[3]  = {0.0, -9.81, 0.0};
  std::string                 output_dir  = "tumbler-output";
  double                      t_end       = 3.0; ///< simulated time after settling [s] (one revolution at 20 rpm)
  double                      revolutions = 0;   ///< if > 0, t_end = revolutions * 60 / rpm
  double                      settle_time = 0.3; ///< drum at rest before it turns [s]
  double                      spinup_time = 0.0; ///< linear ramp of the drum speed [s]
  unsigned long long          seed        = 1;
  std::string                 particles_init, particles_final_csv, restart;
  ParticlePhase               particles      = ParticlePhase::dem;
  FluidPhase                  fluid          = FluidPhase::none;           ///< none (dry) unless -fluid, or -particles none (the fluid alone)
  std::string                 particles_name = "dem", fluid_name = "none"; ///< as given (summary.json)
  bool                        has_fluid() const { return fluid != FluidPhase::none; }
  bool                        has_particles() const { return particles != ParticlePhase::none; }
  double                      monitor_interval    = 0.05; ///< [s] simulated
  double                      snapshot_interval   = 0.5;  ///< [s] simulated, 0 = none
  double                      checkpoint_interval = 0.0;  ///< [s] simulated, 0 = none
  double                      progress_interval   = 10.0; ///< [s] wall clock
  analysis::LaceyParams       lacey;                      ///< cells, least count, visible layer (read by analysis' reader)
  std::vector<analysis::Zone> zones;                      ///< -monitor_zones: grains per species in each, in the time series
  double                      contact_factor      = 1.05; ///< contact criterion l <= factor (r_i + r_j)
  double                      max_overlap         = 0.2;  ///< stop when an overlap exceeds this fraction of a diameter
  PetscInt                    timing_warmup_steps = 0;    ///< DEM steps left out of the particle-steps/s figure
  bool                        settle_set          = false;
};

/// Reads -output_dir, -t_end/-revolutions, -settle_time, -drum_*, -gravity, -seed,
/// -particles_init, -particles_final_csv, -checkpoint_interval, -restart, -monitor_*,
/// -lacey_* and checks them (errors name option, value and range).
PetscErrorCode run_params_from_options(RunParams *r);

} // namespace tumbler::app
