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

// One lane is the loop's geometry before contact() (DemSolver::forces) and then contact() itself,
// the scalar form of contact_kernel.hpp that the wall loop also runs, and, when the constants are
// made here, grain_pair_const()'s expressions: keep the geometry and the constants the same
// expression for expression as the loop and grain_pair_const(), or the block stops giving their
// bits (test_contact_block). The constants are written out in scalars because GCC 12 does not
// vectorise the loop through grain_pair_const()'s returned aggregate ("no vectype").
template <class Rolling, bool Made> static void block_lanes(ContactBlock &blk, double dt)
{
  const int n = blk.n;
#pragma omp simd
  for (int l = 0; l < n; ++l) {
    // the pair's constants: given, or made as grain_pair_const() and pair_const() make them
    PairConst c;
    if constexpr (Made) {
      const double ra = blk.ra[l], rb = blk.rb[l], ma = blk.ma[l], mb = blk.mb[l], alpha = blk.alpha[l];
      const double ia = 0.4 * ma * ra * ra, ib = 0.4 * mb * rb * rb;
      c.r_star = ra * rb / (ra + rb), c.i_star = ia * ib / (ia + ib);
      const double m_star = ma * mb / (ma + mb);
      c.kn                = 4.0 / 3.0 * blk.e_star[l] * std::sqrt(c.r_star);
      c.cn                = alpha * std::sqrt(m_star * c.kn);
      c.kt1               = 8.0 * blk.g_star[l] * std::sqrt(c.r_star);
      c.ct                = alpha * std::sqrt(m_star * c.kt1);
    } else {
      c.kn = blk.kn[l], c.cn = blk.cn[l], c.kt1 = blk.kt1[l], c.ct = blk.ct[l], c.r_star = blk.r_star[l], c.i_star = blk.i_star[l];
    }
    c.mu_s = blk.mu_s[l], c.mu_r = blk.mu_r[l], c.dt = dt;
    // geometry: unit normal from b to a, overlap, lever arms, relative velocity of the contact point
    const double d = std::sqrt(blk.d2[l]), delta = (blk.ra[l] + blk.rb[l]) - d;
    const double inv = 1.0 / d;
    const double nx = inv * blk.dx[l], ny = inv * blk.dy[l], nz = inv * blk.dz[l];
    const double la = blk.ra[l] - 0.5 * delta, lb = blk.rb[l] - 0.5 * delta;
    const double wax = blk.wax[l], way = blk.way[l], waz = blk.waz[l], wbx = blk.wbx[l], wby = blk.wby[l], wbz = blk.wbz[l];
    const double ax = la * wax + lb * wbx, ay = la * way + lb * wby, az = la * waz + lb * wbz;
    const double vx = blk.vx[l] - (ay * nz - az * ny), vy = blk.vy[l] - (az * nx - ax * nz), vz = blk.vz[l] - (ax * ny - ay * nx);
    // the law
    double hx = blk.hx[l], hy = blk.hy[l], hz = blk.hz[l], fn, ftx, fty, ftz, rx, ry, rz;
    contact<Rolling>(c, delta, nx, ny, nz, vx, vy, vz, wax - wbx, way - wby, waz - wbz, hx, hy, hz, fn, ftx, fty, ftz, rx, ry, rz);
    blk.hx[l] = hx, blk.hy[l] = hy, blk.hz[l] = hz;
    // the force on a, and the torques: -l n x ft on each grain plus the rolling torque (opposite on b)
    const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
    blk.fx[l] = fn * nx + ftx, blk.fy[l] = fn * ny + fty, blk.fz[l] = fn * nz + ftz;
    blk.tax[l] = (-la) * cx + rx, blk.tay[l] = (-la) * cy + ry, blk.taz[l] = (-la) * cz + rz;
    blk.tbx[l] = (-lb) * cx - rx, blk.tby[l] = (-lb) * cy - ry, blk.tbz[l] = (-lb) * cz - rz;
  }
}

/// The forms of the kernel of one instruction set, as the dispatcher in contact_block.cpp indexes
/// them: [rolling model (its place in TUMBLER_ROLLING_MODELS)][Made].
struct BlockKernels {
  void (*f[rolling_model_count()][2])(ContactBlock &, double);
};
#define TUMBLER_BLOCK_ROW(name, type, text) {block_lanes<type, false>, block_lanes<type, true>},
#define TUMBLER_BLOCK_KERNELS                   \
  {                                             \
    {                                           \
      TUMBLER_ROLLING_MODELS(TUMBLER_BLOCK_ROW) \
    }                                           \
  }

} // namespace tumbler::dem
