#include "tumbler/app/run_params.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/config/options.hpp"

#include <cmath>
#include <vector>

namespace tumbler::app {

using options::check_range;
using options::help;
using options::Range;

const Registry<ParticlePhase> &particle_phases()
{
  static const Registry<ParticlePhase> r = [] {
    Registry<ParticlePhase> reg("particle phase");
    reg.add("dem", "grains by the DEM (DMSwarm)", ParticlePhase::dem);
    reg.add("none", "no grains: the fluid alone, no swarm built", ParticlePhase::none);
    return reg;
  }();
  return r;
}

const Registry<FluidPhase> &fluid_phases()
{
  static const Registry<FluidPhase> r = [] {
    Registry<FluidPhase> reg("fluid phase");
    reg.add("none", "dry: no fluid objects built", FluidPhase::none);
    reg.add("navier_stokes", "an incompressible liquid on the DMDA grid, coupled to the grains", FluidPhase::navier_stokes);
    return reg;
  }();
  return r;
}

PetscErrorCode run_params_from_options(RunParams *r)
{
  char        buf[PETSC_MAX_PATH_LEN];
  PetscBool   set, t_set = PETSC_FALSE, rev_set = PETSC_FALSE;
  std::string g    = options::format_list(std::vector<double>{r->gravity[0], r->gravity[1], r->gravity[2]});
  PetscInt    seed = (PetscInt)r->seed;
  PetscFunctionBeginUser;
  PetscCall(drum_set_from_options(&r->drum));
  PetscCall(analysis::lacey_set_from_options(&r->lacey));
  char zones[4096] = "";
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Run: scene, phases and outputs", "tumbler");
  PetscCall(
      PetscOptionsReal("-drum_spinup_time", help("linear ramp of the drum speed after settling", "s").c_str(), "", r->spinup_time, &r->spinup_time, nullptr));
  PetscCall(PetscOptionsString("-gravity", help("gravity gx,gy,gz", "m/s2").c_str(), "", g.c_str(), buf, sizeof buf, &set));
  if (set) g = buf;
  PetscCall(PetscOptionsReal("-t_end", help("simulated time after settling", "s").c_str(), "", r->t_end, &r->t_end, &t_set));
  PetscCall(PetscOptionsReal("-revolutions", help("drum revolutions after settling (instead of -t_end)", "-").c_str(), "", r->revolutions, &r->revolutions,
                             &rev_set));
  PetscCall(PetscOptionsReal("-settle_time", help("settling under gravity with the drum at rest (default 0 with -particles_init)", "s").c_str(), "",
                             r->settle_time, &r->settle_time, &set));
  r->settle_set = set;
  PetscCall(PetscOptionsInt("-seed", "seed of the random insertion [-]", "", seed, &seed, nullptr));
  PetscCall(PetscOptionsString("-output_dir", "folder for all outputs (created)", "", r->output_dir.c_str(), buf, sizeof buf, &set));
  if (set) r->output_dir = buf;
  PetscCall(PetscOptionsString("-particles_init", "start from the grains in this particle CSV instead of inserting", "", "", buf, sizeof buf, &set));
  if (set) r->particles_init = buf;
  PetscCall(PetscOptionsString("-particles_final_csv", "write the final grains to this particle CSV", "", "", buf, sizeof buf, &set));
  if (set) r->particles_final_csv = buf;
  PetscCall(PetscOptionsString("-particles", "particle phase: dem | none (fluid alone, no swarm built)", "", r->particles_name.c_str(), buf, sizeof buf, &set));
  if (set) r->particles_name = buf;
  PetscCall(
      PetscOptionsString("-fluid", "fluid phase: none (dry run, no fluid objects built) | navier_stokes", "", r->fluid_name.c_str(), buf, sizeof buf, &set));
  if (set) r->fluid_name = buf;
  PetscCall(PetscOptionsString("-restart", "continue from this checkpoint file", "", "", buf, sizeof buf, &set));
  if (set) r->restart = buf;
  PetscCall(PetscOptionsReal("-checkpoint_interval", help("simulated time between checkpoints (and one at the end of the run), 0 none", "s").c_str(), "",
                             r->checkpoint_interval, &r->checkpoint_interval, nullptr));
  PetscCall(PetscOptionsReal("-monitor_interval", help("simulated time between time-series rows", "s").c_str(), "", r->monitor_interval, &r->monitor_interval,
                             nullptr));
  PetscCall(PetscOptionsString("-monitor_zones",
                               "add the grains of each species in these zones of the lab frame to the time series: q1..q4 (quadrants about the axis) or "
                               "box:x0,x1,y0,y1[,z0,z1] [m], separated by ';'",
                               "", zones, zones, sizeof zones, nullptr));
  PetscCall(PetscOptionsReal("-output_snapshot_interval", help("simulated time between HDF5 snapshots, 0 none", "s").c_str(), "", r->snapshot_interval,
                             &r->snapshot_interval, nullptr));
  PetscCall(
      PetscOptionsReal("-progress_interval", help("wall time between progress lines", "s").c_str(), "", r->progress_interval, &r->progress_interval, nullptr));
  PetscCall(PetscOptionsReal("-contact_count_factor", help("contact criterion for z ratios: l <= factor (r_i + r_j)", "-").c_str(), "", r->contact_factor,
                             &r->contact_factor, nullptr));
  PetscCall(PetscOptionsReal("-dem_max_overlap", help("stop when an overlap exceeds this fraction of the smaller diameter", "-").c_str(), "", r->max_overlap,
                             &r->max_overlap, nullptr));
  PetscCall(PetscOptionsInt("-timing_warmup_steps", "DEM steps left out of the particle-steps/s figure in summary.json [-]", "", r->timing_warmup_steps,
                            &r->timing_warmup_steps, nullptr));
  PetscOptionsEnd();

  PetscCall(analysis::parse_zones("-monitor_zones", zones, &r->zones));
  std::vector<double> gv;
  PetscCall(options::parse_real_list("-gravity", g, &gv));
  TUMBLER_CHECK_INPUT(gv.size() == 3, "-gravity needs 3 components gx,gy,gz, got %zu", gv.size());
  for (int d = 0; d < 3; ++d) r->gravity[d] = gv[d];
  TUMBLER_CHECK_INPUT(!(t_set && rev_set), "give either -t_end or -revolutions, not both");
  PetscCall(check_range("-drum_spinup_time", r->spinup_time, Range::non_negative(), "s"));
  PetscCall(check_range("-t_end", r->t_end, Range::non_negative(), "s"));
  if (rev_set) {
    PetscCall(check_range("-revolutions", r->revolutions, Range::positive(), "-"));
    TUMBLER_CHECK_INPUT(r->drum.rpm != 0, "-revolutions needs -drum_rpm != 0 (got %g)", r->drum.rpm);
    r->t_end = r->revolutions * 60.0 / std::fabs(r->drum.rpm);
  }
  PetscCall(check_range("-settle_time", r->settle_time, Range::non_negative(), "s"));
  PetscCall(options::check_int_range("-seed", seed, 0, PETSC_MAX_INT));
  r->seed = (unsigned long long)seed;
  PetscCall(check_range("-checkpoint_interval", r->checkpoint_interval, Range::non_negative(), "s"));
  PetscCall(check_range("-monitor_interval", r->monitor_interval, Range::positive(), "s"));
  PetscCall(check_range("-output_snapshot_interval", r->snapshot_interval, Range::non_negative(), "s"));
  PetscCall(check_range("-progress_interval", r->progress_interval, Range::positive(), "s"));
  PetscCall(check_range("-contact_count_factor", r->contact_factor, Range::closed(1.0, 2.0), "-"));
  PetscCall(options::check_int_range("-timing_warmup_steps", r->timing_warmup_steps, 0, 1000000000));
  PetscCall(check_range("-dem_max_overlap", r->max_overlap, Range::open_closed(0.0, 1.0), "-"));
  const ParticlePhase *pp;
  const FluidPhase    *fp;
  PetscCall(particle_phases().find("-particles", r->particles_name, &pp));
  PetscCall(fluid_phases().find("-fluid", r->fluid_name, &fp));
  r->particles = *pp, r->fluid = *fp;
  if (!r->has_particles() && !r->has_fluid()) r->fluid = FluidPhase::navier_stokes, r->fluid_name = "navier_stokes"; // the fluid alone

  if (!r->particles_init.empty() && !r->settle_set) r->settle_time = 0.0;
  PetscFunctionReturn(0);
}

} // namespace tumbler::app
