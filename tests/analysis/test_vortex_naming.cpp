// The paper's vortex names (vortex_naming.hpp): V1 the heavy field's largest core, V3 the light core
// nearest the drum axis when the light field has two or more, V2 the largest other light core; so
// A_V2 < A_V3 can occur (the paper reports it at D = 5), which a ranking by size could not give.
#include "tumbler/analysis/vortex_naming.hpp"
#include <catch2/catch.hpp>

using namespace tumbler::analysis;

namespace {
Vortex core(double x, double y, double area)
{
  Vortex v;
  v.x    = x;
  v.y    = y;
  v.area = area;
  return v;
}
} // namespace

TEST_CASE("V1 is the heavy field's largest core, V2 the light field's when it has one", "[unit][analysis]")
{
  const std::vector<Vortex> heavy{core(0.02, -0.05, 4e-4), core(-0.03, -0.04, 1e-4)};
  const std::vector<Vortex> light{core(0.0, -0.02, 2e-4)};
  const VortexNames         n = name_vortices(heavy, light, 0.0, 0.0);
  CHECK(n.field[0] == 0);
  CHECK(n.index[0] == 0);
  CHECK(n.field[1] == 1);
  CHECK(n.index[1] == 0);
  CHECK(n.field[2] == -1); // one light core: no V3, however near the axis
  CHECK(n.name_of(0, 0) == "V1");
  CHECK(n.name_of(0, 1) == "");
  CHECK(n.name_of(1, 0) == "V2");
}

TEST_CASE("V3 is the light core nearest the axis, whatever its size; V2 the largest of the others", "[unit][analysis]")
{
  const std::vector<Vortex> heavy{core(0.03, -0.05, 3e-4)};
  // sorted by area as find_vortices returns them: the large one near the axis is V3, the smaller far one V2
  const std::vector<Vortex> light{core(0.004, -0.012, 2.5e-4), core(-0.05, -0.03, 1.2e-4), core(-0.02, -0.06, 0.9e-4)};
  const VortexNames         n = name_vortices(heavy, light, 0.0, 0.0);
  CHECK(n.name_of(1, 0) == "V3");
  CHECK(n.name_of(1, 1) == "V2");
  CHECK(n.name_of(1, 2) == "");
  CHECK(light[(size_t)n.index[1]].area < light[(size_t)n.index[2]].area); // A_V2 < A_V3
  // about another axis the nearest light core changes, and so do the names
  const VortexNames m = name_vortices(heavy, light, -0.05, -0.03);
  CHECK(m.name_of(1, 1) == "V3");
  CHECK(m.name_of(1, 0) == "V2");
}

TEST_CASE("fields without cores leave their names empty", "[unit][analysis]")
{
  const VortexNames none = name_vortices({}, {}, 0.0, 0.0);
  for (int k = 0; k < 3; ++k) {
    CHECK(none.field[(size_t)k] == -1);
    CHECK(none.index[(size_t)k] == -1);
  }
  const VortexNames light_only = name_vortices({}, {core(0.0, -0.01, 1e-4), core(0.04, -0.04, 2e-4)}, 0.0, 0.0);
  CHECK(light_only.field[0] == -1);
  CHECK(light_only.name_of(1, 0) == "V3");
  CHECK(light_only.name_of(1, 1) == "V2");
}
