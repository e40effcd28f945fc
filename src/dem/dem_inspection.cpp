// The DEM's physics checks before any work; what they check and derive is stated in
// include/tumbler/dem/dem_inspection.hpp.
#include "tumbler/dem/dem_inspection.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/dem/collision_time.hpp"
#include "tumbler/dem/contact_normal_hertz.hpp"

#include <algorithm>
#include <cmath>

namespace tumbler::dem {

namespace {
double grain_mass(double density, double radius) { return density * 4.0 / 3.0 * M_PI * radius * radius * radius; }
} // namespace

PetscErrorCode inspect_inputs(const DemParams &p, const DrumGeometry &drum, ContactTable *table, DemDerived *derived)
{
  PetscFunctionBeginUser;
  TUMBLER_CHECK_INPUT(!p.species.empty(), "-species_density: at least one species is needed");
  for (const auto &s : p.species)
    TUMBLER_CHECK_INPUT(s.diameter < drum.radius && s.diameter < drum.length, "-species_diameter = %g m does not fit a drum of radius %g m and length %g m",
                        s.diameter, drum.radius, drum.length);

  *table         = contact_table(p);
  const double g = std::sqrt(p.gravity[0] * p.gravity[0] + p.gravity[1] * p.gravity[1] + p.gravity[2] * p.gravity[2]);
  // a grain can at most fall across the drum (in a liquid: at most settle at its terminal speed
  // while the liquid moves at most with the wall), or be hit by the wall at twice its speed
  const double free_fall = std::sqrt(2.0 * g * 2.0 * drum.radius), wall = std::fabs(drum.omega()) * drum.radius;
  derived->impact_speed      = free_fall;
  derived->impact_speed_from = "free fall across the drum";
  if (p.liquid && p.terminal_speed + wall < free_fall) {
    derived->impact_speed      = p.terminal_speed + wall;
    derived->impact_speed_from = "terminal speed in the liquid plus the wall speed";
  }
  if (2.0 * wall > derived->impact_speed) {
    derived->impact_speed      = 2.0 * wall;
    derived->impact_speed_from = "twice the wall speed";
  }
  derived->impact_speed   = std::max(derived->impact_speed, 1e-3);
  derived->collision_time = 1e300;
  derived->rayleigh_time  = 1e300;
  derived->grain_mass.clear();
  derived->pairs.clear();
  const int n        = (int)p.species.size();
  double    v_grains = 0;
  for (int a = 0; a < n; ++a) {
    const double ra = p.species[a].diameter / 2, ma = grain_mass(p.species[a].density, ra);
    double       ea, nua;
    species_elastic(p, a, &ea, &nua);
    derived->grain_mass.push_back(ma);
    v_grains += p.species[a].count * 4.0 / 3.0 * M_PI * ra * ra * ra;
    derived->rayleigh_time = std::min(derived->rayleigh_time, rayleigh_time(ra, p.species[a].density, ea / (2.0 * (1.0 + nua)), nua));
  }
  // every pair of species, then every species against the wall (b = -1; the curved wall's
  // Hertz radius, slightly above the flat caps' r, is the stiffer)
  auto add_entry = [&](int a, int b) {
    const double ra = p.species[a].diameter / 2, ma = derived->grain_mass[a];
    PairDerived  e;
    e.a = a;
    e.b = b;
    if (b >= 0) {
      const double rb = p.species[b].diameter / 2, mb = derived->grain_mass[b];
      e.m_star = ma * mb / (ma + mb);
      e.r_star = ra * rb / (ra + rb);
      e.law    = table->of(a, b);
    } else {
      e.m_star = ma;
      e.r_star = ra * drum.radius / (drum.radius - ra);
      e.law    = table->wall[a];
    }
    e.collision_time = hertz_collision_time(e.m_star, e.r_star, e.law.e_star, derived->impact_speed);
    derived->pairs.push_back(e);
  };
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b) add_entry(a, b);
  for (int a = 0; a < n; ++a) add_entry(a, -1);
  size_t worst = 0;
  for (size_t k = 0; k < derived->pairs.size(); ++k)
    if (derived->pairs[k].collision_time < derived->pairs[worst].collision_time) worst = k;
  derived->stiffest            = worst;
  derived->collision_time      = derived->pairs[worst].collision_time;
  const std::string worst_name = derived->pair_name(worst);
  derived->steps_per_collision = derived->collision_time / p.dt;
  TUMBLER_CHECK_INPUT(
      derived->steps_per_collision >= p.min_steps_per_collision,
      "-dem_dt = %g s is too large: the Hertz collision time of the stiffest pair (%s) at the largest expected impact speed %.3g m/s is %.4g s, "
      "so -dem_dt must lie in (0, %.4g] s (%g steps per collision, -dem_min_steps_per_collision); lower -dem_dt or the moduli (-contact_young, -species_young, "
      "-wall_young)",
      p.dt, worst_name.c_str(), derived->impact_speed, derived->collision_time, derived->collision_time / p.min_steps_per_collision, p.min_steps_per_collision);
  const double wall_speed = std::max(std::fabs(drum.omega()) * drum.radius, 1e-3);
  for (size_t k = 0; k < derived->pairs.size(); ++k) {
    PairDerived &e  = derived->pairs[k];
    const double kh = HertzNormal::stiffness(e.law.e_star, e.r_star);
    if (p.damping_discrete) { // each pair's alpha from its own collision at this step
      const double v = p.calibration_speed > 0 ? p.calibration_speed : wall_speed;
      e.law.alpha    = hertz_alpha_discrete(e.law.e, kh, e.m_star, v, p.dt);
      TUMBLER_CHECK_INPUT(
          e.law.alpha >= 0,
          "-contact_damping_calibration discrete: no damping makes -dem_dt %g s return e = %g for %s at %g m/s; use continuous or a smaller -dem_dt", p.dt,
          e.law.e, derived->pair_name(k).c_str(), v);
      if (e.b >= 0) table->grain[e.a * n + e.b].alpha = table->grain[e.b * n + e.a].alpha = e.law.alpha;
      else table->wall[e.a].alpha = e.law.alpha;
    }
    e.restitution_at_impact_speed = hertz_restitution_discrete(e.law.alpha, kh, e.m_star, derived->impact_speed, p.dt);
    e.restitution_at_wall_speed   = hertz_restitution_discrete(e.law.alpha, kh, e.m_star, wall_speed, p.dt);
  }
  const PairDerived &st                = derived->pairs[worst];
  derived->alpha                       = st.law.alpha;
  derived->restitution                 = st.law.e;
  derived->restitution_at_impact_speed = st.restitution_at_impact_speed;
  derived->restitution_at_wall_speed   = st.restitution_at_wall_speed;
  const double rcp                     = 0.64;
  TUMBLER_CHECK_INPUT(v_grains <= rcp * drum.volume(),
                      "-species_count: the grains fill %.3g m3, more than random close packing (%.2f) of the drum (%.3g m3) allows", v_grains, rcp,
                      drum.volume());

  PetscFunctionReturn(0);
}

} // namespace tumbler::dem
