// Contact kernels on their own (header-only, no swarm): the damping calibration alpha(e),
// checked against an independent fine integration of the dimensional impact, and the caps
// of the Mindlin and CDT models.
#include "dem_test_util.hpp"
#include "tumbler/dem/contact_kernel.hpp"

#include <cstdio>

using namespace demtest;
using tumbler::dem::HertzNormal;
using tumbler::dem::MindlinTangential;
using tumbler::dem::RollingCdt;
using tumbler::dem::Vec3;

namespace {

// Dimensional head-on impact of a grain (mass m, Hertz radius R*) at speed v, through
// HertzNormal::force with alpha, by RK4 at t_c/20000 (independent of the code's own
// dimensionless integration); returns the exit speed over v.
double fine_restitution(double alpha, double v, double m, double r_star, double e_star)
{
  const double k   = HertzNormal::stiffness(e_star, r_star);
  const double eta = alpha * std::sqrt(m * k);
  const double h   = tumbler::dem::hertz_collision_time(m, r_star, e_star, v) / 20000;
  auto         acc = [&](double d, double dd) { return d > 0 ? HertzNormal::force(d, -dd, k, eta) / m * -1.0 : 0.0; };
  double       d = 0, dd = v; // overlap and its rate (approach speed = -vn)
  for (long n = 0; n < 10000000; ++n) {
    const double k1 = dd, l1 = acc(d, dd);
    const double k2 = dd + 0.5 * h * l1, l2 = acc(d + 0.5 * h * k1, dd + 0.5 * h * l1);
    const double k3 = dd + 0.5 * h * l2, l3 = acc(d + 0.5 * h * k2, dd + 0.5 * h * l2);
    const double k4 = dd + h * l3, l4 = acc(d + h * k3, dd + h * l3);
    const double dn = d + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), ddn = dd + h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
    if (dn <= 0) return -ddn / v;
    d  = dn;
    dd = ddn;
  }
  return -1;
}

} // namespace

TEST_CASE("alpha(e) inverts e(alpha) and returns e in an independent integration", "[unit][dem]")
{
  CHECK(tumbler::dem::hertz_alpha_of_restitution(1.0) == 0.0);
  double prev = 1e300;
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
    const double a = tumbler::dem::hertz_alpha_of_restitution(e);
    CHECK(a < prev); // less damping for more restitution
    prev = a;
    // round trip through the code's own e(alpha): the bisection stops at 1e-10 in alpha
    CHECK(std::abs(tumbler::dem::hertz_restitution_of_alpha(a) - e) < 1e-8);
    // independent: dimensional RK4 at two speeds and two mass/radius sets. Measured: within
    // 4e-6 of e (the delta^{1/4} damping is not smooth at delta = 0, which limits the fine
    // integration); 1e-4 leaves room for that and still catches any mis-calibration (the
    // linear-spring formula for alpha(e) would be off by >= 5 % in e here).
    Material m;
    for (double v : {0.1, 1.0})
      for (double scale : {1.0, 8.0}) {
        const double mass = sphere_mass(2500.0, 1e-3 * scale), got = fine_restitution(a, v, mass, 1e-3 * scale, m.e_star());
        std::printf("alpha(%.2f) = %.8f: fine integration at v = %.1f, scale %g gives e = %.6f (rel err %+.1e)\n", e, a, v, scale, got, got / e - 1);
        CHECK(std::abs(got / e - 1) < 1e-4);
      }
  }
}

TEST_CASE("the Mindlin force is capped at mu_s F_n and the spring reset to carry it", "[unit][dem]")
{
  const double g_star = 5e5, r_star = 1e-3, m_star = 1e-5, alpha = 0.3, mu = 0.3, delta = 1e-6, fn = 1e-4, dt = 1e-5;
  const Vec3   n{0, 0, 1};
  double       xi[3] = {0, 0, 0};
  // fast slip: capped
  Vec3 ft = MindlinTangential::force(g_star, r_star, m_star, alpha, mu, delta, fn, n, {0.1, 0, 0}, dt, xi);
  CHECK(tumbler::dem::norm(ft) == Approx(mu * fn).epsilon(1e-12));
  CHECK(ft.x < 0); // opposes the slip
  // the reset spring alone gives back exactly the capped force, stretched along the slip (the
  // dashpot alone, etat v_t = 1.1e-3 N, exceeds the cap 3e-5 N here: a reset that counted it
  // would store a stretch against the slip, and the next step would push along it)
  const double kt   = 8 * g_star * std::sqrt(r_star * delta);
  const double etat = alpha * std::sqrt(m_star * kt);
  REQUIRE(etat * 0.1 > mu * fn);
  CHECK(-kt * xi[0] == Approx(ft.x).epsilon(1e-12));
  CHECK(xi[0] > 0);
  // the next step, with the overlap grown (k_t up), still opposes the slip and stays capped
  const Vec3 ft2 = MindlinTangential::force(g_star, r_star, m_star, alpha, mu, 4 * delta, 2 * fn, n, {0.1, 0, 0}, dt, xi);
  CHECK(ft2.x < 0);
  CHECK(tumbler::dem::norm(ft2) == Approx(mu * 2 * fn).epsilon(1e-12));
  // a stored stretch is rotated into the new tangent plane with its length kept
  double xs[3] = {1e-7, 0, 1e-7};
  MindlinTangential::force(g_star, r_star, m_star, alpha, 1e9, delta, fn, n, {0, 0, 0}, dt, xs);
  CHECK(xs[2] == 0.0);
  CHECK(xs[0] == Approx(std::sqrt(2.0) * 1e-7).epsilon(1e-12));
  // slow slip: elastic, below the cap
  double xz[3] = {0, 0, 0};
  ft           = MindlinTangential::force(g_star, r_star, m_star, 0.0, mu, delta, fn, n, {1e-6, 0, 0}, dt, xz);
  CHECK(ft.x == Approx(-kt * 1e-6 * dt).epsilon(1e-12));
}

TEST_CASE("the CDT torque opposes rolling, ignores twisting and cannot reverse it in a step", "[unit][dem]")
{
  const double mu_r = 0.05, r_star = 1e-3, fn = 1e-4, i_star = 4e-12, dt = 1e-5;
  const Vec3   n{0, 0, 1};
  // fast rolling: the full mu_r R* F_n against w_roll; the twist (w along n) is ignored
  Vec3 m = RollingCdt::torque(mu_r, r_star, fn, n, {0, 100, 5}, i_star, dt);
  CHECK(m.y == Approx(-mu_r * r_star * fn).epsilon(1e-12));
  CHECK(m.x == 0.0);
  CHECK(m.z == 0.0);
  // slow rolling: capped at I* w / dt so that one step brings it to rest, not beyond
  m = RollingCdt::torque(mu_r, r_star, fn, n, {1e-3, 0, 0}, i_star, dt);
  CHECK(m.x == Approx(-i_star * 1e-3 / dt).epsilon(1e-12));
  // pure twist: no torque
  m = RollingCdt::torque(mu_r, r_star, fn, n, {0, 0, 3}, i_star, dt);
  CHECK(tumbler::dem::norm(m) == 0.0);
}
