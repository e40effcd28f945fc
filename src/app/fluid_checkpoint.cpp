#include "tumbler/app/fluid_checkpoint.hpp"
#include "tumbler/config/error.hpp"

#include <petscdmda.h>

namespace tumbler::app {

namespace {

/// The natural-ordered values of @p g (a vector of @p da) owned by this rank, and their block size.
PetscErrorCode natural_slice(DM da, Vec g, std::vector<double> *out, PetscInt *bs)
{
  PetscFunctionBeginUser;
  Vec nat;
  PetscCall(DMDACreateNaturalVector(da, &nat));
  PetscCall(DMDAGlobalToNaturalBegin(da, g, INSERT_VALUES, nat));
  PetscCall(DMDAGlobalToNaturalEnd(da, g, INSERT_VALUES, nat));
  PetscInt n;
  PetscCall(VecGetLocalSize(nat, &n));
  PetscCall(DMDAGetInfo(da, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, bs, nullptr, nullptr, nullptr, nullptr, nullptr));
  const PetscScalar *a;
  PetscCall(VecGetArrayRead(nat, &a));
  out->assign(a, a + n);
  PetscCall(VecRestoreArrayRead(nat, &a));
  PetscCall(VecDestroy(&nat));
  PetscFunctionReturn(0);
}

/// Puts @p slice (this rank's rows of the natural vector, in the reader's even split) into @p g.
PetscErrorCode from_natural_slice(DM da, const std::vector<double> &slice, const char *name, Vec g)
{
  PetscFunctionBeginUser;
  MPI_Comm comm;
  PetscCall(PetscObjectGetComm((PetscObject)da, &comm));
  Vec      nat, even;
  PetscInt N, bs, lo, hi;
  PetscCall(DMDACreateNaturalVector(da, &nat));
  PetscCall(VecGetSize(nat, &N));
  PetscCall(VecGetBlockSize(nat, &bs));
  PetscInt total = (PetscInt)slice.size();
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &total, 1, MPIU_INT, MPI_SUM, comm));
  TUMBLER_CHECK_INPUT(total == N,
                      "-restart: the checkpoint's fluid field %s has %" PetscInt_FMT " values, this run's grid %" PetscInt_FMT
                      ": the fluid grid (-fluid_cell, -drum_*) differs",
                      name, total, N);
  PetscCall(VecCreateMPIWithArray(comm, 1, (PetscInt)slice.size(), N, slice.data(), &even));
  PetscCall(VecGetOwnershipRange(nat, &lo, &hi));
  IS is;
  PetscCall(ISCreateStride(comm, hi - lo, lo, 1, &is));
  VecScatter sc;
  PetscCall(VecScatterCreate(even, is, nat, is, &sc));
  PetscCall(VecScatterBegin(sc, even, nat, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(sc, even, nat, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(DMDANaturalToGlobalBegin(da, nat, INSERT_VALUES, g));
  PetscCall(DMDANaturalToGlobalEnd(da, nat, INSERT_VALUES, g));
  PetscCall(VecScatterDestroy(&sc));
  PetscCall(ISDestroy(&is));
  PetscCall(VecDestroy(&even));
  PetscCall(VecDestroy(&nat));
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode write_fluid_state(const fluid::FluidSolver &f, io::CheckpointWriter *w)
{
  PetscFunctionBeginUser;
  const fluid::FluidSolver::State s = f.state();
  std::vector<double>             v;
  PetscInt                        bs;
  PetscCall(natural_slice(f.dm_vector(), s.velocity, &v, &bs));
  PetscCall(w->add_array("fluid_velocity_faces", v, bs));
  PetscCall(natural_slice(f.dm(), s.dynamic_pressure, &v, &bs));
  PetscCall(w->add_array("fluid_dynamic_pressure", v, bs));
  PetscCall(natural_slice(f.dm(), s.fluid_fraction, &v, &bs));
  PetscCall(w->add_array("fluid_fraction", v, bs));
  PetscCall(w->add_attribute("fluid_time", s.time));
  PetscCall(w->add_attribute("fluid_omega", s.omega));
  PetscCall(w->add_attribute("fluid_stepped", (std::int64_t)(s.stepped ? 1 : 0)));
  PetscCall(w->add_attribute("fluid_dt", f.params().dt));
  PetscFunctionReturn(0);
}

PetscErrorCode read_fluid_state(fluid::FluidSolver *f, const io::CheckpointReader &r)
{
  PetscFunctionBeginUser;
  TUMBLER_CHECK_INPUT(r.has_array("fluid_velocity_faces"),
                      "-restart: the checkpoint holds no fluid state (it was written by a dry run); this run has -fluid navier_stokes");
  double dt;
  PetscCall(r.read_attribute("fluid_dt", &dt));
  TUMBLER_CHECK_INPUT(dt == f->params().dt, "-restart: the checkpoint was written with -fluid_dt %g s, this run has %g s", dt, f->params().dt);
  fluid::FluidSolver::State s;
  PetscCall(DMGetGlobalVector(f->dm_vector(), &s.velocity));
  PetscCall(DMGetGlobalVector(f->dm(), &s.dynamic_pressure));
  PetscCall(DMGetGlobalVector(f->dm(), &s.fluid_fraction));
  std::vector<double> v;
  PetscCall(r.read_array("fluid_velocity_faces", &v));
  PetscCall(from_natural_slice(f->dm_vector(), v, "fluid_velocity_faces", s.velocity));
  PetscCall(r.read_array("fluid_dynamic_pressure", &v));
  PetscCall(from_natural_slice(f->dm(), v, "fluid_dynamic_pressure", s.dynamic_pressure));
  PetscCall(r.read_array("fluid_fraction", &v));
  PetscCall(from_natural_slice(f->dm(), v, "fluid_fraction", s.fluid_fraction));
  std::int64_t stepped;
  PetscCall(r.read_attribute("fluid_time", &s.time));
  PetscCall(r.read_attribute("fluid_omega", &s.omega));
  PetscCall(r.read_attribute("fluid_stepped", &stepped));
  s.stepped = stepped != 0;
  PetscCall(f->restore_state(s));
  PetscCall(DMRestoreGlobalVector(f->dm_vector(), &s.velocity));
  PetscCall(DMRestoreGlobalVector(f->dm(), &s.dynamic_pressure));
  PetscCall(DMRestoreGlobalVector(f->dm(), &s.fluid_fraction));
  PetscFunctionReturn(0);
}

} // namespace tumbler::app
