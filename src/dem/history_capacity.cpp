#include "tumbler/dem/history_capacity.hpp"

#include <algorithm>
#include <cmath>

namespace tumbler::dem {

double touching_bound(double big, double r)
{
  const double s = r / (big + r), c = std::sqrt(1.0 - s * s);
  return M_PI / (2.0 * std::sqrt(3.0)) * 2.0 / (1.0 - c);
}

PetscInt history_slots_for(const std::vector<Species> &species)
{
  double big = 0, small = 1e300;
  for (const auto &s : species) {
    big   = std::max(big, s.diameter / 2);
    small = std::min(small, s.diameter / 2);
  }
  if (species.empty()) return 16;
  return std::max<PetscInt>(16, (PetscInt)std::ceil(1.15 * touching_bound(big, small)));
}

} // namespace tumbler::dem
