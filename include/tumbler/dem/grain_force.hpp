/// @file
/// @brief A force on every local grain that another module adds at each DEM step.
///
/// The DEM knows nothing of the fluid: the coupling implements this interface and the
/// solver calls it after the contact forces of every step (and in initialize()), with the
/// grains at their new positions and their half-step velocities (velocity Verlet), so that
/// a velocity-dependent force such as drag is recomputed at every DEM sub-step. Per-grain
/// data that the force keeps between steps lives in extra swarm fields
/// (DemParams::extra_fields), which migrate, sort and checkpoint with their grain.
#pragma once
#include "tumbler/dem/swarm_fields.hpp"

namespace tumbler::dem {

class GrainForce {
public:
  virtual ~GrainForce() = default;
  /// Adds to s.f (and s.t) of the local grains [0, n_local); @p sw is the swarm (for the extra fields).
  virtual PetscErrorCode add(DM sw, SwarmView &s, PetscInt n_local) = 0;
};

} // namespace tumbler::dem
