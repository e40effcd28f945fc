// Checkpoints of the DEM written before the contact-history store (per-grain slots: K partner
// ids and 3K stretches per grain, the first dem_history_count of them used, and the attribute
// dem_history_slots) still restart, to the bit: a settled bed of two sizes (2:1) is checkpointed,
// the file rewritten in the slot layout, and runs restarted from both files end in the same
// state. A third file with every spring zeroed ends elsewhere, so the history matters here.
#include "dem_test_util.hpp"

#include "tumbler/io/checkpoint.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <unistd.h>

using namespace demtest;
using tumbler::io::CheckpointReader;
using tumbler::io::CheckpointWriter;

namespace {

DemParams params()
{
  Material m;
  m.young       = 5e6;
  m.poisson     = 0.3;
  m.restitution = 0.5;
  m.friction    = 0.3;
  DemParams p   = make_params({{2500, 2e-3, 0}, {2000, 4e-3, 0}}, m, 2e-5);
  p.gravity[1]  = -9.81;
  return p;
}

const DrumGeometry drum = make_drum(0.03, 0.016, 30.0);

// grains on a loose lattice in the lower half of the drum, a 4 mm grain at every third site of
// two layers, the small grains that would overlap one left out
std::vector<Grain> bed()
{
  std::vector<Grain> sites, out;
  for (double z = 2.5e-3; z < 0.0135; z += 2.6e-3)
    for (double y = -0.027; y < -0.002; y += 2.6e-3)
      for (double x = -0.027; x < 0.027; x += 2.6e-3) {
        if (x * x + y * y > 0.026 * 0.026) continue;
        Grain a;
        a.x[0] = x, a.x[1] = y, a.x[2] = z;
        const bool big_layer = std::fabs(z - 5.1e-3) < 1e-4 || std::fabs(z - 10.3e-3) < 1e-4;
        a.species            = big_layer && sites.size() % 3 == 0 ? 1 : 0;
        sites.push_back(a);
      }
  for (const auto &a : sites) {
    bool clash = false;
    for (const auto &b : sites)
      if (a.species == 0 && b.species == 1) {
        const double dx = a.x[0] - b.x[0], dy = a.x[1] - b.x[1], dz = a.x[2] - b.x[2];
        clash = clash || dx * dx + dy * dy + dz * dz < 3.1e-3 * 3.1e-3;
      }
    if (clash) continue;
    out.push_back(a);
    out.back().id = (std::int64_t)out.size() - 1;
  }
  return out;
}

// how the rewrite stores the history: as written (entries), in K slots per grain of which the
// first count[i] are used (the former layout), or in slots with every stretch zero
enum class History { as_written, slots, zeroed };

void rewrite(const std::string &from, const std::string &to, History how)
{
  CheckpointReader r;
  REQUIRE(r.open(PETSC_COMM_SELF, from) == 0);
  CheckpointWriter          w;
  std::vector<std::int32_t> count;
  REQUIRE(r.read_array("dem_history_count", &count) == 0);
  for (const auto &name : r.array_names()) {
    if (name.rfind("dem_history_", 0) == 0) continue;
    if (name == "dem_id") {
      std::vector<std::int64_t> v;
      REQUIRE(r.read_array(name, &v) == 0);
      REQUIRE(w.add_array(name, v, 1) == 0);
    } else if (name == "dem_species") {
      std::vector<std::int32_t> v;
      REQUIRE(r.read_array(name, &v) == 0);
      REQUIRE(w.add_array(name, v, 1) == 0);
    } else {
      std::vector<double> v;
      PetscInt            c = 0;
      REQUIRE(r.read_array(name, &v, &c) == 0);
      REQUIRE(w.add_array(name, v, c) == 0);
    }
  }
  std::vector<std::int64_t> partner;
  std::vector<double>       stretch;
  REQUIRE(r.read_array("dem_history_partner", &partner) == 0);
  REQUIRE(r.read_array("dem_history_stretch", &stretch) == 0);
  const std::int32_t K = *std::max_element(count.begin(), count.end()) + 3;
  if (how == History::as_written) {
    REQUIRE(w.add_array("dem_history_count", count, 1) == 0);
    REQUIRE(w.add_array("dem_history_partner", partner, 1) == 0);
    REQUIRE(w.add_array("dem_history_stretch", stretch, 3) == 0);
  } else {
    std::vector<std::int64_t> sp(count.size() * K, -1);
    std::vector<double>       ss(3 * count.size() * K, 0.0);
    size_t                    e = 0;
    for (size_t i = 0; i < count.size(); ++i)
      for (std::int32_t c = 0; c < count[i]; ++c, ++e) {
        sp[K * i + c] = partner[e];
        for (int d = 0; d < 3; ++d) ss[3 * (K * i + c) + d] = how == History::zeroed ? 0.0 : stretch[3 * e + d];
      }
    REQUIRE(w.add_array("dem_history_count", count, 1) == 0);
    REQUIRE(w.add_array("dem_history_partner", sp, K) == 0);
    REQUIRE(w.add_array("dem_history_stretch", ss, 3 * K) == 0);
    REQUIRE(w.add_attribute("dem_history_slots", (std::int64_t)K) == 0);
  }
  std::string  cuts, scene;
  std::int64_t rebuilds = 0;
  REQUIRE(r.read_attribute("dem_decomposition", &cuts) == 0);
  REQUIRE(r.read_attribute("dem_rebuilds", &rebuilds) == 0);
  REQUIRE(r.read_attribute("dem_scene", &scene) == 0);
  REQUIRE(w.add_attribute("dem_decomposition", cuts) == 0);
  REQUIRE(w.add_attribute("dem_rebuilds", rebuilds) == 0);
  REQUIRE(w.add_attribute("dem_scene", scene) == 0);
  REQUIRE(r.close() == 0);
  REQUIRE(w.write(PETSC_COMM_SELF, to) == 0);
}

// restart from a file, step n times; the grains by id
std::map<std::int64_t, std::array<double, 6>> restart(const std::string &file, int n)
{
  DemSolver dem;
  REQUIRE(dem.setup(PETSC_COMM_SELF, params(), drum) == 0);
  CheckpointReader r;
  REQUIRE(r.open(PETSC_COMM_SELF, file) == 0);
  REQUIRE(dem.read_state(r) == 0);
  REQUIRE(r.close() == 0);
  for (int k = 0; k < n; ++k) REQUIRE(dem.step(drum.omega()) == 0);
  ParticleTable t;
  REQUIRE(dem.local_table(&t) == 0);
  std::map<std::int64_t, std::array<double, 6>> out;
  for (size_t k = 0; k < t.size(); ++k) out[t.id[k]] = {t.x[3 * k], t.x[3 * k + 1], t.x[3 * k + 2], t.v[3 * k], t.v[3 * k + 1], t.v[3 * k + 2]};
  dem.destroy();
  return out;
}

} // namespace

TEST_CASE("a checkpoint in the former per-grain slot layout restarts bit for bit", "[unit][dem]")
{
  const std::string dir = "dem_ckpt_compat_" + std::to_string(getpid());
  const std::string a = dir + "_a.h5", b = dir + "_b.h5", c = dir + "_c.h5", z = dir + "_z.h5";
  {
    Scene s(PETSC_COMM_SELF, params(), drum, bed());
    for (int k = 0; k < 20000; ++k) s.step(drum.omega()); // 0.4 s: settle and turn, springs with history
    CheckpointWriter w;
    REQUIRE(s.dem.write_state(&w) == 0);
    REQUIRE(w.write(PETSC_COMM_SELF, a) == 0);
  }
  rewrite(a, c, History::as_written); // the same layout through the same rewrite (a control of it)
  rewrite(a, b, History::slots);
  rewrite(a, z, History::zeroed);
  {
    CheckpointReader r;
    REQUIRE(r.open(PETSC_COMM_SELF, a) == 0);
    std::vector<std::int32_t> count;
    REQUIRE(r.read_array("dem_history_count", &count) == 0);
    REQUIRE(r.close() == 0);
    const auto most = *std::max_element(count.begin(), count.end());
    std::printf("%zu grains, %d springs at most on one grain\n", count.size(), most);
    CHECK(most > 8); // a big grain among small ones holds many springs
  }
  const int  n        = 2000;
  const auto ra       = restart(a, n);
  const auto rb       = restart(b, n);
  const auto rc       = restart(c, n);
  const auto rz       = restart(z, n);
  auto       max_diff = [](const auto &p, const auto &q) {
    double d = 0;
    for (const auto &[id, s] : p)
      for (int k = 0; k < 3; ++k) d = std::max(d, std::fabs(s[k] - q.at(id)[k]));
    return d;
  };
  std::printf("after %d steps: slots vs entries max |dx| = %.3g m; springs zeroed vs kept: %.3g m\n", n, max_diff(ra, rb), max_diff(ra, rz));
  CHECK(ra.size() == rb.size());
  CHECK(ra == rc);
  CHECK(ra == rb);                // bit for bit
  CHECK(max_diff(ra, rz) > 1e-9); // the history changes the run
  for (const auto &f : {a, b, c, z}) std::remove(f.c_str());
}
