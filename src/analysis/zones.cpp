#include "tumbler/analysis/zones.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/config/options.hpp"

#include <cmath>
#include <sstream>

namespace tumbler::analysis {

bool Zone::contains(const DrumGeometry &d, const double x[3]) const
{
  if (quadrant > 0) {
    const bool right = x[0] >= d.cx, up = x[1] >= d.cy;
    switch (quadrant) {
    case 1: return right && up;
    case 2: return !right && up;
    case 3: return !right && !up;
    default: return right && !up;
    }
  }
  for (int k = 0; k < 3; ++k)
    if (!(x[k] >= lo[k] && x[k] < hi[k])) return false;
  return true;
}

PetscErrorCode parse_zones(const char *option, const std::string &text, std::vector<Zone> *zones)
{
  PetscFunctionBeginUser;
  zones->clear();
  std::stringstream ss(text);
  std::string       item;
  int               boxes = 0;
  while (std::getline(ss, item, ';')) {
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    TUMBLER_CHECK_INPUT(!item.empty(), "%s = '%s': an empty zone; give zones as q1..q4 or box:x0,x1,y0,y1[,z0,z1] separated by ';'", option, text.c_str());
    Zone z;
    z.name  = item;
    z.label = item;
    if (item.size() == 2 && item[0] == 'q' && item[1] >= '1' && item[1] <= '4') z.quadrant = item[1] - '0';
    else {
      z.label = "box" + std::to_string(++boxes);
      TUMBLER_CHECK_INPUT(item.rfind("box:", 0) == 0, "%s: zone '%s' is neither a quadrant q1..q4 nor box:x0,x1,y0,y1[,z0,z1]", option, item.c_str());
      std::vector<double> v;
      PetscCall(options::parse_real_list(option, item.substr(4), &v));
      TUMBLER_CHECK_INPUT(v.size() == 4 || v.size() == 6, "%s: zone '%s' has %zu bounds; a box needs 4 (x0,x1,y0,y1) or 6 (and z0,z1)", option, item.c_str(),
                          v.size());
      for (size_t k = 0; k < v.size(); k += 2) {
        TUMBLER_CHECK_INPUT(std::isfinite(v[k]) && std::isfinite(v[k + 1]) && v[k] < v[k + 1], "%s: zone '%s': bounds %g, %g must be finite and increasing [m]",
                            option, item.c_str(), v[k], v[k + 1]);
        z.lo[k / 2] = v[k];
        z.hi[k / 2] = v[k + 1];
      }
    }
    zones->push_back(z);
  }
  PetscFunctionReturn(0);
}

} // namespace tumbler::analysis
