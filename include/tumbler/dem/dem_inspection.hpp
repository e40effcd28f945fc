/// @file
/// @brief The DEM's physics checks before any work (input inspection, as Lethe inspects its
/// input before it builds anything): the grains fit the drum and below random close packing, the
/// largest impact speed a grain can expect, every pair's Hertz collision time at that speed, the
/// DEM step against the stiffest pair, the damping of each pair (calibrated to its own e, and to
/// this step with -contact_damping_calibration discrete) and the restitution velocity Verlet then
/// returns. An input error names the option, its value and the range allowed. What it derives is
/// kept in DemDerived (the start-up line and summary.json report it).
#pragma once
#include "tumbler/config/drum.hpp"
#include "tumbler/dem/contact_kernel.hpp"
#include "tumbler/dem/contact_table.hpp"
#include "tumbler/dem/dem_params.hpp"

#include <petscsys.h>

#include <string>
#include <utility>
#include <vector>

namespace tumbler::dem {

/// One entry of the contact table with what the step check derived for it.
struct PairDerived {
  int        a = 0, b = 0;           ///< species; b = -1: species a against the wall
  double     m_star = 0, r_star = 0; ///< reduced mass [kg], Hertz radius [m] (the curved wall's for b = -1)
  ContactLaw law{};                  ///< the law the contact loop uses (alpha after calibration)
  double     collision_time = 0;     ///< Hertz collision time at the impact speed of the check [s]
  /// e that velocity Verlet returns at this dt, at the impact speed of the check and at the wall speed
  double restitution_at_impact_speed = 0, restitution_at_wall_speed = 0;
};

/// Numbers derived from the parameters at set-up (reported in summary.json).
struct DemDerived {
  double      impact_speed;           ///< largest expected impact speed used in the step check [m/s]
  const char *impact_speed_from = ""; ///< what set it: free fall across the drum, the terminal speed in the liquid plus the wall speed, or twice the wall speed
  double      collision_time;         ///< Hertz collision time of the stiffest pair at that speed [s]
  double      rayleigh_time;          ///< smallest Rayleigh time over the species [s]
  double      steps_per_collision;    ///< collision_time / dt
  double      alpha;                  ///< damping ratio alpha(e) of the stiffest pair
  double      restitution;            ///< e of the stiffest pair
  /// e that velocity Verlet returns at this dt for the stiffest pair, at the impact speed
  /// of the step check and at the wall speed omega R (a typical speed in the turning bed)
  double                   restitution_at_impact_speed, restitution_at_wall_speed;
  std::vector<double>      grain_mass;   ///< per species [kg]
  std::vector<PairDerived> pairs;        ///< every pair of species (a <= b), then every species against the wall
  size_t                   stiffest = 0; ///< index in pairs of the shortest collision
  /// index in pairs of species a with species b, or with the wall for b = -1
  size_t pair_index(int a, int b) const
  {
    const int n = (int)grain_mass.size();
    if (b < 0) return (size_t)(n * (n + 1) / 2 + a);
    if (a > b) std::swap(a, b);
    return (size_t)(a * n - a * (a - 1) / 2 + (b - a));
  }
  std::string pair_name(size_t k) const
  {
    const PairDerived &e = pairs[k];
    return e.b < 0 ? "species " + std::to_string(e.a) + " against a wall" : "species " + std::to_string(e.a) + " - species " + std::to_string(e.b);
  }
};

/// Checks @p p against @p drum and derives *derived; *table gets every pair's law with the alpha
/// the run uses. Errors are input errors (TUMBLER_CHECK_INPUT), before any PETSc object is made.
PetscErrorCode inspect_inputs(const DemParams &p, const DrumGeometry &drum, ContactTable *table, DemDerived *derived);

} // namespace tumbler::dem
