// A lone sphere settling from rest in still water in the drum at rest reaches the drag law's
// own lone-sphere terminal velocity, (rho_p - rho_f) V g = K(v) v. The fluid the grain drags
// along (the undisturbed-velocity error of unresolved CFD-DEM) makes it fall faster than that
// on coarse-enough grids too; the test measures by how much for cells of 2, 3 and 4 d, with and
// without smoothing, for the cell and trilinear interpolations, and asserts 3 % at 3 d and more
// (1 mm glass in water, Re_p ~ 150). Measured (Schiller-Naumann): cell 3.3 / 1.6 / 0.9 % at 2 / 3 / 4 d,
// trilinear 0.6 / 0.3 / 0.3 %: the trilinear read averages over the grain's neighbours, which it
// disturbs less than its own cell.
#include <catch2/catch.hpp>

#include "coupling_test_util.hpp"

#include <cmath>
#include <cstdio>

using namespace tumbler;

namespace {

struct Result {
  double v_end, v_law, eps_at_grain;
};

Result settle(double cell_over_d, double smooth_over_d, const char *drag, coupling::Interpolation interp)
{
  const double d = 1e-3, rho_p = 2500, rho_f = 1000, mu = 1e-3, g = 9.81;
  DrumGeometry drum;
  drum.radius = 0.03;
  drum.length = 4 * cell_over_d * d;
  drum.rpm    = 0.0;
  dem::DemParams dp;
  dp.species        = {dem::Species{rho_p, d, 0}};
  dp.material.young = 5e6;
  dp.dt             = 2.5e-5;
  fluid::FluidParams fp;
  fp.density   = rho_f;
  fp.viscosity = mu;
  fp.cell      = cell_over_d * d;
  fp.ib_closed_projection = true; // as the submerged runs
  fp.dt        = 1e-3;
  coupling::CouplingParams cp;
  cp.drag_name     = drag;
  cp.interpolation = interp;
  cp.smooth_length = smooth_over_d * d;
  cpltest::Rig rig;
  REQUIRE(rig.setup(PETSC_COMM_WORLD, dp, fp, cp, drum) == 0);
  const io::ParticleTable t = cpltest::lone_grain(0.5 * d, {0.0003, 0.022, 0.5 * drum.length + 0.0002}); // off the cell corners
  REQUIRE(rig.dem.add(t) == 0);
  REQUIRE(rig.start() == 0);
  const double vt = coupling::terminal_velocity(rig.cpl.drag().coefficient, d, rho_p, rho_f, mu, g);
  // relaxation time ~ v_t / g' = 0.025 s: 0.16 s is more than 6 of them (the velocity is within
  // 0.3 % of terminal); the grain falls about 2 cm and stays 8 mm clear of the wall
  const int steps = 160;
  double    vsum = 0, esum = 0;
  int       nsum = 0;
  for (int n = 0; n < steps; ++n) {
    REQUIRE(rig.cfd_step(n * fp.dt, 0.0) == 0);
    if (n >= steps - 20) {
      io::ParticleTable lt;
      REQUIRE(rig.dem.local_table(&lt) == 0);
      double vy = lt.size() ? lt.v[1] : 0.0, e = 0.0;
      if (lt.size()) {
        double *ef;
        DMSwarmGetField(rig.dem.swarm(), coupling::field::eps, nullptr, nullptr, (void **)&ef);
        e = ef[0];
        DMSwarmRestoreField(rig.dem.swarm(), coupling::field::eps, nullptr, nullptr, (void **)&ef);
      }
      MPI_Allreduce(MPI_IN_PLACE, &vy, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
      MPI_Allreduce(MPI_IN_PLACE, &e, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
      vsum += -vy;
      esum += e;
      ++nsum;
    }
  }
  REQUIRE(rig.destroy() == 0);
  return {vsum / nsum, vt, esum / nsum};
}

} // namespace

TEST_CASE("a lone sphere settles at the drag law's terminal velocity", "[verification]")
{
  using coupling::Interpolation;
  struct Run {
    const char   *drag;
    Interpolation interp;
    const char   *name;
  };
  for (const Run &run : {Run{"schiller_naumann", Interpolation::cell, "cell"}, Run{"schiller_naumann", Interpolation::trilinear, "trilinear"},
                         Run{"gidaspow_cfdem", Interpolation::trilinear, "trilinear"}})
    for (double c : {2.0, 3.0, 4.0})
      for (double sm : {0.0, 1.0}) {
        const Result r   = settle(c, sm, run.drag, run.interp);
        const double err = r.v_end / r.v_law - 1.0;
        PetscPrintf(PETSC_COMM_WORLD, "%-16s %-9s cell %.0f d, smoothing %.0f d: v = %.5f m/s, law's lone sphere %.5f m/s, error %+.2f %%, eps at the grain %.4f\n", run.drag,
                    run.name, c, sm, r.v_end, r.v_law, 100 * err, r.eps_at_grain);
        if (c >= 3.0) CHECK(std::fabs(err) < 0.03);
        else CHECK(std::fabs(err) < 0.15); // 2 d: reported, bounded
      }
}
