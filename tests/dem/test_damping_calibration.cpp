// The `discrete` damping calibration: at a coarse step (about 4 steps per collision) the
// solver's own head-on impact at the calibration speed returns the requested e, where the
// continuous calibration (exact for resolved impacts) is off by a few per cent.
#include "dem_test_util.hpp"

using namespace demtest;

namespace {

// Measured e of a head-on POM-POM impact at relative speed v, averaged over where in a
// step the contact starts (as hertz_restitution_discrete averages).
double measured_e(const DemParams &p, const DrumGeometry &drum, double v)
{
  const int    phases = 8;
  double       sum    = 0;
  const double r      = p.species[0].diameter / 2;
  for (int ph = 0; ph < phases; ++ph) {
    // gap closed after (10 + (ph + 0.5)/phases) steps
    const double gap = (10.0 + (ph + 0.5) / phases) * v * p.dt;
    Grain        a, b;
    a.id   = 0;
    b.id   = 1;
    a.x[0] = -r - gap / 2;
    b.x[0] = r + gap / 2;
    a.x[2] = b.x[2] = 0.05;
    a.v[0]          = v / 2;
    b.v[0]          = -v / 2;
    Scene s(PETSC_COMM_WORLD, p, drum, {a, b});
    for (int n = 0; n < 200; ++n) s.step(0.0);
    const auto &t = s.table();
    sum += (t.v[3 * s.row(1)] - t.v[3 * s.row(0)]) / v;
  }
  return sum / phases;
}

} // namespace

TEST_CASE("discrete damping calibration returns e at a coarse step", "[verification][dem]")
{
  Material m;
  m.young                   = 5e6;
  m.restitution             = 0.5;
  m.friction                = 0.0;
  const double v            = 1.0;  // relative impact speed [m/s]
  const double dt           = 5e-5; // ~4 steps per collision for POM at 1 m/s (t_c ~ 2.1e-4 s)
  DemParams    p            = make_params({{1382.0, 2e-3, 0}}, m, dt);
  p.min_steps_per_collision = 1.0;
  const DrumGeometry drum   = make_drum(0.1, 0.1, 0.0);

  const double e_continuous = measured_e(p, drum, v);
  p.damping_discrete        = true;
  p.calibration_speed       = v;
  const double e_discrete   = measured_e(p, drum, v);
  INFO("continuous calibration: e = " << e_continuous << ", discrete: e = " << e_discrete);
  // the coarse step shifts e by more than 2 % with the continuous calibration (measured
  // 0.482: -3.7 %) ...
  CHECK(std::fabs(e_continuous - 0.5) > 0.01);
  // ... and the discrete calibration puts it back: the test averages over the same 8
  // contact phases as the calibration, so only the bisection tolerance is left (0.5 %)
  CHECK(e_discrete == Approx(0.5).epsilon(0.005));
}
