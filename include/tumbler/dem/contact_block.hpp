/// @file
/// @brief Grain-grain contacts a block at a time (contact_block), in structure-of-arrays form, so that the
/// compiler computes several contacts in one vector instruction.
///
/// The contact loop gathers the pairs found touching into a block (positions' difference,
/// radii, velocities, spins, stretch and the pair's constants, one array per component),
/// evaluates the block with contact_block(), then adds the forces and torques to the grains in
/// the pairs' order. Each lane is the loop's geometry for one pair followed by a call of the
/// contact law, contact() of contact_kernel.hpp, the one the wall loop runs too (its branches are
/// selects, so one form serves the vector loop and the scalar one): the results are the same bits
/// as the pair-by-pair path (test_contact_block checks every field over random contacts that
/// exercise each branch, for every rolling model and instruction set). A block is about 11 kB, so it stays
/// in the first-level cache between the gather, the kernel and the scatter.
#pragma once
#include "tumbler/dem/contact_kernel.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace tumbler::dem {

struct ContactBlock {
  static constexpr int capacity = 32;
  int                  n        = 0; ///< lanes filled
  // per lane: the pair (index in the pair list) and its grains
  std::size_t pair[capacity];
  int         a[capacity], b[capacity];
  // inputs: x_a - x_b and its square, radii, v_a - v_b, spins, the pair's constants
  alignas(64) double dx[capacity], dy[capacity], dz[capacity], d2[capacity];
  alignas(64) double ra[capacity], rb[capacity];
  alignas(64) double vx[capacity], vy[capacity], vz[capacity];
  alignas(64) double wax[capacity], way[capacity], waz[capacity], wbx[capacity], wby[capacity], wbz[capacity];
  alignas(64) double kn[capacity], cn[capacity], kt1[capacity], ct[capacity], mu_s[capacity], mu_r[capacity], r_star[capacity], i_star[capacity];
  // or, for grains not of their species' size, the masses and the law's moduli and damping
  // ratio, from which the kernel makes the constants (grain_pair_const's expressions)
  alignas(64) double ma[capacity], mb[capacity], e_star[capacity], g_star[capacity], alpha[capacity];
  // in and out: the tangential stretch (in a's frame)
  alignas(64) double hx[capacity], hy[capacity], hz[capacity];
  // outputs: force on a (b gets its opposite), torques on a and b
  alignas(64) double fx[capacity], fy[capacity], fz[capacity];
  alignas(64) double tax[capacity], tay[capacity], taz[capacity], tbx[capacity], tby[capacity], tbz[capacity];

  /// Lane l's velocity difference v_a - v_b, spins, constants and stretch (its pair, grains and
  /// geometry are written by the caller: the contact loop writes them before it knows whether
  /// the pair touches).
  void set_motion(int l, Vec3 dv, Vec3 w_a, Vec3 w_b, const PairConst &c, const double *h)
  {
    set_state(l, dv, w_a, w_b, h);
    kn[l] = c.kn, cn[l] = c.cn, kt1[l] = c.kt1, ct[l] = c.ct, mu_s[l] = c.mu_s, mu_r[l] = c.mu_r, r_star[l] = c.r_star, i_star[l] = c.i_star;
  }
  /// The same for grains of masses m_a, m_b under the law (the constants made in the kernel).
  void set_motion(int l, Vec3 dv, Vec3 w_a, Vec3 w_b, double m_a, double m_b, const ContactLaw &law, const double *h)
  {
    set_state(l, dv, w_a, w_b, h);
    ma[l] = m_a, mb[l] = m_b, e_star[l] = law.e_star, g_star[l] = law.g_star, alpha[l] = law.alpha, mu_s[l] = law.mu_s, mu_r[l] = law.mu_r;
  }
  bool full() const { return n == capacity; }
  /// Appends pair k of grains a and b (x_a - x_b = dx with square d2, radii, v_a - v_b, spins,
  /// constants c, stretch h); returns the lane.
  int push(std::size_t k, int ia, int ib, Vec3 d, double dd, double r_a, double r_b, Vec3 dv, Vec3 w_a, Vec3 w_b, const PairConst &c, const double *h)
  {
    const int l = n++;
    pair[l] = k, a[l] = ia, b[l] = ib;
    dx[l] = d.x, dy[l] = d.y, dz[l] = d.z, d2[l] = dd;
    ra[l] = r_a, rb[l] = r_b;
    set_motion(l, dv, w_a, w_b, c, h);
    return l;
  }

private:
  void set_state(int l, Vec3 dv, Vec3 w_a, Vec3 w_b, const double *h)
  {
    vx[l] = dv.x, vy[l] = dv.y, vz[l] = dv.z;
    wax[l] = w_a.x, way[l] = w_a.y, waz[l] = w_a.z, wbx[l] = w_b.x, wby[l] = w_b.y, wbz[l] = w_b.z;
    hx[l] = h[0], hy[l] = h[1], hz[l] = h[2];
  }
};

/// Evaluates lanes [0, blk.n) of the block (every lane in contact: d2 < (ra + rb)^2, d2 > 0), DEM step dt;
/// Rolling: a model of TUMBLER_ROLLING_MODELS (contact_rolling.hpp); Made: the lanes carry masses and
/// laws (set_motion's second form), the constants are made per lane, otherwise they are given.
template <class Rolling, bool Made> void contact_block(ContactBlock &blk, double dt);

/// The instruction sets contact_block() can run with on this processor, widest first: in a
/// portable x86-64 build "x86-64-v4" (AVX-512) and "x86-64-v3" (AVX2) where the processor has
/// them, and always "baseline" (the build's own target). All give the same bits.
std::vector<std::string> contact_block_isas();
/// The one contact_block() runs with: the widest, unless contact_block_select() chose another.
std::string contact_block_isa();
/// Runs contact_block() with the named instruction set from now on ("auto": the widest); false,
/// and nothing changed, if this build or processor lacks it.
bool contact_block_select(const std::string &isa);

} // namespace tumbler::dem
