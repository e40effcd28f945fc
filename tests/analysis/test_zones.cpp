// Zone counts (zones.hpp): quadrants about an off-centre axis and boxes, with the boundary
// convention (lower bound in, upper bound out: adjacent zones never share a grain), and the
// refusal of malformed zone lists naming the option and the entry.
#include "test_util.hpp"
#include "tumbler/analysis/zones.hpp"
#include <catch2/catch.hpp>

using namespace tumbler::analysis;

TEST_CASE("zones: quadrants about the axis and boxes count each grain once", "[unit][analysis]")
{
  std::vector<Zone> zones;
  REQUIRE(parse_zones("-analysis_zones", "q1;q2; q3 ;q4;box:0,1e-2,0,1e-2;box:-1,1,-1,1,0,0.5e-2", &zones) == 0);
  REQUIRE(zones.size() == 6);
  tumbler::DrumGeometry d;
  d.cx = 0.01, d.cy = -0.02;
  // grains: one per quadrant of the axis (0.01, -0.02), one on the axis itself (counts in q1:
  // lower bounds inclusive), one exactly on the box's upper x bound (out), one above z 5 mm
  const double               pts[][3]  = {{0.02, -0.01, 1e-3}, {0.0, -0.01, 1e-3}, {0.0, -0.03, 1e-3}, {0.02, -0.03, 1e-3},
                                          {0.01, -0.02, 1e-3}, {1e-2, 5e-3, 1e-3}, {5e-3, 5e-3, 8e-3}};
  const int                  species[] = {0, 1, 0, 1, 0, 1, 0};
  tumbler::io::ParticleTable t;
  t.resize(7);
  for (int i = 0; i < 7; ++i) {
    t.id[i] = i, t.species[i] = species[i], t.radius[i] = 1e-3;
    for (int k = 0; k < 3; ++k) t.x[3 * i + k] = pts[i][k];
  }
  std::vector<double> c(zones.size() * 2, 0.0);
  count_in_zones(t, d, zones, 2, c.data());
  // q1: grains 0, 4 (species 0), 5 (species 1: x = 0.01 >= cx, y > cy); q2: grain 1 and 6;
  // q3: grain 2; q4: grain 3
  CHECK(c[0] == 2);
  CHECK(c[1] == 1);
  CHECK(c[2] == 1); // grain 6 (species 0) in q2
  CHECK(c[3] == 1);
  CHECK(c[4] == 1);
  CHECK(c[5] == 0);
  CHECK(c[6] == 0);
  CHECK(c[7] == 1);
  // the 1 cm box: grain 6 only (grain 5 sits on x = 1e-2, its upper bound)
  CHECK(c[8] == 1);
  CHECK(c[9] == 0);
  // the thin box z in [0, 5 mm): every grain but 6
  CHECK(c[10] + c[11] == 6);
  CHECK(c[10] == 3);
}

TEST_CASE("zones: malformed lists are refused with the option and the entry", "[unit][analysis]")
{
  auto refused = [](const char *text, std::vector<std::string> want) {
    std::vector<Zone>                   z;
    tumbler::test_support::ErrorCapture cap;
    const PetscErrorCode                rc = parse_zones("-analysis_zones", text, &z);
    INFO("'" << text << "': " << cap.message());
    CHECK(rc == PETSC_ERR_USER_INPUT);
    for (const auto &w : want) CHECK(cap.message().find(w) != std::string::npos);
  };
  refused("q5", {"-analysis_zones", "'q5'", "q1..q4"});
  refused("q1;;q3", {"empty zone"});
  refused("box:0,1,0", {"'box:0,1,0'", "3 bounds"});
  refused("box:1,0,0,1", {"increasing"});
  refused("box:0,x,0,1", {"-analysis_zones", "cannot read"});
}
