/// @file
/// @brief Mindlin tangential spring with history, viscous damping and a Coulomb cap.
///
/// k_t = 8 G* sqrt(R* delta); the history xi is the tangential spring stretch, rotated
/// into the current tangent plane each step (magnitude kept) and advanced by v_t dt;
/// F_t = -k_t xi - eta_t v_t with eta_t = alpha(e) sqrt(m* k_t) (the normal damping ratio,
/// so that e applies in both directions as in the paper); when |F_t| > mu_s F_n the force is
/// capped at mu_s F_n and the spring is reset to the stretch whose spring force alone is the
/// capped force. (Resetting it so that spring plus dashpot give the cap, as LAMMPS'
/// gran/hertz/history does, stores a stretch of the wrong sign when the dashpot alone exceeds
/// the cap, at the start of a sliding impact; k_t grows with delta and the next step's spring
/// then pushes the grain along its slip: a sliding impact at e = 0.4 took 25 % too little
/// tangential impulse. test_materials.cpp checks Delta v_t = mu (1 + e) v_n.)
#pragma once
#include "tumbler/dem/vec3.hpp"
#include <cmath>

namespace tumbler::dem {

struct MindlinTangential {
  /// Returns the tangential force on grain i; updates the history xi (3 doubles, in/out).
  static Vec3 force(double g_star, double r_star, double m_star, double alpha, double mu_s, double delta, double fn, Vec3 n, Vec3 vt, double dt,
                    double *xi)
  {
    const double kt = 8.0 * g_star * std::sqrt(r_star * delta);
    return force_k(kt, alpha * std::sqrt(m_star * kt), mu_s, fn, n, vt, dt, xi);
  }
  /// The same with k_t and eta_t given (the contact loop has them from per-pair constants
  /// and the powers of delta it computed for the normal force).
  static Vec3 force_k(double kt, double etat, double mu_s, double fn, Vec3 n, Vec3 vt, double dt, double *xi)
  {
    Vec3         s   = load3(xi);
    const double s2  = dot(s, s);
    if (s2 > 0.0) { // rotate the stored stretch into the current tangent plane
      Vec3         sp  = s - dot(s, n) * n;
      const double sp2 = dot(sp, sp);
      s                = sp2 > 0.0 ? std::sqrt(s2 / sp2) * sp : Vec3{};
    }
    s                 = s + dt * vt;
    Vec3         ft   = -1.0 * (kt * s + etat * vt);
    const double f2   = dot(ft, ft);
    const double fmax = mu_s * fn;
    if (f2 > fmax * fmax) {
      const double f = std::sqrt(f2);
      ft             = (fmax / f) * ft;
      s              = (-1.0 / kt) * ft; // the spring alone carries the sliding force
    }
    store3(xi, s);
    return ft;
  }
};

} // namespace tumbler::dem
