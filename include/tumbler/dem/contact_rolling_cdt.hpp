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

#include <cmath>

namespace tumbler::dem {

struct RollingCdt {
  static Vec3 torque(double mu_r, double r_star, double fn, Vec3 n, Vec3 w_rel, double i_star, double dt)
  {
    Vec3 m;
    torque(mu_r, r_star, fn, n.x, n.y, n.z, w_rel.x, w_rel.y, w_rel.z, i_star, dt, m.x, m.y, m.z);
    return m;
  }
  /// The law in scalars (the one place it is written; see MindlinTangential::force): the torque
  /// m on grain i for the relative spin u = w_i - w_j.
  [[gnu::always_inline]] static inline void torque(double mu_r, double r_star, double fn, double nx, double ny, double nz, double ux, double uy, double uz,
                                                   double i_star, double dt, double &mx, double &my, double &mz)
  {
    const double un = ux * nx + uy * ny + uz * nz;
    const double qx = ux - un * nx, qy = uy - un * ny, qz = uz - un * nz; // the rolling part of u
    const double wr    = std::sqrt(qx * qx + qy * qy + qz * qz);
    const bool   rolls = wr > 0.0;
    double       m     = mu_r * r_star * fn;
    const double cap   = i_star * wr / dt;
    m                  = m > cap ? cap : m;
    const double g     = -m / (rolls ? wr : 1.0);
    mx = rolls ? g * qx : 0.0, my = rolls ? g * qy : 0.0, mz = rolls ? g * qz : 0.0;
  }
};

} // namespace tumbler::dem
