/// @file
/// @brief One contact, composed of the normal, tangential and rolling models.
///
/// Particle-particle and particle-wall contacts share this code (the wall is a partner of
/// infinite mass and radius, moving with the drum). Conventions: n points from the partner
/// to grain i; v_rel is the velocity of i's contact point relative to the partner's;
/// w_rel = w_i - w_partner. Returns the force on i; the partner gets the opposite.
#pragma once
#include "tumbler/dem/contact_normal_hertz.hpp"
#include "tumbler/dem/contact_rolling.hpp"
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

/// What a contact needs of its pair of grains (or grain and wall) and law besides the state:
/// reduced radius, mass and moment of inertia, and the law's constants folded with them, so
/// that a contact costs two roots of the overlap (delta^1/2 and delta^1/4) and no other
/// root or division of constants. For mono-sized species these are per species pair, made
/// once (DemSolver's table); otherwise pair_const() per contact.
struct PairConst {
  double r_star, m_star, i_star; ///< [m], [kg], [kg m2]
  double kn;                     ///< Hertz prefactor 4/3 E* sqrt(R*): F = kn delta^3/2 [N m^-3/2]
  double cn;                     ///< normal dashpot alpha sqrt(m* kn): F_d = -cn delta^1/4 v_n
  double kt1;                    ///< Mindlin k_t = kt1 delta^1/2, kt1 = 8 G* sqrt(R*)
  double ct;                     ///< tangential dashpot eta_t = ct delta^1/4, ct = alpha sqrt(m* kt1)
  double mu_s, mu_r, dt;
};

inline PairConst pair_const(const ContactLaw &law, double r_star, double m_star, double i_star)
{
  PairConst c;
  c.r_star = r_star, c.m_star = m_star, c.i_star = i_star;
  c.kn   = HertzNormal::stiffness(law.e_star, r_star);
  c.cn   = law.alpha * std::sqrt(m_star * c.kn);
  c.kt1  = 8.0 * law.g_star * std::sqrt(r_star);
  c.ct   = law.alpha * std::sqrt(m_star * c.kt1);
  c.mu_s = law.mu_s, c.mu_r = law.mu_r, c.dt = law.dt;
  return c;
}

/// The constants of two grains (radius, mass) in contact: the per-species-pair table and the
/// per-contact path both call this, so they give the same bits.
inline PairConst grain_pair_const(const ContactLaw &law, double ra, double ma, double rb, double mb)
{
  const double ia = 0.4 * ma * ra * ra, ib = 0.4 * mb * rb * rb;
  return pair_const(law, ra * rb / (ra + rb), ma * mb / (ma + mb), ia * ib / (ia + ib));
}

/// The constants of a grain (radius r, mass m) against a wall of Hertz radius r_star.
inline PairConst wall_pair_const(const ContactLaw &law, double r_star, double r, double m) { return pair_const(law, r_star, m, 0.4 * m * r * r); }

/// The contact law: one contact of overlap delta > 0 along n (from the partner to i), in scalars,
/// the one place the composition is written. The grain-pair block kernel calls it in its vector
/// loop (contact_block_lanes.hpp: GCC vectorises it there only with scalar arguments and
/// results, not through Vec3 or a returned aggregate), the wall loop and the tests through the
/// Vec3 form below. v: the contact point's velocity relative to the partner; u = w_i - w_partner;
/// h: the tangential stretch (in and out). Out: the normal force fn >= 0, the tangential force
/// ft and the rolling torque m on i.
template <class Rolling>
[[gnu::always_inline]] inline void contact(const PairConst &c, double delta, double nx, double ny, double nz, double vx, double vy, double vz, double ux,
                                           double uy, double uz, double &hx, double &hy, double &hz, double &fn, double &ftx, double &fty, double &ftz,
                                           double &mx, double &my, double &mz)
{
  const double vn  = vx * nx + vy * ny + vz * nz;
  const double vtx = vx - vn * nx, vty = vy - vn * ny, vtz = vz - vn * nz;
  const double s = std::sqrt(delta), q = std::sqrt(s); // delta^1/2, delta^1/4
  fn = HertzNormal::force(delta, s, q, vn, c.kn, c.cn);
  MindlinTangential::force(c.kt1 * s, c.ct * q, c.mu_s, fn, nx, ny, nz, vtx, vty, vtz, c.dt, hx, hy, hz, ftx, fty, ftz);
  Rolling::torque(c.mu_r, c.r_star, fn, nx, ny, nz, ux, uy, uz, c.i_star, c.dt, mx, my, mz);
}

/// The same contact with vectors (the wall loop, the tests): the stretch in stretch[3].
template <class Rolling> inline ContactResult contact(const PairConst &c, double delta, Vec3 n, Vec3 v_rel, Vec3 w_rel, double *stretch)
{
  ContactResult out;
  contact<Rolling>(c, delta, n.x, n.y, n.z, v_rel.x, v_rel.y, v_rel.z, w_rel.x, w_rel.y, w_rel.z, stretch[0], stretch[1], stretch[2], out.fn, out.ft.x,
                   out.ft.y, out.ft.z, out.rolling.x, out.rolling.y, out.rolling.z);
  out.force = out.fn * n + out.ft;
  return out;
}

} // namespace tumbler::dem
