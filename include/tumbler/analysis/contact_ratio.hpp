/// @file
/// @brief Contact-number ratios z_hh, z_ll, z_hl of a binary mixture (paper Fig. 3b).
///
/// Two grains are in contact when their centre distance l <= factor (r_i + r_j); the paper
/// uses l <= 1.05 d_p, i.e. factor = 1.05. Contacts between two heavy grains count as hh,
/// between two non-heavy grains as ll, the rest as hl; z_xx = count_xx / total, so that
/// z_hh + z_ll + z_hl = 1 (the paper's z_h, z_l, z_d).
#pragma once
#include "tumbler/io/particle_table.hpp"

namespace tumbler::analysis {

struct ContactCounts {
  long long hh = 0, ll = 0, hl = 0;
  long long total() const { return hh + ll + hl; }
};

/// @brief Ratios and the counts they came from; ratios are NaN when there is no contact.
struct ContactRatios {
  double        z_hh, z_ll, z_hl;
  ContactCounts counts;
};

/// True when centres at squared distance @p dist2 [m^2] are within factor (ri + rj).
inline bool is_contact(double dist2, double ri, double rj, double factor)
{
  double s = factor * (ri + rj);
  return dist2 <= s * s;
}

/// Counts one contact between species @p si and @p sj: hh when both are @p heavy_species,
/// ll when neither is, hl otherwise.
inline void count_contact(int si, int sj, int heavy_species, ContactCounts &c)
{
  const bool hi = si == heavy_species, hj = sj == heavy_species;
  if (hi && hj) ++c.hh;
  else if (!hi && !hj) ++c.ll;
  else ++c.hl;
}

/// Ratios from counts (NaN when the total is zero).
ContactRatios ratios_from_counts(const ContactCounts &c);

/// @brief Contact ratios of a table; serial, cell lists of side factor * 2 r_max, each pair
/// visited once: O(N) for a dense packing. The solver may instead call is_contact and
/// count_contact from its own neighbour lists and reduce the counts over ranks.
ContactRatios contact_ratios(const io::ParticleTable &t, int heavy_species, double factor);

} // namespace tumbler::analysis
