/// @file
/// @brief `none`: no rolling resistance.
#pragma once
#include "tumbler/dem/vec3.hpp"

namespace tumbler::dem {

struct RollingNone {
  static Vec3                               torque(double, double, double, Vec3, Vec3, double, double) { return {}; }
  [[gnu::always_inline]] static inline void torque(double, double, double, double, double, double, double, double, double, double, double, double &mx,
                                                   double &my, double &mz)
  {
    mx = my = mz = 0.0;
  }
};

} // namespace tumbler::dem
