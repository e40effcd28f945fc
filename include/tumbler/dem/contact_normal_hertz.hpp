/// @file
/// @brief Hertz normal contact with Tsuji-form viscous damping calibrated to return e exactly.
///
/// F_n = k delta^{3/2} - eta delta^{1/4} v_n, k = (4/3) E* sqrt(R*), eta = alpha(e) sqrt(m* k),
/// clamped at F_n >= 0 (no attraction at the end of the impact). With this damping the
/// dimensionless impact X'' = -X^{3/2} - alpha X^{1/4} X' (X' (0) = 1) has no velocity or
/// mass scale left (Tsuji, Tanaka & Ishida 1992), so the restitution coefficient is a
/// function of alpha alone. Unlike the closed forms used in many codes (which are exact
/// only for a linear spring), alpha(e) is found here by integrating that ODE and solving
/// e(alpha) = e, so a normal impact returns the requested e at any speed once the step
/// resolves the collision (within 1 % from ~100 steps per collision, tested). At coarse
/// steps the integrator shifts e (the damping term is not smooth at contact onset):
/// hertz_restitution_discrete() says by how much, and summary.json reports it for a run.
#pragma once
#include <cmath>

namespace tumbler::dem {

struct HertzNormal {
  /// Stiffness prefactor k = 4/3 E* sqrt(R*) [N m^-3/2].
  static double stiffness(double e_star, double r_star) { return 4.0 / 3.0 * e_star * std::sqrt(r_star); }
  /// Normal force magnitude (>= 0) for overlap delta > 0 and normal approach speed vn (< 0 approaching).
  static double force(double delta, double vn, double k, double alpha_sqrt_mk)
  {
    const double s = std::sqrt(delta);
    return force(delta, s, std::sqrt(s), vn, k, alpha_sqrt_mk);
  }
  /// The same with the powers s = delta^{1/2} and q = delta^{1/4} given (the contact law has
  /// them for the tangential spring too). The one place the normal law is written.
  static double force(double delta, double s, double q, double vn, double k, double alpha_sqrt_mk)
  {
    const double fn = k * delta * s - alpha_sqrt_mk * q * vn;
    return fn > 0.0 ? fn : 0.0;
  }
};

/// Restitution coefficient returned by Hertz + Tsuji damping with damping ratio alpha
/// (integrates the dimensionless impact; with the no-attraction clamp).
double hertz_restitution_of_alpha(double alpha);

/// Damping ratio alpha that makes Hertz + Tsuji damping return @p e (0 < e <= 1), to 1e-10.
double hertz_alpha_of_restitution(double e);

/// Restitution coefficient that the solver's velocity Verlet returns for a head-on impact
/// at speed @p v with step @p dt (pair constants k = 4/3 E* sqrt(R*), reduced mass m*),
/// averaged over where within a step the contact begins. Coarse steps lose accuracy
/// (the damping term is not smooth at contact onset): this says how much at a run's dt.
double hertz_restitution_discrete(double alpha, double k, double m_star, double v, double dt);

/// Damping ratio that makes the solver's integrator return @p e at impact speed @p v and step
/// @p dt for the pair (k, m*) (the `discrete` calibration); -1 when no alpha in [0, 1e3] does.
double hertz_alpha_discrete(double e, double k, double m_star, double v, double dt);

} // namespace tumbler::dem
