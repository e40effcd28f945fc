/// @file
/// @brief Time scales that bound the DEM step: Hertz collision time and Rayleigh time.
#pragma once

namespace tumbler::dem {

/// Duration of an elastic Hertz impact at approach speed v [s]:
/// t_c = 2.868 (m*^2 / (R* E*^2 v))^{1/5} (Johnson 1985, eq. 11.24 with 15/16 folded in).
double hertz_collision_time(double m_star, double r_star, double e_star, double v);

/// Rayleigh-wave time of a grain, pi r sqrt(rho/G) / (0.1631 nu + 0.8766) [s].
double rayleigh_time(double radius, double density, double shear_modulus, double poisson);

} // namespace tumbler::dem
