#include "tumbler/dem/collision_time.hpp"

#include <cmath>

namespace tumbler::dem {

double hertz_collision_time(double m_star, double r_star, double e_star, double v)
{
  // Elastic Hertz impact: delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^{2/5}; t_c = 2.94 delta_max / v.
  const double dmax = std::pow(15.0 * m_star * v * v / (16.0 * e_star * std::sqrt(r_star)), 0.4);
  return 2.9432 * dmax / v;
}

double rayleigh_time(double radius, double density, double shear_modulus, double poisson)
{
  return M_PI * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson + 0.8766);
}

} // namespace tumbler::dem
