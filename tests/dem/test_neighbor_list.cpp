// The Verlet half list (neighbor_list.hpp) against a brute-force search over every pair:
//   - the same pairs, each once: centre distance < r_a + r_b + skin, and no other;
//   - canonical orientation: a has the smaller id;
//   - no pair of two ghosts (grains n_local .. n_total), every pair with a ghost kept;
// over grains of several sizes in boxes of one, two and many cells along each axis (the runs of
// the stencil clipped at every face), grains on the grid's faces and two at one point included.
// A pair listed twice, one missed (a row of the stencil cut short) or one too many fails.
#include <catch2/catch.hpp>

#include "tumbler/dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

using tumbler::dem::build_pairs;
using tumbler::dem::CellGrid;
using tumbler::dem::PairList;

namespace {

struct Grains {
  std::vector<double>       x, r;
  std::vector<std::int64_t> id;
  int                       n() const { return (int)r.size(); }
};

// n grains uniform in [0, a] x [0, b] x [0, c], radii in [0.5, 1] r_max, ids shuffled
Grains cloud(int n, double a, double b, double c, double r_max, unsigned seed)
{
  std::mt19937_64                        g(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Grains                                 s;
  for (int i = 0; i < n; ++i) {
    s.x.insert(s.x.end(), {a * u(g), b * u(g), c * u(g)});
    s.r.push_back(r_max * (0.5 + 0.5 * u(g)));
    s.id.push_back(1000 + 7 * (std::int64_t)i);
  }
  std::shuffle(s.id.begin(), s.id.end(), g);
  return s;
}

using IdPairs = std::set<std::pair<std::int64_t, std::int64_t>>;

IdPairs brute_force(const Grains &s, int n_local, double skin)
{
  IdPairs want;
  for (int i = 0; i < s.n(); ++i)
    for (int j = i + 1; j < s.n(); ++j) {
      if (i >= n_local && j >= n_local) continue;
      const double dx = s.x[3 * i] - s.x[3 * j], dy = s.x[3 * i + 1] - s.x[3 * j + 1], dz = s.x[3 * i + 2] - s.x[3 * j + 2];
      const double c = s.r[i] + s.r[j] + skin;
      if (dx * dx + dy * dy + dz * dz < c * c) want.insert({std::min(s.id[i], s.id[j]), std::max(s.id[i], s.id[j])});
    }
  return want;
}

// the list's pairs as ids, checking orientation and that none is listed twice
IdPairs listed(const Grains &s, int n_local, const PairList &p)
{
  IdPairs got;
  REQUIRE(p.a.size() == p.b.size());
  REQUIRE(p.stretch.size() == 3 * p.size());
  REQUIRE(p.held.size() == p.size());
  for (size_t k = 0; k < p.size(); ++k) {
    const int a = p.a[k], b = p.b[k];
    REQUIRE(a >= 0);
    REQUIRE(b >= 0);
    REQUIRE(a < s.n());
    REQUIRE(b < s.n());
    CHECK(s.id[a] < s.id[b]);
    CHECK((a < n_local || b < n_local));
    CHECK(got.insert({s.id[a], s.id[b]}).second);
  }
  return got;
}

} // namespace

TEST_CASE("the half neighbour list holds exactly the pairs within r_a + r_b + skin, once each", "[unit][dem]")
{
  const double r_max = 1e-3, skin = 0.4e-3, cut = 2 * r_max + skin;
  struct Box {
    const char *what;
    int         n;
    double      a, b, c;
  };
  // cells along x, y, z: many x many x many; one cell thick; two cells wide; one cell in all
  const Box boxes[] = {{"many cells each way", 3000, 30 * cut, 12 * cut, 9 * cut},
                       {"one cell along z", 800, 20 * cut, 15 * cut, 0.5 * cut},
                       {"one cell along x, two along y", 300, 0.9 * cut, 1.5 * cut, 30 * cut},
                       {"a single cell", 12, 0.8 * cut, 0.8 * cut, 0.8 * cut},
                       {"dense: many grains per cell", 4000, 6 * cut, 6 * cut, 6 * cut}};
  for (const Box &bx : boxes)
    for (int ghosts : {0, 1}) {
      DYNAMIC_SECTION(bx.what << (ghosts ? ", a third of the grains ghosts" : ", no ghosts"))
      {
        Grains s = cloud(bx.n, bx.a, bx.b, bx.c, r_max, 17u + (unsigned)bx.n);
        // two grains at one point and one on the far corner of the box (the grid's last cell)
        s.x[3] = s.x[0], s.x[4] = s.x[1], s.x[5] = s.x[2];
        s.x[6] = bx.a, s.x[7] = bx.b, s.x[8] = bx.c;
        const int n_local = ghosts ? 2 * s.n() / 3 : s.n();
        CellGrid  grid;
        PairList  p;
        build_pairs(s.x.data(), s.r.data(), s.id.data(), n_local, s.n(), skin, r_max, grid, &p);
        const IdPairs want = brute_force(s, n_local, skin), got = listed(s, n_local, p);
        CHECK(want.size() > 0);
        CHECK(got == want);
        // a second build on the same grid (its buffers reused) lists the same pairs in the same order
        PairList q;
        build_pairs(s.x.data(), s.r.data(), s.id.data(), n_local, s.n(), skin, r_max, grid, &q);
        CHECK(q.a == p.a);
        CHECK(q.b == p.b);
      }
    }
}

TEST_CASE("a listed pair starts without history", "[unit][dem]")
{
  Grains   s = cloud(200, 0.01, 0.01, 0.01, 1e-3, 5);
  CellGrid grid;
  PairList p;
  p.stretch.assign(30, 1.0); // left over from an earlier list
  build_pairs(s.x.data(), s.r.data(), s.id.data(), s.n(), s.n(), 0.4e-3, 1e-3, grid, &p);
  REQUIRE(p.size() > 0);
  for (double h : p.stretch) CHECK(h == 0.0);
  for (unsigned char b : p.held) CHECK(b == 0);
}
