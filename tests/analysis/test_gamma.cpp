#include "tumbler/analysis/gamma_vortex.hpp"
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

using namespace tumbler::analysis;

// A field u(x, y) sampled at the cell centres of an n x n grid of side h centred on 0.
static VectorField2D sample(int n, double h, const std::function<void(double, double, double *, double *)> &f)
{
  Grid2D g;
  g.nx = g.ny = n;
  g.h         = h;
  g.x0 = g.y0 = -0.5 * n * h;
  VectorField2D out;
  out.resize(g);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const long long c = (long long)j * n + i;
      f(g.xc(i), g.yc(j), &out.u[c], &out.v[c]);
      out.valid[c] = 1;
    }
  return out;
}

static double at_centre(const VectorField2D &f, const std::vector<double> &g)
{
  const int n = f.grid.nx;
  return g[(long long)(n / 2) * n + n / 2];
}

TEST_CASE("Gamma2: solid-body rotation gives 1, pure shear the lattice value (-> 2/pi on a disc)", "[unit][analysis][gamma]")
{
  const double  h = 1e-3, Om = 3.0;
  VectorField2D solid = sample(21, h, [&](double x, double y, double *u, double *v) { *u = -Om * y + 0.2, *v = Om * x - 0.1; });
  for (int k : {1, 2, 3}) {
    GammaFields g = gamma_criteria(solid, k, Neighbourhood::square);
    CHECK(at_centre(solid, g.gamma2) == Approx(1.0).epsilon(1e-12));
  }
  GammaFields gcw = gamma_criteria(sample(21, h, [&](double x, double y, double *u, double *v) { *u = Om * y, *v = -Om * x; }), 2, Neighbourhood::square);
  CHECK(gcw.gamma2[10 * 21 + 10] == Approx(-1.0).epsilon(1e-12));
  CHECK(gcw.gamma1[10 * 21 + 10] == Approx(-1.0).epsilon(1e-12));

  // Pure shear u = (gamma y, 0): each term is -|dy|/|PM|, so Gamma2 = -mean(|sin theta|).
  VectorField2D shear = sample(61, h, [&](double x, double y, double *u, double *v) { *u = 5.0 * y + 0.3, *v = 0.0; });
  for (int k : {1, 2, 4}) {
    double s = 0;
    int    n = 0;
    for (int dj = -k; dj <= k; ++dj)
      for (int di = -k; di <= k; ++di)
        if (di || dj) s += std::abs(dj) / std::hypot(di, dj), ++n;
    GammaFields g = gamma_criteria(shear, k, Neighbourhood::square);
    INFO("square k = " << k << ": Gamma2 = " << at_centre(shear, g.gamma2));
    CHECK(at_centre(shear, g.gamma2) == Approx(-s / n).epsilon(1e-12));
    CHECK(gamma2_pure_shear(k, Neighbourhood::square) == Approx(s / n).epsilon(1e-12));
    CHECK(std::fabs(at_centre(shear, g.gamma2) + 2 / M_PI) < 0.035);
  }
  GammaFields gd = gamma_criteria(shear, 25, Neighbourhood::disc);
  INFO("disc k = 25: Gamma2 = " << at_centre(shear, gd.gamma2));
  CHECK(at_centre(shear, gd.gamma2) == Approx(-2.0 / M_PI).margin(0.005));
  CHECK(-at_centre(shear, gd.gamma2) == Approx(gamma2_pure_shear(25, Neighbourhood::disc)).epsilon(1e-12));
  CHECK(gamma2_pure_shear(2, Neighbourhood::square) < 2 / M_PI); // the default neighbourhood
  CHECK(gamma2_pure_shear(4, Neighbourhood::square) > 2 / M_PI);
}

// Equivalent radius sqrt(A / pi) of the detected core against the analytic core radius.
static void check_core(const char *name, double a_exact, const std::function<double(double)> &utheta, int k)
{
  const double        h  = 1e-3;
  VectorField2D       f  = sample(101, h, [&](double x, double y, double *u, double *v) {
    const double r = std::hypot(x, y), ut = r > 0 ? utheta(r) : 0.0;
    *u = r > 0 ? -ut * y / r : 0.0, *v = r > 0 ? ut * x / r : 0.0;
  });
  GammaFields         g  = gamma_criteria(f, k, Neighbourhood::square);
  std::vector<Vortex> vs = find_vortices(f.grid, g, 4 * h * h, 2e-3, 1);
  REQUIRE(vs.size() == 1);
  const double req = std::sqrt(vs[0].area / M_PI);
  INFO(name << " k = " << k << ": core area " << vs[0].area << " m^2 (analytic " << M_PI * a_exact * a_exact << "), radius " << req << " vs " << a_exact
            << ", centre (" << vs[0].x << ", " << vs[0].y << ")");
  CHECK(std::fabs(req - a_exact) < h);
  CHECK(vs[0].sense == 1);
  CHECK(std::fabs(vs[0].x) <= 0.5 * h + 1e-15);
  CHECK(std::fabs(vs[0].y) <= 0.5 * h + 1e-15);
  CHECK(vs[0].field == 1);
  CHECK(vs[0].area_over_grain == Approx(vs[0].area / (M_PI * 1e-6)));
  CHECK(vs[0].gamma1_peak > 0.95);
}

TEST_CASE("Gamma2 cores of Rankine and Lamb-Oseen vortices match the analytic radius", "[verification][analysis][gamma]")
{
  // Gamma2 > 2/pi where rotation beats strain: for u_theta(r) that is du_theta/dr > 0, i.e.
  // inside the radius of peak velocity: a for Rankine, 1.12091 r_c for Lamb-Oseen.
  const double a = 12.3e-3;
  for (int k : {1, 2})
    check_core(
        "Rankine", a, [&](double r) { return r < a ? 2.0 * r / a : 2.0 * a / r; }, k);
  const double rc = 10.7e-3, rmax = 1.1209064 * rc;
  for (int k : {1, 2})
    check_core(
        "Lamb-Oseen", rmax, [&](double r) { return 0.05 / (2 * M_PI * r) * (1 - std::exp(-r * r / (rc * rc))); }, k);
}

TEST_CASE("Gamma2: two separated vortices of opposite sense", "[unit][analysis][gamma]")
{
  const double rc = 6e-3, x1 = -20e-3, x2 = 22e-3;
  auto         lo = [&](double x, double y, double G, double *u, double *v) {
    const double r2 = x * x + y * y;
    if (r2 == 0) return;
    const double f = G / (2 * M_PI * r2) * (1 - std::exp(-r2 / (rc * rc)));
    *u += -f * y, *v += f * x;
  };
  VectorField2D       f  = sample(101, 1e-3, [&](double x, double y, double *u, double *v) {
    *u = *v = 0;
    lo(x - x1, y, 0.02, u, v);
    lo(x - x2, y - 3e-3, -0.03, u, v);
  });
  GammaFields         g  = gamma_criteria(f, 2, Neighbourhood::square);
  std::vector<Vortex> vs = find_vortices(f.grid, g, 4e-6, 2e-3, -1);
  REQUIRE(vs.size() == 2);
  // sorted by area; find each by position
  const Vortex &L = vs[0].x < vs[1].x ? vs[0] : vs[1], &R = vs[0].x < vs[1].x ? vs[1] : vs[0];
  CHECK(L.sense == 1);
  CHECK(R.sense == -1);
  CHECK(L.x == Approx(x1).margin(1e-3));
  CHECK(R.x == Approx(x2).margin(1e-3));
  CHECK(R.y == Approx(3e-3).margin(1e-3));
  // min_area above both drops them
  CHECK(find_vortices(f.grid, g, 1.0, 2e-3, -1).empty());
}

TEST_CASE("Gamma: cells without data are skipped, sparse neighbourhoods undefined", "[unit][analysis][gamma]")
{
  VectorField2D f = sample(11, 1e-3, [&](double x, double y, double *u, double *v) { *u = -y, *v = x; });
  for (int j = 0; j < 11; ++j)
    for (int i = 0; i < 11; ++i)
      if (i > 5) f.valid[j * 11 + i] = 0, f.u[j * 11 + i] = NAN;
  GammaFields g = gamma_criteria(f, 1, Neighbourhood::square);
  CHECK(std::isnan(g.gamma2[5 * 11 + 7]));    // no data
  CHECK(std::isfinite(g.gamma2[5 * 11 + 5])); // 5 of 8 neighbours
  CHECK(g.gamma2[5 * 11 + 4] == Approx(1.0)); // full neighbourhood
  CHECK(std::isnan(g.gamma2[0 * 11 + 5]));    // corner of the data: 3 of 8
}
