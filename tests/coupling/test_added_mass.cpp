// Added mass: a lone sphere released from rest in still water, in the drum at rest, follows
//   (m + C m_f) dv/dt = (m - m_f) g - K(|v|) v,      m_f = rho_f V, C = 0.5,
// the equation of a sphere in an unbounded fluid with buoyancy, the drag law's lone-sphere drag
// and added mass (the Basset history force left out, as the coupling does). The test integrates
// that equation (RK4, a step far below the relaxation time) with the coupling's own K and checks
// the simulated velocity against it over 0.1 s, for a glass grain (m_a / m = 0.2) and a light
// grain (rho_p = 200 kg/m3, m_a / m = 2.5, where an added-mass force lagged by a step is
// unstable). The same runs with added mass off follow the equation without the C m_f term; the
// two equations differ by much more than the tolerance, so the test tells them apart; and the first
// CFD step's mean acceleration must be the added-mass equation's within 1 %.
// Tolerance 2 % of the terminal speed, on cells of 6 d: the grain drags the fluid along (the
// undisturbed-velocity error) and reads it back; a light grain, whose relaxation time (2.5 ms
// without added mass) is close to the CFD step, follows that disturbance most. Measured: glass
// 0.17 % (on) / 0.16 % (off), light 0.80 % / 1.65 %; on cells of 4 d the light grain's gap is
// 1.7 % / 3.2 %, and with a CFD step of 2.5e-4 s larger still (the fluid answers the grain sooner),
// so the gap is the grain's wake, not the added-mass term. The first-step acceleration is also
// printed next to the lone-sphere (rho_p - rho_f) g / (rho_p + C rho_f).
#include <catch2/catch.hpp>

#include "coupling_test_util.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

using namespace tumbler;

namespace {

constexpr double d = 1e-3, rho_f = 1000, mu = 1e-3, g = 9.81, C = 0.5, T = 1e-3;
constexpr int    steps = 100; // 0.1 s: four relaxation times of the glass grain, nine of the light one

/// v_y of the grain after each CFD step.
std::vector<double> run(double rho_p, bool added_mass, double y0, double *v_terminal, coupling::DragFn *drag)
{
  DrumGeometry drum;
  drum.radius = 0.03;
  drum.length = 24 * d;
  drum.rpm    = 0.0;
  dem::DemParams dp;
  dp.species        = {dem::Species{rho_p, d, 0}};
  dp.material.young = 5e6;
  dp.dt             = 1e-5; // the light grain's collision time sets it (no collision happens)
  fluid::FluidParams fp;
  fp.density              = rho_f;
  fp.viscosity            = mu;
  fp.cell                 = 6 * d;
  fp.ib_closed_projection = true;
  fp.dt                   = T;
  coupling::CouplingParams cp;
  cp.drag_name              = "schiller_naumann";
  cp.interpolation          = coupling::Interpolation::trilinear;
  cp.added_mass             = added_mass;
  cp.added_mass_coefficient = C;
  cpltest::Rig rig;
  REQUIRE(rig.setup(PETSC_COMM_WORLD, dp, fp, cp, drum) == 0);
  const io::ParticleTable t = cpltest::lone_grain(0.5 * d, {0.0003, y0, 0.5 * drum.length + 0.0002}); // off the cell corners
  REQUIRE(rig.dem.add(t) == 0);
  REQUIRE(rig.start() == 0);
  *drag       = rig.cpl.drag().coefficient;
  *v_terminal = coupling::terminal_velocity(*drag, d, rho_p, rho_f, mu, g);
  std::vector<double> v;
  for (int n = 0; n < steps; ++n) {
    REQUIRE(rig.cfd_step(n * T, 0.0) == 0);
    io::ParticleTable lt;
    REQUIRE(rig.dem.local_table(&lt) == 0);
    double vy = lt.size() ? lt.v[1] : 0.0;
    MPI_Allreduce(MPI_IN_PLACE, &vy, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
    v.push_back(vy);
  }
  REQUIRE(rig.destroy() == 0);
  return v;
}

/// The sphere's equation, v_y after each CFD step, with added-mass coefficient @p c.
std::vector<double> model(double rho_p, double c, coupling::DragFn drag)
{
  const double V = PETSC_PI * d * d * d / 6.0, m = rho_p * V, mf = rho_f * V;
  auto         accel = [&](double v) { return (-(m - mf) * g - drag(coupling::DragInput{1.0, d, std::fabs(v), rho_f, mu}) * v) / (m + c * mf); };
  const int    sub   = 100; // RK4 step 1e-5 s
  const double h     = T / sub;
  double       v     = 0.0;
  std::vector<double> out;
  for (int n = 0; n < steps; ++n) {
    for (int k = 0; k < sub; ++k) {
      const double k1 = accel(v), k2 = accel(v + 0.5 * h * k1), k3 = accel(v + 0.5 * h * k2), k4 = accel(v + h * k3);
      v += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    out.push_back(v);
  }
  return out;
}

double max_gap(const std::vector<double> &a, const std::vector<double> &b, size_t *at = nullptr)
{
  double e = 0.0;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::fabs(a[i] - b[i]) > e) {
      e = std::fabs(a[i] - b[i]);
      if (at) *at = i;
    }
  return e;
}

} // namespace

TEST_CASE("a sphere released from rest accelerates with its added mass", "[verification]")
{
  struct Grain {
    const char *name;
    double      rho_p, y0;
  };
  for (const Grain &gr : {Grain{"glass", 2500.0, 0.022}, Grain{"light", 200.0, -0.02}}) {
    double           vt_on, vt_off;
    coupling::DragFn drag;
    const auto       on  = run(gr.rho_p, true, gr.y0, &vt_on, &drag);
    const auto       off = run(gr.rho_p, false, gr.y0, &vt_off, &drag);
    const auto       m_on = model(gr.rho_p, C, drag), m_off = model(gr.rho_p, 0.0, drag);
    size_t           i_on = 0, i_off = 0;
    const double     e_on = max_gap(on, m_on, &i_on) / vt_on, e_off = max_gap(off, m_off, &i_off) / vt_off, apart = max_gap(m_on, m_off) / vt_on;
    PetscPrintf(PETSC_COMM_WORLD, "  gaps at t = %.3f s (on) and %.3f s (off); at 0.1 s: v/v_t %.4f on, %.4f off\n", (i_on + 1) * T, (i_off + 1) * T, std::fabs(on.back()) / vt_on, std::fabs(off.back()) / vt_off);
    const double     a0 = on[0] / T, a0_model = m_on[0] / T; // mean acceleration over the first CFD step
    PetscPrintf(PETSC_COMM_WORLD,
                "%-5s rho_p %6.0f: terminal %.4f m/s; added mass on: largest gap to its equation %.2f %% of v_t, first-step acceleration %.4f m/s2 (equation %.4f, "
                "lone-sphere (rho_p - rho_f) g / (rho_p + C rho_f) = %.4f); off: gap %.2f %%; the two equations %.1f %% apart\n",
                gr.name, gr.rho_p, vt_on, 100 * e_on, a0, a0_model, -(gr.rho_p - rho_f) * g / (gr.rho_p + C * rho_f), 100 * e_off, 100 * apart);
    // the release: the first step's mean acceleration is the added-mass equation's (measured within
    // 0.03 %); without the C m_f term it would be (rho_p - rho_f) g / rho_p, 20 % (glass) and 3.5 times
    // (light) the added-mass value
    CHECK(std::fabs(a0 / a0_model - 1.0) < 0.01);
    CHECK(e_on < 0.02);
    CHECK(e_off < 0.02);
    CHECK(apart > 0.05); // the runs tell the two models apart by more than twice the tolerance
    CHECK(std::fabs(on.back() / vt_on) > 0.95); // both reach (nearly) the terminal speed in 0.1 s
  }
}
