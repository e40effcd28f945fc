/// @file
/// @brief The fluid's part of a checkpoint: its State (staggered velocity, dynamic pressure,
/// fluid fraction of the last step, time and wall speed) in the DMDA's natural ordering.
///
/// Natural ordering makes the file independent of how the DMDA splits the section: the arrays
/// are written as each rank's slice of the natural vector (in rank order, so the file holds the
/// natural vector) and read back through the even split the reader hands out, scattered into the
/// DMDA. A restart on the same rank count continues bit for bit; on another count the fields are
/// the same values in other places of memory (the sums that follow may round differently).
#pragma once
#include "tumbler/fluid/fluid_solver.hpp"
#include "tumbler/io/checkpoint.hpp"

namespace tumbler::app {

PetscErrorCode write_fluid_state(const fluid::FluidSolver &f, io::CheckpointWriter *w);
/// Restores what write_fluid_state wrote; errors if the grid differs (naming both grids).
PetscErrorCode read_fluid_state(fluid::FluidSolver *f, const io::CheckpointReader &r);

} // namespace tumbler::app
