#include "table_check.hpp"

namespace tumbler::io::detail {

PetscErrorCode check_table(MPI_Comm comm, const ParticleTable &t, const std::string &what)
{
  PetscFunctionBeginUser;
  // Reduced first, so that a bad table on one rank cannot leave the others waiting.
  int ok = t.consistent();
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_LAND, comm));
  PetscCheck(t.consistent(), PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
             "writing '%s': inconsistent ParticleTable: %zu ids, %zu species, %zu radii, %zu/%zu/%zu position/velocity/omega entries (want 3 per grain)",
             what.c_str(), t.size(), t.species.size(), t.radius.size(), t.x.size(), t.v.size(), t.w.size());
  PetscCheck(ok, comm, PETSC_ERR_ARG_SIZ, "writing '%s': inconsistent ParticleTable on another rank", what.c_str());
  PetscFunctionReturn(0);
}

} // namespace tumbler::io::detail
