// Fixed bed with an imposed superficial flow: the pressure drop over the bed is Ergun's,
//   -dp/dy = 150 mu (1-eps)^2 U / (eps^3 d^2) + 1.75 rho (1-eps) U^2 / (eps^3 d),
// at low (Re_p = rho U d / mu = 0.5) and moderate (Re_p = 30) Reynolds number.
//
// Scene: the fluid's immersed boundary is off, so the box walls are the boundary, and every box
// wall moves with the plug u = (0, U, 0) (FluidSolver::set_boundary_velocity): flow along y. A
// simple cubic lattice, 2 x 2 x 2 grains in every cell of the middle rows j in [4, 12) of a
// 16 x 16 x 4 grid, fills the whole cross-section; with the centre kernel (-voidfrac_type centre)
// every bed cell holds the same 8 grain volumes, so eps = 1 - 8 V / V_c is uniform in the bed
// (0.5 here, the lattice spacing 1.0155 d: no two grains touch). The grains are held fixed: the
// DEM is not stepped; each CFD step is deposit, fluid step, interpolate and n_sub calls of
// Coupling::add (cpltest::fixed_bed_step), so the grains see the fluid and hand the fluid the
// reaction of a resting bed. Gravity is 0, so fluid.pressure() is the dynamic pressure only.
//
// Why this gives Ergun: in the bed the steady fluid is the plug u = U/eps, and model A reads
//   0 = -eps dp/dy - n K_A u,     n = (1-eps)/V grains per volume, K_A = eps K_gidaspow,
// so -dp/dy = n K_gidaspow u = beta u / eps, and with Gidaspow's Ergun branch (eps <= 0.8) and
// u = U/eps this is Ergun's expression exactly. The pressure drop is measured between the cell
// rows j = 5 and j = 10 (plane averages), one row inside each end of the bed, where the bed is
// uniform along y. What separates the measured value from Ergun is the wall: the side walls move
// at U, the plug in the bed at U/eps = 2 U, so the walls hold the fluid back through a shear layer
// of about the Brinkman length sqrt(mu eps / (n K_A)) (~0.1 d here, far below a cell) and the
// pressure drop carries that wall shear too (measured: +0.13 % at Re_p 0.5, +0.08 % at 30; the
// pressure is uniform across a plane to 4e-5 of the drop). The 2 % tolerance of the Gidaspow cases
// allows for it with a margin; a wrong eps factor in the coupling (model B forces in model A give
// twice the drop), a kernel that loses volume or a reaction of the wrong size would be off by
// tens of percent. The CFD step does not enter the steady state (no time error, see the fluid
// notes); the run stops when the drop changes by < 1e-9 relative over 10 steps (55-105 steps).
//
// Di Felice and Beetstra are other published closures of the same bed: they are run through the
// same scene, asserted against their own fixed-bed prediction -dp/dy = n K_A(eps, U/eps) U/eps^2
// (2 %, the same wall allowance), and against Ergun only within 30 %: at eps = 0.5 Beetstra's
// Stokes-limit drag is 23 % above Ergun's (eps^2 F = 0.25 (10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi)))
// = 5.13 against Ergun's 150 phi/18 = 4.17) and Di Felice's 25 % below (0.96 eps^-1.7 = 3.12
// against 4.17); measured: Beetstra +21.8 % at Re_p 0.5 and +5.3 % at 30, Di Felice -19.0 % and
// -17.0 % (its chi falls from 3.7 with Re). 30 % holds both with a margin and still catches an eps
// factor off by one power (a factor 2 at eps = 0.5).
#include <catch2/catch.hpp>

#include "coupling_test_util.hpp"

#include <cmath>
#include <cstdio>

using namespace tumbler;

namespace {

constexpr PetscInt nx = 16, ny = 16, nz = 4, bed_lo = 4, bed_hi = 12, row_a = 5, row_b = 10, m_per_cell = 2;

struct Result {
  double eps, U, re, dpdy, ergun, law, cross_var;
  int    steps;
};

Result run_bed(const char *drag, double re_p)
{
  const double d = 1e-3, rho_f = 1000.0, mu = 1e-3, eps_target = 0.5;
  const double a = d * std::cbrt(PETSC_PI / (6.0 * (1.0 - eps_target))); // lattice spacing
  const double h = m_per_cell * a, U = re_p * mu / (rho_f * d);
  DrumGeometry drum;
  drum.radius = 0.5 * nx * h;
  drum.length = nz * h;
  drum.rpm    = 0.0;
  dem::DemParams dp;
  dp.species        = {dem::Species{2500.0, d, 0}};
  dp.material.young = 5e6;
  dp.dt             = 5e-5;
  dp.gravity[0] = dp.gravity[1] = dp.gravity[2] = 0.0;
  fluid::FluidParams fp;
  fp.density           = rho_f;
  fp.viscosity         = mu;
  fp.cell              = h;
  fp.dt                = 1e-3;
  fp.immersed_boundary = false;
  coupling::CouplingParams cp;
  cp.drag_name     = drag;
  cp.voidfrac      = coupling::VoidfracKernel::centre;
  cp.voidfrac_name = "centre";
  cp.interpolation = coupling::Interpolation::cell;
  cpltest::Rig rig;
  REQUIRE(rig.setup(PETSC_COMM_WORLD, dp, fp, cp, drum) == 0);
  PetscInt n[3];
  double   hh[3], c0[3], x0[3];
  rig.fluid.grid_size(n);
  rig.fluid.spacing(hh);
  rig.fluid.cell_centre(0, 0, 0, c0);
  REQUIRE((n[0] == nx && n[1] == ny && n[2] == nz));
  for (int q = 0; q < 3; ++q) x0[q] = c0[q] - 0.5 * hh[q];
  const PetscInt lo[3] = {0, bed_lo, 0}, hi[3] = {nx, bed_hi, nz};
  REQUIRE(rig.dem.add(cpltest::cell_lattice(x0, hh, lo, hi, m_per_cell, 0.5 * d)) == 0);
  REQUIRE(rig.fluid.set_boundary_velocity([U](double, double, const double *, double u[3]) {
    u[0] = 0.0;
    u[1] = U;
    u[2] = 0.0;
  }) == 0);
  REQUIRE(rig.fluid.set_velocity([U](double, double, const double *, double u[3]) {
    u[0] = 0.0;
    u[1] = U;
    u[2] = 0.0;
  }, 0.0, 0.0) == 0);
  REQUIRE(rig.start() == 0);

  std::vector<double> p, e;
  auto                row_mean = [&](const std::vector<double> &f, PetscInt j, double *mn, double *mx) {
    double s = 0.0;
    *mn = 1e300;
    *mx = -1e300;
    for (PetscInt k = 0; k < nz; ++k)
      for (PetscInt i = 0; i < nx; ++i) {
        const double v = f[(size_t)(i + nx * (j + ny * k))];
        s += v;
        *mn = std::min(*mn, v);
        *mx = std::max(*mx, v);
      }
    return s / (nx * nz);
  };
  double dpdy = 0.0, hist[11] = {0};
  int    step = 0;
  const int max_steps = 600;
  for (; step < max_steps; ++step) {
    REQUIRE(cpltest::fixed_bed_step(rig, step * fp.dt) == 0);
    REQUIRE(cpltest::gather_natural(rig.fluid.dm(), rig.fluid.pressure(), &p) == 0);
    double mn, mx;
    dpdy            = (row_mean(p, row_b, &mn, &mx) - row_mean(p, row_a, &mn, &mx)) / ((row_b - row_a) * hh[1]);
    hist[step % 11] = dpdy;
    if (step >= 20 && std::fabs(dpdy - hist[(step + 1) % 11]) < 1e-9 * std::fabs(dpdy)) break;
  }
  REQUIRE(cpltest::gather_natural(rig.fluid.dm(), rig.fluid.fluid_fraction(), &e) == 0);
  // the bed's fluid fraction as deposited: one value over every bed cell
  double emn = 1e300, emx = -1e300;
  for (PetscInt k = 0; k < nz; ++k)
    for (PetscInt j = bed_lo; j < bed_hi; ++j)
      for (PetscInt i = 0; i < nx; ++i) {
        const double v = e[(size_t)(i + nx * (j + ny * k))];
        emn            = std::min(emn, v);
        emx            = std::max(emx, v);
      }
  CHECK(emx - emn < 1e-14);
  const double eps = emn;
  // pressure variation across the cross-section at the two planes, over the drop between them
  double pa_mn, pa_mx, pb_mn, pb_mx;
  row_mean(p, row_a, &pa_mn, &pa_mx);
  row_mean(p, row_b, &pb_mn, &pb_mx);
  const double drop = -dpdy * (row_b - row_a) * hh[1];
  const double var  = std::max(pa_mx - pa_mn, pb_mx - pb_mn) / drop;
  const double ergun = 150.0 * mu * (1 - eps) * (1 - eps) * U / (eps * eps * eps * d * d) + 1.75 * rho_f * (1 - eps) * U * U / (eps * eps * eps * d);
  // the law's own fixed-bed answer under model A: -dp/dy = n K_A(eps, u) u / eps, u = U/eps
  const double V = PETSC_PI * d * d * d / 6.0, nV = 1.0 - eps, u = U / eps;
  const double KA = rig.cpl.coefficient(coupling::DragInput{eps, d, u, rho_f, mu});
  const double law = nV / V * KA * u / eps;
  REQUIRE(rig.destroy() == 0);
  return {eps, U, re_p, -dpdy, ergun, law, var, step + 1};
}

} // namespace

TEST_CASE("a fixed bed gives Ergun's pressure drop", "[verification]")
{
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  for (double re : {0.5, 30.0})
    for (const char *drag : {"gidaspow", "di_felice", "beetstra"}) {
      const Result r  = run_bed(drag, re);
      const double eE = r.dpdy / r.ergun - 1.0, eL = r.dpdy / r.law - 1.0;
      PetscPrintf(PETSC_COMM_WORLD,
                  "%d ranks, %-9s Re_p %4.1f (U = %.4g m/s), eps %.6f: -dp/dy = %.6g Pa/m after %d steps; Ergun %.6g (%+.3f %%); the law's own bed %.6g (%+.3f %%); "
                  "pressure spread across a plane / drop %.2e\n",
                  size, drag, r.re, r.U, r.eps, r.dpdy, r.steps, r.ergun, 100 * eE, r.law, 100 * eL, r.cross_var);
      CHECK(std::fabs(r.eps - 0.5) < 1e-3);
      CHECK(std::fabs(eL) < 0.02);
      if (std::string(drag) == "gidaspow") CHECK(std::fabs(eE) < 0.02);
      else CHECK(std::fabs(eE) < 0.30);
    }
}
