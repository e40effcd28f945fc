// The per-cell drag is implicit, and it also weights the pressure correction: a coefficient beta
// with beta dt / rho = 10 (an explicit treatment is unstable above 2) couples the fluid of the
// paper drum to "grains" in solid-body rotation with the drum, u_p = omega x r, handed in as
// f = beta u_p on the cells whose centre is inside the drum (where the coupling hands them), the
// fluid starting from rest. The drag must spin the fluid up stably and hold it at u_p.
// Next to the wall a cell whose faces of a component are wall rows hands its f and beta to the
// fluid rows nearest it (FluidSolver::build_source_map: the liquid receives all of the reaction),
// so a face there settles at a mean of u_p over cell centres up to a cell away: a smear of order
// omega h / 2 there (h / (2 R) = 2.6e-2 of the wall speed on this grid; measured 2.35e-2), which is
// not divergence free, and the pressure that answers it reaches the interior. Asserted after 60
// steps: within 0.05 of the wall speed everywhere, within 5e-3 more than three cells from the wall
// (measured 3.0e-3; 1000 steps give 2.35e-2 and 2.97e-3: steady). With the drag dropped on the wall
// rows instead (the fluid before), the points three cells in were within 8e-6 after 5 steps, but up
// to half the reaction of a cell by the wall never reached the liquid.
#include <catch2/catch.hpp>
#include "fluid_test_util.hpp"

#include <algorithm>
#include <cmath>

using namespace tumbler;
using namespace tumbler::fluid;

namespace {
constexpr int NSTEPS = 60; // steps run (the state is steady within 1e-3 of the wall speed by then: 1000 steps change it by less)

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
  {
    PetscScalar ****a, ***b;
    PetscInt        xs, ys, zs, xm, ym, zm;
    PetscCall(DMDAGetCorners(s.dm(), &xs, &ys, &zs, &xm, &ym, &zm));
    PetscCall(DMDAVecGetArrayDOF(s.dm_vector(), f, &a));
    PetscCall(DMDAVecGetArray(s.dm(), beta, &b));
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i) {
          double x[3];
          s.cell_centre(i, j, k, x);
          const bool in = s.in_fluid(x[0], x[1]);
          b[k][j][i]    = in ? beta0 : 0.0;
          a[k][j][i][0] = -beta0 * omp * x[1];
          a[k][j][i][1] = beta0 * omp * x[0];
          a[k][j][i][2] = 0.0;
          for (int c = 0; c < 2; ++c) a[k][j][i][c] *= in ? 1.0 : 0.0;
        }
    PetscCall(DMDAVecRestoreArrayDOF(s.dm_vector(), f, &a));
    PetscCall(DMDAVecRestoreArray(s.dm(), beta, &b));
  }
  PetscCall(s.set_momentum_source(beta, f));
  // the transient: the change of u from step n to the steady state (step 60), at n = 5 and 10
  Vec u5, u10;
  PetscCall(VecDuplicate(s.velocity(), &u5));
  PetscCall(VecDuplicate(s.velocity(), &u10));
  for (int n = 0; n < NSTEPS; ++n) {
    PetscCall(s.step(n * p.dt, omp));
    if (n == 4) PetscCall(VecCopy(s.velocity(), u5));
    if (n == 9) PetscCall(VecCopy(s.velocity(), u10));
  }
  PetscCall(VecAXPY(u5, -1.0, s.velocity()));
  PetscCall(VecAXPY(u10, -1.0, s.velocity()));
  PetscCall(VecNorm(u5, NORM_INFINITY, &err[2]));
  PetscCall(VecNorm(u10, NORM_INFINITY, &err[3]));
  err[2] /= omp * drum.radius;
  err[3] /= omp * drum.radius;
  PetscCall(VecDestroy(&u5));
  PetscCall(VecDestroy(&u10));
  auto   up = [&](double, double, const double x[3], double u[3]) {
    u[0] = -omp * x[1];
    u[1] = omp * x[0];
    u[2] = 0.0;
  };
  double l2, linf;
  PetscCall(s.velocity_error(up, 0, omp, &l2, &linf, nullptr));
  err[1] = linf / (omp * drum.radius);
  { // the interior: velocity points more than three cells from the wall
    double           h[3], mx = 0.0;
    const PetscScalar ****u;
    PetscInt         xs, ys, zs, xm, ym, zm;
    s.spacing(h);
    PetscCall(DMDAGetCorners(s.dm(), &xs, &ys, &zs, &xm, &ym, &zm));
    PetscCall(DMDAVecGetArrayDOFRead(s.dm_vector(), s.velocity(), &u));
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i)
          for (int c = 0; c < 3; ++c) {
            double x[3], ue[3];
            s.cell_centre(i, j, k, x);
            x[c] += 0.5 * h[c];
            if (std::hypot(x[0] - drum.cx, x[1] - drum.cy) > drum.radius - 3.0 * h[0]) continue;
            up(0, omp, x, ue);
            mx = std::max(mx, std::fabs(u[k][j][i][c] - ue[c]));
          }
    PetscCall(DMDAVecRestoreArrayDOFRead(s.dm_vector(), s.velocity(), &u));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &mx, 1, MPI_DOUBLE, MPI_MAX, comm));
    err[0] = mx / (omp * drum.radius);
  }
  PetscCall(VecDestroy(&beta));
  PetscCall(VecDestroy(&f));
  PetscCall(s.destroy());
  PetscFunctionReturn(0);
}
} // namespace

TEST_CASE("a stiff drag (beta dt / rho = 10) is stable and spins the fluid up with the grains", "[verification][fluid]")
{
  double e[4];
  REQUIRE(run(PETSC_COMM_WORLD, e) == 0);
  PetscPrintf(PETSC_COMM_WORLD, "implicit drag: max |u - u_p| / (omega R) after 60 steps: %.3e more than three cells from the wall, %.3e everywhere; max |u^n - u^60| / (omega R) at n = 5: %.3e, n = 10: %.3e\n", e[0], e[1], e[2], e[3]);
  CHECK(e[0] < 5e-3);
  CHECK(e[1] < 0.05);
  if (fluid_test::comm_size(PETSC_COMM_WORLD) > 1) {
    double es[4];
    REQUIRE(run(PETSC_COMM_SELF, es) == 0);
    CHECK(std::fabs(es[0] - e[0]) < 1e-10);
    CHECK(std::fabs(es[1] - e[1]) < 1e-10);
  }
}
