#include "tumbler/analysis/vortex_naming.hpp"

namespace tumbler::analysis {

std::string VortexNames::name_of(int f, int i) const
{
  for (int n = 0; n < 3; ++n)
    if (field[n] == f && index[n] == i) return "V" + std::to_string(n + 1);
  return "";
}

VortexNames name_vortices(const std::vector<Vortex> &heavy, const std::vector<Vortex> &light, double axis_x, double axis_y)
{
  VortexNames out;
  auto        largest = [](const std::vector<Vortex> &v, int skip) {
    int best = -1;
    for (int i = 0; i < (int)v.size(); ++i)
      if (i != skip && (best < 0 || v[i].area > v[best].area)) best = i;
    return best;
  };
  if (!heavy.empty()) {
    out.field[0] = 0;
    out.index[0] = largest(heavy, -1);
  }
  int v3 = -1;
  if (light.size() >= 2) {
    double best = 0.0;
    for (int i = 0; i < (int)light.size(); ++i) {
      const double dx = light[i].x - axis_x, dy = light[i].y - axis_y, r2 = dx * dx + dy * dy;
      if (v3 < 0 || r2 < best) // ties: the first (the larger, in find_vortices' order)
        v3 = i, best = r2;
    }
    out.field[2] = 1;
    out.index[2] = v3;
  }
  const int v2 = largest(light, v3);
  if (v2 >= 0) {
    out.field[1] = 1;
    out.index[1] = v2;
  }
  return out;
}

} // namespace tumbler::analysis
