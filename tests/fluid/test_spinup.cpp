// Spin-up of the fluid-filled paper drum (R = 75 mm, W = 30 mm, 5 rpm, default grid of 2 d_p =
// 4 mm cells: 38x38x8) from rest to solid-body rotation u = omega x r.
// With water (nu = 1e-6 m2/s) the spin-up by the end caps takes ~ 1/(omega sqrt(E)) ~ 20 s and
// fully ~ 100 s of simulated time (cases/fluid_spinup_water.opts and the benchmark run it);
// ctest uses the same grid and geometry with mu = 1 Pa s (nu = 1e-3 m2/s, a glycerol-like
// liquid), for which the axial diffusion time W^2/(pi^2 nu) is 0.09 s, so 1 s reaches the
// steady state (1 s is 11 of those times).
#include <catch2/catch.hpp>
#include "fluid_test_util.hpp"

using namespace tumbler;
using namespace tumbler::fluid;

namespace {
struct Result {
  double e_early, e_final, div, ke, ke_exact, grad_err;
};

PetscErrorCode run(MPI_Comm comm, double t_end, Result *r)
{
  PetscFunctionBeginUser;
  DrumGeometry drum; // the paper drum, 5 rpm
  FluidParams  p;
  p.viscosity = 1.0;
  p.dt        = 1e-2; // wall CFL 0.1
  PetscCall(fluid_params_from_options(&p, 0.002)); // default cell 2 d_p = 4 mm
  const double g[3] = {0, -9.81, 0};
  FluidSolver  s;
  PetscCall(s.setup(comm, drum, p, g));
  const double om = drum.omega();
  auto         solid = [&](double, double w, const double x[3], double u[3]) { drum.wall_velocity(w, x[0], x[1], u); u[2] = 0; };
  const int    nst   = (int)std::round(t_end / p.dt);
  for (int n = 0; n < nst; ++n) {
    PetscCall(s.step(n * p.dt, om));
    if (n == 4) {
      double l2, li;
      PetscCall(s.velocity_error(solid, 0, om, &l2, &li, nullptr));
      r->e_early = l2 / (om * drum.radius);
    }
  }
  double l2, li;
  PetscCall(s.velocity_error(solid, 0, om, &l2, &li, nullptr));
  r->e_final = l2 / (om * drum.radius);
  r->div     = s.stats().div_max;
  PetscCall(s.kinetic_energy(&r->ke));
  // the discrete solid-body energy over the same cells
  r->ke_exact = 0;
  {
    PetscInt n[3];
    double   h[3];
    s.grid_size(n);
    s.spacing(h);
    for (PetscInt k = 0; k < n[2]; ++k)
      for (PetscInt j = 0; j < n[1]; ++j)
        for (PetscInt i = 0; i < n[0]; ++i) {
          double x[3];
          s.cell_centre(i, j, k, x);
          if (s.in_fluid(x[0], x[1])) r->ke_exact += 0.5 * p.density * om * om * (x[0] * x[0] + x[1] * x[1]) * h[0] * h[1] * h[2];
        }
  }
  // velocity gradient of solid-body rotation: du/dy = -omega, dv/dx = omega, the rest 0 (cells away from the wall)
  Vec grad;
  PetscCall(s.velocity_gradient(&grad));
  {
    const PetscScalar *a;
    PetscInt           xs, ys, zs, xm, ym, zm;
    double             h[3], e = 0;
    s.spacing(h);
    PetscCall(DMDAGetCorners(s.dm(), &xs, &ys, &zs, &xm, &ym, &zm));
    PetscCall(VecGetArrayRead(grad, &a));
    size_t q = 0;
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i, q += 9) {
          double x[3];
          s.cell_centre(i, j, k, x);
          if (std::hypot(x[0], x[1]) > drum.radius - 3 * h[0]) continue;
          const double ex[9] = {0, -om, 0, om, 0, 0, 0, 0, 0};
          for (int c = 0; c < 9; ++c) e = std::max(e, std::fabs(a[q + c] - ex[c]));
        }
    PetscCall(VecRestoreArrayRead(grad, &a));
    PetscCall(MPIU_Allreduce(&e, &r->grad_err, 1, MPI_DOUBLE, MPI_MAX, comm));
    r->grad_err /= om;
  }
  PetscCall(VecDestroy(&grad));
  PetscCall(s.destroy());
  PetscFunctionReturn(0);
}
} // namespace

TEST_CASE("the fluid-filled paper drum spins up to solid-body rotation", "[verification][fluid]")
{
  if (fluid_test::comm_size(PETSC_COMM_WORLD) > 1) {
    // on N ranks: the first 0.1 s of the spin-up must match the serial run
    Result rp, rs;
    REQUIRE(run(PETSC_COMM_WORLD, 0.1, &rp) == 0);
    REQUIRE(run(PETSC_COMM_SELF, 0.1, &rs) == 0);
    PetscPrintf(PETSC_COMM_WORLD, "spin-up to 0.1 s on all ranks: %.10e (KE %.10e); serial %.10e (KE %.10e)\n", rp.e_final, rp.ke, rs.e_final, rs.ke);
    CHECK(fluid_test::rel_diff(rs.e_final, rp.e_final) < 1e-6);
    CHECK(fluid_test::rel_diff(rs.ke, rp.ke) < 1e-8);
    return;
  }
  Result r;
  REQUIRE(run(PETSC_COMM_WORLD, 1.0, &r) == 0);
  PetscPrintf(PETSC_COMM_WORLD, "spin-up: L2 error / (omega R) after 0.05 s = %.4e, after 1 s = %.4e; max div %.2e; KE %.6e J vs solid body %.6e J; velocity gradient error %.2e omega\n", r.e_early, r.e_final, r.div, r.ke, r.ke_exact, r.grad_err);
  CHECK(r.e_early > 0.05);  // it did start from rest
  CHECK(r.e_final < 0.01);  // the bound: 1 % of the wall speed
  CHECK(r.e_final < 1e-4);  // measured ~1e-6: solid-body rotation is linear, the IB interpolation is exact for it
  CHECK(fluid_test::rel_diff(r.ke, r.ke_exact) < 1e-4);
  CHECK(r.grad_err < 1e-3); // velocity_gradient() on the rotating fluid (error ~ the spin-up residual)
}
