/// @file
/// @brief The contact laws of every pair of species and of every species against the wall,
/// computed once at set-up; the contact loop indexes them by the species of the pair.
///
/// A law holds E* and G* from both sides' E and nu (material.hpp), the pair's own e, mu_s,
/// mu_r and the damping ratio alpha(e) of the pair. Without overrides (one material) every
/// entry is the same law.
#pragma once
#include "tumbler/dem/contact_kernel.hpp"
#include "tumbler/dem/dem_params.hpp"

#include <vector>

namespace tumbler::dem {

struct ContactTable {
  int                     n = 0; ///< species
  std::vector<ContactLaw> grain; ///< n x n, symmetric: grain[a n + b]
  std::vector<ContactLaw> wall;  ///< per species, against the drum (curved wall and caps)

  const ContactLaw &of(int a, int b) const { return grain[a * n + b]; }
};

/// Resolves the materials of @p p (base material and overrides) into the table, with alpha
/// from the continuous calibration alpha(e) of each entry's own e.
ContactTable contact_table(const DemParams &p);

/// E and nu of species @p a, and of the wall against species @p a (its own when the wall's are unset).
void species_elastic(const DemParams &p, int a, double *young, double *poisson);
void wall_elastic(const DemParams &p, int a, double *young, double *poisson);

} // namespace tumbler::dem
