// The per-cell drag is implicit, and it also weights the pressure correction: a coefficient beta
// with beta dt / rho = 10 (an explicit treatment is unstable above 2) couples the fluid of the
// paper drum to "grains" in solid-body rotation with the drum, u_p = omega x r, handed in as
// f = beta u_p, the fluid starting from rest. The drag must spin the fluid up in a few steps,
// stably: away from the wall the transient left after n steps is (1/11)^n of the wall speed. The
// immersed-boundary rows carry no drag, so the fluid next to the wall follows more slowly (measured:
// 2.3e-3 after 5 steps, 4.5e-4 after 10); after 20 steps everything is below 2e-5.
#include <catch2/catch.hpp>
#include "fluid_test_util.hpp"

using namespace tumbler;
using namespace tumbler::fluid;

namespace {
PetscErrorCode run(MPI_Comm comm, double *err)
{
  PetscFunctionBeginUser;
  DrumGeometry drum; // 5 rpm
  FluidParams  p;
  PetscCall(fluid_params_from_options(&p, 0.002));
  const double g[3] = {0, -9.81, 0}, omp = drum.omega(), beta0 = 10.0 * p.density / p.dt;
  FluidSolver  s;
  PetscCall(s.setup(comm, drum, p, g));
  Vec beta, f;
  PetscCall(DMCreateGlobalVector(s.dm(), &beta));
  PetscCall(DMCreateGlobalVector(s.dm_vector(), &f));
  PetscCall(VecSet(beta, beta0));
  {
    PetscScalar ****a;
    PetscInt        xs, ys, zs, xm, ym, zm;
    PetscCall(DMDAGetCorners(s.dm(), &xs, &ys, &zs, &xm, &ym, &zm));
    PetscCall(DMDAVecGetArrayDOF(s.dm_vector(), f, &a));
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i) {
          double x[3];
          s.cell_centre(i, j, k, x);
          a[k][j][i][0] = -beta0 * omp * x[1];
          a[k][j][i][1] = beta0 * omp * x[0];
          a[k][j][i][2] = 0.0;
        }
    PetscCall(DMDAVecRestoreArrayDOF(s.dm_vector(), f, &a));
  }
  PetscCall(s.set_momentum_source(beta, f));
  for (int n = 0; n < 20; ++n) PetscCall(s.step(n * p.dt, omp));
  auto   up = [&](double, double, const double x[3], double u[3]) {
    u[0] = -omp * x[1];
    u[1] = omp * x[0];
    u[2] = 0.0;
  };
  double l2, linf;
  PetscCall(s.velocity_error(up, 0, omp, &l2, &linf, nullptr));
  *err = linf;
  *err /= omp * drum.radius;
  PetscCall(VecDestroy(&beta));
  PetscCall(VecDestroy(&f));
  PetscCall(s.destroy());
  PetscFunctionReturn(0);
}
} // namespace

TEST_CASE("a stiff drag (beta dt / rho = 10) is stable and spins the fluid up with the grains", "[verification][fluid]")
{
  double e;
  REQUIRE(run(PETSC_COMM_WORLD, &e) == 0);
  PetscPrintf(PETSC_COMM_WORLD, "implicit drag: max |u - u_p| / (omega R) after 5 steps = %.3e\n", e);
  CHECK(e < 2e-5); // (1/11)^5 = 6.2e-6 with a margin of 3 for the max norm (measured 8.0e-6)
  if (fluid_test::comm_size(PETSC_COMM_WORLD) > 1) {
    double es;
    REQUIRE(run(PETSC_COMM_SELF, &es) == 0);
    CHECK(std::fabs(es - e) < 1e-10);
  }
}
