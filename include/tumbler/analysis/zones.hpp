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
  std::string name;        ///< as given ("q1", "box:...")
  std::string label;       ///< for column names: "q1".."q4", or "box1", "box2", .. in the order given
  int         quadrant = 0; ///< 1-4, or 0 for a box
  double      lo[3] = {-1e300, -1e300, -1e300}, hi[3] = {1e300, 1e300, 1e300};
  bool        contains(const DrumGeometry &d, const double x[3]) const;
};

/// Parses the -analysis_zones text; errors name the option, the entry and the expected form.
PetscErrorCode parse_zones(const char *option, const std::string &text, std::vector<Zone> *zones);

/// counts[z * nspecies + s] += grains of species s in zone z (species outside [0, nspecies) are skipped).
void count_in_zones(const io::ParticleTable &t, const DrumGeometry &d, const std::vector<Zone> &zones, int nspecies, double *counts);

} // namespace tumbler::analysis
