/// @file
/// @brief The drum: geometry and wall motion shared by every module.
///
/// Axis along z, end caps at z = 0 and z = W, section centred at (cx, cy), inner radius R.
/// Counter-clockwise rotation seen from +z at angular speed omega (rad/s): the wall
/// velocity at x is omega * (-(y - cy), x - cx, 0), on the curved wall and on both end caps.
#pragma once
#include <petscsys.h>

namespace tumbler {

struct DrumGeometry {
  double radius = 0.075;     ///< inner radius R [m]
  double length = 0.030;     ///< axial length W [m]
  double rpm    = 5.0;       ///< rotation rate [rev/min]
  double cx = 0.0, cy = 0.0; ///< centre of the circular section [m]

  /// Angular speed [rad/s].
  double omega() const { return rpm * 2.0 * PETSC_PI / 60.0; }
  /// Wall velocity omega x r at (x, y) [m/s].
  void wall_velocity(double omega_now, double x, double y, double u[3]) const
  {
    u[0] = -omega_now * (y - cy);
    u[1] = omega_now * (x - cx);
    u[2] = 0.0;
  }
  double volume() const { return PETSC_PI * radius * radius * length; }
};

/// Reads -drum_radius, -drum_length, -drum_rpm (negative: clockwise) and -drum_center x,y
/// into @p drum (its values are the defaults) and checks them.
PetscErrorCode drum_set_from_options(DrumGeometry *drum);

} // namespace tumbler
