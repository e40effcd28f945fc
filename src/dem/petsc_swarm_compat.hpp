// Private to src/dem: the one use of PETSc's private DMSwarm header, behind a version guard.
// The DEM migrates grains by the rank field it sets from its boxes (the basic migration type), not
// by locating them in the swarm's cell DM. PETSc 3.19 sets that with DMSwarmSetMigrateType; 3.18
// (Debian 12's) has no such call, so the type is set on the swarm's private struct there.
#pragma once
#include <petscdmswarm.h>
#include <petscversion.h>

#if PETSC_VERSION_GE(3, 19, 0)
namespace tumbler::dem::compat {
inline PetscErrorCode swarm_set_basic_migration(DM sw) { return DMSwarmSetMigrateType(sw, DMSWARM_MIGRATE_BASIC); }
} // namespace tumbler::dem::compat
#else
#include <petsc/private/dmswarmimpl.h>
namespace tumbler::dem::compat {
inline PetscErrorCode swarm_set_basic_migration(DM sw)
{
  ((DM_Swarm *)sw->data)->migrate_type = DMSWARM_MIGRATE_BASIC;
  return 0;
}
} // namespace tumbler::dem::compat
#endif
