#include "tumbler/analysis/velocity_field.hpp"
#include <catch2/catch.hpp>

#include <cmath>

using namespace tumbler;
using namespace tumbler::analysis;

static void push(io::ParticleTable &t, double x, double y, double z, int s, double u, double v)
{
  const std::size_t n = t.size();
  t.resize(n + 1);
  t.id[n] = (std::int64_t)n, t.species[n] = s, t.radius[n] = 5e-4;
  t.x[3 * n] = x, t.x[3 * n + 1] = y, t.x[3 * n + 2] = z;
  t.v[3 * n] = u, t.v[3 * n + 1] = v, t.v[3 * n + 2] = 0;
}

TEST_CASE("velocity averages: depth selection, species fields, drum frame", "[unit][analysis][velocity]")
{
  DrumGeometry drum;
  drum.radius = 0.01, drum.length = 0.01, drum.rpm = 30;
  const Grid2D g = Grid2D::covering_drum(drum, 1e-3);
  CHECK(g.nx == 20);
  CHECK(g.x0 == Approx(-0.01));
  io::ParticleTable t;
  // one cell (centre 0.5, 0.5 mm): front cap grain, back cap grain, middle grain
  push(t, 4e-4, 6e-4, 0.4e-3, 0, 1.0, 0.0);
  push(t, 4e-4, 6e-4, 9.7e-3, 1, 0.0, 3.0);
  push(t, 6e-4, 4e-4, 5.0e-3, 0, 0.0, 1.0);
  const long long c = 10 * 20 + 10;
  {
    VelocityAverager a(g, 2);
    a.add_table(t, drum, Frame::lab, Depth::visible, 1e-3);
    VectorField2D s0 = a.mean(0, 1), s1 = a.mean(1, 1), all = a.mean(2, 1);
    CHECK(s0.valid[c]);
    CHECK(s0.u[c] == Approx(1.0));
    CHECK(s0.v[c] == Approx(0.0).margin(1e-12));
    CHECK(s1.v[c] == Approx(3.0));
    CHECK(all.samples[c] == 2); // the middle grain is not visible
    CHECK(all.u[c] == Approx(0.5));
    CHECK(all.v[c] == Approx(1.5));
    CHECK(a.mean(2, 3).valid[c] == 0); // min_samples 3
  }
  {
    VelocityAverager a(g, 2);
    a.add_table(t, drum, Frame::lab, Depth::all, 1e-3);
    CHECK(a.mean(2, 1).samples[c] == 3);
    CHECK(a.mean(0, 1).v[c] == Approx(0.5));
  }
  {
    // grains moving with the drum wall have no velocity in the drum frame
    io::ParticleTable rigid;
    const double      om = drum.omega();
    for (int k = 0; k < 50; ++k) {
      const double x = -0.008 + 3.1e-4 * k, y = 0.005 - 2.3e-4 * k;
      push(rigid, x, y, 5e-3, k % 2, -om * y, om * x);
    }
    VelocityAverager a(g, 2);
    a.add_table(rigid, drum, Frame::drum, Depth::all, 1e-3);
    VectorField2D f    = a.mean(2, 1);
    double        umax = 0;
    int           n    = 0;
    for (long long k = 0; k < g.size(); ++k)
      if (f.valid[k]) umax = std::max(umax, std::hypot(f.u[k], f.v[k])), ++n;
    CHECK(n > 10);
    CHECK(umax < 1e-9); // fixed-point quantum
  }
  // grains outside the grid count nowhere; species out of range count in "all" only
  VelocityAverager a(g, 2);
  a.add(0.5, 0.5, 0, 1.0, 1.0);
  a.add(4e-4, 6e-4, 7, 2.0, 0.0);
  CHECK(a.mean(2, 1).samples[c] == 1);
  CHECK(a.mean(0, 1).samples[c] == 0);
  CHECK(a.mean(2, 1).u[c] == Approx(2.0));
}
