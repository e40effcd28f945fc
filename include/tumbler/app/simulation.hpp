/// @file
/// @brief The time loop of a run: settle, spin, monitor, write.
///
/// Time advances in DEM steps; the fluid, when built, advances once per `n_sub` DEM steps
/// (one CFD step = n_sub DEM sub-steps) before them, so that the particles see a fluid
/// field frozen over the sub-steps. t = 0 is the end of settling (settling rows have t < 0).
#pragma once
#include "tumbler/app/monitor.hpp"
#include "tumbler/app/run_params.hpp"
#include "tumbler/config/log_phase.hpp"
#include "tumbler/coupling/coupling.hpp"
#include "tumbler/dem/dem_solver.hpp"
#include "tumbler/fluid/fluid_solver.hpp"
#include "tumbler/io/particle_snapshot.hpp"
#include "tumbler/io/timeseries_csv.hpp"

namespace tumbler::app {

struct StageTimes {
  double dem = 0, cfd = 0, setup = 0, total = 0; ///< DEM steps and CFD steps after the warm-up; monitors and output: their log phases
};

class Simulation {
public:
  /// A submerged run: the fluid and the coupling to build in setup() (call before it; without it the run is dry).
  void                set_fluid(const fluid::FluidParams &fp, const coupling::CouplingParams &cp);
  PetscErrorCode      setup(MPI_Comm comm, const RunParams &r, const dem::DemParams &p);
  PetscErrorCode      run();
  PetscErrorCode      destroy();
  dem::DemSolver     &dem() { return dem_; }
  fluid::FluidSolver &fluid() { return fluid_; }
  coupling::Coupling &coupling() { return coupling_; }
  bool                coupled() const { return coupled_; }
  PetscInt64          step() const { return step_; }
  /// simulated time of DEM step s (t = 0 at the end of settling) [s]
  double time_of(PetscInt64 s) const { return (double)(s - n_settle_) * p_.dt; }

private:
  PetscErrorCode monitor_row();
  PetscErrorCode write_summary();
  PetscErrorCode write_checkpoint();
  PetscErrorCode read_checkpoint(const std::string &path);
  PetscErrorCode write_snapshot();
  PetscErrorCode write_fluid_snapshot();
  double         omega_at(double t) const;
  PetscErrorCode cfd_step();

  MPI_Comm                   comm_ = MPI_COMM_NULL;
  int                        rank_ = 0;
  RunParams                  r_;
  dem::DemParams             p_;
  dem::DemSolver             dem_;
  bool                       coupled_ = false;
  fluid::FluidParams         fp_;
  coupling::CouplingParams   cp_;
  fluid::FluidSolver         fluid_;
  coupling::Coupling         coupling_;
  PetscInt64                 n_sub_ = 1;
  Monitor                    monitor_;
  MonitorRow                 last_{};
  io::TimeSeriesCsv          series_;
  io::ParticleSnapshotWriter snapshots_;
  PetscInt64                 step_ = 0, n_settle_ = 0, n_total_ = 0, monitor_every_ = 1, snapshot_every_ = 0, checkpoint_every_ = 0;
  StageTimes                 times_;
  LogPhase                   log_monitor_, log_output_;
  double                     wall0_       = 0;
  PetscInt64                 steps_timed_ = 0, step0_ = 0;
};

} // namespace tumbler::app
