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
  for (int k = 0; k < 3; ++k)
    bins.add(p, true), bins.add(q, true);
  CHECK_FALSE(bins.compute(1).valid);
  CHECK(std::isnan(bins.compute(1).M));
  bins.clear();
  for (int k = 0; k < 3; ++k)
    bins.add(p, k == 0);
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
