#include "tumbler/app/run_fluid_only.hpp"
#include "tumbler/config/options.hpp"
#include "tumbler/fluid/fluid_solver.hpp"
#include "tumbler/io/atomic_file.hpp"
#include "tumbler/io/timeseries_csv.hpp"

#include <cmath>

namespace tumbler::app {

PetscErrorCode run_fluid_only(MPI_Comm comm, const DrumGeometry &drum, const fluid::FluidParams &params, const double gravity[3], double t_end,
                              double spinup_time, const std::string &output_dir, int n_snapshots)
{
  PetscFunctionBeginUser;
  PetscCheck(params.enabled, comm, PETSC_ERR_USER_INPUT, "-particles none with -fluid none: nothing to simulate");
  fluid::FluidSolver s;
  PetscCall(s.setup(comm, drum, params, gravity));
  PetscCall(options::refuse_unused_options()); // set up: an option nobody read is a mistake
  const double dt = params.dt, om_final = drum.omega(), uw = std::fabs(om_final) * drum.radius;
  const long   nsteps    = (long)std::ceil(t_end / dt - 1e-9);
  const long   csv_every = std::max(1L, nsteps / 200), snap_every = n_snapshots > 0 ? std::max(1L, nsteps / n_snapshots) : 0;
  PetscMPIInt  rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  const bool write = !output_dir.empty();
  // one row per output interval, flushed as it is written: a killed run keeps its rows
  io::TimeSeriesCsv csv;
  if (write) {
    if (rank == 0) PetscCall(io::ensure_directory(output_dir));
    PetscCallMPI(MPI_Barrier(comm));
    PetscCall(csv.open(comm, output_dir + "/fluid_timeseries.csv",
                       {"t", "omega", "err_solid_body", "kinetic_energy", "pressure_its", "momentum_its", "div_max", "wall_s"}));
  }
  auto solid = [&](double, double w, const double x[3], double u[3]) {
    drum.wall_velocity(w, x[0], x[1], u);
    u[2] = 0.0;
  };
  PetscInt snap = 0;
  if (write && snap_every) PetscCall(s.write_hdf5(output_dir, snap++, 0.0));
  const double w0 = MPI_Wtime();
  for (long n = 0; n < nsteps; ++n) {
    const double t1 = (n + 1) * dt;
    const double om = spinup_time > 0.0 ? om_final * std::min(1.0, t1 / spinup_time) : om_final;
    PetscCall(s.step(n * dt, om));
    const bool last = n + 1 == nsteps;
    if ((n + 1) % csv_every == 0 || last) {
      double l2, li, ke;
      PetscCall(s.velocity_error(solid, t1, om, &l2, &li, nullptr));
      PetscCall(s.kinetic_energy(&ke));
      if (write)
        PetscCall(csv.append(
            {t1, om, l2 / std::max(uw, 1e-300), ke, (double)s.stats().pressure_its, (double)s.stats().momentum_its, s.stats().div_max, MPI_Wtime() - w0}));
    }
    if (write && snap_every && ((n + 1) % snap_every == 0 || last)) PetscCall(s.write_hdf5(output_dir, snap++, t1));
  }
  if (write) PetscCall(csv.close());
  PetscCall(s.destroy());
  PetscFunctionReturn(0);
}

} // namespace tumbler::app
