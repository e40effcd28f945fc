// The block contact kernel (contact_block.hpp) against the pair-by-pair one (contact() of
// contact_kernel.hpp and the geometry of the loop around it): over random contacts that take
// every branch (force clamped to zero, stretch zero / rotated / along the normal, sticking and
// sliding, rolling and not rolling, with and without the rolling model), every output of every
// lane must be the same bits, with the pair's constants given or made in the block. With fused
// multiply-adds (a -march build) the compiler may fuse the two codes' products differently, so
// there the bound is a relative 1e-12 of each quantity's scale (one contraction changes a result
// by about 1e-16 of it). Every instruction set the build carries for the block and this processor
// has (a portable x86-64 build: baseline SSE2, x86-64-v3 AVX2, x86-64-v4 AVX-512) is checked the
// same way, so they all give the same bits.
#include "dem_test_util.hpp"
#include "tumbler/dem/contact_block.hpp"

#include <memory>
#include <random>
#include <string>

using tumbler::dem::ContactBlock;
using tumbler::dem::PairConst;
using tumbler::dem::RollingCdt;
using tumbler::dem::Vec3;

namespace {

using tumbler::dem::contact_block_isas;
using tumbler::dem::contact_block_select;

// runs body once per instruction set of the block kernel, as a section of its own, then goes back to auto
#define FOR_EACH_ISA(...)                                                                        \
  for (const std::string &isa : contact_block_isas()) DYNAMIC_SECTION("instruction set " << isa) \
    {                                                                                            \
      REQUIRE(contact_block_select(isa));                                                        \
      __VA_ARGS__;                                                                               \
      REQUIRE(contact_block_select("auto"));                                                     \
    }

struct Case {
  Vec3                     xa, xb, va, vb, wa, wb, h;
  double                   ra, rb, ma, mb;
  tumbler::dem::ContactLaw law;
  PairConst                c; ///< grain_pair_const(law, ra, ma, rb, mb)
};

/// What the pair-by-pair loop gives for one case: force on a, torques on a and b, new stretch.
/// Returns contact()'s result (normal and tangential force) for the branch counts.
template <class Rolling> tumbler::dem::ContactResult reference(const Case &k, double dt, Vec3 *f, Vec3 *ta, Vec3 *tb, Vec3 *h)
{
  using namespace tumbler::dem;
  const Vec3          dx = k.xa - k.xb;
  const double        d = std::sqrt(dot(dx, dx)), delta = (k.ra + k.rb) - d;
  const Vec3          nrm = (1.0 / d) * dx;
  const double        la = k.ra - 0.5 * delta, lb = k.rb - 0.5 * delta;
  const Vec3          vrel  = (k.va - k.vb) - cross(la * k.wa + lb * k.wb, nrm);
  double              st[3] = {k.h.x, k.h.y, k.h.z};
  const ContactResult c     = contact<Rolling>(k.c, delta, nrm, vrel, k.wa - k.wb, st);
  const Vec3          nxft  = cross(nrm, c.ft);
  *f                        = c.force;
  *ta                       = (-la) * nxft + c.rolling;
  *tb                       = (-lb) * nxft - c.rolling;
  *h                        = load3(st);
  return c;
}

std::vector<Case> make_cases(int count, std::uint64_t seed)
{
  std::mt19937_64                        rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), p(0.0, 1.0);
  const double                           r = 1e-3, rho = 2500, m = rho * 4.0 / 3.0 * M_PI * r * r * r;
  tumbler::dem::ContactLaw               law{};
  law.e_star = 1e7, law.g_star = 4e6, law.alpha = 0.3, law.mu_s = 0.5, law.mu_r = 0.01, law.dt = 5e-5, law.e = 0.6;
  std::vector<Case> cases;
  for (int i = 0; i < count; ++i) {
    Case      k;
    const int kind = i % 8;
    k.ra = r * (0.8 + 0.4 * p(rng)), k.rb = r * (0.8 + 0.4 * p(rng));
    k.ma = m * std::pow(k.ra / r, 3), k.mb = m * std::pow(k.rb / r, 3);
    k.law = law;
    k.c   = tumbler::dem::grain_pair_const(law, k.ra, k.ma, k.rb, k.mb);
    Vec3 dir{u(rng), u(rng), u(rng)};
    if (kind == 3) dir = {1.0, 0.0, 0.0}; // a normal along x: the stretch below lies exactly along it
    dir                = (1.0 / tumbler::dem::norm(dir)) * dir;
    const double delta = (k.ra + k.rb) * 0.02 * (0.01 + p(rng));
    k.xb               = {u(rng) * 0.05, u(rng) * 0.05, u(rng) * 0.05};
    k.xa               = k.xb + ((k.ra + k.rb) - delta) * dir;
    const double vs    = kind == 1 ? 5.0 : (kind == 5 ? 1e-4 : 0.3); // 1: separating fast, the normal force clamps to 0
    k.va = {vs * u(rng), vs * u(rng), vs * u(rng)}, k.vb = {vs * u(rng), vs * u(rng), vs * u(rng)};
    if (kind == 1) k.va = k.va + 20.0 * dir;
    k.wa = {100 * u(rng), 100 * u(rng), 100 * u(rng)}, k.wb = {100 * u(rng), 100 * u(rng), 100 * u(rng)};
    if (kind == 2) k.wb = k.wa;                                                         // not rolling: w_roll = 0
    if (kind == 6) k.wb = k.wa + Vec3{1e-5 * u(rng), 1e-5 * u(rng), 1e-5 * u(rng)};     // barely rolling: the cap binds
    const double hs = kind == 4 ? 1e-4 : (kind == 5 ? 1e-9 : 1e-6);                     // 4: sliding, 5: sticking (slow too)
    k.h             = kind == 0 ? Vec3{} : Vec3{hs * u(rng), hs * u(rng), hs * u(rng)}; // 0: no stretch yet
    if (kind == 3) k.h = {hs, 0.0, 0.0};                                                // rotated length has no direction
    cases.push_back(k);
  }
  return cases;
}

double scale_of(Vec3 a) { return std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(a.z)}); }

/// Made: the block makes the constants from the masses and the law, as for grains not of their species' size.
template <class Rolling, bool Made>
void check_block(const std::vector<Case> &cases, double dt, int *sliding, int *clamped, int *capped = nullptr, int *sticking = nullptr)
{
#ifdef __FMA__
  const double rel = 1e-12;
#else
  const double rel = 0.0;
#endif
  auto same = [&](Vec3 got, Vec3 want) {
    const double tol = rel * scale_of(want);
    CHECK(std::fabs(got.x - want.x) <= tol);
    CHECK(std::fabs(got.y - want.y) <= tol);
    CHECK(std::fabs(got.z - want.z) <= tol);
  };
  auto blk = std::make_unique<ContactBlock>();
  for (std::size_t first = 0; first < cases.size(); first += ContactBlock::capacity) {
    blk->n = 0;
    for (std::size_t i = first; i < cases.size() && !blk->full(); ++i) {
      const Case  &k    = cases[i];
      const Vec3   dx   = k.xa - k.xb;
      const double h[3] = {k.h.x, k.h.y, k.h.z};
      const int    l    = blk->push(i, 0, 1, dx, tumbler::dem::dot(dx, dx), k.ra, k.rb, k.va - k.vb, k.wa, k.wb, k.c, h);
      if (Made) { // the constants poisoned: the kernel must make its own
        blk->kn[l] = blk->cn[l] = blk->kt1[l] = blk->ct[l] = blk->r_star[l] = blk->i_star[l] = std::nan("");
        blk->set_motion(l, k.va - k.vb, k.wa, k.wb, k.ma, k.mb, k.law, h);
      }
    }
    tumbler::dem::contact_block<Rolling, Made>(*blk, dt);
    for (int l = 0; l < blk->n; ++l) {
      const Case &k = cases[blk->pair[l]];
      Vec3        f, ta, tb, h;
      const auto  c = reference<Rolling>(k, dt, &f, &ta, &tb, &h);
      same({blk->fx[l], blk->fy[l], blk->fz[l]}, f);
      same({blk->tax[l], blk->tay[l], blk->taz[l]}, ta);
      same({blk->tbx[l], blk->tby[l], blk->tbz[l]}, tb);
      same({blk->hx[l], blk->hy[l], blk->hz[l]}, h);
      // which branches the cases took
      if (c.fn == 0.0) ++*clamped;
      else if (tumbler::dem::norm(c.ft) >= (1.0 - 1e-12) * k.c.mu_s * c.fn) ++*sliding;
      else if (sticking) ++*sticking;
      const double mr = tumbler::dem::norm(c.rolling);
      if (capped && mr > 0.0 && mr < 0.999 * k.c.mu_r * k.c.r_star * c.fn) ++*capped;
    }
  }
}

// every model of the rolling list (contact_rolling.hpp), each checked lane by lane, so that a new
// model is covered without an edit here
template <bool Made> void check_every_model(const std::vector<Case> &cases, double dt)
{
  int sliding = 0, clamped = 0;
#define CHECK_ONE_MODEL(name, type, text) check_block<tumbler::dem::type, Made>(cases, dt, &sliding, &clamped);
  TUMBLER_ROLLING_MODELS(CHECK_ONE_MODEL)
#undef CHECK_ONE_MODEL
  CHECK(sliding > 0);
}

} // namespace

TEST_CASE("the block kernel gives the pair-by-pair contact's bits, lane by lane", "[dem][contact]")
{
  const auto   cases = make_cases(4000, 20261219);
  const double dt    = 5e-5;
  FOR_EACH_ISA({
    int sliding = 0, clamped = 0, capped = 0, sticking = 0;
    check_block<RollingCdt, false>(cases, dt, &sliding, &clamped, &capped, &sticking);
    check_every_model<false>(cases, dt);
    INFO("sliding " << sliding << ", sticking " << sticking << ", clamped " << clamped << ", rolling capped " << capped);
    // every branch was taken: cases slide and stick, an eighth separate fast, and in an eighth the
    // rolling torque is held to the cap that stops the rolling within a step
    CHECK(sticking > 200);
    CHECK(sliding > 200);
    CHECK(clamped > 200);
    CHECK(capped > 200);
  })
}

TEST_CASE("the block makes a pair's constants from masses and law as grain_pair_const does", "[dem][contact]")
{
  const auto cases = make_cases(2000, 99); // radii 0.8-1.2 mm: every pair of its own size
  FOR_EACH_ISA({
    int sliding = 0, clamped = 0, capped = 0;
    check_block<RollingCdt, true>(cases, 5e-5, &sliding, &clamped, &capped);
    check_every_model<true>(cases, 5e-5);
    INFO("sliding " << sliding << ", clamped " << clamped << ", rolling capped " << capped);
    CHECK(sliding > 100);
    CHECK(clamped > 100);
    CHECK(capped > 100);
  })
}

TEST_CASE("a partly filled block evaluates its lanes and leaves the others alone", "[dem][contact]")
{
  const auto cases = make_cases(ContactBlock::capacity + 5, 7);
  FOR_EACH_ISA({
    int sliding = 0, clamped = 0;
    check_block<RollingCdt, false>(cases, 5e-5, &sliding, &clamped); // one full block, then 5 lanes
    auto blk = std::make_unique<ContactBlock>();
    for (int l = 0; l < ContactBlock::capacity; ++l) blk->fx[l] = blk->hx[l] = -7.0;
    blk->n = 0;
    for (int i = 0; i < 5; ++i) {
      const Case  &k    = cases[i];
      const Vec3   dx   = k.xa - k.xb;
      const double h[3] = {k.h.x, k.h.y, k.h.z};
      blk->push(i, 0, 1, dx, tumbler::dem::dot(dx, dx), k.ra, k.rb, k.va - k.vb, k.wa, k.wb, k.c, h);
    }
    tumbler::dem::contact_block<RollingCdt, false>(*blk, 5e-5);
    for (int l = 0; l < 5; ++l) CHECK(blk->fx[l] != -7.0);
    for (int l = 5; l < ContactBlock::capacity; ++l) {
      CHECK(blk->fx[l] == -7.0);
      CHECK(blk->hx[l] == -7.0);
    }
  })
}

TEST_CASE("the block kernel's instruction set is chosen by name", "[dem][contact]")
{
  const auto isas = contact_block_isas();
  REQUIRE(!isas.empty());
  CHECK(isas.back() == "baseline"); // always there, the narrowest
  REQUIRE(contact_block_select("auto"));
  CHECK(tumbler::dem::contact_block_isa() == isas.front()); // auto: the widest this processor has
  for (const auto &isa : isas) {
    REQUIRE(contact_block_select(isa));
    CHECK(tumbler::dem::contact_block_isa() == isa);
  }
  CHECK_FALSE(contact_block_select("x86-64-v9")); // unknown: refused, the choice unchanged
  CHECK(tumbler::dem::contact_block_isa() == isas.back());
  REQUIRE(contact_block_select("auto"));
#if defined(__x86_64__) && !defined(__AVX2__)
  // a portable x86-64 build carries the wider forms: a processor with AVX2 must be offered them
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) CHECK(isas.size() >= 2);
#endif
}
