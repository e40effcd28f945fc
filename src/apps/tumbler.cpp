// tumbler: coupled CFD-DEM of granular mixtures in a rotating drum, from the PETSc command line.
// With no options it runs a small dry binary drum (see README.md) into ./tumbler-output.
#include "tumbler/app/run_params.hpp"
#include "tumbler/app/simulation.hpp"
#include "tumbler/dem/dem_params.hpp"

static const char help[] = "tumbler: CFD-DEM of granular mixtures in rotating drums, dry or submerged.\n"
                           "Every option is listed below with its unit and default; -options_file F reads a case file.\n";

int main(int argc, char **argv)
{
  PetscCall(PetscInitialize(&argc, &argv, nullptr, help));
  PetscCall(PetscLogDefaultBegin());
  tumbler::app::RunParams r;
  tumbler::dem::DemParams p;
  PetscCall(tumbler::app::run_params_from_options(&r));
  PetscCall(tumbler::dem::dem_params_from_options(&p));
  PetscBool help_only = PETSC_FALSE;
  PetscCall(PetscOptionsHasHelp(nullptr, &help_only));
  if (!help_only) {
    tumbler::app::Simulation sim;
    PetscCall(sim.setup(PETSC_COMM_WORLD, r, p));
    PetscCall(sim.run());
    PetscCall(sim.destroy());
  }
  PetscCall(PetscFinalize());
  return 0;
}
