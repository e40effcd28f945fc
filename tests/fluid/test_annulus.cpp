// Taylor-Couette flow: the drum wall (radius Ro) rotates at omega, a fixed immersed core of
// radius Ri = Ro/2 sits on the axis, the end caps are free-slip so that the flow is the 2-D
// exact solution u_theta(r) = A r + B / r, A = omega Ro^2 / (Ro^2 - Ri^2), B = -A Ri^2. Both
// cylinders are immersed boundaries of the Cartesian grid (direct forcing, linear interpolation
// along grid lines). The steady state is compared with the analytic profile on three grids and
// the observed order log(e1/e2)/log(2) is computed and asserted.
#include <catch2/catch.hpp>
#include "fluid_test_util.hpp"

using namespace tumbler;
using namespace tumbler::fluid;

namespace {
const double Ro = 1.0, Ri = 0.5, om = 1.0, rho = 1.0, mu = 1.0;

void couette(double, double, const double x[3], double u[3])
{
  const double A = om * Ro * Ro / (Ro * Ro - Ri * Ri), B = -A * Ri * Ri;
  const double r2 = x[0] * x[0] + x[1] * x[1], r = std::sqrt(r2);
  const double ut = r >= Ro ? om * r : (r <= Ri ? 0.0 : A * r + B / r);
  u[0] = -ut * x[1] / std::max(r, 1e-300);
  u[1] = ut * x[0] / std::max(r, 1e-300);
  u[2] = 0.0;
}

struct Result {
  double l2, linf, div;
  PetscInt its;
};

PetscErrorCode run(MPI_Comm comm, PetscInt N, Result *r)
{
  PetscFunctionBeginUser;
  DrumGeometry drum;
  drum.radius = Ro;
  drum.length = 2.0 * (2.0 * Ro / N);
  drum.rpm    = om * 60.0 / (2.0 * PETSC_PI);
  FluidParams p;
  p.density     = rho;
  p.viscosity   = mu;
  p.cell        = 2.0 * Ro / N;
  p.dt          = 0.4 * p.cell / (om * Ro);
  p.core_radius = Ri;
  p.end_caps    = EndCaps::slip;
  const double g[3] = {0, 0, 0};
  FluidSolver  s;
  PetscCall(s.setup(comm, drum, p, g));
  // viscous time across the gap (Ro - Ri)^2 / (pi^2 nu) = 0.025: 0.5 s is 20 of them
  const int nst = (int)std::ceil(0.5 / p.dt);
  for (int n = 0; n < nst; ++n) PetscCall(s.step(n * p.dt, om));
  PetscCall(s.velocity_error(couette, 0, om, &r->l2, &r->linf, nullptr));
  r->l2 /= om * Ro;
  r->linf /= om * Ro;
  r->div = s.stats().div_max;
  r->its = s.stats().pressure_its;
  PetscCall(s.destroy());
  PetscFunctionReturn(0);
}
} // namespace

TEST_CASE("Taylor-Couette annulus between immersed cylinders converges to the analytic profile", "[verification][fluid]")
{
  if (fluid_test::comm_size(PETSC_COMM_WORLD) > 1) {
    Result rp, rs;
    REQUIRE(run(PETSC_COMM_WORLD, 24, &rp) == 0);
    REQUIRE(run(PETSC_COMM_SELF, 24, &rs) == 0);
    PetscPrintf(PETSC_COMM_WORLD, "annulus N=24 on all ranks: %.10e; serial %.10e\n", rp.l2, rs.l2);
    CHECK(fluid_test::rel_diff(rs.l2, rp.l2) < 1e-6);
    return;
  }
  const PetscInt N[3] = {24, 48, 96};
  Result         r[3];
  for (int i = 0; i < 3; ++i) {
    REQUIRE(run(PETSC_COMM_WORLD, N[i], &r[i]) == 0);
    PetscPrintf(PETSC_COMM_WORLD, "annulus N=%d: L2 err/(omega Ro) = %.4e  Linf = %.4e  max div = %.2e  p its %d\n", (int)N[i], r[i].l2, r[i].linf, r[i].div, (int)r[i].its);
  }
  const double o1 = fluid_test::order(r[0].l2, r[1].l2, 2), o2 = fluid_test::order(r[1].l2, r[2].l2, 2);
  const double o13 = fluid_test::order(r[0].l2, r[2].l2, 4);
  PetscPrintf(PETSC_COMM_WORLD, "annulus observed L2 order: %.3f %.3f (24 -> 96: %.3f)\n", o1, o2, o13);
  // A sharp immersed boundary cuts the cylinders differently on each grid, so the pairwise order
  // fluctuates (measured here at t = 0.5: 1.47 and 1.94); over the factor 4 the scheme must be
  // clearly above first order (measured 1.70), and each pair above 1.3. At t = 0.5 a slow mode
  // (a few % of the error) has not quite died out; at the converged steady state (t = 16,
  // bench/fluid/results/annulus_steady.md) the orders are 1.41, 1.97 and 1.69.
  CHECK(o1 > 1.3);
  CHECK(o2 > 1.3);
  CHECK(o13 > 1.6);
  CHECK(r[2].l2 < 5e-4);
  CHECK(r[2].div < 1e-9);
}
