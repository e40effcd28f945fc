// Bad DEM input is rejected with PETSC_ERR_USER_INPUT and a message that names the option
// (and, where there is one, the allowed range or the valid names). Options go through the
// real options database (dem_params_from_options), the physics checks through setup().
#include "dem_test_util.hpp"
#include "test_util.hpp"
#include "tumbler/dem/contact_registry.hpp"

#include <cstdio>
#include <string>
#include <utility>

using namespace demtest;

namespace {

using Opts = std::vector<std::pair<const char *, const char *>>;

// Sets the options, reads the DEM parameters and (when @p with_setup) sets a solver up on
// the default drum; returns what the error handler saw and the code returned.
std::string try_options(const Opts &opts, bool with_setup, PetscErrorCode *rc)
{
  for (const auto &o : opts) REQUIRE(PetscOptionsSetValue(nullptr, o.first, o.second) == 0);
  std::string msg;
  {
    tumbler::test_support::ErrorCapture cap;
    DemParams                           p;
    *rc = tumbler::dem::dem_params_from_options(&p);
    if (*rc == 0 && with_setup) {
      DemSolver             dem;
      tumbler::DrumGeometry drum; // defaults: R = 75 mm, W = 30 mm, 5 rpm
      *rc = dem.setup(PETSC_COMM_WORLD, p, drum);
      if (*rc == 0) dem.destroy();
    }
    msg = cap.message();
  }
  for (const auto &o : opts) REQUIRE(PetscOptionsClearValue(nullptr, o.first) == 0);
  std::printf("%-60s -> %d: %s\n", (std::string(opts.at(0).first) + " " + opts.at(0).second).c_str(), (int)*rc, msg.c_str());
  return msg;
}

void expect_rejected(const Opts &opts, bool with_setup, std::vector<std::string> must_contain)
{
  PetscErrorCode    rc  = 0;
  const std::string msg = try_options(opts, with_setup, &rc);
  INFO("options " << opts.at(0).first << " " << opts.at(0).second << ": message '" << msg << "'");
  CHECK(rc == PETSC_ERR_USER_INPUT);
  for (const auto &s : must_contain) {
    INFO("expected to contain '" << s << "'");
    CHECK(msg.find(s) != std::string::npos);
  }
}

} // namespace

TEST_CASE("the default DEM options are accepted", "[unit][dem]")
{
  // The baseline the rejections below differ from in one option each.
  PetscErrorCode    rc  = 1;
  const std::string msg = try_options({{"-dem_skin", "0.4e-3"}}, true, &rc);
  CHECK(rc == 0);
  CHECK(msg.empty());
}

TEST_CASE("a DEM step too large for the Hertz collision time is rejected with the allowed range", "[unit][dem]")
{
  // Defaults: steel (7803) and POM (1382), 2 mm, E = 5 MPa; drum R = 75 mm at 5 rpm, g = 9.81.
  // The largest expected impact speed is sqrt(4 g R) (a fall across the drum) and the
  // stiffest pair is POM-POM (smallest m*^2/R*); its collision time over the default 3.5
  // steps is the largest allowed -dem_dt, and the message must say so with that number.
  tumbler::dem::Material m;
  const double           v  = std::sqrt(4 * 9.81 * 0.075);
  const double           mp = sphere_mass(1382.0, 1e-3);
  const double           tc = tumbler::dem::hertz_collision_time(mp / 2, 0.5e-3, m.e_star(), v);
  char                   bound[32];
  std::snprintf(bound, sizeof bound, "(0, %.4g] s", tc / 3.5);
  std::printf("largest allowed -dem_dt: %.4g s (t_c = %.4g s at %.4g m/s)\n", tc / 3.5, tc, v);
  expect_rejected({{"-dem_dt", "1e-2"}}, true, {"-dem_dt", "too large", bound, "species 1 - species 1"});
  // just above the bound fails, just below passes
  char above[32], below[32];
  std::snprintf(above, sizeof above, "%.8g", tc / 3.5 * 1.01);
  std::snprintf(below, sizeof below, "%.8g", tc / 3.5 * 0.99);
  expect_rejected({{"-dem_dt", above}}, true, {"-dem_dt", bound});
  PetscErrorCode rc = 1;
  try_options({{"-dem_dt", below}}, true, &rc);
  CHECK(rc == 0);
  // and a non-positive step is caught by its range before any physics
  expect_rejected({{"-dem_dt", "-1e-5"}}, false, {"-dem_dt", "out of range", "(0,"});
}

TEST_CASE("non-positive species density or diameter and negative counts are rejected", "[unit][dem]")
{
  expect_rejected({{"-species_density", "7803,0"}}, false, {"-species_density", "species 1", "(0, inf)"});
  expect_rejected({{"-species_density", "-2500,1382"}}, false, {"-species_density", "species 0"});
  expect_rejected({{"-species_diameter", "0,2e-3"}}, false, {"-species_diameter", "species 0", "(0, inf)"});
  expect_rejected({{"-species_diameter", "2e-3,-1e-3"}}, false, {"-species_diameter", "species 1"});
  expect_rejected({{"-species_count", "733,-5"}}, false, {"-species_count", "species 1", "-5", "[0, inf)"});
}

TEST_CASE("more grains than random close packing of the drum are rejected", "[unit][dem]")
{
  // 2 x 10^5 grains of 2 mm fill 8.4e-4 m3, more than 0.64 x 5.3e-4 = 3.4e-4 m3 of the
  // default drum; 2 x 10^4 (8.4e-5 m3) fit.
  expect_rejected({{"-species_count", "100000,100000"}}, true, {"-species_count", "random close packing"});
  PetscErrorCode rc = 1;
  try_options({{"-species_count", "10000,10000"}}, true, &rc);
  CHECK(rc == 0);
}

TEST_CASE("unknown contact model names are rejected with the list of valid names", "[unit][dem]")
{
  const std::string rollings = tumbler::dem::rolling_models().names();
  CHECK(rollings == "cdt, none");
  expect_rejected({{"-contact_rolling_type", "epsd"}}, false, {"-contact_rolling_type", "'epsd'", rollings});
  // the valid names are accepted
  PetscErrorCode rc = 1;
  try_options({{"-contact_rolling_type", "none"}}, false, &rc);
  CHECK(rc == 0);
}

TEST_CASE("materials per species, per pair and for the wall: wrong counts and values are refused", "[unit][dem]")
{
  // the defaults have 2 species, so 3 pairs (00, 01, 11)
  expect_rejected({{"-contact_restitution", "0.5,0.4"}}, false, {"-contact_restitution", "2 values", "1 or 3", "2 species"});
  expect_rejected({{"-contact_friction", "0.3,0.2,0.4,0.1"}}, false, {"-contact_friction", "4 values", "1 or 3"});
  expect_rejected({{"-contact_rolling_friction", "0,0"}}, false, {"-contact_rolling_friction", "2 values"});
  expect_rejected({{"-species_young", "1e9"}}, false, {"-species_young", "1 values", "allowed: 2", "one per species"});
  expect_rejected({{"-wall_friction", "0.1,0.2,0.3"}}, false, {"-wall_friction", "3 values", "1 or 2"});
  expect_rejected({{"-contact_restitution", "0.5,1.2,0.4"}}, false, {"-contact_restitution", "pair 0-1", "1.2", "(0, 1]"});
  expect_rejected({{"-contact_restitution", "0"}}, false, {"-contact_restitution = 0", "(0, 1]"});
  expect_rejected({{"-contact_friction", "0.3,0.2,-0.1"}}, false, {"-contact_friction", "pair 1-1", "-0.1", "[0, inf"});
  expect_rejected({{"-species_poisson", "0.3,0.5"}}, false, {"-species_poisson", "species 1", "0.5", "(-1, 0.5)"});
  expect_rejected({{"-species_young", "-1e9,1e9"}}, false, {"-species_young", "species 0", "(0, inf"});
  expect_rejected({{"-wall_young", "0"}}, false, {"-wall_young", "(0, inf"});
  expect_rejected({{"-wall_poisson", "-1"}}, false, {"-wall_poisson", "(-1, 0.5)"});
  expect_rejected({{"-wall_restitution", "0.4,1.5"}}, false, {"-wall_restitution", "species 1", "(0, 1]"});
  expect_rejected({{"-wall_rolling_friction", "nan"}}, false, {"-wall_rolling_friction"});
}

TEST_CASE("material lists are read into the base material or the per-pair overrides", "[unit][dem]")
{
  const Opts opts{{"-contact_restitution", "0.5,0.45,0.4"}, {"-contact_friction", "0.25"}, {"-species_young", "1e9,5e8"},
                  {"-species_poisson", "0.2,0.2"},          {"-wall_young", "2.1e11"},     {"-wall_friction", "0.2"}};
  for (const auto &o : opts) REQUIRE(PetscOptionsSetValue(nullptr, o.first, o.second) == 0);
  DemParams p;
  REQUIRE(tumbler::dem::dem_params_from_options(&p) == 0);
  for (const auto &o : opts) REQUIRE(PetscOptionsClearValue(nullptr, o.first) == 0);
  CHECK(p.overrides.restitution == std::vector<double>{0.5, 0.45, 0.4});
  CHECK(p.overrides.friction.empty()); // one value: the base material
  CHECK(p.material.friction == 0.25);
  CHECK(p.overrides.young == std::vector<double>{1e9, 5e8});
  REQUIRE(p.overrides.wall_young.has_value());
  CHECK(*p.overrides.wall_young == 2.1e11);
  CHECK(!p.overrides.wall_poisson.has_value());
  CHECK(p.overrides.wall_friction == std::vector<double>{0.2});
}
