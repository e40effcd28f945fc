#include "tumbler/coupling/drag_beetstra.hpp"

#include <algorithm>
#include <cmath>

namespace tumbler::coupling {

double beetstra_f(double eps, double re)
{
  const double phi    = std::max(0.0, 1.0 - eps);
  const double stokes = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi));
  // Re (...)/(1 + 10^(3 phi) Re^-a) rewritten over Re^a, so Re = 0 gives 0 instead of inf/inf
  const double a     = 0.5 * (1.0 + 4.0 * phi);
  const double ra    = std::pow(re, a);
  const double num   = re * ra * (1.0 / eps + 3.0 * eps * phi) + 8.4 * std::pow(re, 0.657) * ra;
  const double inert = 0.413 / (24.0 * eps * eps) * num / (ra + std::pow(10.0, 3.0 * phi));
  return stokes + inert;
}

double drag_beetstra(const DragInput &in)
{
  const double re = in.rho_f * in.eps * in.d * in.slip / in.mu_f;
  return 3.0 * M_PI * in.mu_f * in.d * in.eps * beetstra_f(in.eps, re);
}

} // namespace tumbler::coupling
