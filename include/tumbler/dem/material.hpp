/// @file
/// @brief Contact materials: per species (E, nu), per pair of species and per species
/// against the wall (e, mu_s, mu_r), and the wall's own elastic constants.
///
/// `Material` is the one material of every species, pair and wall unless
/// `MaterialOverrides` says otherwise (-species_young, -contact_restitution a,b,c, ...).
/// Effective moduli follow Hertz-Mindlin for two bodies a, b:
///   1/E* = (1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b,   1/G* = (2 - nu_a)/G_a + (2 - nu_b)/G_b,
/// G = E/(2 (1 + nu)). Without -wall_young the wall is taken as the grain's own material
/// (as LAMMPS' hertz/material with one material), so one material gives one law everywhere.
#pragma once
#include <optional>
#include <vector>

namespace tumbler::dem {

struct Material {
  double young       = 5e6;    ///< Young's modulus E [Pa] (softened; see docs/physics.md section 1)
  double poisson     = 0.3;    ///< Poisson's ratio nu [-]
  double restitution = 0.5;    ///< normal (and tangential) coefficient of restitution e [-]
  double friction    = 0.3;    ///< sliding friction mu_s [-]
  double rolling     = 0.0002; ///< rolling friction mu_r [-]

  double shear_modulus() const { return young / (2.0 * (1.0 + poisson)); }
  /// E* for two grains of this material [Pa].
  double e_star() const { return young / (2.0 * (1.0 - poisson * poisson)); }
  /// G* for two grains of this material [Pa].
  double g_star() const { return shear_modulus() / (2.0 * (2.0 - poisson)); }
};

/// E* of two bodies (E_a, nu_a) and (E_b, nu_b) [Pa]; the one-material form when they agree
/// (so that a one-material run keeps its constants to the last bit).
inline double effective_young(double ea, double nua, double eb, double nub)
{
  if (ea == eb && nua == nub) return Material{ea, nua}.e_star();
  return 1.0 / ((1.0 - nua * nua) / ea + (1.0 - nub * nub) / eb);
}

/// G* of two bodies [Pa]; as effective_young.
inline double effective_shear(double ea, double nua, double eb, double nub)
{
  if (ea == eb && nua == nub) return Material{ea, nua}.g_star();
  const double ga = ea / (2.0 * (1.0 + nua)), gb = eb / (2.0 * (1.0 + nub));
  return 1.0 / ((2.0 - nua) / ga + (2.0 - nub) / gb);
}

/// Values that differ by species, pair or wall (empty / unset: the base Material).
struct MaterialOverrides {
  std::vector<double>   young, poisson;                                ///< one per species
  std::vector<double>   restitution, friction, rolling;                ///< one per pair of species, order 00, 01, .., 11, ..
  std::optional<double> wall_young, wall_poisson;                      ///< the drum's material (unset: the grain's own)
  std::vector<double>   wall_restitution, wall_friction, wall_rolling; ///< one per species (empty: that species' pair with itself)
};

/// Index of the pair (a, b) of n species in the order 00, 01, ..., 0(n-1), 11, 12, ...
inline int pair_index(int a, int b, int n)
{
  if (a > b) {
    const int t = a;
    a           = b;
    b           = t;
  }
  return a * n - a * (a - 1) / 2 + (b - a);
}

} // namespace tumbler::dem
