/// @file
/// @brief The lanes of the block contact kernel (contact_block.hpp), included by each file that
/// compiles them for one instruction set: contact_block.cpp (the build's own target) and, in a
/// portable x86-64 build, contact_block_x86_64_v3.cpp (AVX2) and contact_block_x86_64_v4.cpp
/// (AVX-512). The functions have internal linkage, so each file keeps its own code. Only IEEE
/// operations that every vector width rounds alike (+, -, *, /, sqrt, selects) and no fused
/// multiply-add (those files are compiled with -ffp-contract=off): every variant gives the same bits.
#pragma once
#include "tumbler/dem/contact_block.hpp"

#include <cmath>

namespace tumbler::dem {

// One lane is contact() of contact_kernel.hpp with the loop's geometry before it
// (DemSolver::forces), and with grain_pair_const() when the constants are made: keep them the
// same expression for expression, or the block stops giving their bits (test_contact_block).
// The lane cannot simply call them: GCC 12 does not vectorise the loop through their Vec3,
// PairConst and ContactResult aggregates ("no vectype"), so the lane is written out in scalars. Every branch of contact() is a select here,
// with its untaken side computed on a safe operand (no division by zero, no root of a negative).
template <bool Cdt, bool Made> static void block_lanes(ContactBlock &blk, double dt)
{
  const int n = blk.n;
#pragma omp simd
  for (int l = 0; l < n; ++l) {
    // the pair's constants: given, or made as grain_pair_const() and pair_const() make them
    double kn, cn, kt1, ct, r_star, i_star;
    if constexpr (Made) {
      const double ra = blk.ra[l], rb = blk.rb[l], ma = blk.ma[l], mb = blk.mb[l], alpha = blk.alpha[l];
      const double ia = 0.4 * ma * ra * ra, ib = 0.4 * mb * rb * rb;
      r_star = ra * rb / (ra + rb), i_star = ia * ib / (ia + ib);
      const double m_star = ma * mb / (ma + mb);
      kn = 4.0 / 3.0 * blk.e_star[l] * std::sqrt(r_star);
      cn = alpha * std::sqrt(m_star * kn);
      kt1 = 8.0 * blk.g_star[l] * std::sqrt(r_star);
      ct = alpha * std::sqrt(m_star * kt1);
    } else {
      kn = blk.kn[l], cn = blk.cn[l], kt1 = blk.kt1[l], ct = blk.ct[l], r_star = blk.r_star[l], i_star = blk.i_star[l];
    }
    // geometry: unit normal from b to a, overlap, lever arms, relative velocity of the contact point
    const double d = std::sqrt(blk.d2[l]), delta = (blk.ra[l] + blk.rb[l]) - d;
    const double inv = 1.0 / d;
    const double nx = inv * blk.dx[l], ny = inv * blk.dy[l], nz = inv * blk.dz[l];
    const double la = blk.ra[l] - 0.5 * delta, lb = blk.rb[l] - 0.5 * delta;
    const double wax = blk.wax[l], way = blk.way[l], waz = blk.waz[l], wbx = blk.wbx[l], wby = blk.wby[l], wbz = blk.wbz[l];
    const double ax = la * wax + lb * wbx, ay = la * way + lb * wby, az = la * waz + lb * wbz;
    const double vx = blk.vx[l] - (ay * nz - az * ny), vy = blk.vy[l] - (az * nx - ax * nz), vz = blk.vz[l] - (ax * ny - ay * nx);
    // normal: Hertz with Tsuji damping, no attraction
    const double vn = vx * nx + vy * ny + vz * nz;
    const double vtx = vx - vn * nx, vty = vy - vn * ny, vtz = vz - vn * nz;
    const double s = std::sqrt(delta), q = std::sqrt(s);
    const double fn_raw = kn * delta * s - cn * q * vn;
    const double fn     = fn_raw > 0.0 ? fn_raw : 0.0;
    // tangential: Mindlin spring (stretch rotated into the tangent plane), dashpot, Coulomb cap
    const double kt = kt1 * s, etat = ct * q;
    double       hx = blk.hx[l], hy = blk.hy[l], hz = blk.hz[l];
    const double h2  = hx * hx + hy * hy + hz * hz;
    const double hn  = hx * nx + hy * ny + hz * nz;
    const double px = hx - hn * nx, py = hy - hn * ny, pz = hz - hn * nz;
    const double p2  = px * px + py * py + pz * pz;
    const double rot = std::sqrt(h2 / (p2 > 0.0 ? p2 : 1.0));
    const bool   turn = h2 > 0.0;
    hx = turn ? (p2 > 0.0 ? rot * px : 0.0) : hx;
    hy = turn ? (p2 > 0.0 ? rot * py : 0.0) : hy;
    hz = turn ? (p2 > 0.0 ? rot * pz : 0.0) : hz;
    hx = hx + dt * vtx, hy = hy + dt * vty, hz = hz + dt * vtz;
    double       ftx = -1.0 * (kt * hx + etat * vtx), fty = -1.0 * (kt * hy + etat * vty), ftz = -1.0 * (kt * hz + etat * vtz);
    const double f2 = ftx * ftx + fty * fty + ftz * ftz;
    const double fmax = blk.mu_s[l] * fn;
    const bool   slide = f2 > fmax * fmax;
    const double cap   = fmax / (slide ? std::sqrt(f2) : 1.0);
    ftx = slide ? cap * ftx : ftx, fty = slide ? cap * fty : fty, ftz = slide ? cap * ftz : ftz;
    const double back = -1.0 / kt;
    hx = slide ? back * ftx : hx, hy = slide ? back * fty : hy, hz = slide ? back * ftz : hz;
    blk.hx[l] = hx, blk.hy[l] = hy, blk.hz[l] = hz;
    const double fx = fn * nx + ftx, fy = fn * ny + fty, fz = fn * nz + ftz;
    // rolling: constant directional torque, capped so that it cannot reverse the rolling in a step
    double rx = 0.0, ry = 0.0, rz = 0.0;
    if constexpr (Cdt) {
      const double ux = wax - wbx, uy = way - wby, uz = waz - wbz;
      const double un = ux * nx + uy * ny + uz * nz;
      const double qx = ux - un * nx, qy = uy - un * ny, qz = uz - un * nz;
      const double wr = std::sqrt(qx * qx + qy * qy + qz * qz);
      const bool   rolls = wr > 0.0;
      double       m     = blk.mu_r[l] * r_star * fn;
      const double mcap  = i_star * wr / dt;
      m                  = m > mcap ? mcap : m;
      const double g     = -m / (rolls ? wr : 1.0);
      rx = rolls ? g * qx : 0.0, ry = rolls ? g * qy : 0.0, rz = rolls ? g * qz : 0.0;
    }
    // torques: -l n x ft on each grain plus the rolling torque (opposite on b)
    const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
    blk.fx[l] = fx, blk.fy[l] = fy, blk.fz[l] = fz;
    blk.tax[l] = (-la) * cx + rx, blk.tay[l] = (-la) * cy + ry, blk.taz[l] = (-la) * cz + rz;
    blk.tbx[l] = (-lb) * cx - rx, blk.tby[l] = (-lb) * cy - ry, blk.tbz[l] = (-lb) * cz - rz;
  }
}

/// The four forms of the kernel of one instruction set, as the dispatcher in contact_block.cpp
/// indexes them: [Cdt][Made].
struct BlockKernels {
  void (*f[2][2])(ContactBlock &, double);
};
#define TUMBLER_BLOCK_KERNELS                                                                                        \
  {                                                                                                                   \
    {{block_lanes<false, false>, block_lanes<false, true>}, {block_lanes<true, false>, block_lanes<true, true>}} \
  }

} // namespace tumbler::dem
