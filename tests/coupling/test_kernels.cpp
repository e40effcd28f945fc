// Deposition and interpolation kernels: weights sum to one, stay on the grid, move the
// grain's volume centroid nowhere (divided, trilinear), and trilinear interpolation is exact
// for linear fields.
#include <catch2/catch.hpp>

#include "tumbler/coupling/deposition_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace tumbler::coupling;

static CellGrid grid()
{
  CellGrid g;
  for (int d = 0; d < 3; ++d) {
    g.x0[d] = -0.02 + 0.001 * d;
    g.h[d]  = 0.004 + 0.0005 * d;
    g.n[d]  = 10 - d;
  }
  return g;
}

static double centre(const CellGrid &g, int d, PetscInt i) { return g.x0[d] + (i + 0.5) * g.h[d]; }

TEST_CASE("kernel weights sum to one and stay on the grid", "[unit]")
{
  const CellGrid                         g = grid();
  std::mt19937_64                        rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 2000; ++t) {
    double x[3];
    for (int d = 0; d < 3; ++d) x[d] = g.x0[d] + (1.2 * u(rng) - 0.1) * g.n[d] * g.h[d]; // some points beyond the grid
    for (int k = 0; k < 3; ++k) {
      Stencil s;
      stencil_voidfrac((VoidfracKernel)k, g, x, 0.001, &s);
      double sum = 0;
      for (int a = 0; a < s.count; ++a) {
        sum += s.w[a];
        for (int d = 0; d < 3; ++d) {
          REQUIRE(s.ijk[a][d] >= 0);
          REQUIRE(s.ijk[a][d] < g.n[d]);
        }
        REQUIRE(s.w[a] >= 0.0);
      }
      REQUIRE(sum == Approx(1.0).margin(1e-15));
    }
  }
}

TEST_CASE("trilinear interpolation is exact for a linear field inside the cell-centre box", "[unit]")
{
  const CellGrid g = grid();
  auto           f = [](const double *x) { return 3.0 + 2.0 * x[0] - 5.0 * x[1] + 7.0 * x[2]; };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 500; ++t) {
    double x[3];
    for (int d = 0; d < 3; ++d) x[d] = centre(g, d, 0) + u(rng) * (g.n[d] - 1) * g.h[d];
    Stencil s;
    stencil_trilinear(g, x, &s);
    double v = 0;
    for (int a = 0; a < s.count; ++a) {
      const double c[3] = {centre(g, 0, s.ijk[a][0]), centre(g, 1, s.ijk[a][1]), centre(g, 2, s.ijk[a][2])};
      v += s.w[a] * f(c);
    }
    REQUIRE(v == Approx(f(x)).epsilon(1e-12));
  }
}

TEST_CASE("divided kernel: 15 parts of the right volume whose centroid is the grain's centre", "[unit]")
{
  // a grid much finer than the grain: every part lands in the cell of its own centroid, so the
  // weighted mean of the cell centres is the grain centre to within half a cell
  CellGrid g;
  for (int d = 0; d < 3; ++d) {
    g.x0[d] = -1.0;
    g.h[d]  = 1e-4;
    g.n[d]  = 20000;
  }
  const double x[3] = {0.01234, -0.00321, 0.00777}, r = 0.01;
  Stencil      s;
  stencil_divided(g, x, r, &s);
  REQUIRE(s.count == 15);
  double m[3] = {0, 0, 0}, w = 0, r2 = 0;
  for (int a = 0; a < s.count; ++a) {
    w += s.w[a];
    for (int d = 0; d < 3; ++d) m[d] += s.w[a] * centre(g, d, s.ijk[a][d]);
    double q = 0;
    for (int d = 0; d < 3; ++d) q += std::pow(centre(g, d, s.ijk[a][d]) - x[d], 2);
    r2 += s.w[a] * q;
  }
  REQUIRE(w == Approx(1.0).margin(1e-15));
  for (int d = 0; d < 3; ++d) REQUIRE(m[d] == Approx(x[d]).margin(0.5e-4));
  // second moment: (7/8)(45/56)^2 r^2 = 0.565 r^2 (a solid sphere has 3/5 r^2; the division keeps most of it)
  REQUIRE(r2 == Approx(7.0 / 8.0 * std::pow(45.0 / 56.0, 2) * r * r).epsilon(0.02));
}

TEST_CASE("centre kernel: the cell that holds the point", "[unit]")
{
  const CellGrid g = grid();
  const double   x[3] = {centre(g, 0, 3) + 0.49 * g.h[0], centre(g, 1, 0) - 0.49 * g.h[1], centre(g, 2, 7)};
  Stencil        s;
  stencil_centre(g, x, &s);
  REQUIRE(s.count == 1);
  REQUIRE(s.ijk[0][0] == 3);
  REQUIRE(s.ijk[0][1] == 0);
  REQUIRE(s.ijk[0][2] == 7);
}

// The continuity equation's d(eps)/dt is the change of the deposited volume over one CFD step.
// For a grain moving at speed v it stays bounded as the step shrinks only if the kernel's weights
// are continuous in the grain's position: then sum_c |w_c(x + delta e) - w_c(x)| <= L delta with
// L = sum_d 2 |e_d| / h_d <= 2 sqrt(3) / h_min for the trilinear weights (each axis factor moves
// by at most delta / h_d on two cells). A kernel that moves a part of the grain to another cell
// at once changes the weights by 2 x that part (1/16 for divided, 1 for centre) however small
// the step: the rate then grows as 1 / delta. Measured over random positions and directions at
// delta = 1e-2 and 1e-5 h_min; continuous() must say which kind each kernel is.
TEST_CASE("only the trilinear kernel is continuous in the grain position: d(eps)/dt bounded as the step shrinks", "[unit]")
{
  const CellGrid g    = grid();
  const double   hmin = std::min(g.h[0], std::min(g.h[1], g.h[2]));
  const double   r    = 0.001;
  auto           dense = [&](VoidfracKernel k, const double x[3]) {
    std::vector<double> w((size_t)(g.n[0] * g.n[1] * g.n[2]), 0.0);
    Stencil             s;
    stencil_voidfrac(k, g, x, r, &s);
    for (int a = 0; a < s.count; ++a) w[(size_t)((s.ijk[a][2] * g.n[1] + s.ijk[a][1]) * g.n[0] + s.ijk[a][0])] += s.w[a];
    return w;
  };
  for (VoidfracKernel k : {VoidfracKernel::centre, VoidfracKernel::trilinear, VoidfracKernel::divided}) {
    double rate[2] = {0, 0}; // max over samples of hmin * sum_c |dw_c| / delta
    int    q       = 0;
    for (double step : {1e-2, 1e-5}) {
      std::mt19937_64                        rng(11);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      std::normal_distribution<double>       nd(0.0, 1.0);
      for (int t = 0; t < 20000; ++t) {
        double x[3], e[3], y[3], ne = 0;
        for (int d = 0; d < 3; ++d) {
          x[d] = g.x0[d] + (0.1 + 0.8 * u(rng)) * g.n[d] * g.h[d];
          e[d] = nd(rng);
          ne += e[d] * e[d];
        }
        for (int d = 0; d < 3; ++d) y[d] = x[d] + step * hmin * e[d] / std::sqrt(ne);
        const auto w0 = dense(k, x), w1 = dense(k, y);
        double     dw = 0;
        for (size_t c = 0; c < w0.size(); ++c) dw += std::fabs(w1[c] - w0[c]);
        rate[q] = std::max(rate[q], dw / step);
      }
      ++q;
    }
    INFO("kernel " << (int)k << ": max h_min sum|dw|/delta = " << rate[0] << " at delta = 1e-2 h_min, " << rate[1] << " at 1e-5 h_min");
    const double bound = 2.0 * std::sqrt(3.0) * (1.0 + 1e-6);
    if (continuous(k)) {
      CHECK(rate[0] <= bound);
      CHECK(rate[1] <= bound);
    } else {
      CHECK(rate[1] > 100.0 * bound);   // a jump: at least 2/16 / 1e-5
      CHECK(rate[1] > 100.0 * rate[0]); // growing as 1 / delta (the step 1000 times smaller)
    }
  }
  CHECK(continuous(VoidfracKernel::trilinear));
  CHECK_FALSE(continuous(VoidfracKernel::divided));
  CHECK_FALSE(continuous(VoidfracKernel::centre));
}
