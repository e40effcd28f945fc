// Materials per species, per pair and for the wall, through the whole solver, against the
// Hertz-Mindlin answers for two bodies of different materials:
//   - a head-on impact between species of different E and nu lasts the elastic Hertz
//     collision time of the pair's own E* = 1/((1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b), and
//     returns the pair's own e (one e per pair: 00, 01, 11 differ);
//   - a grain on a stiff wall (-wall_young) lasts the time of its E* with the wall, and
//     returns its species' wall restitution;
//   - an oblique impact that slides throughout takes the tangential impulse mu J_n with the
//     pair's (or the species-wall) own mu: Delta v_t = mu (1 + e) v_n exactly while sliding.
// Tolerances: 2 % on e (test_restitution.cpp: measured 0.9 % at 100 steps per collision),
// 2 % on the duration (counted in whole steps of t_c/100, so +-1 % from counting alone; a
// pair that used either side's own one-material E* would be 20-30 % off here), 2 % on
// Delta v_t (the impulse of the capped force is mu times the normal impulse step by step).
#include "dem_test_util.hpp"
#include "tumbler/dem/contact_table.hpp"

#include <cstdio>

using namespace demtest;
using tumbler::dem::effective_shear;
using tumbler::dem::effective_young;

namespace {

constexpr double steps_per_collision = 100.0;

// Species 0: E 5 MPa, nu 0.3; species 1: E 50 MPa, nu 0.2; pair e 0.9 / 0.5 / 0.3, pair mu
// 0.1 / 0.2 / 0.4; wall: E 200 GPa, nu 0.3, e 0.7 / 0.4, mu 0.15 / 0.35 per species.
DemParams two_materials(double dt)
{
  Material base;
  base.young         = 5e6;
  base.poisson       = 0.3;
  base.rolling       = 0.0;
  DemParams p        = make_params({{2500.0, 2e-3, 0}, {7800.0, 3e-3, 0}}, base, dt);
  auto     &o        = p.overrides;
  o.young            = {5e6, 50e6};
  o.poisson          = {0.3, 0.2};
  o.restitution      = {0.9, 0.5, 0.3};
  o.friction         = {0.1, 0.2, 0.4};
  o.wall_young       = 200e9;
  o.wall_poisson     = 0.3;
  o.wall_restitution = {0.7, 0.4};
  o.wall_friction    = {0.15, 0.35};
  return p;
}

double young_of(int s) { return s == 0 ? 5e6 : 50e6; }
double poisson_of(int s) { return s == 0 ? 0.3 : 0.2; }
double e_pair(int a, int b) { return a != b ? 0.5 : a == 0 ? 0.9 : 0.3; }
double mu_pair(int a, int b) { return a != b ? 0.2 : a == 0 ? 0.1 : 0.4; }

struct Impact {
  double e, duration, dvt_over_vn;
};

// Grains of species a and b meet along x at relative speed vn (and vt along y), centre of mass at rest.
Impact pair_impact(int a, int b, double vn, double vt, double elastic_scale)
{
  DemParams    p0 = two_materials(1.0);
  const double ra = p0.species[a].diameter / 2, rb = p0.species[b].diameter / 2;
  const double ma = sphere_mass(p0.species[a].density, ra), mb = sphere_mass(p0.species[b].density, rb);
  const double es = effective_young(young_of(a), poisson_of(a), young_of(b), poisson_of(b));
  const double tc = tumbler::dem::hertz_collision_time(ma * mb / (ma + mb), ra * rb / (ra + rb), es, vn);
  DemParams    p  = two_materials(tc / steps_per_collision);
  if (elastic_scale > 0) p.overrides.restitution = {1.0, 1.0, 1.0};
  const auto   drum = make_drum(0.03, 0.03, 0.0);
  const double gap = 1e-3 * std::min(ra, rb), zc = drum.length / 2; // touching: the grains meet head-on although they slide
  Grain        ga, gb;
  ga.id = 0, ga.species = a;
  gb.id = 1, gb.species = b;
  // sliding: b passes a along -y; it starts vt t_c / 2 up, so that the centres line up halfway
  // through the contact and the tilt of the normal cancels in the impulses to first order
  ga.x[0] = -(ra + gap / 2), ga.x[2] = zc;
  gb.x[0] = rb + gap / 2, gb.x[2] = zc, gb.x[1] = 0.5 * vt * tc;
  ga.v[0] = vn * mb / (ma + mb), ga.v[1] = vt * mb / (ma + mb);
  gb.v[0] = -vn * ma / (ma + mb), gb.v[1] = -vt * ma / (ma + mb);
  Scene s(PETSC_COMM_WORLD, p, drum, {ga, gb});
  long  in = 0;
  for (long n = 0; n < 200000; ++n) {
    s.step(0.0);
    const auto  &t  = s.table();
    const int    ia = s.row(0), ib = s.row(1);
    const double d = std::hypot(t.x[3 * ib] - t.x[3 * ia], t.x[3 * ib + 1] - t.x[3 * ia + 1]);
    if (d < ra + rb) ++in;
    else if (in) {
      const double vx = t.v[3 * ib] - t.v[3 * ia], vy = t.v[3 * ib + 1] - t.v[3 * ia + 1];
      // tangential change of the relative centre velocity, reduced-mass form: Delta(v_rel,t) = J_t / m*
      return {vx / vn, in * p.dt / tc, (vt - (-vy)) / vn};
    }
  }
  FAIL("the grains never separated");
  return {};
}

// A grain of species a onto the end cap z = 0 at normal speed vn (and vt along x).
Impact wall_impact(int a, double vn, double vt, bool elastic)
{
  DemParams    p0 = two_materials(1.0);
  const double r = p0.species[a].diameter / 2, m = sphere_mass(p0.species[a].density, r);
  const double es = effective_young(young_of(a), poisson_of(a), 200e9, 0.3);
  const double tc = tumbler::dem::hertz_collision_time(m, r, es, vn);
  DemParams    p  = two_materials(tc / steps_per_collision);
  if (elastic) p.overrides.wall_restitution = {1.0, 1.0};
  const auto drum = make_drum(0.03, 0.03, 0.0);
  Grain      g;
  g.species = a;
  g.x[2]    = r * 1.05;
  g.v[2]    = -vn;
  g.v[0]    = vt;
  Scene s(PETSC_COMM_WORLD, p, drum, {g});
  long  in = 0;
  for (long n = 0; n < 200000; ++n) {
    s.step(0.0);
    const auto &t = s.table();
    if (t.x[2] < r) ++in;
    else if (in) return {t.v[2] / vn, in * p.dt / tc, (vt - t.v[0]) / vn};
  }
  FAIL("the grain never left the wall");
  return {};
}

} // namespace

TEST_CASE("effective moduli of two materials follow Hertz-Mindlin and reduce to one material's", "[unit][dem]")
{
  const double ea = 1e9, na = 0.2, eb = 210e9, nb = 0.3;
  const double want_e = 1.0 / ((1 - na * na) / ea + (1 - nb * nb) / eb);
  const double ga = ea / (2 * (1 + na)), gb = eb / (2 * (1 + nb));
  const double want_g = 1.0 / ((2 - na) / ga + (2 - nb) / gb);
  CHECK(effective_young(ea, na, eb, nb) == Approx(want_e).epsilon(1e-14));
  CHECK(effective_young(eb, nb, ea, na) == Approx(want_e).epsilon(1e-14));
  CHECK(effective_shear(ea, na, eb, nb) == Approx(want_g).epsilon(1e-14));
  const Material one{5e6, 0.3};
  CHECK(effective_young(5e6, 0.3, 5e6, 0.3) == one.e_star()); // bit for bit: one-material runs unchanged
  CHECK(effective_shear(5e6, 0.3, 5e6, 0.3) == one.g_star());
  // the table: symmetric, one law per pair; one material gives every entry the same law
  const auto t = tumbler::dem::contact_table(two_materials(1e-6));
  CHECK(t.of(0, 1).e == 0.5);
  CHECK(t.of(1, 0).mu_s == 0.2);
  CHECK(t.of(1, 1).e == 0.3);
  CHECK(t.wall[1].e == 0.4);
  CHECK(t.wall[0].e_star == Approx(effective_young(5e6, 0.3, 200e9, 0.3)).epsilon(1e-14));
  const auto u    = tumbler::dem::contact_table(make_params({{2500.0, 2e-3, 0}, {7800.0, 3e-3, 0}}, one, 1e-6));
  auto       same = [](const tumbler::dem::ContactLaw &x, const tumbler::dem::ContactLaw &y) {
    return x.e_star == y.e_star && x.g_star == y.g_star && x.e == y.e && x.mu_s == y.mu_s && x.mu_r == y.mu_r && x.alpha == y.alpha;
  };
  CHECK((same(u.of(0, 0), u.of(0, 1)) && same(u.of(0, 1), u.of(1, 1)) && same(u.of(1, 1), u.wall[0]) && same(u.wall[0], u.wall[1])));
  CHECK(!same(t.of(0, 0), t.of(1, 1)));
}

TEST_CASE("each pair of species collides with its own E* and returns its own e", "[verification][dem]")
{
  const int pairs[3][2] = {{0, 0}, {0, 1}, {1, 1}};
  for (const auto &ab : pairs) {
    const int    a = ab[0], b = ab[1];
    const Impact el = pair_impact(a, b, 0.5, 0.0, 1.0);
    const Impact dm = pair_impact(a, b, 0.5, 0.0, 0.0);
    std::printf("pair %d-%d: elastic duration / t_c(E*) = %.4f, e = %.4f (want %.2f)\n", a, b, el.duration, dm.e, e_pair(a, b));
    INFO("pair " << a << "-" << b);
    CHECK(el.duration == Approx(1.0).epsilon(0.02));
    CHECK(dm.e == Approx(e_pair(a, b)).epsilon(0.02));
  }
}

TEST_CASE("a grain against a wall of its own material collides with the grain-wall E* and the species' wall e", "[verification][dem]")
{
  for (int a = 0; a < 2; ++a) {
    const Impact el   = wall_impact(a, 0.5, 0.0, true);
    const Impact dm   = wall_impact(a, 0.5, 0.0, false);
    const double want = a == 0 ? 0.7 : 0.4;
    std::printf("species %d on a 200 GPa wall: elastic duration / t_c(E*) = %.4f, e = %.4f (want %.2f)\n", a, el.duration, dm.e, want);
    INFO("species " << a);
    CHECK(el.duration == Approx(1.0).epsilon(0.02));
    CHECK(dm.e == Approx(want).epsilon(0.02));
  }
}

TEST_CASE("sliding impacts take the tangential impulse of the pair's and the wall's own friction", "[verification][dem]")
{
  // vt = 10 vn: the contact point slides throughout (sticking would need Delta v_t of order
  // vt), so Delta v_t = mu (1 + e) v_n for the grain-wall impact and, in the reduced-mass
  // form, for the pair.
  for (int a = 0; a < 2; ++a) {
    const Impact w    = wall_impact(a, 0.2, 2.0, false);
    const double mu   = a == 0 ? 0.15 : 0.35;
    const double want = mu * (1 + w.e);
    std::printf("species %d on the wall: Delta v_t / v_n = %.4f, mu (1 + e) = %.4f\n", a, w.dvt_over_vn, want);
    CHECK(w.dvt_over_vn == Approx(want).epsilon(0.02));
  }
  // the pair: vt = 3.5 vn still slides throughout (the slip speed falls by 3.5 mu (1 + e) v_n
  // <= 1.8 v_n, rotation included); slowly (vn = 1 cm/s), so that the normal tilts by less
  // than 0.01 rad during the contact (at 5 cm/s and vt = 4 vn: 0.03 rad and a 2 % error)
  const int pairs[3][2] = {{0, 0}, {0, 1}, {1, 1}};
  for (const auto &ab : pairs) {
    const Impact c    = pair_impact(ab[0], ab[1], 0.01, 0.035, 0.0);
    const double want = mu_pair(ab[0], ab[1]) * (1 + c.e);
    std::printf("pair %d-%d: Delta v_t / v_n = %.4f, mu (1 + e) = %.4f\n", ab[0], ab[1], c.dvt_over_vn, want);
    CHECK(c.dvt_over_vn == Approx(want).epsilon(0.02));
  }
}
