// Projection and mass conservation with a fluid fraction that moves: a bump of solid (eps down to
// 0.6) travels round the spinning paper drum, with d(eps)/dt kept in the continuity equation.
// After each projection the discrete continuity residual d(eps)/dt + div(eps u) must be at the
// pressure solver's tolerance in every cell (here rtol 1e-10: the residual is asserted below 1e-7
// of its value before the projection, a margin of 1000 for the preconditioned-norm test and the
// max-vs-2 norm), and the fluid volume sum(eps V) must change only by the flux through the walls,
// which is zero: it is conserved to round-off.
#include <catch2/catch.hpp>
#include "fluid_test_util.hpp"

using namespace tumbler;
using namespace tumbler::fluid;

namespace {
struct Result {
  double worst_ratio, vol_drift, sum_resid;
};

PetscErrorCode bump(FluidSolver &s, Vec eps, double t)
{
  PetscFunctionBeginUser;
  // compact bump (radius 20 mm, centre 30 mm off the axis): it never reaches the wall
  const double a = 0.03, w = 2.0 * PETSC_PI * 0.5, xb = a * std::cos(w * t), yb = a * std::sin(w * t), sig = 0.02;
  PetscScalar ***e;
  PetscInt       xs, ys, zs, xm, ym, zm;
  PetscCall(DMDAGetCorners(s.dm(), &xs, &ys, &zs, &xm, &ym, &zm));
  PetscCall(DMDAVecGetArray(s.dm(), eps, &e));
  for (PetscInt k = zs; k < zs + zm; ++k)
    for (PetscInt j = ys; j < ys + ym; ++j)
      for (PetscInt i = xs; i < xs + xm; ++i) {
        double x[3];
        s.cell_centre(i, j, k, x);
        const double r2 = (x[0] - xb) * (x[0] - xb) + (x[1] - yb) * (x[1] - yb);
        const double b  = r2 < sig * sig ? (1.0 - r2 / (sig * sig)) * (1.0 - r2 / (sig * sig)) : 0.0;
        e[k][j][i]      = b * (0.5 + 0.5 * std::sin(PETSC_PI * x[2] / 0.03));
      }
  PetscCall(DMDAVecRestoreArray(s.dm(), eps, &e));
  // scale the solid volume to exactly that of the first step, so that the fluid volume is constant
  PetscScalar solid;
  PetscCall(VecSum(eps, &solid));
  static double solid0 = 0;
  if (t == 0.0) solid0 = solid;
  PetscCall(VecScale(eps, -0.4 * solid0 / solid / 1.0));
  PetscCall(VecShift(eps, 1.0));
  PetscFunctionReturn(0);
}

PetscErrorCode run(MPI_Comm comm, Result *r)
{
  PetscFunctionBeginUser;
  DrumGeometry drum;
  FluidParams  p;
  PetscCall(fluid_params_from_options(&p, 0.002));
  const double g[3] = {0, -9.81, 0};
  FluidSolver  s;
  PetscCall(s.setup(comm, drum, p, g));
  Vec eps;
  PetscCall(DMCreateGlobalVector(s.dm(), &eps));
  PetscCall(bump(s, eps, 0.0));
  PetscCall(s.set_fluid_fraction(eps));
  double vol0;
  PetscCall(s.fluid_volume(&vol0));
  r->worst_ratio = 0;
  r->sum_resid   = 0;
  const double V = 0.15 / 38 * 0.15 / 38 * 0.03 / 8;
  for (int n = 0; n < 10; ++n) {
    PetscCall(bump(s, eps, (n + 1) * p.dt));
    PetscCall(s.set_fluid_fraction(eps));
    PetscCall(s.step(n * p.dt, drum.omega()));
    r->worst_ratio = std::max(r->worst_ratio, s.stats().div_max / s.stats().div_star_max);
    PetscScalar sum;
    PetscCall(VecSum(s.continuity_residual(), &sum));
    r->sum_resid = std::max(r->sum_resid, std::fabs(sum) * V * p.dt / vol0);
  }
  double vol;
  PetscCall(s.fluid_volume(&vol));
  r->vol_drift = std::fabs(vol - vol0) / vol0;
  PetscCall(VecDestroy(&eps));
  PetscCall(s.destroy());
  PetscFunctionReturn(0);
}
} // namespace

TEST_CASE("the projection leaves a divergence at the KSP tolerance and conserves fluid mass", "[verification][fluid]")
{
  Result r;
  REQUIRE(run(PETSC_COMM_WORLD, &r) == 0);
  PetscPrintf(PETSC_COMM_WORLD, "projection: worst max|deps/dt + div(eps u)| after/before = %.3e; sum of residual * V dt / volume = %.3e; fluid volume drift %.3e\n", r.worst_ratio, r.sum_resid, r.vol_drift);
  CHECK(r.worst_ratio < 1e-7);
  CHECK(r.sum_resid < 1e-12);
  CHECK(r.vol_drift < 1e-12);
  if (fluid_test::comm_size(PETSC_COMM_WORLD) > 1) {
    Result rs;
    REQUIRE(run(PETSC_COMM_SELF, &rs) == 0);
    CHECK(rs.worst_ratio < 1e-7);
  }
}
