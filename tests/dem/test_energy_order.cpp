// Conservative contacts (e = 1, mu_s = 0, no rolling resistance, no gravity): the kinetic
// energy after a set of collisions, and the observed order of accuracy of the velocity
// Verlet step on an elastic Hertz impact.
#include "dem_test_util.hpp"

#include <cstdio>

using namespace demtest;

namespace {

Material elastic_frictionless()
{
  Material m;
  m.young       = 5e6;
  m.poisson     = 0.3;
  m.restitution = 1.0; // alpha = 0: no dashpot
  m.friction    = 0.0; // tangential force capped at 0
  m.rolling     = 0.0;
  return m;
}

} // namespace

TEST_CASE("elastic frictionless collisions conserve the kinetic energy", "[verification][dem]")
{
  // Five grains in a drum of R = 30 mm, W = 30 mm, no gravity: a head-on pair of unequal
  // grains, an oblique pair (impact parameter half the contact distance) and a grain
  // bouncing off the end cap z = 0. After every contact has ended the kinetic energy must
  // equal the initial one. Velocity Verlet is symplectic: during a contact the energy error
  // oscillates with amplitude ~(dt/t_c)^2 and most of it is given back on exit; what is
  // left after a collision comes from the contact switching on and off inside a step, where
  // the Hertz force ~ delta^{3/2} is not smooth. Measured: 3e-6 at dt = t_c/100, so 1e-4
  // (the brief's) has a wide margin yet fails for any dissipation left in the model (a
  // dashpot with e = 0.999 alone would remove 2e-3 of the energy of each head-on pair).
  const Material     m = elastic_frictionless();
  const Species      s0{2500.0, 2e-3, 0}, s1{7800.0, 3e-3, 0};
  const double       v  = 0.5;
  const double       r0 = 1e-3, m0 = sphere_mass(s0.density, r0);
  const double       tc   = tumbler::dem::hertz_collision_time(m0 / 2, r0 / 2, m.e_star(), 2 * v); // stiffest, fastest pair
  DemParams          p    = make_params({s0, s1}, m, tc / 100.0);
  const auto         drum = make_drum(0.03, 0.03, 0.0);
  const double       zc   = 0.015;
  std::vector<Grain> g(5);
  for (int k = 0; k < 5; ++k) g[k].id = k;
  // head-on, species 0 against species 1
  g[0].x[0] = -0.003, g[0].x[1] = -0.01, g[0].x[2] = zc, g[0].v[0] = v;
  g[1].species = 1, g[1].x[0] = 0.003, g[1].x[1] = -0.01, g[1].x[2] = zc, g[1].v[0] = -v;
  // oblique, species 0 pair, offset in y by half the contact distance
  g[2].x[0] = -0.003, g[2].x[1] = 0.01, g[2].x[2] = zc, g[2].v[0] = v;
  g[3].x[0] = 0.003, g[3].x[1] = 0.01 + r0, g[3].x[2] = zc, g[3].v[0] = -v, g[3].v[2] = 0.1;
  // onto the end cap
  g[4].x[0] = 0.01, g[4].x[2] = 0.003, g[4].v[2] = -v, g[4].v[1] = 0.2;
  Scene  s(PETSC_COMM_WORLD, p, drum, g);
  double ke0 = 0, ke = 0;
  REQUIRE(s.dem.kinetic_energy(&ke0) == 0);
  // every contact is over by 10 ms (the pairs close 4 mm at 1 m/s, the wall grain is 2 mm
  // off the cap at 0.5 m/s); nothing reaches another wall by 15 ms
  const long nsteps = (long)std::ceil(0.015 / p.dt);
  for (long n = 0; n < nsteps; ++n) s.step(0.0);
  REQUIRE(s.dem.kinetic_energy(&ke) == 0);
  const auto &t = s.table();
  // the collisions happened: every grain has turned or slowed
  for (int k = 0; k < 5; ++k) {
    const int i = s.row(k);
    REQUIRE(i >= 0);
    const double dv = std::hypot(t.v[3 * i] - g[k].v[0], t.v[3 * i + 1] - g[k].v[1], t.v[3 * i + 2] - g[k].v[2]);
    INFO("grain " << k << " velocity change " << dv);
    CHECK(dv > 0.1 * v);
  }
  double ov = 1;
  REQUIRE(s.dem.max_overlap(&ov, nullptr) == 0);
  CHECK(ov == 0.0); // no contact left open
  std::printf("energy: %ld steps of t_c/100, KE %.9e -> %.9e J, relative change %+.3e\n", nsteps, ke0, ke, ke / ke0 - 1);
  CHECK(std::abs(ke / ke0 - 1) < 1e-4);
}

namespace {

// Two equal grains, elastic and frictionless, starting exactly in touch (delta = 0) with
// approach speed v; returns x of grain 0 at time T (a multiple of every dt used).
double elastic_pair_position(double dt, long nsteps, double v)
{
  const Material m = elastic_frictionless();
  const Species  sp{2500.0, 2e-3, 0};
  DemParams      p          = make_params({sp}, m, dt);
  p.min_steps_per_collision = 1.0; // the coarsest run uses 20 steps; let the check not interfere
  const auto drum           = make_drum(0.03, 0.03, 0.0);
  Grain      a, b;
  a.id = 0, b.id = 1;
  a.x[0] = -1e-3, a.x[2] = 0.015, a.v[0] = v / 2;
  b.x[0] = 1e-3, b.x[2] = 0.015, b.v[0] = -v / 2;
  Scene s(PETSC_COMM_WORLD, p, drum, {a, b});
  for (long n = 0; n < nsteps; ++n) s.step(0.0);
  const auto &t = s.table();
  return t.x[3 * s.row(0)];
}

} // namespace

TEST_CASE("velocity Verlet is second order on an elastic Hertz impact", "[verification][dem]")
{
  // Smooth enough: starting at delta = 0 removes the entry event; the Hertz force is C^1 in
  // delta (its second derivative ~ delta^{-1/2} is integrable), and the exit inside a step
  // costs an impulse error ~ dt (v dt)^{3/2} = O(dt^{5/2}). So the global error of the
  // position at a fixed time after the impact, set by the O(dt^2) phase error of the
  // contact, should fall like dt^2. Reference: dt0/128 (its own error is ~(1/32)^2 of the
  // finest run's, changing p by < 0.01). Accept p in [1.8, 2.3].
  const Material m = elastic_frictionless();
  const double   v = 1.0, r = 1e-3, mass = sphere_mass(2500.0, r);
  const double   tc  = tumbler::dem::hertz_collision_time(mass / 2, r / 2, m.e_star(), v);
  const double   dt0 = tc / 20;
  const long     n0  = 40; // T = 2 t_c: contact over, grains apart by ~v t_c
  const double   ref = elastic_pair_position(dt0 / 128, n0 * 128, v);
  double         err[3];
  for (int k = 0; k < 3; ++k) {
    const long f = 1L << k;
    err[k]       = std::abs(elastic_pair_position(dt0 / f, n0 * f, v) - ref);
  }
  const double p1 = std::log2(err[0] / err[1]), p2 = std::log2(err[1] / err[2]);
  std::printf("order: t_c = %.4e s; |x - x_ref| at dt0 = t_c/20, /40, /80: %.3e %.3e %.3e m (x_ref = %.9e m); p = %.3f, %.3f\n", tc, err[0], err[1], err[2],
              ref, p1, p2);
  CHECK(err[2] > 0.0);
  CHECK(p1 >= 1.8);
  CHECK(p1 <= 2.3);
  CHECK(p2 >= 1.8);
  CHECK(p2 <= 2.3);
}
