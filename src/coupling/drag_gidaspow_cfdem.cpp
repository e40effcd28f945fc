#include "tumbler/coupling/drag_gidaspow_cfdem.hpp"

#include <algorithm>
#include <cmath>

namespace tumbler::coupling {

// Kept apart from drag_gidaspow.cpp on purpose: this one follows CFDEM's own arithmetic
// (kinematic viscosity, betaP = beta/(1-eps), model-B division last), so that a change to the
// printed law cannot silently change the form that reproduces the paper's numbers.
double drag_gidaspow_cfdem(const DragInput &in)
{
  const double eps = std::clamp(in.eps, 0.1, 1.0);
  const double d   = in.d;
  const double nu  = in.mu_f / in.rho_f;
  const double vs  = M_PI * d * d * d / 6.0;
  double       beta_p; // beta / (1 - eps), per unit slip and particle volume
  if (eps > 0.8) {
    const double re      = d * eps * in.slip / nu;
    const double cd_slip = 24.0 * nu / (d * eps) * (1.0 + 0.15 * std::pow(re, 0.687)); // no 0.44 cap
    beta_p               = 0.75 * in.rho_f * eps * cd_slip / (d * std::pow(eps, 2.65));
  } else {
    beta_p = 150.0 * (1.0 - eps) * nu * in.rho_f / (eps * d * d) + 1.75 * in.slip * in.rho_f / d;
  }
  return vs * beta_p / eps; // modelType B
}

} // namespace tumbler::coupling
