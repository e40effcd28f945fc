// Private to src/io: the collective consistency check of a ParticleTable before it is written.
#pragma once
#include "tumbler/io/particle_table.hpp"

#include <petscsys.h>
#include <string>

namespace tumbler::io::detail {

/// Collective on @p comm: errors (PETSC_ERR_ARG_SIZ) on every rank if any rank's table is
/// inconsistent; the rank at fault names the array lengths. @p what names the output.
PetscErrorCode check_table(MPI_Comm comm, const ParticleTable &t, const std::string &what);

} // namespace tumbler::io::detail
