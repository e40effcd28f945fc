#include "tumbler/coupling/drag_schiller_naumann.hpp"

#include <cmath>

namespace tumbler::coupling {

double drag_schiller_naumann(const DragInput &in)
{
  const double re = in.rho_f * in.d * in.slip / in.mu_f;
  if (re <= 1000.0)
    return 3.0 * M_PI * in.mu_f * in.d * (1.0 + 0.15 * std::pow(re, 0.687));
  return M_PI / 8.0 * 0.44 * in.rho_f * in.d * in.d * in.slip; // Newton regime
}

} // namespace tumbler::coupling
