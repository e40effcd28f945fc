/// @file
/// @brief Contact geometry of a grain against the drum: the curved wall and both end caps.
///
/// All three walls move with the drum, u_w = omega x r at the contact point (end caps that
/// did not rotate would change the flow; Lethe's drum needed rotating end walls to match
/// experiments). The curved wall is concave: its curvature enters the Hertz radius,
/// 1/R* = 1/r - 1/R. The caps are flat: R* = r.
#pragma once
#include "tumbler/config/drum.hpp"
#include "tumbler/dem/vec3.hpp"

#include <cmath>

namespace tumbler::dem {

enum Wall { wall_cylinder = 0, wall_cap_low = 1, wall_cap_high = 2, n_walls = 3 };

struct WallTouch {
  Vec3   n;      ///< unit normal from the wall to the grain centre
  double delta;  ///< overlap [m]
  Vec3   point;  ///< contact point on the wall [m]
  double r_star; ///< Hertz radius [m]
};

/// Hertz radius of a grain of radius @p r against wall @p k (the curved wall is concave).
inline double wall_hertz_radius(const DrumGeometry &drum, int k, double r) { return k == wall_cylinder ? r * drum.radius / (drum.radius - r) : r; }

/// Fills @p t and returns true when the grain (centre x, radius r) overlaps wall @p k.
inline bool wall_touch(const DrumGeometry &drum, int k, Vec3 x, double r, WallTouch *t)
{
  if (k == wall_cylinder) {
    const double dx = x.x - drum.cx, dy = x.y - drum.cy;
    const double rho2 = dx * dx + dy * dy, lim = drum.radius - r;
    if (rho2 <= lim * lim || rho2 == 0.0) return false;
    const double rho = std::sqrt(rho2);
    t->delta         = rho + r - drum.radius;
    t->n             = {-dx / rho, -dy / rho, 0.0};
    t->point         = {drum.cx + dx / rho * drum.radius, drum.cy + dy / rho * drum.radius, x.z};
    t->r_star        = wall_hertz_radius(drum, k, r);
    return true;
  }
  if (k == wall_cap_low) {
    if (x.z >= r) return false;
    t->delta  = r - x.z;
    t->n      = {0.0, 0.0, 1.0};
    t->point  = {x.x, x.y, 0.0};
    t->r_star = wall_hertz_radius(drum, k, r);
    return true;
  }
  if (x.z <= drum.length - r) return false;
  t->delta  = x.z + r - drum.length;
  t->n      = {0.0, 0.0, -1.0};
  t->point  = {x.x, x.y, drum.length};
  t->r_star = r;
  return true;
}

} // namespace tumbler::dem
