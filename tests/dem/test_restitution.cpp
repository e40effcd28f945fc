// Normal restitution of single impacts through the whole solver (DemSolver::step), for
// grain-grain (equal and unequal masses) and grain-wall (end cap z = 0, curved wall) impacts.
//
// The damping is calibrated so that the continuous-time Hertz + Tsuji impact returns e
// exactly at any speed and mass (contact_normal_hertz.hpp); what is measured here is that
// the solver, with its discrete step, contact detection mid-step and no-attraction clamp,
// returns the requested e. Tolerance 2 %: the step error of velocity Verlet on the smooth
// Hertz part is ~(dt/t_c)^2 ~ 1e-4 at 100 steps, but the damping force ~ delta^{1/4} v is
// not smooth where contact begins and ends, so the impulse of the first and last contact
// step carries an error that falls only about like dt/t_c (measured, see below); 2 % bounds
// that with a factor > 2 at 100 steps per collision, and still catches a wrong alpha(e)
// (the linear-spring closed form alpha(e) would be off by 5-20 % in e at these values) or
// a wrong effective mass or radius in the dashpot (e scales with them once alpha is fixed).
#include "dem_test_util.hpp"

#include <cstdio>

using namespace demtest;

namespace {

// Steps per elastic Hertz collision time at the impact speed. Measured errors (relative,
// worst over the 24 impacts): 1.8e-2 at 50 steps (e = 0.3, 0.1 m/s, unequal masses),
// 8.6e-3 at 100, 3.5e-3 at 200, 1.3e-3 at 400: the error falls about linearly with dt
// (the delta^{1/4} damping is not smooth where contact begins, so the phase of the first
// contact step within dt matters). 100 keeps a factor > 2 to the 2 % tolerance.
constexpr double steps_per_collision = 100.0;

Material material_with(double e)
{
  Material m;
  m.young       = 5e6;
  m.poisson     = 0.3;
  m.restitution = e;
  m.friction    = 0.3;
  m.rolling     = 0.0;
  return m;
}

// Two grains head-on along x, centre of mass at rest, relative approach speed v.
double pp_restitution(double e, double v, const Species &sa, const Species &sb)
{
  const Material m  = material_with(e);
  const double   ra = sa.diameter / 2, rb = sb.diameter / 2;
  const double   ma = sphere_mass(sa.density, ra), mb = sphere_mass(sb.density, rb);
  const double   tc   = tumbler::dem::hertz_collision_time(ma * mb / (ma + mb), ra * rb / (ra + rb), m.e_star(), v);
  DemParams      p    = make_params({sa, sb}, m, tc / steps_per_collision);
  const auto     drum = make_drum(0.03, 0.03, 0.0);
  const double   gap = 0.05 * std::min(ra, rb), zc = drum.length / 2;
  Grain          a, b;
  a.id = 0, a.species = 0;
  b.id = 1, b.species = 1;
  a.x[0] = -(ra + gap / 2), a.x[2] = zc;
  b.x[0] = rb + gap / 2, b.x[2] = zc;
  a.v[0] = v * mb / (ma + mb);
  b.v[0] = -v * ma / (ma + mb);
  Scene s(PETSC_COMM_WORLD, p, drum, {a, b});
  bool  touched = false;
  long  n       = 0;
  for (; n < 200000; ++n) {
    s.step(0.0);
    const auto  &t  = s.table();
    const int    ia = s.row(0), ib = s.row(1);
    const double d = t.x[3 * ib] - t.x[3 * ia];
    if (d < ra + rb) touched = true;
    else if (touched) return (t.v[3 * ib] - t.v[3 * ia]) / v;
  }
  FAIL("the grains never separated after " << n << " steps");
  return 0;
}

// One grain onto a wall of the drum at rest: the cap z = 0 (moving -z) or the curved wall
// (moving +x towards x = R).
double wall_restitution(double e, double v, bool cap)
{
  const Material m = material_with(e);
  const Species  sp{2500.0, 2e-3, 0};
  const double   r = sp.diameter / 2, mass = sphere_mass(sp.density, r);
  const auto     drum   = make_drum(0.03, 0.03, 0.0);
  const double   r_star = cap ? r : r * drum.radius / (drum.radius - r);
  const double   tc     = tumbler::dem::hertz_collision_time(mass, r_star, m.e_star(), v);
  DemParams      p      = make_params({sp}, m, tc / steps_per_collision);
  const double   gap    = 0.05 * r;
  Grain          g;
  if (cap) {
    g.x[2] = r + gap;
    g.v[2] = -v;
  } else {
    g.x[0] = drum.radius - r - gap;
    g.x[2] = drum.length / 2;
    g.v[0] = v;
  }
  Scene s(PETSC_COMM_WORLD, p, drum, {g});
  bool  touched = false;
  for (long n = 0; n < 200000; ++n) {
    s.step(0.0);
    const auto &t  = s.table();
    const int   i  = s.row(0);
    const bool  in = cap ? t.x[3 * i + 2] < r : t.x[3 * i] > drum.radius - r;
    if (in) touched = true;
    else if (touched) return cap ? t.v[3 * i + 2] / v : -t.v[3 * i] / v;
  }
  FAIL("the grain never left the wall");
  return 0;
}

} // namespace

TEST_CASE("grain-grain normal impact returns the requested restitution", "[verification][dem]")
{
  const Species light{2500.0, 2e-3, 0}, heavy{7800.0, 3e-3, 0}; // mass ratio 11.8
  for (double e : {0.3, 0.5, 0.9})
    for (double v : {0.1, 1.0})
      for (int unequal = 0; unequal < 2; ++unequal) {
        const double got = pp_restitution(e, v, light, unequal ? heavy : light);
        std::printf("pp  e = %.2f v = %4.1f m/s %-8s: measured e = %.5f (rel err %+.2e)\n", e, v, unequal ? "unequal" : "equal", got, got / e - 1);
        INFO("e = " << e << ", v = " << v << (unequal ? ", unequal masses" : ", equal masses") << ": measured " << got);
        CHECK(std::abs(got / e - 1.0) < 0.02);
      }
}

TEST_CASE("grain-wall normal impact returns the requested restitution", "[verification][dem]")
{
  for (double e : {0.3, 0.5, 0.9})
    for (double v : {0.1, 1.0})
      for (int cap = 0; cap < 2; ++cap) {
        const double got = wall_restitution(e, v, cap);
        std::printf("pw  e = %.2f v = %4.1f m/s %-8s: measured e = %.5f (rel err %+.2e)\n", e, v, cap ? "cap z=0" : "cylinder", got, got / e - 1);
        INFO("e = " << e << ", v = " << v << (cap ? ", end cap" : ", curved wall") << ": measured " << got);
        CHECK(std::abs(got / e - 1.0) < 0.02);
      }
}
