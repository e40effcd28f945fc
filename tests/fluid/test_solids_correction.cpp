// The solids correction (FluidSolver::set_solid_mobility): the projection counts the solid volume the
// grains' answer to it moves. In a uniform bed, eps = 0.5 and mobility q, the correction solves
// div((eps a + rho q) grad phi) = rho/dt S for the source S = d(eps)/dt (a = 1: no drag here, so that
// every face has the same coefficient up to the box walls; the drag's a is test_drag's), and the
// liquid's own share of the displaced volume is
//   div(eps u) = -(eps a / (eps a + rho q)) S                 in every cell, exactly (discretely),
// the rest, dt div(q grad phi), the grains' expected answer: the mixture's residual div(eps u) + S -
// dt div(q grad phi) is the solver's tolerance (stats().div_max). Without a mobility the liquid carries
// all of it, div(eps u) = -S. The scene: the paper drum's box with the immersed boundary off, liquid
// at rest, no gravity, eps stepped from 0.5 to 0.5 + 1e-4 cos(2 pi (i + 1/2)/n_x) cos(2 pi (j + 1/2)/n_y)
// (a zero-sum source, as a bed's own compaction gives) over one CFD step. The eps variation (2e-4
// relative) makes the face values of eps a differ from the uniform ones by as much, so the share is
// asserted to 1e-3 of max |S| (measured 3-5e-5); the residual to 1e-6 of it (rtol 1e-10; measured 2e-10).
#include <catch2/catch.hpp>
#include "fluid_test_util.hpp"

#include <algorithm>
#include <cmath>

using namespace tumbler;
using namespace tumbler::fluid;

namespace {

struct Result {
  double smax;     ///< max |S| [1/s]
  double share;    ///< max over cells of |div(eps u) + f S|, f the expected liquid share [1/s]
  double residual; ///< the solver's mixture residual, stats().div_max [1/s]
  double f;        ///< the expected share
};

PetscErrorCode run(MPI_Comm comm, double q0, Result *r)
{
  PetscFunctionBeginUser;
  DrumGeometry drum;
  drum.rpm = 0.0;
  FluidParams p;
  PetscCall(fluid_params_from_options(&p, 0.004));
  p.immersed_boundary    = false;
  p.ib_closed_projection = false;
  const double g[3] = {0, 0, 0}, e0 = 0.5, A = 1e-4;
  FluidSolver  s;
  PetscCall(s.setup(comm, drum, p, g));
  PetscInt n[3];
  s.grid_size(n);
  Vec eps, q;
  PetscCall(DMCreateGlobalVector(s.dm(), &eps));
  PetscCall(VecDuplicate(eps, &q));
  PetscCall(VecSet(eps, e0));
  PetscCall(VecSet(q, q0));
  PetscCall(s.set_fluid_fraction(eps)); // eps_old = 0.5: no history before the first step
  if (q0 > 0.0) PetscCall(s.set_solid_mobility(q));
  PetscInt xs, ys, zs, xm, ym, zm;
  PetscCall(DMDAGetCorners(s.dm(), &xs, &ys, &zs, &xm, &ym, &zm));
  {
    PetscScalar ***e;
    PetscCall(DMDAVecGetArray(s.dm(), eps, &e));
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i)
          e[k][j][i] = e0 + A * std::cos(2.0 * PETSC_PI * (i + 0.5) / n[0]) * std::cos(2.0 * PETSC_PI * (j + 0.5) / n[1]);
    PetscCall(DMDAVecRestoreArray(s.dm(), eps, &e));
  }
  PetscCall(s.step(0.0, 0.0)); // the first step: eps_old becomes 0.5
  PetscCall(s.set_fluid_fraction(eps));
  PetscCall(s.step(p.dt, 0.0)); // S = (eps - 0.5) / dt; the liquid was at rest (nothing moved it)
  const double a = 1.0;
  r->f           = e0 * a / (e0 * a + p.density * q0);
  r->residual    = s.stats().div_max;
  // div(eps u) with the solver's face values of eps, on the box's cells (its walls: u = 0 there)
  double h[3];
  s.spacing(h);
  Vec Ul, El;
  PetscCall(DMGetLocalVector(s.dm_vector(), &Ul));
  PetscCall(DMGetLocalVector(s.dm(), &El));
  PetscCall(DMGlobalToLocal(s.dm_vector(), s.velocity(), INSERT_VALUES, Ul));
  PetscCall(DMGlobalToLocal(s.dm(), s.fluid_fraction(), INSERT_VALUES, El));
  const PetscScalar ****u, ***ep;
  PetscCall(DMDAVecGetArrayDOFRead(s.dm_vector(), Ul, &u));
  PetscCall(DMDAVecGetArrayRead(s.dm(), El, &ep));
  double mx[2] = {0.0, 0.0}; // max |S|, max |div(eps u) + f S|
  for (PetscInt k = zs; k < zs + zm; ++k)
    for (PetscInt j = ys; j < ys + ym; ++j)
      for (PetscInt i = xs; i < xs + xm; ++i) {
        double dv = 0.0;
        for (int c = 0; c < 3; ++c) {
          PetscInt P[3] = {i, j, k}, M[3] = {i, j, k};
          P[c] += 1;
          M[c] -= 1;
          const double up = P[c] < n[c] ? u[k][j][i][c] : 0.0, um = M[c] >= 0 ? u[M[2]][M[1]][M[0]][c] : 0.0;
          const double fp = P[c] < n[c] ? 0.5 * (ep[k][j][i] + ep[P[2]][P[1]][P[0]]) : 0.0;
          const double fm = M[c] >= 0 ? 0.5 * (ep[k][j][i] + ep[M[2]][M[1]][M[0]]) : 0.0;
          dv += (fp * up - fm * um) / h[c];
        }
        const double S = (ep[k][j][i] - e0) / p.dt;
        mx[0]          = std::max(mx[0], std::fabs(S));
        mx[1]          = std::max(mx[1], std::fabs(dv + r->f * S));
      }
  PetscCall(DMDAVecRestoreArrayDOFRead(s.dm_vector(), Ul, &u));
  PetscCall(DMDAVecRestoreArrayRead(s.dm(), El, &ep));
  PetscCall(DMRestoreLocalVector(s.dm_vector(), &Ul));
  PetscCall(DMRestoreLocalVector(s.dm(), &El));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, mx, 2, MPI_DOUBLE, MPI_MAX, comm));
  r->smax  = mx[0];
  r->share = mx[1];
  for (Vec *v : {&eps, &q}) PetscCall(VecDestroy(v));
  PetscCall(s.destroy());
  PetscFunctionReturn(0);
}

} // namespace

TEST_CASE("with the solids correction the liquid carries its share eps a / (eps a + rho q) of the displaced volume", "[verification][fluid]")
{
  for (double q0 : {0.0, 4e-4, 2e-3}) {
    Result r{};
    REQUIRE(run(PETSC_COMM_WORLD, q0, &r) == 0);
    PetscPrintf(PETSC_COMM_WORLD, "q = %.1e m3/kg: liquid share f = %.4f, max |S| = %.3e 1/s, max |div(eps u) + f S| = %.3e 1/s (%.2e of it), mixture residual %.3e 1/s\n", q0, r.f, r.smax,
                r.share, r.share / r.smax, r.residual);
    CHECK(r.smax > 0.0);
    CHECK(r.share < 1e-3 * r.smax);
    CHECK(r.residual < 1e-6 * r.smax);
    if (q0 > 0.0) CHECK(r.f < 0.9); // the case does test a share away from one
  }
}
