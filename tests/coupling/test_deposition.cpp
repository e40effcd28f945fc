// Deposition across ranks: the solid volume deposited on the fluid grid equals the grains'
// volume to round-off, and the fluid fraction field is the same on 1, 2 and 3 ranks (the
// parallel answer is compared with a serial one computed inside the same run on
// PETSC_COMM_SELF), for every kernel, with and without smoothing.
#include <catch2/catch.hpp>

#include "coupling_test_util.hpp"

#include <cmath>
#include <cstdio>

using namespace tumbler;

namespace {

struct Scene {
  dem::DemParams           dp;
  fluid::FluidParams       fp;
  coupling::CouplingParams cp;
  DrumGeometry             drum;
};

Scene scene(coupling::VoidfracKernel k, double smooth)
{
  Scene s;
  s.drum.radius = 0.02;
  s.drum.length = 0.008;
  s.drum.rpm    = 0.0;
  s.dp.species  = {dem::Species{2500.0, 2e-3, 150}, dem::Species{7800.0, 2e-3, 150}};
  s.dp.material.young = 5e6;
  s.dp.dt       = 5e-5;
  s.fp.cell     = 4e-3;
  s.fp.ib_closed_projection = true; // as the submerged runs
  s.fp.dt       = 1e-3;
  s.cp.voidfrac = k;
  s.cp.smooth_length = smooth;
  s.cp.drag_name     = "gidaspow_cfdem";
  return s;
}

} // namespace

TEST_CASE("deposited volume is conserved and the fluid fraction does not depend on the rank count", "[verification][mpi]")
{
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  const char *names[3] = {"centre", "trilinear", "divided"};
  for (int k = 0; k < 3; ++k)
    for (double smooth : {0.0, 3e-3}) {
      Scene      s = scene((coupling::VoidfracKernel)k, smooth);
      cpltest::Rig par, ser;
      REQUIRE(par.setup(PETSC_COMM_WORLD, s.dp, s.fp, s.cp, s.drum) == 0);
      REQUIRE(par.dem.insert_random(11) == 0);
      REQUIRE(par.start() == 0);
      REQUIRE(ser.setup(PETSC_COMM_SELF, s.dp, s.fp, s.cp, s.drum) == 0);
      REQUIRE(ser.dem.insert_random(11) == 0);
      REQUIRE(ser.start() == 0);
      double vg = 0;
      REQUIRE(par.cpl.grain_volume(&vg) == 0);
      PetscScalar vs;
      REQUIRE(VecSum(par.cpl.solid_volume(), &vs) == 0);
      const double vol_err = std::fabs(vs - vg) / vg;
      std::vector<double> ep, es;
      REQUIRE(cpltest::gather_natural(par.fluid.dm(), par.fluid.fluid_fraction(), &ep) == 0);
      REQUIRE(cpltest::gather_natural(ser.fluid.dm(), ser.fluid.fluid_fraction(), &es) == 0);
      REQUIRE(ep.size() == es.size());
      double diff = 0, emin = 1, solid = 0, h[3];
      par.fluid.spacing(h);
      for (size_t c = 0; c < ep.size(); ++c) {
        diff = std::max(diff, std::fabs(ep[c] - es[c]));
        emin = std::min(emin, ep[c]);
        solid += (1.0 - ep[c]) * h[0] * h[1] * h[2];
      }
      // what the fluid holds: (1 - eps) V summed over the cells (no cell is clamped in this dilute
      // bed; with smoothing, to the KSP tolerance 1e-12 of the diffusion solve)
      const double field_err = std::fabs(solid - vg) / vg;
      PetscPrintf(PETSC_COMM_WORLD, "%d ranks, %-9s smooth %g m: volume error %.2e (in the eps field %.2e), eps min %.3f, |eps(%d ranks) - eps(1 rank)| = %.2e\n", size, names[k], smooth, vol_err, field_err, emin,
                  size, diff);
      CHECK(vol_err < 1e-13);
      CHECK(field_err < (smooth > 0 ? 1e-9 : 1e-12));
      CHECK(diff < 1e-13);
      CHECK(emin < 0.9); // grains were deposited
      REQUIRE(par.destroy() == 0);
      REQUIRE(ser.destroy() == 0);
    }
}
