/// @file
/// @brief Names of the DMSwarm fields that hold the grains, and a view of their arrays.
///
/// The swarm is the container of record: local grains [0, n_local) and, between neighbour
/// rebuilds, ghost copies of other ranks' grains [n_local, n_total) after them. Contact
/// history lives in per-pair arrays of the neighbour list during a step and in a store of its
/// own (ContactHistory) across a rebuild, which migrates, sorts and checkpoints with the grains.
#pragma once
#include <cstdint>
#include <petscdmswarm.h>

namespace tumbler::dem {

namespace field {
inline constexpr const char *id             = "id";             ///< int64, 1
inline constexpr const char *species        = "species";        ///< int, 1
inline constexpr const char *radius         = "radius";         ///< real, 1 [m]
inline constexpr const char *mass           = "mass";           ///< real, 1 [kg]
inline constexpr const char *velocity       = "velocity";       ///< real, 3 [m/s]
inline constexpr const char *omega          = "omega";          ///< real, 3 [rad/s]
inline constexpr const char *force          = "force";          ///< real, 3 [N]
inline constexpr const char *torque         = "torque";         ///< real, 3 [N m]
inline constexpr const char *x_ref          = "x_ref";          ///< real, 3: position at the last rebuild [m]
inline constexpr const char *wall_history   = "wall_history";   ///< real, 9: tangential stretch against cylinder, cap z=0, cap z=W [m]
inline constexpr const char *history_ticket = "history_ticket"; ///< int64, 1: finds the grain's contact history after a migration (contact_history.hpp)
} // namespace field

/// Raw pointers to every field, fetched once per step (DMSwarm fields are contiguous arrays).
struct SwarmView {
  std::int64_t *id;
  PetscInt     *species;
  PetscReal    *radius, *mass, *x, *v, *w, *f, *t, *x_ref, *wall_history;
  PetscInt      n = 0; ///< entries in the arrays (local + ghosts)
};

PetscErrorCode swarm_register_fields(DM sw);
PetscErrorCode swarm_get_view(DM sw, SwarmView *v);
PetscErrorCode swarm_restore_view(DM sw, SwarmView *v);

} // namespace tumbler::dem
