#include "tumbler/coupling/drag_di_felice.hpp"

#include <cmath>

namespace tumbler::coupling {

double drag_di_felice(const DragInput &in)
{
  const double eps = in.eps, d = in.d;
  const double re = in.rho_f * eps * d * in.slip / in.mu_f;
  // C_D slip = (0.63 + 4.8/sqrt(Re))^2 slip with sqrt(slip/Re) = sqrt(mu/(rho eps d)): finite at slip = 0
  const double root    = 0.63 * std::sqrt(in.slip) + 4.8 * std::sqrt(in.mu_f / (in.rho_f * eps * d));
  const double cd_slip = root * root;
  // log10(0) would be -inf; the exponential has long vanished by then, chi -> 3.7
  const double lg  = re > 0.0 ? std::log10(re) : -300.0;
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * (1.5 - lg) * (1.5 - lg));
  return M_PI / 8.0 * in.rho_f * d * d * cd_slip * std::pow(eps, 2.0 - chi);
}

} // namespace tumbler::coupling
