#include "tumbler/config/error.hpp"
#include "tumbler/config/options.hpp"
#include "tumbler/dem/contact_registry.hpp"
#include "tumbler/dem/dem_params.hpp"

namespace tumbler::dem {

using options::Range;
using options::check_range;

PetscErrorCode dem_params_from_options(DemParams *p)
{
  char      buf[PETSC_MAX_PATH_LEN];
  PetscBool set;
  // Defaults: the paper's materials (steel and POM, 2 mm); counts give a small drum.
  std::vector<double>   rho{7803.0, 1382.0}, diam{2e-3, 2e-3};
  std::vector<PetscInt> count{733, 733};
  std::string           rho_s = options::format_list(rho), diam_s = options::format_list(diam), count_s = options::format_list(count);
  std::string           normal = p->normal_name, rolling = p->rolling_name, calib = p->damping_discrete ? "discrete" : "continuous";

  PetscFunctionBeginUser;
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "DEM: species, contact and stepping", "dem");
  PetscCall(PetscOptionsString("-species_density", options::help("grain density per species, comma separated", "kg/m3").c_str(), "", rho_s.c_str(), buf, sizeof buf, &set));
  if (set) rho_s = buf;
  PetscCall(PetscOptionsString("-species_diameter", options::help("grain diameter per species", "m").c_str(), "", diam_s.c_str(), buf, sizeof buf, &set));
  if (set) diam_s = buf;
  PetscCall(PetscOptionsString("-species_count", options::help("grains per species", "-").c_str(), "", count_s.c_str(), buf, sizeof buf, &set));
  if (set) count_s = buf;
  PetscCall(PetscOptionsReal("-contact_young", options::help("Young's modulus E of the grains and walls", "Pa").c_str(), "", p->material.young, &p->material.young, nullptr));
  PetscCall(PetscOptionsReal("-contact_poisson", options::help("Poisson's ratio", "-").c_str(), "", p->material.poisson, &p->material.poisson, nullptr));
  PetscCall(PetscOptionsReal("-contact_restitution", options::help("coefficient of restitution e (normal and tangential)", "-").c_str(), "", p->material.restitution, &p->material.restitution, nullptr));
  PetscCall(PetscOptionsReal("-contact_friction", options::help("sliding friction coefficient mu_s", "-").c_str(), "", p->material.friction, &p->material.friction, nullptr));
  PetscCall(PetscOptionsReal("-contact_rolling_friction", options::help("rolling friction coefficient mu_r", "-").c_str(), "", p->material.rolling, &p->material.rolling, nullptr));
  PetscCall(PetscOptionsString("-contact_normal_type", ("normal contact model: " + normal_models().names()).c_str(), "", normal.c_str(), buf, sizeof buf, &set));
  if (set) normal = buf;
  PetscCall(PetscOptionsString("-contact_rolling_type", ("rolling resistance model: " + rolling_models().names()).c_str(), "", rolling.c_str(), buf, sizeof buf, &set));
  if (set) rolling = buf;
  PetscCall(PetscOptionsString("-contact_damping_calibration", "alpha(e) of the resolved impact (continuous) or of this run's step at -contact_calibration_speed (discrete)", "", calib.c_str(), buf, sizeof buf, &set));
  if (set) calib = buf;
  PetscCall(PetscOptionsReal("-contact_calibration_speed", options::help("impact speed of the discrete calibration, 0 = the wall speed", "m/s").c_str(), "", p->calibration_speed, &p->calibration_speed, nullptr));
  PetscCall(PetscOptionsReal("-dem_dt", options::help("DEM time step", "s").c_str(), "", p->dt, &p->dt, nullptr));
  PetscCall(PetscOptionsReal("-dem_skin", options::help("Verlet skin of the neighbour list", "m").c_str(), "", p->skin, &p->skin, nullptr));
  PetscCall(PetscOptionsReal("-dem_min_steps_per_collision", options::help("fewest DEM steps per Hertz collision of the stiffest pair at the largest expected impact speed", "-").c_str(), "", p->min_steps_per_collision, &p->min_steps_per_collision, nullptr));
  PetscCall(PetscOptionsInt("-dem_history_slots", "contact-history slots per grain [-]", "", p->history_slots, &p->history_slots, nullptr));
  PetscCall(PetscOptionsReal("-dem_rebalance_tolerance", "rebalance when the largest rank holds this times the mean grain count [-]", "", p->rebalance_tolerance, &p->rebalance_tolerance, nullptr));
  PetscCall(PetscOptionsInt("-dem_sort_every", "sort the grains by cell every this many neighbour rebuilds [-]", "", p->sort_every, &p->sort_every, nullptr));
  PetscOptionsEnd();

  PetscCall(options::parse_real_list("-species_density", rho_s, &rho));
  PetscCall(options::parse_real_list("-species_diameter", diam_s, &diam));
  PetscCall(options::parse_int_list("-species_count", count_s, &count));
  TUMBLER_CHECK_INPUT(rho.size() == diam.size() && rho.size() == count.size(),
                      "-species_density, -species_diameter and -species_count must list the same number of species (got %zu, %zu, %zu)", rho.size(), diam.size(), count.size());
  p->species.clear();
  for (size_t s = 0; s < rho.size(); ++s) {
    TUMBLER_CHECK_INPUT(rho[s] > 0 && std::isfinite(rho[s]), "-species_density: species %zu has density %g kg/m3; allowed (0, inf)", s, rho[s]);
    TUMBLER_CHECK_INPUT(diam[s] > 0 && std::isfinite(diam[s]), "-species_diameter: species %zu has diameter %g m; allowed (0, inf)", s, diam[s]);
    TUMBLER_CHECK_INPUT(count[s] >= 0, "-species_count: species %zu has count %" PetscInt_FMT "; allowed [0, inf)", s, count[s]);
    p->species.push_back({rho[s], diam[s], count[s]});
  }
  PetscCall(check_range("-contact_young", p->material.young, Range::positive(), "Pa"));
  PetscCall(check_range("-contact_poisson", p->material.poisson, {-1.0, 0.5, true, true}, "-"));
  PetscCall(check_range("-contact_restitution", p->material.restitution, Range::open_closed(0.0, 1.0), "-"));
  PetscCall(check_range("-contact_friction", p->material.friction, Range::non_negative(), "-"));
  PetscCall(check_range("-contact_rolling_friction", p->material.rolling, Range::non_negative(), "-"));
  PetscCall(check_range("-dem_dt", p->dt, Range::positive(), "s"));
  PetscCall(check_range("-dem_skin", p->skin, Range::positive(), "m"));
  PetscCall(check_range("-dem_min_steps_per_collision", p->min_steps_per_collision, Range::positive(), "-"));
  PetscCall(check_range("-dem_rebalance_tolerance", p->rebalance_tolerance, {1.0, 1e300, false, false}, "-"));
  PetscCall(options::check_int_range("-dem_sort_every", p->sort_every, 1, 1000000000));
  PetscCall(options::check_int_range("-dem_history_slots", p->history_slots, 4, 64));
  TUMBLER_CHECK_INPUT(calib == "continuous" || calib == "discrete", "-contact_damping_calibration: unknown value '%s'; valid choices: continuous, discrete", calib.c_str());
  p->damping_discrete = calib == "discrete";
  PetscCall(check_range("-contact_calibration_speed", p->calibration_speed, Range::non_negative(), "m/s"));
  const NormalModel  *nm;
  const RollingModel *rm;
  PetscCall(normal_models().find("-contact_normal_type", normal, &nm));
  PetscCall(rolling_models().find("-contact_rolling_type", rolling, &rm));
  p->normal       = *nm;
  p->rolling      = *rm;
  p->normal_name  = normal;
  p->rolling_name = rolling;
  PetscFunctionReturn(0);
}

} // namespace tumbler::dem
