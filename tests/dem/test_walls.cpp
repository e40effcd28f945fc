// The drum walls move with the drum: the curved wall and both end caps have velocity
// omega x r at the contact point (drum_walls.hpp), and a grain's rolling is measured
// against the wall's rotation omega z. Checked by three rigid-body answers.
#include "dem_test_util.hpp"

#include <cstdio>

using namespace demtest;

namespace {

Material wall_material(double mu_r)
{
  Material m;
  m.young       = 5e6;
  m.poisson     = 0.3;
  m.restitution = 0.5;
  m.friction    = 0.5;
  m.rolling     = mu_r;
  return m;
}

double unwrap(double a, double ref)
{
  while (a - ref > M_PI) a -= 2 * M_PI;
  while (a - ref < -M_PI) a += 2 * M_PI;
  return a;
}

} // namespace

TEST_CASE("a grain carried by the curved wall stays in solid-body rotation", "[verification][dem]")
{
  // No gravity, drum at 30 rpm. The grain touches the curved wall with the overlap that
  // makes the Hertz force the centripetal force m omega^2 rho, moves with the wall
  // (v = omega x r at its centre) and spins with it (w = omega z). That is an exact steady
  // solution of the model when the wall moves: the normal force passes through the centre
  // (no torque), the contact point has no slip (up to omega delta/2 ~ 1e-8 m/s from the
  // lever arm r - delta/2) and the rolling relative to the wall, w - omega z, is zero, so
  // neither friction nor the CDT torque (mu_r = 0.05) acts. If the wall were at rest, the
  // friction (0.3 of the centripetal force) would slow the grain by tens of percent within
  // the quarter turn run here; if the rolling were measured against w instead of w - omega z,
  // the CDT torque would stop the spin in ~0.1 s.
  const Species  sp{2500.0, 2e-3, 0};
  const Material m     = wall_material(0.05);
  const auto     drum  = make_drum(0.02, 0.02, 30.0);
  const double   omega = drum.omega(), r = sp.diameter / 2, mass = sphere_mass(sp.density, r);
  const double   r_star = r * drum.radius / (drum.radius - r);
  double         rho    = drum.radius - r;
  rho += static_overlap(m, r_star, mass * omega * omega * rho);
  // the radial spring has a period of ~3 ms; dt = 5e-5 s resolves it with 60 steps
  DemParams p = make_params({sp}, m, 5e-5, RollingModel::cdt);
  Grain     g;
  g.x[0] = rho, g.x[2] = drum.length / 2;
  g.v[1] = omega * rho;
  g.w[2] = omega;
  Scene      s(PETSC_COMM_WORLD, p, drum, {g});
  const long nsteps = 10000; // 0.5 s: a quarter turn
  for (long n = 0; n < nsteps; ++n) s.step(omega);
  const auto  &t = s.table();
  const double x = t.x[0], y = t.x[1];
  const double angle = std::atan2(y, x), speed = std::hypot(t.v[0], t.v[1]);
  const double want = omega * s.time();
  std::printf("curved wall: after %.3f s angle %.8f rad (omega t = %.8f), radius %.9e m (start %.9e), speed/(omega rho) - 1 = %+.2e, w_z/omega - 1 = %+.2e, "
              "|w_xy| = %.2e\n",
              s.time(), angle, want, std::hypot(x, y), rho, speed / (omega * rho) - 1, t.w[2] / omega - 1, std::hypot(t.w[0], t.w[1]));
  // Tolerances 1e-4 (relative): the exact solution leaves only the omega delta/2 slip
  // (~1e-7 relative) and the step error of following a circle, ~(omega dt)^2 ~ 2e-8.
  CHECK(std::abs(angle - want) < 1e-4 * want);
  CHECK(std::abs(speed / (omega * rho) - 1) < 1e-4);
  CHECK(std::abs(std::hypot(x, y) - rho) < 1e-4 * r);
  CHECK(std::abs(t.w[2] / omega - 1) < 1e-4);
}

TEST_CASE("a grain released at rest on a turning end cap orbits the axis at 2/7 of the drum's rate", "[verification][dem]")
{
  // Gravity -z presses the grain on the cap z = 0, the drum turns at 30 rpm, the grain starts
  // at rest at rho0 = 20 mm with no rolling resistance. A sphere cannot simply ride along with
  // a turntable: holding its spin at omega z while its centre turns needs a torque that the
  // friction at the contact point does not give. Once the brief slip phase is over (about
  // (2/7) omega rho0 / (mu g) = 4 ms), rolling without slip on the turning cap gives
  //   m dv/dt = F,  I dw/dt = -la z x F,  v - la w x z = omega z x r
  //   =>  dv/dt = omega beta/(1 + beta) z x v,  beta = I/(m la^2) (= 2/5),
  // so the velocity turns at the constant rate (2/7) omega with constant magnitude, and for
  // a start from rest the centre circles the axis at radius ~rho0. If the cap were at rest,
  // the grain would not move at all; if it turned the other way, the rate would change sign.
  const Species  sp{2500.0, 2e-3, 0};
  const Material m     = wall_material(0.0);
  const auto     drum  = make_drum(0.05, 0.02, 30.0);
  const double   omega = drum.omega(), r = sp.diameter / 2, mass = sphere_mass(sp.density, r), gz = 9.81;
  const double   delta = static_overlap(m, r, mass * gz), la = r - delta / 2;
  const double   beta = 0.4 * r * r / (la * la), rate = omega * beta / (1 + beta);
  DemParams      p = make_params({sp}, m, 2e-5, RollingModel::none);
  p.gravity[2]     = -gz;
  Grain g;
  g.x[0] = 0.02, g.x[2] = r - delta;
  Scene        s(PETSC_COMM_WORLD, p, drum, {g});
  const double t1 = 0.05, t2 = 0.55;
  double       a_prev = 0, a_acc = 0, speed1 = 0, speed2 = 0, rmin = 1, rmax = 0;
  bool         started = false;
  while (s.time() < t2 - 1e-12) {
    s.step(omega);
    if (s.time() < t1 - 1e-12) continue;
    const auto  &t = s.table();
    const double a = std::atan2(t.v[1], t.v[0]), sp_now = std::hypot(t.v[0], t.v[1]);
    if (!started) {
      started = true;
      a_prev  = a;
      speed1  = sp_now;
    } else {
      const double au = unwrap(a, a_prev);
      a_acc += au - a_prev;
      a_prev = au;
    }
    speed2 = sp_now;
    rmin   = std::min(rmin, std::hypot(t.x[0], t.x[1]));
    rmax   = std::max(rmax, std::hypot(t.x[0], t.x[1]));
  }
  const double measured = a_acc / (t2 - t1);
  std::printf("turning cap: velocity turns at %.6f rad/s (analytic (2/7) omega = %.6f), speed %.6e -> %.6e m/s, orbit radius in [%.5e, %.5e] m\n", measured,
              rate, speed1, speed2, rmin, rmax);
  // 1 %: after the slip phase the only departures from the rolling solution are the
  // tangential spring's elasticity (stretch ~ m v rate / k_t ~ 1e-9 m) and the step
  // (rate dt ~ 2e-5 rad per step).
  CHECK(std::abs(measured / rate - 1) < 0.01);
  CHECK(std::abs(speed2 / speed1 - 1) < 0.01);
  CHECK(speed1 > 0.1 * omega * 0.02); // it was set moving by the cap
}

TEST_CASE("with rolling resistance a grain on a turning end cap is carried in solid-body rotation", "[verification][dem]")
{
  // Same start as above, with the CDT torque mu_r r F_n, mu_r = 0.1. Riding along with the
  // cap needs the centripetal friction m omega^2 rho at the contact point, whose torque
  // la m omega^2 rho = 2e-9 N m about the centre would set the grain rolling; the CDT torque
  // gives up to mu_r r m g = 1e-8 N m against rolling relative to the cap (the part of
  // w - omega z normal to the contact normal), so once the slip and the relative rolling
  // have died out the grain rests on the cap and its centre moves at omega x r. Its spin
  // about z is not driven by anything (neither model has a twisting torque, and a cap
  // contact's friction torque is horizontal): it stays at its initial 0.
  // Tolerance 1 % on |v - omega z x r| / (omega rho): in this static regime the capped CDT
  // torque acts like I |w_roll| / dt, so it balances the friction torque only with a steady
  // relative rolling |w_roll| = la omega^2 rho dt / (0.4 r^2) ~ 1e-2 rad/s (vanishing with
  // dt), a contact slip la |w_roll| ~ 1e-5 m/s against omega rho = 6e-2 m/s.
  const Species  sp{2500.0, 2e-3, 0};
  const Material m     = wall_material(0.1);
  const auto     drum  = make_drum(0.05, 0.02, 30.0);
  const double   omega = drum.omega(), r = sp.diameter / 2, mass = sphere_mass(sp.density, r), gz = 9.81;
  const double   delta = static_overlap(m, r, mass * gz);
  DemParams      p     = make_params({sp}, m, 2e-5, RollingModel::cdt);
  p.gravity[2]         = -gz;
  Grain g;
  g.x[0] = 0.02, g.x[2] = r - delta;
  Scene s(PETSC_COMM_WORLD, p, drum, {g});
  while (s.time() < 0.5) s.step(omega);
  const auto  &t = s.table();
  const double x = t.x[0], y = t.x[1], rho = std::hypot(x, y);
  const double ux = -omega * y, uy = omega * x;
  const double dev = std::hypot(t.v[0] - ux, t.v[1] - uy) / (omega * rho);
  std::printf("turning cap with CDT: after %.3f s at radius %.5e m, |v - omega x r|/(omega rho) = %.2e, w = (%.2e, %.2e, %.6f) rad/s (omega %.6f)\n", s.time(),
              rho, dev, t.w[0], t.w[1], t.w[2], omega);
  const double w_roll = std::hypot(t.w[0], t.w[1]), la = r - delta / 2;
  const double w_cap = la * omega * omega * rho * p.dt / (0.4 * r * r);
  std::printf("turning cap with CDT: |w_roll| = %.4e rad/s, la omega^2 rho dt/(0.4 r^2) = %.4e rad/s\n", w_roll, w_cap);
  CHECK(dev < 0.01);
  CHECK(la * w_roll < 1e-3 * omega * rho); // not rolling on the cap
  CHECK(t.w[2] == 0.0);                    // no twisting torque
}
