// FluidSolver::viscous_stress_divergence, div tau = mu (lap u + (1/3) grad div u) at the cell centres
// (the Newtonian, deviatoric stress):
// - solid-body rotation in the paper drum (immersed boundary on) has no stress: zero to round-off;
// - u = (a y^2, 0, 0) in a box (immersed boundary off, the same field on the walls) gives 2 a mu in
//   every cell, to round-off (the stencils are exact on quadratics, the quadratic wall ghost too);
// - a smooth compressible field (three plane waves, div u != 0: the form mu (lap u + grad div u)
//   misses it by mu (2/3) grad div u, up to 0.55 of the answer's max, and fails) converges at second order in the cells off the
//   box walls (measured 1.94, 1.98 on N = 8, 16, 32); the wall cells are first order asymptotically
//   (the quadratic ghost's O(h^3) over h^2; measured 1.91, 1.81 in the max over all cells, falling).
// On 2 ranks the field must equal the serial one (no solve involved: to round-off).
#include "fluid_test_util.hpp"
#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

using namespace tumbler;
using namespace tumbler::fluid;

namespace {

const double mu = 0.3;

/// Max over cells of |div tau - exact| (and of |exact|), over the fluid cells with @p keep(i, j, k, x).
template <class Exact, class Keep> PetscErrorCode max_error(FluidSolver &s, MPI_Comm comm, Exact exact, Keep keep, double *err, double *scale, PetscInt *ncells)
{
  PetscFunctionBeginUser;
  Vec dt;
  PetscCall(s.viscous_stress_divergence(&dt));
  const PetscScalar ****a;
  PetscInt              xs, ys, zs, xm, ym, zm;
  PetscCall(DMDAGetCorners(s.dm(), &xs, &ys, &zs, &xm, &ym, &zm));
  PetscCall(DMDAVecGetArrayDOFRead(s.dm_vector(), dt, &a));
  double loc[3] = {0, 0, 0};
  for (PetscInt k = zs; k < zs + zm; ++k)
    for (PetscInt j = ys; j < ys + ym; ++j)
      for (PetscInt i = xs; i < xs + xm; ++i) {
        double x[3], e[3];
        s.cell_centre(i, j, k, x);
        if (!keep(i, j, k, x))
          continue;
        exact(x, e);
        for (int c = 0; c < 3; ++c) {
          loc[0] = std::max(loc[0], std::fabs(a[k][j][i][c] - e[c]));
          loc[1] = std::max(loc[1], std::fabs(e[c]));
        }
        loc[2] += 1.0;
      }
  PetscCall(DMDAVecRestoreArrayDOFRead(s.dm_vector(), dt, &a));
  double glob[2], n;
  PetscCallMPI(MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_MAX, comm));
  PetscCallMPI(MPI_Allreduce(&loc[2], &n, 1, MPI_DOUBLE, MPI_SUM, comm));
  *err    = glob[0];
  *scale  = glob[1];
  *ncells = (PetscInt)n;
  PetscFunctionReturn(0);
}

/// A unit box [0, 1]^3 (the drum's bounding box with R = 1/2, W = 1) of N^3 cells, no immersed boundary.
PetscErrorCode box_solver(MPI_Comm comm, PetscInt N, FluidSolver *s)
{
  PetscFunctionBeginUser;
  DrumGeometry box;
  box.radius = 0.5;
  box.cx = box.cy = 0.5;
  box.length      = 1.0;
  box.rpm         = 0.0;
  FluidParams p;
  p.viscosity         = mu;
  p.cell              = 1.0 / N;
  p.immersed_boundary = false;
  const double g[3]   = {0, 0, 0};
  PetscCall(s->setup(comm, box, p, g));
  PetscFunctionReturn(0);
}

// three plane waves u_a = A_a sin(k_a . x + phi_a), not divergence-free
const double A[3] = {1.0, 0.7, 0.5}, phi[3] = {0.3, 1.1, -0.4};
const double K[3][3] = {{2.0, 1.5, 1.0}, {1.0, 2.5, 1.5}, {1.5, 1.0, 2.0}};

double arg(int a, const double x[3])
{
  return K[a][0] * x[0] + K[a][1] * x[1] + K[a][2] * x[2] + phi[a];
}

void waves(double, double, const double x[3], double u[3])
{
  for (int a = 0; a < 3; ++a)
    u[a] = A[a] * std::sin(arg(a, x));
}

// lap u_a = -|k_a|^2 u_a; d_a div u = -sum_b A_b k_b,b k_b,a sin(k_b . x + phi_b)
void waves_div_tau(const double x[3], double t[3])
{
  for (int a = 0; a < 3; ++a) {
    const double k2 = K[a][0] * K[a][0] + K[a][1] * K[a][1] + K[a][2] * K[a][2];
    double       gd = 0.0;
    for (int b = 0; b < 3; ++b)
      gd -= A[b] * K[b][b] * K[b][a] * std::sin(arg(b, x));
    t[a] = mu * (-k2 * A[a] * std::sin(arg(a, x)) + gd / 3.0);
  }
}

struct WaveErr {
  double interior, all, scale;
};

PetscErrorCode wave_error(MPI_Comm comm, PetscInt N, WaveErr *r)
{
  PetscFunctionBeginUser;
  FluidSolver s;
  PetscCall(box_solver(comm, N, &s));
  PetscCall(s.set_boundary_velocity(waves));
  PetscCall(s.set_velocity(waves, 0.0, 0.0));
  PetscInt n;
  auto     interior = [&](PetscInt i, PetscInt j, PetscInt k, const double *) { return i > 0 && j > 0 && k > 0 && i < N - 1 && j < N - 1 && k < N - 1; };
  auto     every    = [](PetscInt, PetscInt, PetscInt, const double *) { return true; };
  PetscCall(max_error(s, comm, waves_div_tau, interior, &r->interior, &r->scale, &n));
  PetscCall(max_error(s, comm, waves_div_tau, every, &r->all, &r->scale, &n));
  PetscCall(s.destroy());
  PetscFunctionReturn(0);
}

} // namespace

TEST_CASE("viscous stress divergence: zero for solid-body rotation in the drum", "[verification][fluid]")
{
  MPI_Comm     comm = PETSC_COMM_WORLD;
  DrumGeometry drum; // the paper drum, 5 rpm
  FluidParams  p;
  p.viscosity       = mu;
  p.cell            = 0.004;
  const double g[3] = {0, -9.81, 0}, om = drum.omega();
  FluidSolver  s;
  REQUIRE(s.setup(comm, drum, p, g) == 0);
  auto rigid = [](double, double w, const double x[3], double u[3]) {
    u[0] = -w * x[1];
    u[1] = w * x[0];
    u[2] = 0.0;
  };
  REQUIRE(s.set_velocity(rigid, 0.0, om) == 0);
  double hh[3];
  s.spacing(hh);
  const double h = hh[0], R = drum.radius;
  // away from the wall: the stencil (two cells) stays off the forcing points
  auto     inner = [&](PetscInt, PetscInt, PetscInt, const double x[3]) { return std::hypot(x[0], x[1]) < R - 3.0 * h; };
  auto     zero  = [](const double *, double t[3]) { t[0] = t[1] = t[2] = 0.0; };
  double   err = 0, scale = 0;
  PetscInt n = 0;
  REQUIRE(max_error(s, comm, zero, inner, &err, &scale, &n) == 0);
  const double ref = mu * om * R / (h * h); // the size of one term of the stencil
  PetscPrintf(comm, "solid-body rotation: max |div tau| = %.3e N/m3 over %d cells away from the wall (mu omega R / h^2 = %.3e)\n", err, (int)n, ref);
  CHECK(n > 1000);
  CHECK(err <= 1e-12 * ref);
  // in every cell (the solid ones hold 0; the linear field is exact through the forcing points and the caps' ghosts)
  auto every = [](PetscInt, PetscInt, PetscInt, const double *) { return true; };
  REQUIRE(max_error(s, comm, zero, every, &err, &scale, &n) == 0);
  PetscPrintf(comm, "solid-body rotation: max |div tau| = %.3e N/m3 over all %d cells\n", err, (int)n);
  CHECK(err <= 1e-12 * ref);
  REQUIRE(s.destroy() == 0);
}

TEST_CASE("viscous stress divergence: u = (a y^2, 0, 0) gives 2 a mu", "[verification][fluid]")
{
  MPI_Comm     comm = PETSC_COMM_WORLD;
  const double a    = 1.7;
  FluidSolver  s;
  REQUIRE(box_solver(comm, 8, &s) == 0);
  auto quad = [a](double, double, const double x[3], double u[3]) {
    u[0] = a * x[1] * x[1];
    u[1] = u[2] = 0.0;
  };
  REQUIRE(s.set_boundary_velocity(quad) == 0);
  REQUIRE(s.set_velocity(quad, 0.0, 0.0) == 0);
  auto exact = [a](const double *, double t[3]) {
    t[0] = 2.0 * a * mu;
    t[1] = t[2] = 0.0;
  };
  auto     interior = [](PetscInt i, PetscInt j, PetscInt k, const double *) { return i > 0 && j > 0 && k > 0 && i < 7 && j < 7 && k < 7; };
  auto     every    = [](PetscInt, PetscInt, PetscInt, const double *) { return true; };
  double   err = 0, scale = 0, err_all = 0;
  PetscInt n = 0, n_all = 0;
  REQUIRE(max_error(s, comm, exact, interior, &err, &scale, &n) == 0);
  REQUIRE(max_error(s, comm, exact, every, &err_all, &scale, &n_all) == 0);
  PetscPrintf(comm, "u = (a y^2, 0, 0): max |div tau - 2 a mu| / (2 a mu) = %.3e over %d interior cells, %.3e over all %d\n", err / scale, (int)n,
              err_all / scale, (int)n_all);
  CHECK(n == 216);
  CHECK(err <= 1e-12 * scale);
  CHECK(err_all <= 1e-12 * scale);
  REQUIRE(s.destroy() == 0);
}

TEST_CASE("viscous stress divergence converges at second order on a smooth field", "[verification][fluid]")
{
  MPI_Comm comm = PETSC_COMM_WORLD;
  if (fluid_test::comm_size(comm) > 1) {
    // the field on 2 ranks against the serial one: no solve, so the same to round-off
    WaveErr rp, rs;
    REQUIRE(wave_error(comm, 16, &rp) == 0);
    REQUIRE(wave_error(PETSC_COMM_SELF, 16, &rs) == 0);
    PetscPrintf(comm, "waves N=16 on all ranks: interior %.15e all %.15e; serial: %.15e %.15e\n", rp.interior, rp.all, rs.interior, rs.all);
    CHECK(fluid_test::rel_diff(rs.interior, rp.interior) < 1e-12);
    CHECK(fluid_test::rel_diff(rs.all, rp.all) < 1e-12);
    return;
  }
  const PetscInt N[3] = {8, 16, 32};
  WaveErr        r[3];
  for (int i = 0; i < 3; ++i) {
    REQUIRE(wave_error(comm, N[i], &r[i]) == 0);
    PetscPrintf(comm, "waves N=%d: max error / max |div tau| off the walls %.4e, in all cells %.4e\n", (int)N[i], r[i].interior / r[i].scale,
                r[i].all / r[i].scale);
  }
  const double o1 = fluid_test::order(r[0].interior, r[1].interior, 2), o2 = fluid_test::order(r[1].interior, r[2].interior, 2);
  const double a1 = fluid_test::order(r[0].all, r[1].all, 2), a2 = fluid_test::order(r[1].all, r[2].all, 2);
  PetscPrintf(comm, "viscous stress divergence observed order (max norm): off the walls %.3f %.3f; all cells %.3f %.3f\n", o1, o2, a1, a2);
  CHECK(o1 >= 1.8);
  CHECK(o2 >= 1.8);
  CHECK(a2 >= 0.9); // the wall cells: first order, stated in the header
}
