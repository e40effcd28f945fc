#include "tumbler/app/simulation.hpp"
#include "tumbler/app/fluid_checkpoint.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/config/options.hpp"
#include "tumbler/io/atomic_file.hpp"
#include "tumbler/io/checkpoint.hpp"
#include "tumbler/io/json_writer.hpp"
#include "tumbler/io/particle_csv.hpp"

#include <cmath>
#include <cstdio>

namespace tumbler::app {

static double now() { return MPI_Wtime(); }

void Simulation::set_fluid(const fluid::FluidParams &fp, const coupling::CouplingParams &cp)
{
  coupled_ = fp.enabled;
  fp_      = fp;
  cp_      = cp;
}

PetscErrorCode Simulation::setup(MPI_Comm comm, const RunParams &r, const dem::DemParams &p)
{
  PetscFunctionBeginUser;
  const double t0 = now();
  wall0_          = t0;
  comm_           = comm;
  r_              = r;
  p_              = p;
  for (int d = 0; d < 3; ++d) p_.gravity[d] = r.gravity[d];
  PetscCallMPI(MPI_Comm_rank(comm, &rank_));
  PetscCall(monitor_.setup(r_, p_));
  PetscCall(log_monitor_.registered("Analysis monitors", "Monitor"));
  PetscCall(log_output_.registered("Output", "Output"));
  if (coupled_) {
    coupling::Coupling::request_fields(&p_, cp_);
    p_.liquid = true;
    PetscCall(coupling::largest_terminal_velocity(cp_, fp_.density, fp_.viscosity, p_, &p_.terminal_speed));
  }
  PetscCall(dem_.setup(comm, p_, r_.drum));
  if (coupled_) {
    PetscCall(fluid_.setup(comm, r_.drum, fp_, r_.gravity));
    PetscCall(coupling_.setup(comm, cp_, &fluid_, &dem_, r_.drum, r_.gravity));
    n_sub_ = coupling_.derived().n_sub;
    dem_.set_grain_force(&coupling_);
  }
  // every solver is set up and has read its options: one nobody read is a mistake, refused before any output
  PetscCall(options::refuse_unused_options());
  if (rank_ == 0) PetscCall(io::ensure_directory(r_.output_dir));
  PetscCallMPI(MPI_Barrier(comm));

  n_settle_         = (PetscInt64)std::llround(r_.settle_time / p_.dt);
  n_total_          = n_settle_ + (PetscInt64)std::llround(r_.t_end / p_.dt);
  monitor_every_    = std::max<PetscInt64>(1, std::llround(r_.monitor_interval / p_.dt));
  snapshot_every_   = r_.snapshot_interval > 0 ? std::max<PetscInt64>(1, std::llround(r_.snapshot_interval / p_.dt)) : 0;
  checkpoint_every_ = r_.checkpoint_interval > 0 ? std::max<PetscInt64>(1, std::llround(r_.checkpoint_interval / p_.dt)) : 0;

  bool resume = false;
  if (!r_.restart.empty()) {
    PetscCall(read_checkpoint(r_.restart)); // with the fluid on, also its state and the grains' frozen fluid fields
    resume = true;
  } else if (!r_.particles_init.empty()) {
    io::ParticleTable t;
    long long         outside        = -1;
    PetscErrorCode    read_err       = 0;
    char              read_msg[1024] = "";
    if (rank_ == 0) {
      // rank 0 reads the file alone: a file it cannot read is told to every rank, so that all
      // fail together (one message, every rank leaves at once) instead of waiting for rank 0
      PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr));
      read_err = io::read_particle_csv(r_.particles_init, &t, (int)p_.species.size());
      if (!read_err && t.size() == 0) { // a header alone: no grains to start from
        read_err = PETSC_ERR_USER_INPUT;
        std::snprintf(read_msg, sizeof read_msg, "-particles_init %s: the file has a header and no grains", r_.particles_init.c_str());
      }
      PetscCall(PetscPopErrorHandler());
      if (read_err && !read_msg[0]) {
        char *m = nullptr;
        PetscCall(PetscErrorMessage(read_err, nullptr, &m));
        std::snprintf(read_msg, sizeof read_msg, "%s", m ? m : "the particle file could not be read");
      }
      for (size_t i = 0; i < t.size() && outside < 0; ++i) {
        const double dx = t.x[3 * i] - r_.drum.cx, dy = t.x[3 * i + 1] - r_.drum.cy, z = t.x[3 * i + 2];
        if (dx * dx + dy * dy > r_.drum.radius * r_.drum.radius || z < 0 || z > r_.drum.length) outside = (long long)i;
      }
    }
    PetscCallMPI(MPI_Bcast(&read_err, 1, MPI_INT, 0, comm));
    if (read_err) {
      PetscCallMPI(MPI_Bcast(read_msg, sizeof read_msg, MPI_CHAR, 0, comm));
      SETERRQ(comm, read_err, "%s", read_msg);
    }
    PetscCallMPI(MPI_Bcast(&outside, 1, MPI_LONG_LONG, 0, comm));
    TUMBLER_CHECK_INPUT(outside < 0,
                        "-particles_init %s: grain in data row %lld has its centre outside the drum (-drum_radius %g m, -drum_length %g m, -drum_center %g,%g)",
                        r_.particles_init.c_str(), outside + 1, r_.drum.radius, r_.drum.length, r_.drum.cx, r_.drum.cy);
    PetscCall(dem_.add(t));
  } else {
    PetscCall(dem_.insert_random(r_.seed));
  }
  if (coupled_ && !resume) { // the grains see the fluid at rest (buoyancy included) from the first force evaluation on
    PetscCall(coupling_.reset_grains());
    PetscCall(coupling_.deposit());
    PetscCall(coupling_.interpolate());
    coupling_.set_accumulate(false);
  }
  if (!resume) PetscCall(dem_.initialize()); // a restart takes forces and history from the file
  // a bed from a file may hold deeper overlaps than the step check planned for (a restart holds
  // what this run's own step made: not checked again)
  if (!resume && !r_.particles_init.empty()) PetscCall(dem_.check_start_overlaps("-particles_init " + r_.particles_init));
  coupling_.set_accumulate(true);
  std::vector<std::string> cols{"t",     "revolutions", "lacey_3d",          "lacey_visible", "z_hh", "z_ll", "z_hl", "kinetic_energy", "max_overlap_ratio",
                                "omega", "step",        "neighbor_rebuilds", "wall_seconds"};
  if (coupled_)
    for (const char *c : {"fluid_kinetic_energy", "pressure_iterations", "eps_min", "clamped_cells", "max_grain_reynolds", "continuity_residual",
                          "solid_volume_error", "grain_reynolds_p99", "max_grain_reynolds_x", "max_grain_reynolds_y", "max_grain_reynolds_z"})
      cols.push_back(c);
  for (const auto &z : r_.zones) // -monitor_zones: grains of each species per zone
    for (size_t sp = 0; sp < p_.species.size(); ++sp) cols.push_back("zone_" + z.label + "_s" + std::to_string(sp));
  PetscCall(series_.open(comm, r_.output_dir + "/timeseries.csv", cols, resume, time_of(step_)));
  if (snapshot_every_) PetscCall(snapshots_.open(comm, r_.output_dir, "particles", resume, time_of(step_)));
  {
    const auto &d = dem_.derived();
    PetscCall(PetscPrintf(comm,
                          "tumbler: %lld grains, DEM step %g s = 1/%.1f of the Hertz collision time %.3g s (%.2f of the Rayleigh time); "
                          "e = %g returns %.3f at this step for the stiffest pair (%s) at %.3g m/s (%s) and %.3f at the wall speed; contact kernel %s\n",
                          (long long)dem_.global_count(), p_.dt, d.steps_per_collision, d.collision_time, p_.dt / d.rayleigh_time, d.restitution,
                          d.restitution_at_impact_speed, d.pair_name(d.stiffest).c_str(), d.impact_speed, d.impact_speed_from, d.restitution_at_wall_speed,
                          dem::contact_block_isa().c_str()));
  }
  if (coupled_) {
    const auto &c = coupling_.derived();
    PetscInt    n[3];
    fluid_.grid_size(n);
    PetscCall(PetscPrintf(comm,
                          "tumbler: fluid grid %" PetscInt_FMT "x%" PetscInt_FMT "x%" PetscInt_FMT ", CFD step %g s = %" PetscInt_FMT
                          " DEM sub-steps, drag %s, void fraction %s, "
                          "interpolation %s; cell = %.3g grain volumes, particle CFL %.3g, DEM step / packed-bed relaxation time %.3g, CFD step / packed-bed "
                          "relaxation time %.3g, acceleration number %.3g; D = %.4g, Re_g = %.4g\n",
                          n[0], n[1], n[2], fp_.dt, c.n_sub, cp_.drag_name.c_str(), cp_.voidfrac_name.c_str(), cp_.interpolation_name.c_str(),
                          c.cell_volume_ratio, c.particle_cfl, c.dt_over_relaxation, c.cfd_dt_over_relaxation, c.acceleration_number, c.D, c.Re_g));
    for (size_t k = 0; k < c.terminal_velocity.size(); ++k)
      PetscCall(PetscPrintf(comm,
                            "tumbler: species %zu: terminal velocity %.4g m/s, Stokes relaxation time %.4g s (Stokes number %.3g), packed-bed relaxation time "
                            "%.3g s, Archimedes %.4g\n",
                            k, c.terminal_velocity[k], c.relaxation_stokes[k], c.stokes_number[k], c.relaxation_dense[k], c.archimedes[k]));
    if (fp_.deps_dt && !coupling::continuous(cp_.voidfrac) && cp_.smooth_length == 0.0)
      PetscCall(PetscPrintf(
          comm,
          "tumbler: warning: -voidfrac_type %s moves a grain's volume between cells at once and d(eps)/dt is on (-fluid_deps_dt): the fluid is driven "
          "where grains cross cell faces, more so with a smaller CFD step (docs/known-problems.md); use -voidfrac_type trilinear or -voidfrac_smooth_length\n",
          cp_.voidfrac_name.c_str()));
  }
  times_.setup = now() - t0;
  PetscFunctionReturn(0);
}

// One CFD step before the n_sub DEM sub-steps it spans (docs/physics.md section 3): the grains'
// volume and drag reaction go to the fluid, the fluid steps, its fields reach the grains.
PetscErrorCode Simulation::cfd_step()
{
  PetscFunctionBeginUser;
  const double t0 = now(), t = time_of(step_);
  // the continuity residual is read by the time series only: computed on the CFD steps whose
  // sub-steps end on a monitor row (a row at step m reads the CFD step that began at or before m - 1)
  const PetscInt64 last = std::min<PetscInt64>(step_ + n_sub_, n_total_);
  fluid_.set_residual_wanted(last / monitor_every_ > step_ / monitor_every_ || last == n_total_);
  PetscCall(coupling_.deposit());
  PetscCall(fluid_.step(t, omega_at(t + fp_.dt)));
  PetscCall(coupling_.interpolate());
  if (step_ - step0_ >= r_.timing_warmup_steps) times_.cfd += now() - t0; // the CFD steps before the timed DEM steps
  PetscFunctionReturn(0);
}

double Simulation::omega_at(double t) const
{
  if (t < 0) return 0.0;
  const double w = r_.drum.omega();
  if (r_.spinup_time > 0 && t < r_.spinup_time) return w * t / r_.spinup_time;
  return w;
}

PetscErrorCode Simulation::monitor_row()
{
  PetscFunctionBeginUser;
  PetscCall(log_monitor_.begin());
  PetscCall(dem_.check_state(step_));
  PetscCall(monitor_.measure(dem_, &last_));
  TUMBLER_CHECK_INPUT(last_.max_overlap_ratio <= r_.max_overlap,
                      "unstable run: grain %lld overlaps by %.3g of its diameter at t = %g s (DEM step %lld), beyond -dem_max_overlap %g; lower -dem_dt or "
                      "raise -contact_young",
                      (long long)last_.max_overlap_grain, last_.max_overlap_ratio, time_of(step_), (long long)step_, r_.max_overlap);
  const double        t   = time_of(step_);
  const double        rev = t > 0 ? t * std::fabs(r_.drum.rpm) / 60.0 : 0.0; // ramp-free count; exact for no spin-up
  std::vector<double> row{t,
                          rev,
                          last_.lacey_3d,
                          last_.lacey_visible,
                          last_.z.z_hh,
                          last_.z.z_ll,
                          last_.z.z_hl,
                          last_.kinetic_energy,
                          last_.max_overlap_ratio,
                          omega_at(t),
                          (double)step_,
                          (double)dem_.rebuilds(),
                          now() - wall0_};
  if (coupled_) {
    coupling::CouplingStats cs;
    double                  ke;
    PetscCall(coupling_.take_stats(&cs));
    PetscCall(fluid_.kinetic_energy(&ke));
    const auto &fs = fluid_.stats();
    for (double v : {ke, (double)fs.pressure_its, cs.eps_min, (double)cs.clamped_cells, cs.max_reynolds, fs.div_max, cs.solid_volume_error, cs.reynolds_p99,
                     cs.max_reynolds_at[0], cs.max_reynolds_at[1], cs.max_reynolds_at[2]})
      row.push_back(v);
  }
  for (long long c : last_.zone_counts) row.push_back((double)c);
  PetscCall(series_.append(row));
  PetscCall(log_monitor_.end());
  PetscFunctionReturn(0);
}

PetscErrorCode Simulation::run()
{
  PetscFunctionBeginUser;
  // The progress line is decided by each rank's own clock: it must not call anything collective.
  double           next_progress = now() + r_.progress_interval;
  const PetscInt64 grains        = dem_.global_count();
  if (step_ == 0) {
    PetscCall(monitor_row());
    if (snapshot_every_) PetscCall(write_snapshot());
  } else {
    // a restarted run: the progress line shows the restarted state's M until the first row
    PetscCall(monitor_.measure(dem_, &last_));
  }
  const double     run_t0 = now();
  const PetscInt64 step0  = step_;
  step0_                  = step_;
  while (step_ < n_total_) {
    if (coupled_ && step_ % n_sub_ == 0) PetscCall(cfd_step());
    const double t0 = now();
    PetscCall(dem_.step(omega_at(time_of(step_ + 1))));
    ++step_;
    if (step_ - step0 > r_.timing_warmup_steps) {
      times_.dem += now() - t0;
      ++steps_timed_;
    }
    if (step_ % monitor_every_ == 0 || step_ == n_total_) PetscCall(monitor_row());
    if (snapshot_every_ && (step_ % snapshot_every_ == 0 || step_ == n_total_)) PetscCall(write_snapshot());
    if (checkpoint_every_ && step_ % checkpoint_every_ == 0) PetscCall(write_checkpoint());
    if (now() >= next_progress) {
      const double el   = now() - run_t0;
      const double rate = (step_ - step0) / el;
      PetscCall(PetscPrintf(comm_, "t = %8.4f s  rev = %6.3f  M = %.3f  M_vis = %.3f  %8.1f steps/s  %.3g particle-steps/s  %6.0f s left\n", time_of(step_),
                            std::max(0.0, time_of(step_)) * std::fabs(r_.drum.rpm) / 60.0, last_.lacey_3d, last_.lacey_visible, rate, rate * grains,
                            (n_total_ - step_) / rate));
      next_progress = now() + r_.progress_interval;
    }
  }
  // the end of a run is a checkpoint too (when checkpoints are on): a finished run can be continued
  // for longer with -restart and a larger -t_end
  if (checkpoint_every_ && step_ % checkpoint_every_ != 0 && step_ > step0) PetscCall(write_checkpoint());
  if (!r_.particles_final_csv.empty()) {
    io::ParticleTable t;
    PetscCall(dem_.local_table(&t));
    PetscCall(io::write_particle_csv(comm_, r_.particles_final_csv, t));
  }
  times_.total = now() - wall0_;
  PetscCall(write_summary());
  PetscFunctionReturn(0);
}

PetscErrorCode Simulation::write_summary()
{
  PetscFunctionBeginUser;
  int size;
  PetscCallMPI(MPI_Comm_size(comm_, &size));
  const PetscInt64 N       = dem_.global_count();
  double           dem_max = times_.dem;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &dem_max, 1, MPI_DOUBLE, MPI_MAX, comm_));
  const auto                    &L = dem_.log;
  const std::vector<std::string> phase_names{"dem_neighbour_search", "dem_contacts", "dem_migration", "dem_ghosts", "dem_integration", "monitors", "output"};
  std::vector<double>            phase_max{L.neighbor.seconds(),  L.contacts.seconds(),   L.migrate.seconds(),  L.ghosts.seconds(),
                                L.integrate.seconds(), log_monitor_.seconds(), log_output_.seconds()};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, phase_max.data(), (int)phase_max.size(), MPI_DOUBLE, MPI_MAX, comm_));
  // how the grains ended split over the ranks: fewest and most grains, ghosts, neighbours
  PetscInt64 split_max[4] = {-(PetscInt64)dem_.local_count(), (PetscInt64)dem_.local_count(), (PetscInt64)dem_.ghost_count(),
                             (PetscInt64)dem_.ghost_neighbours().size()};
  PetscInt64 ghosts_total = (PetscInt64)dem_.ghost_count();
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, split_max, 4, MPIU_INT64, MPI_MAX, comm_));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ghosts_total, 1, MPIU_INT64, MPI_SUM, comm_));
  double rtol[2] = {0, 0}; // the solves' tolerances change the answer (a little): kept with the inputs
  if (coupled_) PetscCall(fluid_.solver_tolerances(&rtol[0], &rtol[1]));
  if (rank_ == 0) {
    io::JsonWriter j;
    const auto    &d = dem_.derived();
    j.begin_object();
    j.key("inputs").begin_object();
    j.field("drum_radius", r_.drum.radius).field("drum_length", r_.drum.length).field("drum_rpm", r_.drum.rpm);
    j.field("gravity", std::vector<double>{r_.gravity[0], r_.gravity[1], r_.gravity[2]});
    std::vector<double>       rho, dia;
    std::vector<std::int64_t> cnt;
    for (auto &s : p_.species) {
      rho.push_back(s.density);
      dia.push_back(s.diameter);
      cnt.push_back(s.count);
    }
    j.field("species_density", rho).field("species_diameter", dia).field("species_count", cnt);
    j.field("contact_young", p_.material.young).field("contact_poisson", p_.material.poisson).field("contact_restitution", p_.material.restitution);
    j.field("contact_friction", p_.material.friction).field("contact_rolling_friction", p_.material.rolling);
    {
      const auto &o    = p_.overrides;
      auto        list = [&](const char *k, const std::vector<double> &v) {
        if (!v.empty()) j.field(k, v);
      };
      list("species_young", o.young);
      list("species_poisson", o.poisson);
      list("contact_restitution_pairs", o.restitution);
      list("contact_friction_pairs", o.friction);
      list("contact_rolling_friction_pairs", o.rolling);
      if (o.wall_young) j.field("wall_young", *o.wall_young);
      if (o.wall_poisson) j.field("wall_poisson", *o.wall_poisson);
      list("wall_restitution", o.wall_restitution);
      list("wall_friction", o.wall_friction);
      list("wall_rolling_friction", o.wall_rolling);
    }
    j.field("contact_rolling_type", p_.rolling_name);
    j.field("contact_damping_calibration", p_.damping_discrete ? "discrete" : "continuous").field("contact_calibration_speed", p_.calibration_speed);
    j.field("dem_dt", p_.dt).field("dem_skin", p_.skin).field("settle_time", r_.settle_time).field("t_end", r_.t_end);
    j.field("seed", (std::int64_t)r_.seed).field("particles_init", r_.particles_init).field("restart", r_.restart).field("fluid", r_.fluid_name);
    j.field("lacey_cell", monitor_.lacey_cell()).field("lacey_layer", monitor_.lacey_layer()).field("lacey_min_count", (std::int64_t)r_.lacey.min_count);
    j.field("mpi_ranks", size).field("dem_decomposition", p_.decomposition_name).field("dem_rebalance_tolerance", p_.rebalance_tolerance);
    if (coupled_) {
      j.field("fluid_density", fp_.density).field("fluid_viscosity", fp_.viscosity).field("fluid_cell", fp_.cell).field("fluid_dt", fp_.dt);
      j.field("fluid_deps_dt", fp_.deps_dt ? "true" : "false").field("drag_type", cp_.drag_name).field("voidfrac_type", cp_.voidfrac_name);
      j.field("voidfrac_smooth_length", cp_.smooth_length).field("voidfrac_min", cp_.eps_min).field("coupling_interpolation", cp_.interpolation_name);
      j.field("coupling_drag_implicit", cp_.drag_implicit ? "true" : "false").field("coupling_viscous_force", cp_.viscous_force ? "true" : "false");
      j.field("coupling_solids_correction", cp_.solids_correction ? "true" : "false");
      j.field("coupling_added_mass", cp_.added_mass ? "on" : "off")
          .field("coupling_added_mass_coefficient", cp_.added_mass_coefficient)
          .field("fluid_ib_projection", fp_.ib_closed_projection ? "closed" : "whole");
      j.field("fluid_pressure_pc_lag", (std::int64_t)fp_.pressure_pc_lag);
      j.field("momentum_ksp_rtol", rtol[0]).field("pressure_ksp_rtol", rtol[1]);
    }
    j.end_object();
    j.key("derived").begin_object();
    j.field("grains", (std::int64_t)N).field("grain_mass", d.grain_mass).field("heavy_species", monitor_.heavy_species());
    double rho_h = p_.species[monitor_.heavy_species()].density, rho_l = rho_h;
    for (auto &s : p_.species) rho_l = std::min(rho_l, s.density);
    j.field("density_ratio_D", rho_h / rho_l);
    j.field("impact_speed", d.impact_speed)
        .field("impact_speed_from", d.impact_speed_from)
        .field("collision_time", d.collision_time)
        .field("steps_per_collision", d.steps_per_collision);
    j.field("rayleigh_time", d.rayleigh_time).field("dt_over_rayleigh", p_.dt / d.rayleigh_time).field("damping_alpha", d.alpha);
    j.field("restitution_at_dt_impact_speed", d.restitution_at_impact_speed).field("restitution_at_dt_wall_speed", d.restitution_at_wall_speed);
    j.field("stiffest_pair", d.pair_name(d.stiffest));
    j.key("contact_pairs").begin_array();
    for (size_t k = 0; k < d.pairs.size(); ++k) {
      const auto &e = d.pairs[k];
      j.begin_object();
      j.field("pair", d.pair_name(k)).field("species_a", (std::int64_t)e.a).field("species_b", e.b < 0 ? std::string("wall") : std::to_string(e.b));
      j.field("e_star", e.law.e_star)
          .field("g_star", e.law.g_star)
          .field("restitution", e.law.e)
          .field("friction", e.law.mu_s)
          .field("rolling_friction", e.law.mu_r);
      j.field("damping_alpha", e.law.alpha).field("reduced_mass", e.m_star).field("hertz_radius", e.r_star).field("collision_time", e.collision_time);
      j.field("restitution_at_dt_impact_speed", e.restitution_at_impact_speed).field("restitution_at_dt_wall_speed", e.restitution_at_wall_speed);
      j.end_object();
    }
    j.end_array();
    j.field("omega", r_.drum.omega()).field("wall_speed", r_.drum.omega() * r_.drum.radius);
    if (coupled_) {
      const auto &c = coupling_.derived();
      j.key("coupling").begin_object();
      j.field("dem_substeps", (std::int64_t)c.n_sub).field("effective_density_ratio_D", c.D).field("Re_g", c.Re_g);
      j.field("cell_volume_over_grain_volume", c.cell_volume_ratio).field("particle_cfl", c.particle_cfl);
      j.field("dem_dt_over_packed_relaxation_time", c.dt_over_relaxation).field("cfd_dt_over_packed_relaxation_time", c.cfd_dt_over_relaxation);
      j.field("acceleration_number", c.acceleration_number);
      j.field("terminal_velocity", c.terminal_velocity)
          .field("relaxation_time_stokes", c.relaxation_stokes)
          .field("relaxation_time_packed", c.relaxation_dense);
      j.field("stokes_number", c.stokes_number).field("archimedes_number", c.archimedes);
      j.end_object();
    }
    j.end_object();
    j.key("final").begin_object();
    j.field("t", time_of(step_)).field("steps", (std::int64_t)step_).field("lacey_3d", last_.lacey_3d).field("lacey_visible", last_.lacey_visible);
    j.field("z_hh", last_.z.z_hh).field("z_ll", last_.z.z_ll).field("z_hl", last_.z.z_hl).field("kinetic_energy", last_.kinetic_energy);
    j.field("max_overlap_ratio", last_.max_overlap_ratio).field("neighbor_rebuilds", (std::int64_t)dem_.rebuilds());
    j.key("decomposition").begin_object();
    j.field("grains_min_rank", (std::int64_t)-split_max[0]).field("grains_max_rank", (std::int64_t)split_max[1]);
    j.field("ghosts_total", (std::int64_t)ghosts_total)
        .field("ghosts_max_rank", (std::int64_t)split_max[2])
        .field("neighbours_max_rank", (std::int64_t)split_max[3]);
    j.field("cuts", dem_.decomposition().text());
    j.end_object();
    j.end_object();
    j.key("timing").begin_object();
    j.field("setup_seconds", times_.setup).field("dem_seconds", dem_max).field("monitor_seconds", phase_max[5]).field("output_seconds", phase_max[6]);
    j.field("total_seconds", times_.total).field("dem_steps_timed", (std::int64_t)steps_timed_).field("contact_kernel", dem::contact_block_isa());
    if (coupled_) j.field("cfd_seconds", times_.cfd);
    const double ps = steps_timed_ > 0 && dem_max > 0 ? (double)N * steps_timed_ / dem_max : 0.0;
    j.field("particle_steps_per_second", ps).field("particle_steps_per_second_per_core", ps / size);
    j.key("phase_seconds_max_over_ranks").begin_object();
    for (size_t k = 0; k < phase_names.size(); ++k) j.field(phase_names[k], phase_max[k]);
    j.end_object();
    j.end_object();
    j.end_object();
    PetscCall(j.write(r_.output_dir + "/summary.json"));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Simulation::write_snapshot()
{
  io::ParticleTable t;
  PetscFunctionBeginUser;
  PetscCall(log_output_.begin());
  PetscCall(dem_.local_table(&t));
  PetscCall(snapshots_.write(time_of(step_), (PetscInt)step_, t));
  if (coupled_) PetscCall(write_fluid_snapshot());
  PetscCall(log_output_.end());
  PetscFunctionReturn(0);
}
// The fluid beside each particle snapshot (same number, same time), and run.xdmf: one temporal
// collection whose every step holds both grids, so that ParaView opens grains and fluid as one series.
PetscErrorCode Simulation::write_fluid_snapshot()
{
  PetscFunctionBeginUser;
  const std::size_t last = snapshots_.count() - 1;
  PetscCall(fluid_.write_hdf5(r_.output_dir, (PetscInt)snapshots_.file_number(last), time_of(step_)));
  if (rank_ == 0) {
    std::string x = "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
    x += "    <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < snapshots_.count(); ++k) {
      char t[64];
      std::snprintf(t, sizeof t, "%.17g", snapshots_.time_of(k));
      x += "    <Grid Name=\"step\" GridType=\"Collection\" CollectionType=\"Spatial\">\n      <Time Value=\"" + std::string(t) + "\"/>\n";
      x += snapshots_.grid_xml(k);
      x += fluid_.xdmf_grid((PetscInt)snapshots_.file_number(k), snapshots_.time_of(k));
      x += "    </Grid>\n";
    }
    x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
    PetscCall(io::write_text_atomically(r_.output_dir + "/run.xdmf", x));
  }
  PetscFunctionReturn(0);
}

// A checkpoint holds the DEM state and where the run is; the time series and snapshots on
// disk are resumed from the checkpoint's time (later rows are dropped).
PetscErrorCode Simulation::write_checkpoint()
{
  io::CheckpointWriter w;
  PetscFunctionBeginUser;
  PetscCall(log_output_.begin());
  PetscCall(w.add_attribute("run_step", (std::int64_t)step_));
  PetscCall(w.add_attribute("run_n_settle", (std::int64_t)n_settle_));
  PetscCall(w.add_attribute("run_dem_dt", p_.dt));
  PetscCall(w.add_attribute("run_time", time_of(step_)));
  PetscCall(dem_.write_state(&w));
  if (coupled_) {
    PetscCall(write_fluid_state(fluid_, &w));
    PetscCall(fluid_.reset_preconditioners()); // the run restarted from here builds them afresh: so does this one
  }
  PetscCall(w.write(comm_, r_.output_dir + "/checkpoint.h5"));
  PetscCall(log_output_.end());
  PetscFunctionReturn(0);
}

PetscErrorCode Simulation::read_checkpoint(const std::string &path)
{
  io::CheckpointReader rd;
  std::int64_t         step = 0, n_settle = 0;
  double               dt = 0;
  PetscFunctionBeginUser;
  PetscCall(rd.open(comm_, path));
  PetscCall(rd.read_attribute("run_step", &step));
  PetscCall(rd.read_attribute("run_n_settle", &n_settle));
  PetscCall(rd.read_attribute("run_dem_dt", &dt));
  TUMBLER_CHECK_INPUT(dt == p_.dt, "-restart: the checkpoint was written with -dem_dt %g s, this run has %g s", dt, p_.dt);
  PetscCall(dem_.read_state(rd));
  if (coupled_) PetscCall(read_fluid_state(&fluid_, rd));
  else
    TUMBLER_CHECK_INPUT(!rd.has_array("fluid_velocity_faces"),
                        "-restart: the checkpoint holds a fluid state (written by a submerged run); this run is dry (-fluid none)");
  PetscCall(rd.close());
  step_ = step;
  // the settling phase of the original run fixes t = 0; the end time is counted from it
  n_total_  = n_settle + (n_total_ - n_settle_);
  n_settle_ = n_settle;
  TUMBLER_CHECK_INPUT(step_ <= n_total_, "-restart: the checkpoint is at t = %g s, past the end of this run (-t_end %g s)", time_of(step_), r_.t_end);
  PetscFunctionReturn(0);
}

PetscErrorCode Simulation::destroy()
{
  PetscFunctionBeginUser;
  PetscCall(series_.close());
  if (coupled_) {
    PetscCall(coupling_.destroy());
    PetscCall(fluid_.destroy());
  }
  PetscCall(dem_.destroy());
  PetscFunctionReturn(0);
}

} // namespace tumbler::app
