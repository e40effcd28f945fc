// Fluid at rest under gravity in the paper drum (not rotating) stays at rest and carries the
// hydrostatic pressure p = p0 - rho g y. The fluid fraction is made non-uniform (a smooth dip to
// 0.6, as a resting bed would give) and a drag coefficient is applied: neither may create motion.
#include <catch2/catch.hpp>
#include "fluid_test_util.hpp"

using namespace tumbler;
using namespace tumbler::fluid;

namespace {
struct Result {
  double umax, perr, gperr;
};

PetscErrorCode run(MPI_Comm comm, Result *r)
{
  PetscFunctionBeginUser;
  DrumGeometry drum;
  drum.rpm = 0.0;
  FluidParams p;
  PetscCall(fluid_params_from_options(&p, 0.002));
  const double gy = 9.81, g[3] = {0, -gy, 0};
  FluidSolver  s;
  PetscCall(s.setup(comm, drum, p, g));
  Vec eps, beta;
  PetscCall(DMCreateGlobalVector(s.dm(), &eps));
  PetscCall(VecDuplicate(eps, &beta));
  {
    PetscScalar ***e, ***b;
    PetscInt       xs, ys, zs, xm, ym, zm;
    PetscCall(DMDAGetCorners(s.dm(), &xs, &ys, &zs, &xm, &ym, &zm));
    PetscCall(DMDAVecGetArray(s.dm(), eps, &e));
    PetscCall(DMDAVecGetArray(s.dm(), beta, &b));
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i) {
          double x[3];
          s.cell_centre(i, j, k, x);
          const double bed = 1.0 / (1.0 + std::exp((x[1] + 0.03) / 0.005)); // 1 low in the drum, 0 above
          e[k][j][i]       = 1.0 - 0.4 * bed;
          b[k][j][i]       = 1e5 * bed;
        }
    PetscCall(DMDAVecRestoreArray(s.dm(), eps, &e));
    PetscCall(DMDAVecRestoreArray(s.dm(), beta, &b));
  }
  PetscCall(s.set_fluid_fraction(eps));
  PetscCall(s.set_momentum_source(beta, nullptr));
  for (int n = 0; n < 10; ++n) PetscCall(s.step(n * p.dt, 0.0));
  PetscReal umax;
  PetscCall(VecNorm(s.velocity(), NORM_INFINITY, &umax));
  r->umax = umax;
  // p + rho g y must be one constant p0 over the fluid
  Vec q;
  PetscCall(VecDuplicate(s.pressure(), &q));
  {
    const PetscScalar ***pp;
    PetscScalar ***a;
    PetscInt       xs, ys, zs, xm, ym, zm;
    PetscCall(DMDAGetCorners(s.dm(), &xs, &ys, &zs, &xm, &ym, &zm));
    PetscCall(DMDAVecGetArrayRead(s.dm(), s.pressure(), &pp));
    PetscCall(DMDAVecGetArray(s.dm(), q, &a));
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i) {
          double x[3];
          s.cell_centre(i, j, k, x);
          a[k][j][i] = pp[k][j][i] + p.density * gy * x[1];
        }
    PetscCall(DMDAVecRestoreArrayRead(s.dm(), s.pressure(), &pp));
    PetscCall(DMDAVecRestoreArray(s.dm(), q, &a));
  }
  PetscReal qmax, qmin;
  PetscCall(VecMax(q, nullptr, &qmax));
  PetscCall(VecMin(q, nullptr, &qmin));
  r->perr = (qmax - qmin) / (p.density * gy * drum.radius);
  PetscCall(VecDestroy(&q));
  // the gradient handed to the coupling (buoyancy) is grad p = rho g
  Vec gp;
  PetscCall(s.pressure_gradient(&gp));
  {
    const PetscScalar ****a;
    PetscInt             xs, ys, zs, xm, ym, zm;
    PetscCall(DMDAGetCorners(s.dm_vector(), &xs, &ys, &zs, &xm, &ym, &zm));
    PetscCall(DMDAVecGetArrayDOFRead(s.dm_vector(), gp, &a));
    double e = 0;
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i)
          for (int c = 0; c < 3; ++c) e = std::max(e, std::fabs(a[k][j][i][c] - p.density * g[c]));
    PetscCall(DMDAVecRestoreArrayDOFRead(s.dm_vector(), gp, &a));
    PetscCall(MPIU_Allreduce(&e, &r->gperr, 1, MPI_DOUBLE, MPI_MAX, comm));
    r->gperr /= p.density * gy;
  }
  PetscCall(VecDestroy(&eps));
  PetscCall(VecDestroy(&beta));
  PetscCall(s.destroy());
  PetscFunctionReturn(0);
}
} // namespace

TEST_CASE("fluid at rest under gravity stays at rest with a hydrostatic pressure", "[verification][fluid]")
{
  Result r;
  REQUIRE(run(PETSC_COMM_WORLD, &r) == 0);
  PetscPrintf(PETSC_COMM_WORLD, "hydrostatics: max |u| = %.3e m/s, spread of p + rho g y = %.3e rho g R, max |grad p - rho g| = %.3e rho g\n", r.umax, r.perr, r.gperr);
  CHECK(r.umax < 1e-10);  // the bound on the spurious velocity
  CHECK(r.perr < 1e-12);  // gravity is carried by the pressure: p0 - rho g y to round-off
  CHECK(r.gperr < 1e-10); // pressure_gradient() returns rho g
  if (fluid_test::comm_size(PETSC_COMM_WORLD) > 1) {
    Result rs;
    REQUIRE(run(PETSC_COMM_SELF, &rs) == 0);
    CHECK(rs.umax < 1e-10);
  }
}
