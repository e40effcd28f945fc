/// @file
/// @brief Names of the DMSwarm fields that hold the grains, and a view of their arrays.
///
/// The swarm is the container of record: local grains [0, n_local) and, between neighbour
/// rebuilds, ghost copies of other ranks' grains [n_local, n_total) after them. Contact
/// history lives in per-pair arrays of the neighbour list during a step and is packed into
/// the per-grain slots below at each rebuild, so that it migrates, sorts and checkpoints
/// with its grain.
#pragma once
#include <cstdint>
#include <petscdmswarm.h>

namespace tumbler::dem {

namespace field {
inline constexpr const char *id              = "id";              ///< int64, 1
inline constexpr const char *species         = "species";         ///< int, 1
inline constexpr const char *radius          = "radius";          ///< real, 1 [m]
inline constexpr const char *mass            = "mass";            ///< real, 1 [kg]
inline constexpr const char *velocity        = "velocity";        ///< real, 3 [m/s]
inline constexpr const char *omega           = "omega";           ///< real, 3 [rad/s]
inline constexpr const char *force           = "force";           ///< real, 3 [N]
inline constexpr const char *torque          = "torque";          ///< real, 3 [N m]
inline constexpr const char *x_ref           = "x_ref";           ///< real, 3: position at the last rebuild [m]
inline constexpr const char *wall_history    = "wall_history";    ///< real, 9: tangential stretch against cylinder, cap z=0, cap z=W [m]
inline constexpr const char *history_count   = "history_count";   ///< int, 1: used slots
inline constexpr const char *history_partner = "history_partner"; ///< int64, K: partner ids
inline constexpr const char *history_stretch = "history_stretch"; ///< real, 3K: stretch in the frame of the smaller id [m]
} // namespace field

/// Raw pointers to every field, fetched once per step (DMSwarm fields are contiguous arrays).
struct SwarmView {
  std::int64_t *id;
  PetscInt     *species;
  PetscReal    *radius, *mass, *x, *v, *w, *f, *t, *x_ref, *wall_history;
  PetscInt     *history_count;
  std::int64_t *history_partner;
  PetscReal    *history_stretch;
  PetscInt      n = 0; ///< entries in the arrays (local + ghosts)
};

PetscErrorCode swarm_register_fields(DM sw, PetscInt history_slots);
PetscErrorCode swarm_get_view(DM sw, SwarmView *v);
PetscErrorCode swarm_restore_view(DM sw, SwarmView *v);

} // namespace tumbler::dem
