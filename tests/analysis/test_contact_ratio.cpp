#include "tumbler/analysis/contact_ratio.hpp"
#include <catch2/catch.hpp>

#include <random>

using namespace tumbler;
using namespace tumbler::analysis;

static void push(io::ParticleTable &t, double x, double y, double z, int s, double r)
{
  const std::size_t n = t.size();
  t.resize(n + 1);
  t.id[n]      = (std::int64_t)n;
  t.species[n] = s, t.radius[n] = r;
  t.x[3 * n] = x, t.x[3 * n + 1] = y, t.x[3 * n + 2] = z;
}

TEST_CASE("contact ratios: a hand-made chain", "[unit][analysis][contact]")
{
  io::ParticleTable t;
  const double      r = 1e-3;
  // heavy(0) - heavy(0) at 2.08 r (contact, < 2.1 r); heavy - light at 2.0 r; light - light at 2.2 r (no)
  push(t, 0, 0, 0, 0, r);
  push(t, 2.08 * r, 0, 0, 0, r);
  push(t, 4.08 * r, 0, 0, 1, r);
  push(t, 6.28 * r, 0, 0, 1, r);
  ContactRatios z = contact_ratios(t, 0, 1.05);
  CHECK(z.counts.hh == 1);
  CHECK(z.counts.hl == 1);
  CHECK(z.counts.ll == 0);
  CHECK(z.z_hh == Approx(0.5));
  // with factor 1.1 the light pair (2.2 r) also counts
  z = contact_ratios(t, 0, 1.1);
  CHECK(z.counts.ll == 1);
  CHECK(z.z_ll == Approx(1.0 / 3.0));
  // heavy species 1 swaps hh and ll
  z = contact_ratios(t, 1, 1.05);
  CHECK(z.counts.ll == 1);
  CHECK(z.counts.hh == 0);
  CHECK(is_contact(4.41 * r * r, r, r, 1.05));
  CHECK_FALSE(is_contact(4.4101 * r * r, r, r, 1.05));
}

TEST_CASE("contact ratios: cell lists agree with all pairs", "[unit][analysis][contact]")
{
  std::mt19937_64                        rng(7);
  std::uniform_real_distribution<double> u(0.0, 0.02), rad(0.9e-3, 1.1e-3);
  io::ParticleTable                      t;
  for (int i = 0; i < 3000; ++i) push(t, u(rng), u(rng), 0.3 * u(rng), i % 3 == 0 ? 0 : 1, rad(rng));
  ContactCounts brute;
  for (std::size_t p = 0; p < t.size(); ++p)
    for (std::size_t q = p + 1; q < t.size(); ++q) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (t.x[3 * p + k] - t.x[3 * q + k]) * (t.x[3 * p + k] - t.x[3 * q + k]);
      if (is_contact(d2, t.radius[p], t.radius[q], 1.05)) count_contact(t.species[p], t.species[q], 0, brute);
    }
  const ContactRatios z = contact_ratios(t, 0, 1.05);
  INFO("contacts " << brute.total());
  REQUIRE(brute.total() > 1000);
  CHECK(z.counts.hh == brute.hh);
  CHECK(z.counts.ll == brute.ll);
  CHECK(z.counts.hl == brute.hl);
  CHECK(z.z_hh + z.z_ll + z.z_hl == Approx(1.0));
}
