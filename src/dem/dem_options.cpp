#include "tumbler/config/error.hpp"
#include "tumbler/config/options.hpp"
#include "tumbler/dem/contact_block.hpp"
#include "tumbler/dem/contact_registry.hpp"
#include "tumbler/dem/decomposition.hpp"
#include "tumbler/dem/dem_params.hpp"

#include <cmath>
#include <string>

namespace tumbler::dem {

using options::check_range;
using options::Range;

namespace {
const Range poisson_range{-1.0, 0.5, true, true};

/// The entry k of a per-pair (per_pair) or per-species list, for messages: "pair 0-1", "species 1".
std::string entry_name(size_t k, int n, bool per_pair)
{
  if (!per_pair) return "species " + std::to_string(k);
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b)
      if ((size_t)pair_index(a, b, n) == k) return "pair " + std::to_string(a) + "-" + std::to_string(b);
  return "entry " + std::to_string(k);
}

/// Parses a material list (empty text: left empty), checks its count against @p counts and each
/// value against @p range; the errors name the option, the entry and the allowed values.
PetscErrorCode material_list(const char *option, const std::string &text, std::vector<int> counts, const Range &range, const char *unit, int n, bool per_pair,
                             std::vector<double> *out)
{
  PetscFunctionBeginUser;
  out->clear();
  if (text.empty()) PetscFunctionReturn(0);
  PetscCall(options::parse_real_list(option, text, out));
  bool ok = false;
  for (int c : counts) ok = ok || (int)out->size() == c;
  if (counts.size() == 2 && counts[0] == counts[1]) counts.pop_back();
  std::string allowed;
  for (size_t i = 0; i < counts.size(); ++i) allowed += (i ? " or " : "") + std::to_string(counts[i]);
  TUMBLER_CHECK_INPUT(ok, "%s: %zu values given; allowed: %s (%s for %d species)", option, out->size(), allowed.c_str(),
                      per_pair ? "one for every pair, or one per pair 00, 01, .., 0(n-1), 11, .. in that order" : "one per species", n);
  if (out->size() == 1) { // one value: the message of every real option
    TUMBLER_CHECK_INPUT(std::isfinite((*out)[0]), "%s = %g is not a finite number", option, (*out)[0]);
    PetscCall(check_range(option, (*out)[0], range, unit));
  }
  for (size_t k = 0; k < out->size() && out->size() > 1; ++k)
    TUMBLER_CHECK_INPUT(std::isfinite((*out)[k]) && range.contains((*out)[k]), "%s: the value for %s is %g%s%s; allowed %s", option,
                        entry_name(k, n, per_pair).c_str(), (*out)[k], std::string(unit) == "-" ? "" : " ", std::string(unit) == "-" ? "" : unit,
                        range.str().c_str());
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode dem_params_from_options(DemParams *p)
{
  char      buf[PETSC_MAX_PATH_LEN];
  PetscBool set;
  // Defaults: the paper's materials (steel and POM, 2 mm); counts give a small drum.
  std::vector<double>   rho{7803.0, 1382.0}, diam{2e-3, 2e-3};
  std::vector<PetscInt> count{733, 733};
  std::string           rho_s = options::format_list(rho), diam_s = options::format_list(diam), count_s = options::format_list(count);
  std::string           young_s, poisson_s, wrest_s, wfric_s, wroll_s;
  std::string           rest_s = options::format_list(std::vector<double>{p->material.restitution});
  std::string           fric_s = options::format_list(std::vector<double>{p->material.friction});
  std::string           roll_s = options::format_list(std::vector<double>{p->material.rolling});
  PetscReal             wall_e = 0, wall_nu = 0;
  PetscBool             wall_e_set = PETSC_FALSE, wall_nu_set = PETSC_FALSE;
  std::string           rolling = p->rolling_name, calib = p->damping_discrete ? "discrete" : "continuous";
  std::string           decomposition = p->decomposition_name;
  std::string           simd          = p->simd;
  std::string           isas          = "auto"; // -dem_simd's choices
  for (const std::string &i : contact_block_isas()) isas += ", " + i;

  PetscFunctionBeginUser;
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "DEM: species, contact and stepping", "dem");
  auto read_list = [&](const char *name, const char *text, const char *unit, std::string *out) -> PetscErrorCode {
    PetscCall(PetscOptionsString(name, options::help(text, unit).c_str(), "", out->c_str(), buf, sizeof buf, &set));
    if (set) *out = buf;
    return 0;
  };
  PetscCall(read_list("-species_density", "grain density per species, comma separated", "kg/m3", &rho_s));
  PetscCall(read_list("-species_diameter", "grain diameter per species", "m", &diam_s));
  PetscCall(read_list("-species_count", "grains per species", "-", &count_s));
  PetscCall(PetscOptionsReal("-contact_young", options::help("Young's modulus E of every species (and of the walls, unless -wall_young)", "Pa").c_str(), "",
                             p->material.young, &p->material.young, nullptr));
  PetscCall(PetscOptionsReal("-contact_poisson", options::help("Poisson's ratio of every species (and of the walls, unless -wall_poisson)", "-").c_str(), "",
                             p->material.poisson, &p->material.poisson, nullptr));
  PetscCall(read_list("-species_young", "Young's modulus per species (default: -contact_young)", "Pa", &young_s));
  PetscCall(read_list("-species_poisson", "Poisson's ratio per species (default: -contact_poisson)", "-", &poisson_s));
  PetscCall(read_list("-contact_restitution", "coefficient of restitution e (normal and tangential): one value, or one per pair 00,01,..,11,..", "-", &rest_s));
  PetscCall(read_list("-contact_friction", "sliding friction mu_s: one value, or one per pair", "-", &fric_s));
  PetscCall(read_list("-contact_rolling_friction", "rolling friction mu_r: one value, or one per pair", "-", &roll_s));
  PetscCall(
      PetscOptionsReal("-wall_young", options::help("Young's modulus of the drum (default: each grain's own)", "Pa").c_str(), "", 0.0, &wall_e, &wall_e_set));
  PetscCall(PetscOptionsReal("-wall_poisson", options::help("Poisson's ratio of the drum (default: each grain's own)", "-").c_str(), "", 0.0, &wall_nu,
                             &wall_nu_set));
  PetscCall(
      read_list("-wall_restitution", "restitution against the wall: one value, or one per species (default: the species' pair with itself)", "-", &wrest_s));
  PetscCall(read_list("-wall_friction", "sliding friction against the wall: one value, or one per species", "-", &wfric_s));
  PetscCall(read_list("-wall_rolling_friction", "rolling friction against the wall: one value, or one per species", "-", &wroll_s));
  PetscCall(PetscOptionsString("-contact_rolling_type", ("rolling resistance model: " + rolling_models().names()).c_str(), "", rolling.c_str(), buf, sizeof buf,
                               &set));
  if (set) rolling = buf;
  PetscCall(PetscOptionsString("-contact_damping_calibration",
                               "alpha(e) of the resolved impact (continuous) or of this run's step at -contact_calibration_speed (discrete)", "", calib.c_str(),
                               buf, sizeof buf, &set));
  if (set) calib = buf;
  PetscCall(PetscOptionsReal("-contact_calibration_speed", options::help("impact speed of the discrete calibration, 0 = the wall speed", "m/s").c_str(), "",
                             p->calibration_speed, &p->calibration_speed, nullptr));
  PetscCall(PetscOptionsReal("-dem_dt", options::help("DEM time step", "s").c_str(), "", p->dt, &p->dt, nullptr));
  PetscCall(PetscOptionsReal("-dem_skin", options::help("Verlet skin of the neighbour list", "m").c_str(), "", p->skin, &p->skin, nullptr));
  PetscCall(PetscOptionsReal("-dem_min_steps_per_collision",
                             options::help("fewest DEM steps per Hertz collision of the stiffest pair at the largest expected impact speed", "-").c_str(), "",
                             p->min_steps_per_collision, &p->min_steps_per_collision, nullptr));
  PetscCall(PetscOptionsString("-dem_decomposition", ("how the grains are split over the ranks: " + decomposition_types().names()).c_str(), "",
                               decomposition.c_str(), buf, sizeof buf, &set));
  if (set) decomposition = buf;
  PetscCall(PetscOptionsReal("-dem_rebalance_tolerance",
                             "cut the ranks' boxes anew when the largest rank's work (grains plus their contacts) is this times the mean [-]", "",
                             p->rebalance_tolerance, &p->rebalance_tolerance, nullptr));
  PetscCall(PetscOptionsInt("-dem_sort_every", "sort the grains by cell every this many neighbour rebuilds [-]", "", p->sort_every, &p->sort_every, nullptr));
  PetscCall(PetscOptionsString("-dem_simd", ("instruction set of the grain contact kernel (all give the same bits): " + isas).c_str(), "", simd.c_str(), buf,
                               sizeof buf, &set));
  if (set) simd = buf;
  PetscOptionsEnd();

  PetscCall(options::parse_real_list("-species_density", rho_s, &rho));
  PetscCall(options::parse_real_list("-species_diameter", diam_s, &diam));
  PetscCall(options::parse_int_list("-species_count", count_s, &count));
  TUMBLER_CHECK_INPUT(rho.size() == diam.size() && rho.size() == count.size(),
                      "-species_density, -species_diameter and -species_count must list the same number of species (got %zu, %zu, %zu)", rho.size(),
                      diam.size(), count.size());
  p->species.clear();
  for (size_t s = 0; s < rho.size(); ++s) {
    TUMBLER_CHECK_INPUT(rho[s] > 0 && std::isfinite(rho[s]), "-species_density: species %zu has density %g kg/m3; allowed (0, inf)", s, rho[s]);
    TUMBLER_CHECK_INPUT(diam[s] > 0 && std::isfinite(diam[s]), "-species_diameter: species %zu has diameter %g m; allowed (0, inf)", s, diam[s]);
    TUMBLER_CHECK_INPUT(count[s] >= 0, "-species_count: species %zu has count %" PetscInt_FMT "; allowed [0, inf)", s, count[s]);
    p->species.push_back({rho[s], diam[s], count[s]});
  }
  PetscCall(check_range("-contact_young", p->material.young, Range::positive(), "Pa"));
  PetscCall(check_range("-contact_poisson", p->material.poisson, poisson_range, "-"));
  const int          n = (int)p->species.size(), npairs = n * (n + 1) / 2;
  MaterialOverrides &o = p->overrides;
  o                    = MaterialOverrides{};
  PetscCall(material_list("-species_young", young_s, {n}, Range::positive(), "Pa", n, false, &o.young));
  PetscCall(material_list("-species_poisson", poisson_s, {n}, poisson_range, "-", n, false, &o.poisson));
  // one value sets the base material (the whole run); n(n+1)/2 values one per pair
  std::vector<double> one;
  PetscCall(material_list("-contact_restitution", rest_s, {1, npairs}, Range::open_closed(0.0, 1.0), "-", n, true, &one));
  if (one.size() == 1) p->material.restitution = one[0];
  else o.restitution = one;
  PetscCall(material_list("-contact_friction", fric_s, {1, npairs}, Range::non_negative(), "-", n, true, &one));
  if (one.size() == 1) p->material.friction = one[0];
  else o.friction = one;
  PetscCall(material_list("-contact_rolling_friction", roll_s, {1, npairs}, Range::non_negative(), "-", n, true, &one));
  if (one.size() == 1) p->material.rolling = one[0];
  else o.rolling = one;
  if (wall_e_set) {
    PetscCall(check_range("-wall_young", wall_e, Range::positive(), "Pa"));
    o.wall_young = wall_e;
  }
  if (wall_nu_set) {
    PetscCall(check_range("-wall_poisson", wall_nu, poisson_range, "-"));
    o.wall_poisson = wall_nu;
  }
  PetscCall(material_list("-wall_restitution", wrest_s, {1, n}, Range::open_closed(0.0, 1.0), "-", n, false, &o.wall_restitution));
  PetscCall(material_list("-wall_friction", wfric_s, {1, n}, Range::non_negative(), "-", n, false, &o.wall_friction));
  PetscCall(material_list("-wall_rolling_friction", wroll_s, {1, n}, Range::non_negative(), "-", n, false, &o.wall_rolling));
  PetscCall(check_range("-dem_dt", p->dt, Range::positive(), "s"));
  PetscCall(check_range("-dem_skin", p->skin, Range::positive(), "m"));
  PetscCall(check_range("-dem_min_steps_per_collision", p->min_steps_per_collision, Range::positive(), "-"));
  PetscCall(check_range("-dem_rebalance_tolerance", p->rebalance_tolerance, {1.0, 1e300, false, false}, "-"));
  PetscCall(options::check_int_range("-dem_sort_every", p->sort_every, 1, 1000000000));
  bool simd_known = simd == "auto";
  for (const std::string &i : contact_block_isas()) simd_known = simd_known || simd == i;
  TUMBLER_CHECK_INPUT(simd_known, "-dem_simd: '%s' is not available in this build on this processor; valid choices: %s", simd.c_str(), isas.c_str());
  p->simd = simd;
  TUMBLER_CHECK_INPUT(calib == "continuous" || calib == "discrete", "-contact_damping_calibration: unknown value '%s'; valid choices: continuous, discrete",
                      calib.c_str());
  p->damping_discrete = calib == "discrete";
  PetscCall(check_range("-contact_calibration_speed", p->calibration_speed, Range::non_negative(), "m/s"));
  const RollingModel *rm;
  PetscCall(rolling_models().find("-contact_rolling_type", rolling, &rm));
  p->rolling      = *rm;
  p->rolling_name = rolling;
  const DecompositionType *dt;
  PetscCall(decomposition_types().find("-dem_decomposition", decomposition, &dt));
  p->decomposition      = *dt;
  p->decomposition_name = decomposition;
  PetscFunctionReturn(0);
}

} // namespace tumbler::dem
