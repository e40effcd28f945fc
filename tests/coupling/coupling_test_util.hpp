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
    coupling::Coupling::request_fields(&dp);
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
