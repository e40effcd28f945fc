#include "tumbler/coupling/drag_gidaspow.hpp"

#include <cmath>

namespace tumbler::coupling {

double drag_gidaspow(const DragInput &in)
{
  const double eps = in.eps, d = in.d;
  if (eps <= 0.8) {
    // Ergun: beta/(1-eps), the (1-eps) cancelled by hand rather than divided out
    const double v              = M_PI * d * d * d / 6.0;
    const double beta_per_solid = 150.0 * (1.0 - eps) * in.mu_f / (eps * d * d) + 1.75 * in.rho_f * in.slip / d;
    return v / eps * beta_per_solid;
  }
  // Wen-Yu: K = (pi/8) rho_f d^2 (C_D slip) eps^-2.65, with C_D slip kept finite as slip -> 0
  const double re      = in.rho_f * eps * d * in.slip / in.mu_f;
  const double cd_slip = re <= 1000.0 ? 24.0 * in.mu_f / (in.rho_f * eps * d) * (1.0 + 0.15 * std::pow(re, 0.687)) : 0.44 * in.slip;
  return M_PI / 8.0 * in.rho_f * d * d * cd_slip * std::pow(eps, -2.65);
}

} // namespace tumbler::coupling
