// The decomposition tree (decomposition.hpp) on one process: the tree of P ranks is built from
// every grain at once (its reductions are then over one rank), so any P can be checked here.
//   - the boxes tile space: every point has exactly one box, and it is owner()'s;
//   - balance: each rank's weight is within the cut's interpolation error of W/P (a bin holds
//     about 16 grains, at most 1/64 of a node's, and the cut is interpolated inside it; with
//     log2(P) nested cuts the bound used is 2 % of W/P plus 2 grains; measured 2.2 %, printed);
//   - weights move the cuts: grains of weight 3 on one side take 3 times the share;
//   - rcb cuts across the longest extent first, slab only along x;
//   - the cuts survive text() -> parse() exactly (same owners), and bad text is refused;
//   - neighbours() is symmetric and finds every box within the cut (brute force over points).
#include <catch2/catch.hpp>

#include "tumbler/dem/decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using tumbler::dem::Decomposition;
using tumbler::dem::DecompositionType;

namespace {

// n points uniform in [0, a] x [0, b] x [0, c]
std::vector<double> cloud(int n, double a, double b, double c, unsigned seed)
{
  std::mt19937_64                        g(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double>                    x(3 * n);
  for (int i = 0; i < n; ++i) {
    x[3 * i]     = a * u(g);
    x[3 * i + 1] = b * u(g);
    x[3 * i + 2] = c * u(g);
  }
  return x;
}

bool inside(const double *lo, const double *hi, const double *p)
{
  for (int d = 0; d < 3; ++d)
    if (p[d] < lo[d] || p[d] >= hi[d]) return false;
  return true;
}

} // namespace

TEST_CASE("bisection boxes tile space, balance the weight and round-trip as text", "[unit][dem]")
{
  const int  n               = 20000;
  const auto x               = cloud(n, 0.15, 0.075, 0.03, 7);
  double     worst_imbalance = 0;
  for (DecompositionType how : {DecompositionType::rcb, DecompositionType::slab})
    for (int P : {1, 2, 3, 5, 8, 13, 32, 96}) {
      INFO((how == DecompositionType::rcb ? "rcb" : "slab") << " on " << P << " ranks");
      Decomposition dec;
      dec.reset(P);
      REQUIRE_FALSE(dec.built());
      REQUIRE(dec.build(PETSC_COMM_SELF, how, n, x.data(), nullptr) == 0);
      REQUIRE(dec.built());
      std::vector<int> count(P, 0);
      bool             tiled = true;
      for (int i = 0; i < n; ++i) {
        const int r = dec.owner(&x[3 * i]);
        REQUIRE(r >= 0);
        REQUIRE(r < P);
        ++count[r];
        int    holders = 0;
        double lo[3], hi[3];
        for (int q = 0; q < P; ++q) {
          dec.box(q, lo, hi);
          if (inside(lo, hi, &x[3 * i])) holders += q == r ? 1 : 100;
        }
        tiled = tiled && holders == 1 && dec.distance2(r, &x[3 * i]) == 0.0;
      }
      CHECK(tiled);
      const double mean = (double)n / P;
      for (int r = 0; r < P; ++r) {
        CHECK(std::abs(count[r] - mean) <= 0.02 * mean + 2);
        worst_imbalance = std::max(worst_imbalance, std::abs(count[r] - mean) / mean);
      }
      // the text form restores the same boxes exactly
      Decomposition again;
      REQUIRE(again.parse(dec.text(), P));
      bool same = true;
      for (int i = 0; i < n; ++i) same = same && again.owner(&x[3 * i]) == dec.owner(&x[3 * i]);
      CHECK(same);
      CHECK(again.text() == dec.text());
      // every cut of a slab decomposition is along x
      if (how == DecompositionType::slab) CHECK(dec.text().find("1:") == std::string::npos);
      if (how == DecompositionType::slab) CHECK(dec.text().find("2:") == std::string::npos);
      // neighbours: symmetric, and every pair of points closer than the cut on two ranks is
      // between neighbours (points of a 2.4 mm cut, checked on a subsample)
      const double                  cut = 2.4e-3;
      std::vector<std::vector<int>> nb(P);
      for (int r = 0; r < P; ++r) nb[r] = dec.neighbours(r, cut);
      bool symmetric = true, complete = true;
      for (int r = 0; r < P; ++r)
        for (int q : nb[r]) symmetric = symmetric && std::count(nb[q].begin(), nb[q].end(), r) == 1;
      for (int i = 0; i < n; i += 7)
        for (int j = i + 1; j < n; j += 3) {
          double s = 0;
          for (int d = 0; d < 3; ++d) s += (x[3 * i + d] - x[3 * j + d]) * (x[3 * i + d] - x[3 * j + d]);
          if (s >= cut * cut) continue;
          const int a = dec.owner(&x[3 * i]), b = dec.owner(&x[3 * j]);
          if (a != b) complete = complete && std::count(nb[a].begin(), nb[a].end(), b) == 1;
        }
      CHECK(symmetric);
      CHECK(complete);
    }
  std::printf("largest deviation of a rank's grain count from the mean: %.2f %%\n", 100 * worst_imbalance);
}

TEST_CASE("rcb cuts the longest extent first; weights move the cuts", "[unit][dem]")
{
  const int     n = 8000;
  const auto    x = cloud(n, 0.15, 0.075, 0.3, 11); // long along z, as the long drum
  Decomposition dec;
  dec.reset(2);
  REQUIRE(dec.build(PETSC_COMM_SELF, DecompositionType::rcb, n, x.data(), nullptr) == 0);
  CHECK(dec.text().rfind("2:", 0) == 0); // the first (only) cut is along z
  dec.reset(2);
  REQUIRE(dec.build(PETSC_COMM_SELF, DecompositionType::slab, n, x.data(), nullptr) == 0);
  CHECK(dec.text().rfind("0:", 0) == 0);
  // weight 3 for grains with x < 0.075: the lower half of x carries 3/4 of the weight, so the
  // slab cut moves to where the weight below it is half: x = 0.075 * 2/3 = 0.05
  std::vector<PetscInt64> w(n);
  for (int i = 0; i < n; ++i) w[i] = x[3 * i] < 0.075 ? 3 : 1;
  dec.reset(2);
  REQUIRE(dec.build(PETSC_COMM_SELF, DecompositionType::slab, n, x.data(), w.data()) == 0);
  double lo[3], hi[3];
  dec.box(0, lo, hi);
  CHECK(hi[0] == Approx(0.05).margin(0.003)); // sampling noise of 8000 points: ~1 %
}

TEST_CASE("bad decomposition text is refused", "[unit][dem]")
{
  Decomposition dec;
  CHECK(dec.parse("", 1)); // one rank: no cuts
  CHECK_FALSE(dec.parse("", 2));
  CHECK(dec.parse("0:0.5", 2));
  CHECK_FALSE(dec.parse("0:0.5 1:0.2", 2)); // one cut too many
  CHECK_FALSE(dec.parse("3:0.5", 2));       // no axis 3
  CHECK_FALSE(dec.parse("0:nan", 2));
  CHECK_FALSE(dec.parse("0:abc", 2));
  CHECK_FALSE(dec.parse("0;0.5", 2));
  CHECK(dec.parse("0:0.5 1:0.25", 3));
}
