#include "tumbler/dem/swarm_fields.hpp"

namespace tumbler::dem {

PetscErrorCode swarm_register_fields(DM sw)
{
  PetscFunctionBeginUser;
  PetscCall(DMSwarmRegisterPetscDatatypeField(sw, field::id, 1, PETSC_INT64));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sw, field::species, 1, PETSC_INT));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sw, field::radius, 1, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sw, field::mass, 1, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sw, field::velocity, 3, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sw, field::omega, 3, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sw, field::force, 3, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sw, field::torque, 3, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sw, field::x_ref, 3, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sw, field::wall_history, 9, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sw, field::history_ticket, 1, PETSC_INT64));
  PetscFunctionReturn(0);
}

template <class T> static PetscErrorCode get(DM sw, const char *name, T **p) { return DMSwarmGetField(sw, name, nullptr, nullptr, (void **)p); }
template <class T> static PetscErrorCode put(DM sw, const char *name, T **p) { return DMSwarmRestoreField(sw, name, nullptr, nullptr, (void **)p); }

PetscErrorCode swarm_get_view(DM sw, SwarmView *v)
{
  PetscFunctionBeginUser;
  PetscCall(DMSwarmGetLocalSize(sw, &v->n));
  PetscCall(get(sw, field::id, &v->id));
  PetscCall(get(sw, field::species, &v->species));
  PetscCall(get(sw, field::radius, &v->radius));
  PetscCall(get(sw, field::mass, &v->mass));
  PetscCall(get(sw, DMSwarmPICField_coor, &v->x));
  PetscCall(get(sw, field::velocity, &v->v));
  PetscCall(get(sw, field::omega, &v->w));
  PetscCall(get(sw, field::force, &v->f));
  PetscCall(get(sw, field::torque, &v->t));
  PetscCall(get(sw, field::x_ref, &v->x_ref));
  PetscCall(get(sw, field::wall_history, &v->wall_history));
  PetscFunctionReturn(0);
}

PetscErrorCode swarm_restore_view(DM sw, SwarmView *v)
{
  PetscFunctionBeginUser;
  PetscCall(put(sw, field::id, &v->id));
  PetscCall(put(sw, field::species, &v->species));
  PetscCall(put(sw, field::radius, &v->radius));
  PetscCall(put(sw, field::mass, &v->mass));
  PetscCall(put(sw, DMSwarmPICField_coor, &v->x));
  PetscCall(put(sw, field::velocity, &v->v));
  PetscCall(put(sw, field::omega, &v->w));
  PetscCall(put(sw, field::force, &v->f));
  PetscCall(put(sw, field::torque, &v->t));
  PetscCall(put(sw, field::x_ref, &v->x_ref));
  PetscCall(put(sw, field::wall_history, &v->wall_history));
  PetscFunctionReturn(0);
}

} // namespace tumbler::dem
