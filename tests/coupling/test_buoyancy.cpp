// Buoyancy in the coupled drum (immersed boundary on, drum at rest, gravity on, water).
//
// (a) Neutral buoyancy: grains of the fluid's density, at rest in fluid at rest, stay at rest and
// so does the fluid, over 200 CFD steps (8000 DEM sub-steps) of the real loop (Rig::cfd_step). A
// grain feels m g + V (-grad p + div tau) + K (u_f - v); the fluid carries p_dyn = p - rho_f g.x,
// so at rest grad p = rho_f g exactly, div tau = 0, u_f = 0, and m g - rho_f V g = 0 up to the
// round-off of two products (m = rho_p 4/3 pi r^3 in the DEM, V = 4/3 pi r^3 in the coupling).
// The fluid sees eps (non-uniform: a lattice of 1.1 d spacing, not aligned with the 2 d cells,
// thins out at the curved wall and the caps) but no reaction and no d(eps)/dt, so its predictor
// and projection have zero right-hand sides. Bound: 1e-9 m/s for both the grains' and the
// fluid's largest speed. Scale: a hydrostatic part missing from -V grad p in one cell would
// accelerate a grain there at g, 1e-9 m/s after 1e-10 s; a hydrostatic balance of the fluid that
// did not close where eps varies (the classic failure next to an immersed wall) would drive a
// current far above the bound within a step; a 1 % density mismatch would
// settle at ~5e-3 m/s. A control run with rho_p = rho_f + 1e-3 kg/m3 (a 1e-6 mismatch) must
// exceed the bound (asserted > 1e-8 m/s). Measured (see the printout): exactly 0 for the grains and
// the fluid. With the whole-box projection (-fluid_ib_projection whole) the control reaches
// 1.9e-4 m/s after 0.2 s, far above the 1e-6 mismatch's own hindered Stokes speed (< 5e-7 m/s):
// the pressure next to the wall drifts (the wall rows' corrections, reset by the penalty, pile up
// in p) and the grains there read it; reported, not asserted. With the closed projection (the
// submerged runs' default) it stays at 3.0e-7 m/s: asserted below 2e-6 m/s.
// Grains are placed without overlaps (1.1 d apart) and 0.1 d clear of every wall, so contacts
// cannot move them either.
//
// (b) Grains at rest in fluid at rest feel exactly their buoyancy: after Rig::start() the frozen
// force coupling::field::fixed_force of every grain is -rho_f V g to 1e-12 relative (round-off of
// the interpolated rho_f g, 1e-16, with margin), also for grains whose cells were remapped from
// outside the drum, the fluid velocity the grain sees is exactly 0, and the grain's force
// (rho_p = 2500 kg/m3 here) is m g + fixed_force: the drag adds nothing (to 1e-12 of m g).
#include <catch2/catch.hpp>

#include "coupling_test_util.hpp"

#include <cmath>
#include <cstdio>

using namespace tumbler;

namespace {

constexpr double d = 1e-3, rho_f = 1000.0, g = 9.81;

struct Scene {
  dem::DemParams           dp;
  fluid::FluidParams       fp;
  coupling::CouplingParams cp;
  DrumGeometry             drum;
};

Scene scene(double rho_p)
{
  Scene s;
  s.drum.radius = 0.01;
  s.drum.length = 0.006;
  s.drum.rpm    = 0.0;
  s.dp.species  = {dem::Species{rho_p, d, 0}};
  s.dp.material.young = 5e6;
  s.dp.dt       = 2.5e-5;
  s.fp.density  = rho_f;
  s.fp.viscosity = 1e-3;
  s.fp.cell     = 2e-3;
  s.fp.dt       = 1e-3;
  s.cp.drag_name = "gidaspow";
  return s;
}

/// A lattice of spacing a with centres at least @p clear + d/2 inside every wall (rank 0).
io::ParticleTable lattice(const DrumGeometry &drum, double a, double clear)
{
  io::ParticleTable t;
  int               rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank != 0) return t;
  const double rmax = drum.radius - 0.5 * d - clear, zlo = 0.5 * d + clear, zhi = drum.length - 0.5 * d - clear;
  std::int64_t id   = 0;
  for (double z = zlo; z <= zhi; z += a)
    for (double y = -rmax + 0.013 * d; y <= rmax; y += a)
      for (double x = -rmax + 0.029 * d; x <= rmax; x += a) {
        if (x * x + y * y > rmax * rmax) continue;
        t.id.push_back(id++);
        t.species.push_back(0);
        t.radius.push_back(0.5 * d);
        for (double c : {x, y, z}) t.x.push_back(c);
        for (int c = 0; c < 3; ++c) {
          t.v.push_back(0.0);
          t.w.push_back(0.0);
        }
      }
  return t;
}

double max_grain_speed(cpltest::Rig &rig)
{
  double *v, m = 0.0;
  DMSwarmGetField(rig.dem.swarm(), dem::field::velocity, nullptr, nullptr, (void **)&v);
  for (PetscInt i = 0; i < rig.dem.local_count(); ++i) m = std::max(m, std::sqrt(v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]));
  DMSwarmRestoreField(rig.dem.swarm(), dem::field::velocity, nullptr, nullptr, (void **)&v);
  MPI_Allreduce(MPI_IN_PLACE, &m, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  return m;
}

} // namespace

TEST_CASE("neutrally buoyant grains in fluid at rest stay at rest", "[verification]")
{
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  // drho = 0: the test; drho = 1e-3 kg/m3 (one part in 10^6 of the buoyancy): the control, which
  // must break the bound (Stokes settling (drho g d^2 / (18 mu)) = 5e-7 m/s, hindered: less)
  for (int closed = 0; closed < 2; ++closed)
  for (double drho : {0.0, 1e-3}) {
    Scene        s = scene(rho_f + drho);
    s.fp.ib_closed_projection = closed;
    cpltest::Rig rig;
    REQUIRE(rig.setup(PETSC_COMM_WORLD, s.dp, s.fp, s.cp, s.drum) == 0);
    REQUIRE(rig.dem.add(lattice(s.drum, 1.1 * d, 0.1 * d)) == 0);
    REQUIRE(rig.start() == 0);
    const PetscInt64 n = rig.dem.global_count();
    PetscReal        emin;
    REQUIRE(VecMin(rig.fluid.fluid_fraction(), nullptr, &emin) == 0);
    const int steps = 200;
    double    vg = 0, vf = 0;
    for (int k = 0; k < steps; ++k) {
      REQUIRE(rig.cfd_step(k * s.fp.dt, 0.0) == 0);
      PetscReal un;
      REQUIRE(VecNorm(rig.fluid.velocity(), NORM_INFINITY, &un) == 0);
      vf = std::max(vf, (double)un);
      vg = std::max(vg, max_grain_speed(rig));
    }
    double       ratio;
    std::int64_t where;
    REQUIRE(rig.dem.max_overlap(&ratio, &where) == 0);
    PetscPrintf(PETSC_COMM_WORLD,
                "%d ranks, %s projection, %lld grains of rho_f + %g kg/m3, eps min %.3f, %d CFD steps (%d DEM steps): max grain speed %.3e m/s, max fluid speed %.3e m/s (bound 1e-9), max overlap / d %.2e\n",
                size, closed ? "closed" : "whole", (long long)n, drho, (double)emin, steps, steps * (int)rig.cpl.derived().n_sub, vg, vf, ratio);
    CHECK(n > 300);
    CHECK(ratio == 0.0);
    if (drho == 0.0) {
      CHECK(vg < 1e-9);
      CHECK(vf < 1e-9);
    } else {
      CHECK(vg > 1e-8); // the bound sees a 1e-6 buoyancy mismatch
      // with the closed projection the wall pressure no longer drifts: the grains stay below the
      // mismatch's own Stokes speed (5e-7 m/s, hindered: less) with a factor 4 of margin
      if (closed) CHECK(vg < 2e-6);
    }
    REQUIRE(rig.destroy() == 0);
  }
}

TEST_CASE("grains at rest in fluid at rest feel exactly their buoyancy", "[verification]")
{
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  const double rho_p = 2500.0;
  Scene        s     = scene(rho_p);
  cpltest::Rig rig;
  REQUIRE(rig.setup(PETSC_COMM_WORLD, s.dp, s.fp, s.cp, s.drum) == 0);
  REQUIRE(rig.dem.add(lattice(s.drum, 1.1 * d, 0.02 * d)) == 0);
  REQUIRE(rig.start() == 0);
  double *ff, *uf, *f, *r, *ms;
  DM      sw = rig.dem.swarm();
  REQUIRE(DMSwarmGetField(sw, coupling::field::fixed_force, nullptr, nullptr, (void **)&ff) == 0);
  REQUIRE(DMSwarmGetField(sw, coupling::field::fluid_velocity, nullptr, nullptr, (void **)&uf) == 0);
  REQUIRE(DMSwarmGetField(sw, dem::field::force, nullptr, nullptr, (void **)&f) == 0);
  REQUIRE(DMSwarmGetField(sw, dem::field::radius, nullptr, nullptr, (void **)&r) == 0);
  REQUIRE(DMSwarmGetField(sw, dem::field::mass, nullptr, nullptr, (void **)&ms) == 0);
  double ebuoy = 0, edrag = 0, umax = 0;
  for (PetscInt i = 0; i < rig.dem.local_count(); ++i) {
    const double V = 4.0 / 3.0 * PETSC_PI * r[i] * r[i] * r[i], B = rho_f * V * g; // buoyancy, +y
    const double gv[3] = {0.0, -g, 0.0};
    for (int c = 0; c < 3; ++c) {
      const double want = -rho_f * V * gv[c];
      ebuoy             = std::max(ebuoy, std::fabs(ff[3 * i + c] - want) / B);
      // the grain's force: gravity + frozen force (+ drag, which must be 0; no contacts)
      edrag = std::max(edrag, std::fabs(f[3 * i + c] - ms[i] * gv[c] - ff[3 * i + c]) / (ms[i] * g));
      umax  = std::max(umax, std::fabs(uf[3 * i + c]));
    }
  }
  REQUIRE(DMSwarmRestoreField(sw, dem::field::mass, nullptr, nullptr, (void **)&ms) == 0);
  REQUIRE(DMSwarmRestoreField(sw, dem::field::radius, nullptr, nullptr, (void **)&r) == 0);
  REQUIRE(DMSwarmRestoreField(sw, dem::field::force, nullptr, nullptr, (void **)&f) == 0);
  REQUIRE(DMSwarmRestoreField(sw, coupling::field::fluid_velocity, nullptr, nullptr, (void **)&uf) == 0);
  REQUIRE(DMSwarmRestoreField(sw, coupling::field::fixed_force, nullptr, nullptr, (void **)&ff) == 0);
  double e[3] = {ebuoy, edrag, umax};
  MPI_Allreduce(MPI_IN_PLACE, e, 3, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  double ratio;
  std::int64_t where;
  REQUIRE(rig.dem.max_overlap(&ratio, &where) == 0);
  PetscPrintf(PETSC_COMM_WORLD,
              "%d ranks, %lld grains at rest: max |fixed_force + rho_f V g| / (rho_f V g) = %.2e (bound 1e-12), max |f - m g - fixed_force| / (m g) = %.2e (bound 1e-12), max |u_f| = %.2e m/s, max overlap / d %.2e\n",
              size, (long long)rig.dem.global_count(), e[0], e[1], e[2], ratio);
  CHECK(e[0] < 1e-12);
  CHECK(e[1] < 1e-12);
  CHECK(e[2] == 0.0);
  CHECK(ratio == 0.0);
  REQUIRE(rig.destroy() == 0);
}
