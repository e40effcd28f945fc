#include "tumbler/analysis/mixing_fit.hpp"
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace tumbler::analysis;

TEST_CASE("mixing law fit recovers b and c from noisy synthetic runs", "[unit][analysis][fit]")
{
  std::mt19937_64                  rng(2024);
  std::normal_distribution<double> noise(0.0, 0.01);
  const double                     b = -0.35, c = 0.21;
  std::vector<double>              D, M;
  for (double d : {1.0, 1.3, 1.6, 2.0, 2.5, 3.0, 4.0, 5.0, 6.5, 8.0, 10.0, 13.0, 17.0, 22.0})
    for (int rep = 0; rep < 2; ++rep) {
      D.push_back(d);
      M.push_back(mixing_law(d, b, c) + noise(rng));
    }
  const ExpFit f = fit_mixing_law(D, M);
  REQUIRE(f.valid);
  INFO("b = " << f.b << " +- " << f.se_b << ", c = " << f.c << " +- " << f.se_c << ", rms " << f.rms << ", iterations " << f.iterations);
  // within 3 standard errors, and the errors themselves are of the expected size (noise 0.01)
  CHECK(std::fabs(f.b - b) < 3 * f.se_b);
  CHECK(std::fabs(f.c - c) < 3 * f.se_c);
  CHECK(f.se_b < 0.03);
  CHECK(f.se_c < 0.01);
  CHECK(f.rms == Approx(0.01).margin(0.004));

  // exact data: recovered to round-off
  for (std::size_t i = 0; i < D.size(); ++i) M[i] = mixing_law(D[i], b, c);
  const ExpFit e = fit_mixing_law(D, M);
  CHECK(e.b == Approx(b).epsilon(1e-8));
  CHECK(e.c == Approx(c).epsilon(1e-8));
  CHECK(e.se_b < 1e-8);
}

TEST_CASE("line and bilinear fits recover their parameters", "[unit][analysis][fit]")
{
  std::mt19937_64                  rng(5);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::vector<double>              x, yl, yb;
  const double                     xb = 2.1, ybk = -0.5, s1 = -0.3, s2 = 0.4;
  for (int i = 0; i < 12; ++i) {
    const double t = 1.0 + 0.2 * i; // log10 Re_g from 1 to 3.2
    x.push_back(t);
    yl.push_back(0.1 + 0.05 * t + noise(rng));
    yb.push_back(ybk + (t < xb ? s1 : s2) * (t - xb) + noise(rng));
  }
  const LineFit l = fit_line(x, yl);
  REQUIRE(l.valid);
  CHECK(std::fabs(l.a0 - 0.1) < 3 * l.se_a0);
  CHECK(std::fabs(l.a1 - 0.05) < 3 * l.se_a1);
  const BilinearFit f = fit_bilinear(x, yb);
  REQUIRE(f.valid);
  INFO("break " << f.xb << " +- " << f.se_xb << ", yb " << f.yb << ", slopes " << f.s1 << " " << f.s2);
  CHECK(std::fabs(f.xb - xb) < std::max(3 * f.se_xb, 1e-3));
  CHECK(f.xb == Approx(xb).margin(0.03));
  CHECK(std::fabs(f.s1 - s1) < 3 * f.se_s1);
  CHECK(std::fabs(f.s2 - s2) < 3 * f.se_s2);
  CHECK(std::fabs(f.yb - ybk) < 3 * f.se_yb);
}

TEST_CASE("weighted line and bilinear fits discount a point with a large standard error", "[unit][analysis][fit]")
{
  // Seven points on y = 0.3 + 0.1 x (b: two lines breaking at x = 2) and one far off the line
  // (+0.3) with a standard error 100 times the others': weighted by 1/se^2 the fit keeps the
  // line, unweighted it is pulled off by the outlier's 0.3 / 8 ~ 0.04.
  std::vector<double> x, yl, yb, w;
  for (int i = 0; i < 8; ++i) {
    const double t = 1.0 + 0.25 * i;
    x.push_back(t);
    yl.push_back(0.3 + 0.1 * t + (i == 6 ? 0.3 : 1e-4 * ((i % 3) - 1)));
    yb.push_back(-0.5 + (t < 2.0 ? -0.3 : 0.4) * (t - 2.0) + (i == 6 ? 0.3 : 1e-4 * ((i % 3) - 1)));
    w.push_back(i == 6 ? 1e-4 : 1.0);
  }
  const LineFit lw = fit_line(x, yl, w), lu = fit_line(x, yl);
  REQUIRE(lw.valid);
  REQUIRE(lu.valid);
  CHECK(lw.weighted);
  CHECK_FALSE(lu.weighted);
  INFO("weighted " << lw.a0 << " + " << lw.a1 << " x, unweighted " << lu.a0 << " + " << lu.a1 << " x");
  CHECK(lw.a0 == Approx(0.3).margin(2e-3));
  CHECK(lw.a1 == Approx(0.1).margin(2e-3));
  CHECK(std::fabs(lu.a0 - 0.3) + std::fabs(lu.a1 - 0.1) > 0.02);
  // the standard errors follow the scatter, not the weights' absolute size
  std::vector<double> w100(w);
  for (double &v : w100) v *= 100;
  const LineFit l100 = fit_line(x, yl, w100);
  CHECK(l100.se_a1 == Approx(lw.se_a1).epsilon(1e-9));
  const BilinearFit bw = fit_bilinear(x, yb, w), bu = fit_bilinear(x, yb);
  REQUIRE(bw.valid);
  INFO("weighted break " << bw.xb << " slopes " << bw.s1 << " " << bw.s2 << "; unweighted " << bu.xb << " " << bu.s1 << " " << bu.s2);
  CHECK(bw.weighted);
  CHECK(bw.xb == Approx(2.0).margin(0.02));
  CHECK(bw.s1 == Approx(-0.3).margin(0.01));
  CHECK(bw.s2 == Approx(0.4).margin(0.01));
  CHECK(std::fabs(bu.s2 - 0.4) + std::fabs(bu.s1 + 0.3) > 0.05);
  // weights that cannot be used: the fit says it is not valid rather than guessing
  CHECK_FALSE(fit_line(x, yl, std::vector<double>(3, 1.0)).valid);
  std::vector<double> w0(w);
  w0[2] = 0;
  CHECK_FALSE(fit_line(x, yl, w0).valid);
  CHECK_FALSE(fit_bilinear(x, yb, w0).valid);
}

TEST_CASE("sweep fit groups runs by Re_g and fits c and b against log10 Re_g", "[unit][analysis][fit]")
{
  std::mt19937_64                  rng(11);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::vector<RunPoint>            runs;
  std::vector<double>              res = {150, 300, 600, 1200, 2400, 4800, 9600};
  for (double re : res) {
    const double lx = std::log10(re), c = 0.05 + 0.06 * lx, b = lx < 3.0 ? -0.3 - 0.15 * (lx - 3.0) : -0.3 + 0.1 * (lx - 3.0);
    for (double d : {1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 7.0, 9.0, 12.0, 17.0}) runs.push_back({d, mixing_law(d, b, c) + noise(rng), re});
  }
  const SweepFit s = fit_sweep(runs);
  REQUIRE(s.groups.size() == res.size());
  for (std::size_t g = 0; g < res.size(); ++g) CHECK(s.groups[g].Re_g == Approx(res[g]));
  REQUIRE(s.c_vs_log_re.valid);
  CHECK(s.c_vs_log_re.weighted);
  CHECK(s.b_vs_log_re.weighted);
  INFO("c = " << s.c_vs_log_re.a0 << " + " << s.c_vs_log_re.a1 << " log10 Re (+- " << s.c_vs_log_re.se_a0 << ", " << s.c_vs_log_re.se_a1 << ")");
  CHECK(std::fabs(s.c_vs_log_re.a1 - 0.06) < 3 * s.c_vs_log_re.se_a1 + 1e-3);
  CHECK(s.c_vs_log_re.a1 == Approx(0.06).margin(0.01));
  REQUIRE(s.b_vs_log_re.valid);
  INFO("b break at log10 Re = " << s.b_vs_log_re.xb << " +- " << s.b_vs_log_re.se_xb);
  CHECK(s.b_vs_log_re.xb == Approx(3.0).margin(0.2));
  CHECK(s.b_vs_log_re.s1 < 0);
  CHECK(s.b_vs_log_re.s2 > 0);
}

TEST_CASE("sweep fit weighs the rates with the pooled residual variance", "[unit][analysis][fit]")
{
  // One rate's points lie exactly on its law (own standard errors ~0): weighing by its own
  // se would give it all the weight; the pooled variance gives it the weight of its design.
  std::mt19937_64                  rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<RunPoint>            runs;
  const std::vector<double>        res = {50, 100, 200, 300, 450, 600};
  for (double re : res) {
    const double lx = std::log10(re), c = 0.2 + 0.05 * lx, b = -0.8 + 0.2 * lx;
    for (double d : {2.0, 3.57, 4.99, 7.5, 17.8}) runs.push_back({d, mixing_law(d, b, c) + (re == 200 ? 0.0 : noise(rng)), re});
  }
  const SweepFit s = fit_sweep(runs);
  REQUIRE(s.groups.size() == res.size());
  CHECK(s.groups[2].fit.se_c < 1e-6);
  CHECK(s.s_pooled == Approx(0.01).epsilon(0.5));
  for (const auto &g : s.groups) {
    INFO("Re_g " << g.Re_g << ": se_c own " << g.fit.se_c << ", pooled " << g.se_c_pooled);
    CHECK(g.se_c_pooled > 1e-4);
    CHECK(g.se_b_pooled > 1e-4);
  }
  REQUIRE(s.c_vs_log_re.valid);
  CHECK(s.c_vs_log_re.weighted);
  INFO("c = " << s.c_vs_log_re.a0 << " + " << s.c_vs_log_re.a1 << " log10 Re (+- " << s.c_vs_log_re.se_a0 << ", " << s.c_vs_log_re.se_a1 << ")");
  CHECK(std::fabs(s.c_vs_log_re.a1 - 0.05) < 3 * s.c_vs_log_re.se_a1);
  CHECK(std::fabs(s.c_vs_log_re.a0 - 0.2) < 3 * s.c_vs_log_re.se_a0);
}
