/// @file
/// @brief One contact, composed of the normal, tangential and rolling models.
///
/// Particle-particle and particle-wall contacts share this code (the wall is a partner of
/// infinite mass and radius, moving with the drum). Conventions: n points from the partner
/// to grain i; v_rel is the velocity of i's contact point relative to the partner's;
/// w_rel = w_i - w_partner. Returns the force on i; the partner gets the opposite.
#pragma once
#include "tumbler/dem/contact_normal_hertz.hpp"
#include "tumbler/dem/contact_rolling_cdt.hpp"
#include "tumbler/dem/contact_rolling_none.hpp"
#include "tumbler/dem/contact_tangential_mindlin.hpp"
#include "tumbler/dem/vec3.hpp"

namespace tumbler::dem {

/// Constants of the contact law of one pair of species (or of a species and the wall).
struct ContactLaw {
  double e_star, g_star; ///< effective moduli [Pa]
  double alpha;          ///< damping ratio alpha(e) of the normal (and tangential) dashpot [-]
  double mu_s, mu_r;     ///< sliding and rolling friction [-]
  double dt;             ///< DEM step [s]
  double e;              ///< coefficient of restitution alpha was calibrated for [-]
};

/// What one contact gives back.
struct ContactResult {
  Vec3   force;   ///< total force on i [N]
  Vec3   ft;      ///< tangential part of it [N] (torque lever: -r_i n x ft)
  Vec3   rolling; ///< rolling torque on i [N m]
  double fn;      ///< normal force magnitude [N]
};

template <class Rolling>
inline ContactResult contact(const ContactLaw &law, double delta, Vec3 n, Vec3 v_rel, Vec3 w_rel, double r_star, double m_star, double i_star, double *stretch)
{
  ContactResult out;
  const double  vn  = dot(v_rel, n);
  const Vec3    vt  = v_rel - vn * n;
  const double  k   = HertzNormal::stiffness(law.e_star, r_star);
  out.fn            = HertzNormal::force(delta, vn, k, law.alpha * std::sqrt(m_star * k));
  out.ft            = MindlinTangential::force(law.g_star, r_star, m_star, law.alpha, law.mu_s, delta, out.fn, n, vt, law.dt, stretch);
  out.force         = out.fn * n + out.ft;
  out.rolling       = Rolling::torque(law.mu_r, r_star, out.fn, n, w_rel, i_star, law.dt);
  return out;
}

} // namespace tumbler::dem
