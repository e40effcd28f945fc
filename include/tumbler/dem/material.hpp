/// @file
/// @brief Contact material of the grains and walls, and the numbers derived from it.
///
/// One material for every species and for the walls (the paper's scenes). Effective
/// moduli follow Hertz-Mindlin: 1/E* = 2 (1 - nu^2)/E, 1/G* = 2 (2 - nu)/G with
/// G = E/(2 (1 + nu)); for a grain against a rigid wall of the same material the same
/// E*, G* are used (the wall is taken as the same material, as LAMMPS' hertz/material).
#pragma once

namespace tumbler::dem {

struct Material {
  double young       = 5e6;    ///< Young's modulus E [Pa] (softened; see DESIGN.md section 1)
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

} // namespace tumbler::dem
