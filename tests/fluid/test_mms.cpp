// Manufactured solution in a box (no immersed boundary): the steady forced Taylor-Green vortex
//   u = U sin(kx) cos(ky), v = -U cos(kx) sin(ky), w = 0, p = rho U^2/4 (cos 2kx + cos 2ky),
// k = pi/L, held steady by the force f = 2 mu k^2 u (which balances the viscous decay; the
// advection is balanced by the pressure). It is an exact solution of the Navier-Stokes
// equations, so the full non-linear scheme is exercised: advection (van Leer), implicit
// viscosity, projection, Dirichlet box walls (tangential by reflection). At steady state an
// incremental projection carries no time error, so the error is the spatial one; the test
// asserts second order for u and for p on grids 12, 24, 48.
#include <catch2/catch.hpp>
#include "fluid_test_util.hpp"

using namespace tumbler;
using namespace tumbler::fluid;

namespace {
const double L = 1.0, U0 = 1.0, kk = PETSC_PI / L, rho = 1.0, mu = 0.2;

void tg(double, double, const double x[3], double u[3])
{
  u[0] = U0 * std::sin(kk * x[0]) * std::cos(kk * x[1]);
  u[1] = -U0 * std::cos(kk * x[0]) * std::sin(kk * x[1]);
  u[2] = 0.0;
}

struct Result {
  double eu, ep, div;
};

PetscErrorCode run(MPI_Comm comm, PetscInt N, Result *r, bool explicit_viscosity = false, double dt = 0.0)
{
  PetscFunctionBeginUser;
  DrumGeometry box; // the bounding box [0, L]^2 x [0, 2h]
  box.radius = 0.5 * L;
  box.cx = box.cy = 0.5 * L;
  box.length      = 2.0 * L / N;
  box.rpm         = 0.0;
  FluidParams p;
  p.density           = rho;
  p.viscosity         = mu;
  p.cell              = L / N;
  p.dt                = dt > 0 ? dt : 0.4 * p.cell / U0; // CFL 0.4
  p.viscous_implicit  = !explicit_viscosity;
  p.immersed_boundary = false;
  const double g[3]   = {0, 0, 0};
  FluidSolver  s;
  PetscCall(s.setup(comm, box, p, g));
  PetscCall(s.set_boundary_velocity(tg));
  PetscCall(s.set_velocity(tg, 0.0, 0.0));
  Vec f;
  PetscCall(DMCreateGlobalVector(s.dm_vector(), &f));
  {
    PetscScalar ****a;
    PetscInt        xs, ys, zs, xm, ym, zm;
    PetscCall(DMDAGetCorners(s.dm_vector(), &xs, &ys, &zs, &xm, &ym, &zm));
    PetscCall(DMDAVecGetArrayDOF(s.dm_vector(), f, &a));
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i) {
          double x[3], u[3];
          s.cell_centre(i, j, k, x);
          tg(0, 0, x, u);
          for (int c = 0; c < 3; ++c) a[k][j][i][c] = 2.0 * mu * kk * kk * u[c];
        }
    PetscCall(DMDAVecRestoreArrayDOF(s.dm_vector(), f, &a));
  }
  PetscCall(s.set_momentum_source(nullptr, f));
  PetscCall(VecDestroy(&f));
  // starting from the exact field, what is left to decay is the discretisation error itself; its
  // slowest mode goes like exp(-2 nu k^2 t): 1.5 s is 6 e-folds, 0.25 % of it is left
  const double t_end = 1.5;
  const int    nst   = (int)std::ceil(t_end / p.dt);
  for (int n = 0; n < nst; ++n) PetscCall(s.step(n * p.dt, 0.0));
  double l2, linf;
  PetscCall(s.velocity_error(tg, 0, 0, &l2, &linf, nullptr));
  r->eu  = l2 / U0;
  r->div = s.stats().div_max;
  // pressure up to a constant: compare deviations from the mean over the cells
  Vec pe;
  PetscCall(VecDuplicate(s.pressure(), &pe));
  {
    PetscScalar ***a;
    PetscInt       xs, ys, zs, xm, ym, zm;
    PetscCall(DMDAGetCorners(s.dm(), &xs, &ys, &zs, &xm, &ym, &zm));
    PetscCall(DMDAVecGetArray(s.dm(), pe, &a));
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i) {
          double x[3];
          s.cell_centre(i, j, k, x);
          a[k][j][i] = 0.25 * rho * U0 * U0 * (std::cos(2 * kk * x[0]) + std::cos(2 * kk * x[1]));
        }
    PetscCall(DMDAVecRestoreArray(s.dm(), pe, &a));
  }
  PetscInt ncell;
  PetscCall(VecGetSize(pe, &ncell));
  PetscScalar m1, m2;
  PetscCall(VecSum(pe, &m1));
  PetscCall(VecSum(s.pressure(), &m2));
  PetscCall(VecAXPY(pe, -1.0, s.pressure()));
  PetscCall(VecShift(pe, -(m1 - m2) / ncell));
  PetscReal n2;
  PetscCall(VecNorm(pe, NORM_2, &n2));
  r->ep = n2 / std::sqrt((double)ncell) / (rho * U0 * U0);
  PetscCall(VecDestroy(&pe));
  PetscCall(s.destroy());
  PetscFunctionReturn(0);
}
} // namespace

TEST_CASE("steady Taylor-Green vortex in a box converges at second order", "[verification][fluid]")
{
  if (fluid_test::comm_size(PETSC_COMM_WORLD) > 1) {
    // on N ranks: the coarse grid must give the serial answer (computed here on each rank alone),
    // to the KSP tolerance (the block preconditioners differ with the partition)
    Result rp, rs;
    REQUIRE(run(PETSC_COMM_WORLD, 12, &rp) == 0);
    REQUIRE(run(PETSC_COMM_SELF, 12, &rs) == 0);
    PetscPrintf(PETSC_COMM_WORLD, "MMS N=12 on all ranks: e_u %.10e e_p %.10e; serial: e_u %.10e e_p %.10e\n", rp.eu, rp.ep, rs.eu, rs.ep);
    CHECK(fluid_test::rel_diff(rs.eu, rp.eu) < 1e-6);
    CHECK(fluid_test::rel_diff(rs.ep, rp.ep) < 1e-6);
    return;
  }
  const PetscInt N[3] = {12, 24, 48};
  Result         r[3];
  for (int i = 0; i < 3; ++i) {
    REQUIRE(run(PETSC_COMM_WORLD, N[i], &r[i]) == 0);
    PetscPrintf(PETSC_COMM_WORLD, "MMS N=%d: |e_u|_2/U = %.4e  |e_p|_2/(rho U^2) = %.4e  max div = %.2e\n", (int)N[i], r[i].eu, r[i].ep, r[i].div);
  }
  const double ou1 = fluid_test::order(r[0].eu, r[1].eu, 2), ou2 = fluid_test::order(r[1].eu, r[2].eu, 2);
  const double op1 = fluid_test::order(r[0].ep, r[1].ep, 2), op2 = fluid_test::order(r[1].ep, r[2].ep, 2);
  PetscPrintf(PETSC_COMM_WORLD, "MMS observed order: u %.3f %.3f, p %.3f %.3f\n", ou1, ou2, op1, op2);
  // second order asserted for both pairs and both fields, with 0.15 of slack for the van Leer
  // limiter, which clips at the extrema of the vortex (measured: u ~4, superconvergent on this
  // symmetric solution; p ~2.3)
  CHECK(ou1 > 1.85);
  CHECK(ou2 > 1.85);
  CHECK(op1 > 1.85);
  CHECK(op2 > 1.85);
  CHECK(r[2].div < 1e-10);
}

TEST_CASE("explicit viscosity: the start-up limit is checked and the steady state is the implicit one", "[verification][fluid]")
{
  Result ri, re;
  REQUIRE(run(PETSC_COMM_WORLD, 12, &ri) == 0);
  // nu dt sum(1/h^2) = 0.2 * 0.005 * 3 * 144 = 0.43 <= 0.5
  REQUIRE(run(PETSC_COMM_WORLD, 12, &re, true, 0.005) == 0);
  PetscPrintf(PETSC_COMM_WORLD, "MMS N=12 explicit viscosity: e_u %.6e e_p %.6e (implicit: %.6e %.6e)\n", re.eu, re.ep, ri.eu, ri.ep);
  // the same discrete steady state; what differs is the transient left (0.25 % of the error)
  CHECK(fluid_test::rel_diff(re.eu, ri.eu) < 1e-2);
  CHECK(fluid_test::rel_diff(re.ep, ri.ep) < 1e-2);
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  Result bad;
  CHECK(run(PETSC_COMM_WORLD, 12, &bad, true, 0.01) == PETSC_ERR_USER_INPUT); // 0.86 > 0.5
  PetscPopErrorHandler();
}
