/// @file
/// @brief `cdt`: constant directional torque rolling resistance (Zhou et al. 1999; model A
/// of Ai et al. 2011).
///
/// M_r = -mu_r R* F_n w_roll/|w_roll| on grain i, with w_roll the part of w_i - w_j normal
/// to the contact normal (twisting excluded). The torque is capped so that within one step
/// it cannot reverse the relative rolling of the pair (I* |w_roll| / dt, with
/// I* = I_i I_j/(I_i + I_j)), which removes the sign chatter of the plain model at rest.
#pragma once
#include "tumbler/dem/vec3.hpp"

namespace tumbler::dem {

struct RollingCdt {
  static Vec3 torque(double mu_r, double r_star, double fn, Vec3 n, Vec3 w_rel, double i_star, double dt)
  {
    const Vec3   w_roll = w_rel - dot(w_rel, n) * n;
    const double wr     = norm(w_roll);
    if (wr <= 0.0) return {};
    double       m   = mu_r * r_star * fn;
    const double cap = i_star * wr / dt;
    if (m > cap) m = cap;
    return (-m / wr) * w_roll;
  }
};

} // namespace tumbler::dem
