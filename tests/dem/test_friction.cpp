// Sliding friction and rolling resistance of a grain resting on the end cap z = 0 under
// gravity g along -z (drum at rest), against the rigid-body answers.
//
// Geometry used by the model: the grain rests with overlap delta_eq (k delta^{3/2} = m g),
// its contact point sits la = r - delta/2 below the centre (the lever arm of the tangential
// force and the radius of the no-slip condition v = la w), and the cap's Hertz radius is
// R* = r (flat wall). la/r - 1 ~ -5e-4 here, so the la-vs-r difference is far below the
// tolerances; the formulas below use la anyway.
#include "dem_test_util.hpp"

#include <cstdio>

using namespace demtest;

namespace {

struct RestingGrain {
  Species  sp{2500.0, 2e-3, 0};
  Material m;
  double   g = 9.81, r = 1e-3, mass = 0, delta = 0, la = 0, inertia = 0;
  RestingGrain(double mu_s, double mu_r)
  {
    m.young       = 5e6;
    m.poisson     = 0.3;
    m.restitution = 0.5;
    m.friction    = mu_s;
    m.rolling     = mu_r;
    mass          = sphere_mass(sp.density, r);
    delta         = static_overlap(m, r, mass * g);
    la            = r - delta / 2;
    inertia       = 0.4 * mass * r * r;
  }
  // Resting contact: linearised normal stiffness 1.5 k delta^{1/2} gives a period of
  // ~1.6 ms for this grain; dt = 1e-5 s resolves it with ~160 steps.
  DemParams params(RollingModel rolling) const
  {
    DemParams p  = make_params({sp}, m, 1e-5, rolling);
    p.gravity[2] = -g;
    return p;
  }
  Grain grain(double v0, double w0) const
  {
    Grain q;
    q.x[0] = -0.01;
    q.x[2] = r - delta; // static equilibrium: no normal bounce at the start
    q.v[0] = v0;
    q.w[1] = w0; // w along +y rolls the grain along +x on a floor below it
    return q;
  }
};

} // namespace

TEST_CASE("a sliding grain on the end cap stops slipping where Coulomb friction says", "[verification][dem]")
{
  // m dv/dt = -mu m g, I dw/dt = +la mu m g while the contact point slips; slipping ends
  // when v = la w, i.e. (with I = 2/5 m r^2, la = r) at t* = 2 v0 / (7 mu g), having slid
  // s = v0 t* - mu g t*^2/2 = 12 v0^2 / (49 mu g); then it rolls at v0 / (1 + I/(m la^2))
  // = (5/7) v0 for ever (no rolling resistance): angular momentum about the contact point
  // is conserved exactly (friction acts there; gravity and the normal force are collinear
  // through it), so that speed does not depend on how the tangential spring ends the slip.
  const double       mu = 0.3, v0 = 0.1;
  const RestingGrain rg(mu, 0.0);
  const auto         drum = make_drum(0.05, 0.05, 0.0);
  Scene              s(PETSC_COMM_WORLD, rg.params(RollingModel::none), drum, {rg.grain(v0, 0.0)});
  const double       beta   = rg.inertia / (rg.mass * rg.la * rg.la); // 2/5 (r/la)^2
  const double       t_star = v0 * beta / ((1 + beta) * mu * rg.g);   // 2 v0/(7 mu g) for beta = 2/5
  const double       s_star = v0 * t_star - 0.5 * mu * rg.g * t_star * t_star;
  const double       v_roll = v0 / (1 + beta);
  double             t_stop = -1, s_stop = 0;
  const double       x0 = -0.01;
  while (s.time() < 0.05) {
    s.step(0.0);
    const auto  &t    = s.table();
    const int    i    = s.row(0);
    const double slip = t.v[3 * i] - rg.la * t.w[3 * i + 1];
    if (t_stop < 0 && slip <= 0.0) {
      t_stop = s.time();
      s_stop = t.x[3 * i] - x0;
    }
  }
  const auto &t = s.table();
  const int   i = s.row(0);
  std::printf("sliding: slip ends at t = %.5e s (analytic %.5e), after %.5e m (analytic %.5e); rolling speed %.6e m/s (analytic %.6e), v/(la w) = %.6f\n",
              t_stop, t_star, s_stop, s_star, t.v[3 * i], v_roll, t.v[3 * i] / (rg.la * t.w[3 * i + 1]));
  REQUIRE(t_stop > 0);
  // Sliding distance and time within 2 %: the step (dt = 1e-5 s against t* ~ 9.7 ms) moves
  // the crossing by at most one step, 0.1 % of t*; the tangential spring at the end of the
  // slip holds a stretch mu m g / k_t ~ 2e-7 m (2e-4 of s*); the normal force stays m g to
  // ~1e-4 (the grain starts at the static overlap with no normal speed).
  CHECK(std::abs(s_stop / s_star - 1) < 0.02);
  CHECK(std::abs(t_stop / t_star - 1) < 0.02);
  // Rolling speed (5/7 v0) within 1 % after the spring's transient has decayed (e = 0.5
  // damps it within a few periods of ~2 ms; 40 ms remain): exact by the momentum argument.
  CHECK(std::abs(t.v[3 * i] / v_roll - 1) < 0.01);
  CHECK(std::abs(t.v[3 * i] / (rg.la * t.w[3 * i + 1]) - 1) < 1e-3); // rolling, not slipping
}

TEST_CASE("a grain rolling on the end cap stops in the time the CDT rolling torque gives", "[verification][dem]")
{
  // CDT torque M_r = mu_r R* F_n against the rolling, R* = r on the flat cap, F_n = m g.
  // Rolling without slip (v = la w), friction F at the contact point:
  //   m dv/dt = F,  I dw/dt = -la F - mu_r r m g  =>  (I + m la^2) dv/dt / la = -mu_r r m g,
  // so the rolling speed falls linearly at a = mu_r g r la / (I/m + la^2) = (5/7) mu_r g
  // and the grain stops at T = v0 / a = 7 v0 / (5 mu_r g). The friction needed, m a =
  // (5/7) mu_r m g = 0.036 m g, is well inside mu_s m g = 0.3 m g: no slip.
  const double       mu_r = 0.05, v0 = 0.02;
  const RestingGrain rg(0.3, mu_r);
  const auto         drum = make_drum(0.05, 0.05, 0.0);
  Scene              s(PETSC_COMM_WORLD, rg.params(RollingModel::cdt), drum, {rg.grain(v0, v0 / rg.la)});
  const double       a      = mu_r * rg.g * rg.r * rg.la / (rg.inertia / rg.mass + rg.la * rg.la);
  const double       T      = v0 / a;
  double             t_stop = -1, t_half = -1, v_max_after = 0;
  while (s.time() < 1.5 * T) {
    s.step(0.0);
    const auto  &t = s.table();
    const double v = t.v[0];
    if (t_half < 0 && v <= 0.5 * v0) t_half = s.time();
    if (t_stop < 0 && v <= 0.01 * v0) t_stop = s.time();
    if (s.time() > 1.2 * T) v_max_after = std::max(v_max_after, std::abs(v));
  }
  const auto &t = s.table();
  std::printf(
      "rolling resistance: v = v0/2 at %.5e s (analytic %.5e), v = v0/100 at %.5e s (analytic %.5e); after 1.2 T max |v| = %.3e m/s, w = (%.3e %.3e %.3e)\n",
      t_half, 0.5 * T, t_stop, 0.99 * T, v_max_after, t.w[0], t.w[1], t.w[2]);
  REQUIRE(t_stop > 0);
  REQUIRE(t_half > 0);
  // Stop time within 5 % (the brief's): the step is 1e-5 s against T ~ 57 ms, and the
  // start-up transient (the spring has to take up the friction m a, ~0.1 ms) shifts the
  // line by < 1e-3 T. A wrong R* (e.g. the pair value r/2) or a torque not reaching the
  // translation would change T by a factor of 2 or 7/5.
  CHECK(std::abs(t_stop / (0.99 * T) - 1) < 0.05);
  CHECK(std::abs(t_half / (0.5 * T) - 1) < 0.05);
  // And it stays stopped: the per-step cap of the CDT torque removes the chatter.
  CHECK(v_max_after < 1e-3 * v0);
}
