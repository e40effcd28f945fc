// A coupled rig for the coupling tests: a DEM, a fluid and the coupling on one communicator,
// built from plain parameter structs (no options), and the fluid fraction gathered in
// natural ordering so that runs on different communicators can be compared cell by cell.
#pragma once
#include "tumbler/coupling/coupling.hpp"
#include "tumbler/dem/dem_solver.hpp"
#include "tumbler/fluid/fluid_solver.hpp"

#include <petscdmda.h>
#include <vector>

namespace cpltest {

using namespace tumbler;

struct Rig {
  dem::DemSolver     dem;
  fluid::FluidSolver fluid;
  coupling::Coupling cpl;
  DrumGeometry       drum;

  PetscErrorCode setup(MPI_Comm comm, dem::DemParams dp, const fluid::FluidParams &fp, const coupling::CouplingParams &cp, const DrumGeometry &d)
  {
    PetscFunctionBeginUser;
    drum = d;
    coupling::Coupling::request_fields(&dp, cp);
    PetscCall(dem.setup(comm, dp, d));
    PetscCall(fluid.setup(comm, d, fp, dp.gravity));
    PetscCall(cpl.setup(comm, cp, &fluid, &dem, d, dp.gravity));
    dem.set_grain_force(&cpl);
    PetscFunctionReturn(0);
  }
  /// After grains were added: first deposit and interpolation, then the DEM's first forces.
  PetscErrorCode start()
  {
    PetscFunctionBeginUser;
    PetscCall(cpl.reset_grains());
    PetscCall(dem.initialize()); // migrates the grains to their slabs (forces are redone below)
    PetscCall(cpl.reset_grains());
    PetscCall(cpl.deposit());
    PetscCall(cpl.interpolate());
    cpl.set_accumulate(false);
    PetscCall(dem.initialize());
    cpl.set_accumulate(true);
    PetscFunctionReturn(0);
  }
  /// One CFD step and its DEM sub-steps (the app's loop).
  PetscErrorCode cfd_step(double t, double omega)
  {
    PetscFunctionBeginUser;
    PetscCall(cpl.deposit());
    PetscCall(fluid.step(t, omega));
    PetscCall(cpl.interpolate());
    for (PetscInt s = 0; s < cpl.derived().n_sub; ++s) PetscCall(dem.step(omega));
    PetscFunctionReturn(0);
  }
  PetscErrorCode destroy()
  {
    PetscFunctionBeginUser;
    PetscCall(cpl.destroy());
    PetscCall(fluid.destroy());
    PetscCall(dem.destroy());
    PetscFunctionReturn(0);
  }
};

/// A scalar field of dm() in natural ordering, on every rank.
inline PetscErrorCode gather_natural(DM da, Vec g, std::vector<double> *out)
{
  PetscFunctionBeginUser;
  Vec nat, all;
  PetscCall(DMDACreateNaturalVector(da, &nat));
  PetscCall(DMDAGlobalToNaturalBegin(da, g, INSERT_VALUES, nat));
  PetscCall(DMDAGlobalToNaturalEnd(da, g, INSERT_VALUES, nat));
  VecScatter sc;
  PetscCall(VecScatterCreateToAll(nat, &sc, &all));
  PetscCall(VecScatterBegin(sc, nat, all, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(sc, nat, all, INSERT_VALUES, SCATTER_FORWARD));
  PetscInt n;
  PetscCall(VecGetSize(all, &n));
  const PetscScalar *a;
  PetscCall(VecGetArrayRead(all, &a));
  out->assign(a, a + n);
  PetscCall(VecRestoreArrayRead(all, &a));
  PetscCall(VecScatterDestroy(&sc));
  PetscCall(VecDestroy(&all));
  PetscCall(VecDestroy(&nat));
  PetscFunctionReturn(0);
}

} // namespace cpltest

// ---- helpers of the coupling verification tests (test_ergun, test_fluidization, test_buoyancy,
// test_momentum) ----

namespace cpltest {

/// Grains held fixed: the drag and frozen force of one DEM sub-cycle without moving them. Calls
/// Coupling::add n_sub times on the local grains, as DemSolver::step would, so that each grain
/// accumulates the impulse J = sum K (u_f - v) dt and sum K dt that the next deposit() hands to
/// the fluid. The grains' velocities stay 0 (their force field just accumulates, unused).
inline PetscErrorCode hold_grains_subcycle(Rig &rig)
{
  PetscFunctionBeginUser;
  dem::SwarmView s;
  PetscCall(dem::swarm_get_view(rig.dem.swarm(), &s));
  for (PetscInt k = 0; k < rig.cpl.derived().n_sub; ++k) PetscCall(rig.cpl.add(rig.dem.swarm(), s, rig.dem.local_count()));
  PetscCall(dem::swarm_restore_view(rig.dem.swarm(), &s));
  PetscFunctionReturn(0);
}

/// One CFD step of a fixed bed: deposit, fluid step, interpolate, then the held sub-cycle.
inline PetscErrorCode fixed_bed_step(Rig &rig, double t)
{
  PetscFunctionBeginUser;
  PetscCall(rig.cpl.deposit());
  PetscCall(rig.fluid.step(t, 0.0));
  PetscCall(rig.cpl.interpolate());
  PetscCall(hold_grains_subcycle(rig));
  PetscFunctionReturn(0);
}

/// Sum over the local grains of every rank of a real swarm field with @p nc components.
inline PetscErrorCode sum_grain_field(Rig &rig, const char *name, int nc, double *out)
{
  PetscFunctionBeginUser;
  double *a;
  for (int c = 0; c < nc; ++c) out[c] = 0.0;
  PetscCall(DMSwarmGetField(rig.dem.swarm(), name, nullptr, nullptr, (void **)&a));
  for (PetscInt i = 0; i < rig.dem.local_count(); ++i)
    for (int c = 0; c < nc; ++c) out[c] += a[nc * i + c];
  PetscCall(DMSwarmRestoreField(rig.dem.swarm(), name, nullptr, nullptr, (void **)&a));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, out, nc, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD));
  PetscFunctionReturn(0);
}

/// Per-component sums over the owned entries of a global Vec with block size @p nc (all ranks).
inline PetscErrorCode sum_components(Vec v, int nc, double *out)
{
  PetscFunctionBeginUser;
  PetscInt           n;
  const PetscScalar *a;
  for (int c = 0; c < nc; ++c) out[c] = 0.0;
  PetscCall(VecGetLocalSize(v, &n));
  PetscCall(VecGetArrayRead(v, &a));
  for (PetscInt i = 0; i < n; ++i) out[i % nc] += a[i];
  PetscCall(VecRestoreArrayRead(v, &a));
  MPI_Comm comm;
  PetscCall(PetscObjectGetComm((PetscObject)v, &comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, out, nc, MPI_DOUBLE, MPI_SUM, comm));
  PetscFunctionReturn(0);
}

/// One grain of species 0 at rest at @p x, on rank 0 only (the other ranks add none).
inline io::ParticleTable lone_grain(double radius, const std::vector<double> &x)
{
  io::ParticleTable t;
  int               rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank != 0) return t;
  t.resize(1);
  t.id[0]      = 0;
  t.species[0] = 0;
  t.radius[0]  = radius;
  t.x          = x;
  t.v          = {0, 0, 0};
  t.w          = {0, 0, 0};
  return t;
}

/// A regular lattice of one species (index 0), m grains per cell and direction centred in each
/// cell of the fluid grid (cells h, box from x0), over the cells [lo, hi) per direction; rank 0 only.
inline io::ParticleTable cell_lattice(const double x0[3], const double h[3], const PetscInt lo[3], const PetscInt hi[3], int m, double radius)
{
  io::ParticleTable t;
  int               rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank != 0) return t;
  std::int64_t id = 0;
  for (PetscInt k = lo[2]; k < hi[2]; ++k)
    for (PetscInt j = lo[1]; j < hi[1]; ++j)
      for (PetscInt i = lo[0]; i < hi[0]; ++i)
        for (int c = 0; c < m; ++c)
          for (int b = 0; b < m; ++b)
            for (int a = 0; a < m; ++a) {
              const PetscInt I[3] = {i, j, k};
              const int      s[3] = {a, b, c};
              t.id.push_back(id++);
              t.species.push_back(0);
              t.radius.push_back(radius);
              for (int d = 0; d < 3; ++d) {
                t.x.push_back(x0[d] + (I[d] + (s[d] + 0.5) / m) * h[d]);
                t.v.push_back(0.0);
                t.w.push_back(0.0);
              }
            }
  return t;
}

} // namespace cpltest
