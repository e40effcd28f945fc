/// @file
/// @brief A fluid-only scene (-particles none): the liquid-filled drum, no swarm built.
#pragma once
#include "tumbler/config/drum.hpp"
#include "tumbler/fluid/fluid_params.hpp"

#include <string>

namespace tumbler::app {

/// @brief Runs the fluid alone from rest to @p t_end [s].
///
/// The wall speed ramps linearly from 0 to drum.omega() over @p spinup_time [s] (0: impulsive
/// start). Writes @p output_dir/fluid_timeseries.csv (t [s], omega [rad/s], L2 error against
/// solid-body rotation over the fluid velocity points normalised by the wall speed omega R,
/// kinetic energy [J], pressure iterations, momentum iterations, max |div(eps u)| [1/s], wall
/// seconds), about 200 rows, and @p n_snapshots HDF5/XDMF snapshots (plus the final state).
/// The folder is created if missing; an empty @p output_dir writes nothing.
PetscErrorCode run_fluid_only(MPI_Comm comm, const DrumGeometry &drum, const fluid::FluidParams &params, const double gravity[3], double t_end,
                              double spinup_time, const std::string &output_dir, int n_snapshots = 10);

} // namespace tumbler::app
