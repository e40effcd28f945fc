// tumbler: coupled CFD-DEM of granular mixtures in a rotating drum, from the PETSc command line.
// With no options it runs a small dry binary drum (see README.md) into ./tumbler-output.
#include "tumbler/app/run_fluid_only.hpp"
#include "tumbler/app/run_params.hpp"
#include "tumbler/app/simulation.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/coupling/coupling_params.hpp"
#include "tumbler/dem/dem_params.hpp"
#include "tumbler/fluid/fluid_params.hpp"
#include "tumbler/io/atomic_file.hpp"

static const char help[] = "tumbler: CFD-DEM of granular mixtures in rotating drums, dry or submerged.\n"
                           "Every option is listed below with its unit and default; -options_file F reads a case file.\n";

static PetscErrorCode run()
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogDefaultBegin());
  tumbler::app::RunParams r;
  tumbler::dem::DemParams p;
  PetscCall(tumbler::app::run_params_from_options(&r));
  PetscCall(tumbler::dem::dem_params_from_options(&p));
  PetscBool help_only = PETSC_FALSE;
  PetscCall(PetscOptionsHasHelp(nullptr, &help_only));
  // Skip what a scene doesn't need: a dry run builds no fluid objects, a fluid-only run no swarm.
  tumbler::fluid::FluidParams fp;
  if (r.has_fluid() || help_only) PetscCall(tumbler::fluid::fluid_params_from_options(&fp, 2.0 * p.max_radius(), r.has_particles()));
  fp.enabled = r.has_fluid();
  tumbler::coupling::CouplingParams cp;
  if ((r.has_fluid() && r.has_particles()) || help_only) PetscCall(tumbler::coupling::coupling_params_from_options(&cp));
  if (help_only) {
  } else if (!r.has_particles()) {
    int rank;
    PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
    if (rank == 0) PetscCall(tumbler::io::ensure_directory(r.output_dir));
    PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
    PetscCall(tumbler::app::run_fluid_only(PETSC_COMM_WORLD, r.drum, fp, r.gravity, r.t_end, r.spinup_time, r.output_dir));
  } else {
    tumbler::app::Simulation sim;
    if (fp.enabled) sim.set_fluid(fp, cp);
    PetscCall(sim.setup(PETSC_COMM_WORLD, r, p));
    PetscCall(sim.run());
    PetscCall(sim.destroy());
  }
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr = PetscInitialize(&argc, &argv, nullptr, help);
  if (ierr) return (int)ierr;
  ierr = tumbler::install_error_handler("tumbler");
  if (!ierr) ierr = run();
  return tumbler::finish(ierr);
}
