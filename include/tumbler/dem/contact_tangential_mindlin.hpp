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
  static Vec3 force(double g_star, double r_star, double m_star, double alpha, double mu_s, double delta, double fn, Vec3 n, Vec3 vt, double dt, double *xi)
  {
    const double kt = 8.0 * g_star * std::sqrt(r_star * delta);
    return force_k(kt, alpha * std::sqrt(m_star * kt), mu_s, fn, n, vt, dt, xi);
  }
  /// The same with k_t and eta_t given (the contact loop has them from per-pair constants
  /// and the powers of delta it computed for the normal force).
  static Vec3 force_k(double kt, double etat, double mu_s, double fn, Vec3 n, Vec3 vt, double dt, double *xi)
  {
    Vec3 ft;
    force(kt, etat, mu_s, fn, n.x, n.y, n.z, vt.x, vt.y, vt.z, dt, xi[0], xi[1], xi[2], ft.x, ft.y, ft.z);
    return ft;
  }
  /// The law itself, in scalars (the one place it is written): the block kernel calls it in its
  /// vector loop, which GCC does not vectorise through Vec3 aggregates, and force_k() wraps it.
  /// Every branch is a select with its untaken side computed on a safe operand, so that one
  /// form serves both. h: the stretch (in and out); ft: the force on grain i (out).
  [[gnu::always_inline]] static inline void force(double kt, double etat, double mu_s, double fn, double nx, double ny, double nz, double vtx, double vty,
                                                  double vtz, double dt, double &hx, double &hy, double &hz, double &ftx, double &fty, double &ftz)
  {
    // the stored stretch rotated into the current tangent plane, its length kept
    const double h2 = hx * hx + hy * hy + hz * hz;
    const double hn = hx * nx + hy * ny + hz * nz;
    const double px = hx - hn * nx, py = hy - hn * ny, pz = hz - hn * nz;
    const double p2   = px * px + py * py + pz * pz;
    const double rot  = std::sqrt(h2 / (p2 > 0.0 ? p2 : 1.0));
    const bool   turn = h2 > 0.0;
    double       sx   = turn ? (p2 > 0.0 ? rot * px : 0.0) : hx;
    double       sy   = turn ? (p2 > 0.0 ? rot * py : 0.0) : hy;
    double       sz   = turn ? (p2 > 0.0 ? rot * pz : 0.0) : hz;
    sx = sx + dt * vtx, sy = sy + dt * vty, sz = sz + dt * vtz;
    double       fx = -1.0 * (kt * sx + etat * vtx), fy = -1.0 * (kt * sy + etat * vty), fz = -1.0 * (kt * sz + etat * vtz);
    const double f2    = fx * fx + fy * fy + fz * fz;
    const double fmax  = mu_s * fn;
    const bool   slide = f2 > fmax * fmax;
    const double cap   = fmax / (slide ? std::sqrt(f2) : 1.0);
    fx = slide ? cap * fx : fx, fy = slide ? cap * fy : fy, fz = slide ? cap * fz : fz;
    const double back = -1.0 / kt; // the spring alone carries the sliding force
    hx = slide ? back * fx : sx, hy = slide ? back * fy : sy, hz = slide ? back * fz : sz;
    ftx = fx, fty = fy, ftz = fz;
  }
};

} // namespace tumbler::dem
