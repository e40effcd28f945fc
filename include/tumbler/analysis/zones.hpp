/// @file
/// @brief Regions of the drum section in the lab frame, and the grains of each species in them.
///
/// A zone is a quadrant about the drum axis (1: x > cx, y > cy; 2: x < cx, y > cy; 3: both
/// below; 4: x > cx, y < cy, counter-clockwise as the drum turns at positive rpm) or a box
/// [x0, x1] x [y0, y1] (x [z0, z1]) in metres. A grain is in a zone when its centre is
/// (boundaries: lower bound inclusive, upper exclusive, so adjacent zones never share a
/// grain). Written "q1;q3;box:-0.01,0.01,-0.1,0" for -analysis_zones; the DEM2020 drum
/// counts its zones 1 and 2 as q1 and q3.
#pragma once
#include "tumbler/config/drum.hpp"
#include "tumbler/io/particle_table.hpp"

#include <petscsys.h>
#include <string>
#include <vector>

namespace tumbler::analysis {

struct Zone {
  std::string name;         ///< as given ("q1", "box:...")
  std::string label;        ///< for column names: "q1".."q4", or "box1", "box2", .. in the order given
  int         quadrant = 0; ///< 1-4, or 0 for a box
  double      lo[3] = {-1e300, -1e300, -1e300}, hi[3] = {1e300, 1e300, 1e300};
  bool        contains(const DrumGeometry &d, const double x[3]) const;
};

/// Parses the -analysis_zones text; errors name the option, the entry and the expected form.
PetscErrorCode parse_zones(const char *option, const std::string &text, std::vector<Zone> *zones);

/// counts[z * nspecies + s] += grains of species s in zone z, over @p n grains at x (3 per grain)
/// of the given species (species outside [0, nspecies) are skipped). One loop for the solver's
/// monitor (swarm fields) and tumbler-analyze (tables).
template <class Species, class Count>
void count_in_zones(const double *x, const Species *species, std::size_t n, const DrumGeometry &d, const std::vector<Zone> &zones, int nspecies, Count *counts)
{
  for (std::size_t i = 0; i < n && !zones.empty(); ++i) {
    const int s = (int)species[i];
    if (s < 0 || s >= nspecies) continue;
    for (std::size_t z = 0; z < zones.size(); ++z)
      if (zones[z].contains(d, x + 3 * i)) counts[z * nspecies + s] += 1;
  }
}

/// The same over a particle table.
inline void count_in_zones(const io::ParticleTable &t, const DrumGeometry &d, const std::vector<Zone> &zones, int nspecies, double *counts)
{
  count_in_zones(t.x.data(), t.species.data(), t.size(), d, zones, nspecies, counts);
}

} // namespace tumbler::analysis
