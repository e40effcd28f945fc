#include "tumbler/dem/contact_normal_hertz.hpp"

#include <cmath>

namespace tumbler::dem {

// Dimensionless impact X'' = -max(0, X^{3/2} + alpha X^{1/4} X'), X(0) = 0, X'(0) = 1,
// integrated by RK4 until X returns to 0; e = -X'(end). The X^{1/4} term is not smooth
// at X = 0, so the first and last stretch of the impact use a finer step.
double hertz_restitution_of_alpha(double alpha)
{
  auto acc = [alpha](double x, double v) {
    if (x <= 0.0) return 0.0;
    const double s = std::sqrt(x);
    const double f = x * s + alpha * std::sqrt(s) * v;
    return f > 0.0 ? -f : 0.0;
  };
  double x = 0.0, v = 1.0;
  for (long step = 0; step < 50000000; ++step) {
    const double h   = (x < 1e-3) ? 1e-6 : 1e-4;
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (step > 0 && xn <= 0.0) return -vn;
    if (vn <= 0.0 && acc(xn, vn) == 0.0) return -vn; // force vanished: leaves at constant speed
    x = xn;
    v = vn;
  }
  return -v;
}

double hertz_alpha_of_restitution(double e)
{
  if (e >= 1.0) return 0.0;
  // e(alpha) decreases monotonically from 1 at alpha = 0; bracket, then bisect.
  double lo = 0.0, hi = 0.5;
  while (hertz_restitution_of_alpha(hi) > e) hi *= 2.0;
  for (int it = 0; it < 60 && hi - lo > 1e-10; ++it) {
    const double mid                                = 0.5 * (lo + hi);
    (hertz_restitution_of_alpha(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double hertz_restitution_discrete(double alpha, double k, double m_star, double v, double dt)
{
  const int    phases = 8;
  double       sum    = 0;
  const double eta    = alpha * std::sqrt(m_star * k);
  for (int ph = 0; ph < phases; ++ph) {
    // delta = overlap, u = d(delta)/dt (> 0 approaching). As in the solver, the last force
    // evaluation before the impact found no contact; the drift of the next step brings the
    // overlap to (ph + 0.5)/phases of v dt.
    double delta = ((ph + 0.5) / phases - 1.0) * v * dt, u = v;
    auto   acc = [&](double d, double ud) { return d > 0 ? -HertzNormal::force(d, -ud, k, eta) / m_star : 0.0; };
    double a   = 0.0;
    for (int n = 0; n < 1000000 && (n == 0 || delta > 0); ++n) {
      const double uh = u + 0.5 * dt * a;
      delta += dt * uh;
      a = acc(delta, uh);
      u = uh + 0.5 * dt * a;
    }
    sum += -u / v;
  }
  return sum / phases;
}

double hertz_alpha_discrete(double e, double k, double m_star, double v, double dt)
{
  // e_discrete(alpha) falls as alpha grows; bracket then bisect
  double lo = 0.0, hi = 0.5;
  if (hertz_restitution_discrete(lo, k, m_star, v, dt) < e) return -1.0;
  while (hertz_restitution_discrete(hi, k, m_star, v, dt) > e) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e3) return -1.0;
  }
  for (int it = 0; it < 60 && hi - lo > 1e-10 * hi; ++it) {
    const double mid                                                  = 0.5 * (lo + hi);
    (hertz_restitution_discrete(mid, k, m_star, v, dt) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

} // namespace tumbler::dem
