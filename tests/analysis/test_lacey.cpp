#include "tumbler/analysis/lacey.hpp"
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace tumbler::analysis;

TEST_CASE("Lacey: hand-computed three-cell case", "[unit][analysis][lacey]")
{
  // cells (1 mm): A = 4 grains / 3 tracers, B = 4 / 1, C = 2 / 0, D = 1 / 1 (dropped, min 2)
  const double lo[3] = {0, 0, 0}, hi[3] = {4e-3, 1e-3, 1e-3};
  LaceyBins    bins(lo, hi, 1e-3, false);
  REQUIRE(bins.cell_count() == 4);
  auto put = [&](double x, int n, int tracers) {
    for (int k = 0; k < n; ++k) {
      const double p[3] = {x, 0.5e-3, 0.5e-3};
      bins.add(p, k < tracers);
    }
  };
  put(0.5e-3, 4, 3);
  put(1.5e-3, 4, 1);
  put(2.5e-3, 2, 0);
  put(3.5e-3, 1, 1);
  const LaceyResult r = bins.compute(2);
  // phi_m = 4/10; sigma^2 = (0.35^2 + 0.15^2 + 0.4^2)/2 = 0.1525; sigma_0^2 = 0.24;
  // n = 10/3, sigma_r^2 = 0.072; M = 0.0875 / 0.168 = 25/48
  REQUIRE(r.valid);
  CHECK(r.cells == 3);
  CHECK(r.phi_m == Approx(0.4).epsilon(1e-14));
  CHECK(r.n_mean == Approx(10.0 / 3.0).epsilon(1e-14));
  CHECK(r.sigma2 == Approx(0.1525).epsilon(1e-13));
  CHECK(r.sigma0_2 == Approx(0.24).epsilon(1e-14));
  CHECK(r.sigmar_2 == Approx(0.072).epsilon(1e-13));
  CHECK(r.M == Approx(25.0 / 48.0).epsilon(1e-13));
  // with min_count 1 the lone tracer cell counts: phi_m = 5/11
  const LaceyResult r1 = bins.compute(1);
  CHECK(r1.cells == 4);
  CHECK(r1.phi_m == Approx(5.0 / 11.0).epsilon(1e-14));
}

TEST_CASE("Lacey: invalid when one species or one cell", "[unit][analysis][lacey]")
{
  const double lo[3] = {0, 0, 0}, hi[3] = {2e-3, 1e-3, 1e-3};
  LaceyBins    bins(lo, hi, 1e-3, false);
  const double p[3] = {0.5e-3, 0.5e-3, 0.5e-3}, q[3] = {1.5e-3, 0.5e-3, 0.5e-3};
  for (int k = 0; k < 3; ++k) bins.add(p, true), bins.add(q, true);
  CHECK_FALSE(bins.compute(1).valid);
  CHECK(std::isnan(bins.compute(1).M));
  bins.clear();
  for (int k = 0; k < 3; ++k) bins.add(p, k == 0);
  CHECK_FALSE(bins.compute(1).valid); // one counted cell
}

// Grains on a jittered cubic lattice (spacing a) filling a box: about 8 grains per cell of 2a.
template <class F> static void lattice(int nx, int ny, int nz, double a, std::mt19937_64 &rng, F f)
{
  std::uniform_real_distribution<double> j(-0.2 * a, 0.2 * a);
  for (int k = 0; k < nz; ++k)
    for (int jj = 0; jj < ny; ++jj)
      for (int i = 0; i < nx; ++i) {
        const double x[3] = {(i + 0.5) * a + j(rng), (jj + 0.5) * a + j(rng), (k + 0.5) * a + j(rng)};
        f(x);
      }
}

TEST_CASE("Lacey: segregated gives ~0, random mixture gives ~1", "[unit][analysis][lacey]")
{
  const double                a = 1e-3, d = a; // grain spacing = diameter
  const int                   nx = 60, ny = 40, nz = 16;
  const double                lo[3] = {0, 0, 0}, hi[3] = {nx * a, ny * a, nz * a};
  std::mt19937_64             rng(42);
  LaceyBins                   seg(lo, hi, 2 * d, false), mix(lo, hi, 2 * d, false), cut(lo, hi, 2 * d, false);
  std::bernoulli_distribution coin(0.5);
  // segregated: tracer in the left half (interface on a cell face); also a tilted interface
  lattice(nx, ny, nz, a, rng, [&](const double *x) {
    seg.add(x, x[0] < 0.5 * nx * a);
    mix.add(x, coin(rng));
    cut.add(x, x[0] + 0.37 * x[1] < 0.5 * nx * a);
  });
  const LaceyResult s = seg.compute(4), m = mix.compute(4), c = cut.compute(4);
  REQUIRE(s.valid);
  REQUIRE(m.valid);
  INFO("segregated M = " << s.M << ", tilted interface M = " << c.M << ", random M = " << m.M << ", n = " << m.n_mean << ", cells = " << m.cells);
  // a segregated bed has sigma^2 = sigma_0^2 N/(N-1): M = -1/((N-1)(1-1/n)) ~ -1e-3
  CHECK(std::fabs(s.M) < 0.02);
  CHECK(s.M == Approx(-1.0 / ((s.cells - 1) * (1 - 1 / s.n_mean))).epsilon(1e-9));
  // an interface cutting cells leaves mixed cells only along it (1 of 30 columns)
  CHECK(c.M < 0.1);
  CHECK(std::fabs(m.M - 1.0) < 0.05);
}

TEST_CASE("Lacey: two_d bins ignore z; points outside clamp", "[unit][analysis][lacey]")
{
  const double lo[3] = {0, 0, 0}, hi[3] = {2e-3, 2e-3, 0};
  LaceyBins    b(lo, hi, 1e-3, true);
  CHECK(b.cell_count() == 4);
  const double p[3] = {0.5e-3, 1.5e-3, 7.0}, q[3] = {-1.0, 5.0, -3.0};
  CHECK(b.index(p) == 2);
  CHECK(b.index(q) == 2);
}

TEST_CASE("Lacey by volume: hand-computed two-cell case with a size ratio of 2", "[unit][analysis][lacey]")
{
  // species 0 (tracer) of volume 1, species 1 of volume 8 (twice the diameter).
  // cell A: 3 tracers + 1 other: V = 11, V_t = 3; cell B: 1 tracer + 2 others: V = 17, V_t = 1.
  // phi_m = 4/28 = 1/7; sigma^2 = (11 (3/11 - 1/7)^2 + 17 (1/17 - 1/7)^2)/28 = 100/9163;
  // sigma_0^2 = 6/49; v_t = 1, v_o = 8, V = 14: sigma_r^2 = 6/49 (8/7 + 6/7)/14 = 6/343;
  // M = (6/49 - 100/9163)/(6/49 - 6/343) = 3577/3366
  const double lo[3] = {0, 0, 0}, hi[3] = {2e-3, 1e-3, 1e-3};
  LaceyBins    bins(lo, hi, 1e-3, false, {1.0, 8.0});
  REQUIRE(bins.by_volume());
  const double a[3] = {0.5e-3, 0.5e-3, 0.5e-3}, b[3] = {1.5e-3, 0.5e-3, 0.5e-3};
  for (int k = 0; k < 3; ++k) bins.add(a, true, 0);
  bins.add(a, false, 1);
  bins.add(b, true, 0);
  bins.add(b, false, 1), bins.add(b, false, 1);
  const LaceyResult r = bins.compute(1);
  REQUIRE(r.valid);
  CHECK(r.phi_m == Approx(1.0 / 7.0).epsilon(1e-14));
  CHECK(r.sigma2 == Approx(100.0 / 9163.0).epsilon(1e-13));
  CHECK(r.sigma0_2 == Approx(6.0 / 49.0).epsilon(1e-14));
  CHECK(r.sigmar_2 == Approx(6.0 / 343.0).epsilon(1e-13));
  CHECK(r.M == Approx(3577.0 / 3366.0).epsilon(1e-13));
  // equal volumes: the count form, unchanged
  LaceyBins eq(lo, hi, 1e-3, false, {2.0, 2.0});
  CHECK_FALSE(eq.by_volume());
}

namespace {
// Cells of 8 mm filled to a solid volume of about 100 small grains (d = 1 mm; the large ones
// have d = 2 mm, 8 times the volume) with grains at random points of the cell; `kind` of each
// grain from pick(cell column). Returns M by volume and by count over the same grains.
template <class Pick> std::pair<double, double> sized_bed(Pick pick, std::mt19937_64 &rng)
{
  const double                           cell = 8e-3, vs = 1.0, vl = 8.0;
  const int                              nx = 12, ny = 12;
  const double                           lo[3] = {0, 0, 0}, hi[3] = {nx * cell, ny * cell, cell};
  LaceyBins                              vol(lo, hi, cell, false, {M_PI / 6 * 1e-9, M_PI / 6 * 8e-9}), cnt(lo, hi, cell, false);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (double filled = 0; filled < 100.0 * vs;) {
        const bool   large = pick(i, u(rng));
        const double x[3]  = {(i + u(rng)) * cell, (j + u(rng)) * cell, u(rng) * cell};
        vol.add(x, !large, large ? 1 : 0);
        cnt.add(x, !large);
        filled += large ? vl : vs;
      }
  return {vol.compute(1).M, cnt.compute(1).M};
}
} // namespace

TEST_CASE("Lacey by volume: about 0 segregated and about 1 random, whatever the size ratio", "[unit][analysis][lacey]")
{
  std::mt19937_64 rng(11);
  // segregated: small grains in the left half of the columns, large in the right
  const auto seg = sized_bed([](int i, double) { return i >= 6; }, rng);
  // random: each grain large with probability 0.3 (by number), so 77 % of the solid by volume
  const auto mix = sized_bed([](int, double r) { return r < 0.3; }, rng);
  std::printf("2:1 sizes, segregated: M by volume %.4f, by count %.4f; random: by volume %.4f, by count %.4f\n", seg.first, seg.second, mix.first, mix.second);
  CHECK(seg.first == Approx(0.0).margin(1e-12)); // pure cells: exactly 0
  CHECK(seg.second < -0.5);                      // the count form leaves [0, 1] (cells hold 8x fewer large grains)
  // random: 144 cells, the estimate's own spread is ~ sqrt(2/143) = 0.12 of sigma^2 for a
  // random bed; 0.25 is two of those
  CHECK(mix.first == Approx(1.0).margin(0.25));
}
