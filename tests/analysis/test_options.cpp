#include "analysis_test_util.hpp"
#include "tumbler/analysis/analysis_options.hpp"
#include <catch2/catch.hpp>

using namespace tumbler::analysis;

static void set(const char *k, const char *v) { PetscOptionsSetValue(nullptr, k, v); }

TEST_CASE("analysis options are read under their documented names and checked", "[unit][analysis][options]")
{
  set("-drum_radius", "0.05");
  set("-drum_center", "0.001,-0.002");
  set("-lacey_cell", "0.004");
  set("-lacey_min_count", "7");
  set("-vortex_frame", "drum");
  set("-vortex_neighbourhood", "disc");
  set("-vortex_halfwidth", "3");
  set("-analysis_heavy_species", "1");
  set("-analyze_type_map", "1,0");
  set("-o", "out.json");
  set("-contact_count_factor", "1.1");
  AnalysisParams p;
  REQUIRE(analysis_set_from_options(&p) == 0);
  CHECK(p.drum.radius == 0.05);
  CHECK(p.drum.cx == 0.001);
  CHECK(p.drum.cy == -0.002);
  CHECK(p.lacey.cell == 0.004);
  CHECK(p.lacey.min_count == 7);
  CHECK(p.vortex.frame == Frame::drum);
  CHECK(p.vortex.shape == Neighbourhood::disc);
  CHECK(p.vortex.halfwidth == 3);
  CHECK(p.heavy_species == 1);
  CHECK(p.type_to_species == std::vector<int>{1, 0});
  CHECK(p.output == "out.json");
  CHECK(p.contact_factor == 1.1);

  tumbler::analysis::testing::ErrorCapture cap;
  set("-vortex_frame", "rotating");
  CHECK(analysis_set_from_options(&p) == PETSC_ERR_USER_INPUT);
  CHECK(cap.message().find("valid choices: lab, drum") != std::string::npos);
  set("-vortex_frame", "lab");
  cap.clear();
  set("-lacey_cell", "-1");
  CHECK(analysis_set_from_options(&p) == PETSC_ERR_USER_INPUT);
  INFO(cap.message());
  CHECK(cap.message().find("-lacey_cell = -1") != std::string::npos);
  set("-lacey_cell", "0");
  cap.clear();
  set("-drum_center", "1");
  CHECK(analysis_set_from_options(&p) == PETSC_ERR_USER_INPUT);
  CHECK(cap.message().find("-drum_center") != std::string::npos);
  for (const char *k : {"-drum_radius", "-drum_center", "-lacey_cell", "-lacey_min_count", "-vortex_frame", "-vortex_neighbourhood", "-vortex_halfwidth",
                        "-analysis_heavy_species", "-analyze_type_map", "-o", "-contact_count_factor"})
    PetscOptionsClearValue(nullptr, k);
}

TEST_CASE("the heavy species follows the solver's convention when densities are given", "[unit][analysis]")
{
  using namespace tumbler::analysis;
  // no -analysis_heavy_species: the densest species of -species_density is heavy (solver's rule)
  PetscOptionsSetValue(nullptr, "-species_density", "1382,7803");
  AnalysisParams p;
  REQUIRE(analysis_set_from_options(&p) == 0);
  CHECK(p.heavy_species == 1);
  // an explicit choice wins
  PetscOptionsSetValue(nullptr, "-analysis_heavy_species", "0");
  AnalysisParams q;
  REQUIRE(analysis_set_from_options(&q) == 0);
  CHECK(q.heavy_species == 0);
  PetscOptionsClearValue(nullptr, "-analysis_heavy_species");
  PetscOptionsClearValue(nullptr, "-species_density");
  // neither: species 0
  AnalysisParams r;
  REQUIRE(analysis_set_from_options(&r) == 0);
  CHECK(r.heavy_species == 0);
}
