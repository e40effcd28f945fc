#include "tumbler/analysis/gamma_vortex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tumbler::analysis {

const Registry<Neighbourhood> &neighbourhood_registry()
{
  static const Registry<Neighbourhood> r = [] {
    Registry<Neighbourhood> reg("Gamma neighbourhood");
    reg.add("square", "(2k+1)^2 grid points around P (Graftieaux et al. 2001)", Neighbourhood::square);
    reg.add("disc", "grid points within k cells of P (pure shear gives 2/pi as k grows)", Neighbourhood::disc);
    return reg;
  }();
  return r;
}

double gamma2_pure_shear(int k, Neighbourhood shape)
{
  double s = 0.0;
  int    n = 0;
  for (int dj = -k; dj <= k; ++dj)
    for (int di = -k; di <= k; ++di) {
      if ((di == 0 && dj == 0) || (shape == Neighbourhood::disc && di * di + dj * dj > k * k)) continue;
      s += std::abs(dj) / std::sqrt((double)(di * di + dj * dj));
      ++n;
    }
  return n ? s / n : 0.0;
}

GammaFields gamma_criteria(const VectorField2D &f, int k, Neighbourhood shape)
{
  const Grid2D &g = f.grid;
  const double  q = std::numeric_limits<double>::quiet_NaN();
  GammaFields   out;
  out.gamma1.assign(g.size(), q);
  out.gamma2.assign(g.size(), q);
  k = std::max(k, 1);
  // offsets of the neighbourhood (without P), with their unit vectors PM/|PM|
  struct Off {
    int    di, dj;
    double ex, ey;
  };
  std::vector<Off> offs;
  for (int dj = -k; dj <= k; ++dj)
    for (int di = -k; di <= k; ++di) {
      if (di == 0 && dj == 0) continue;
      if (shape == Neighbourhood::disc && di * di + dj * dj > k * k) continue;
      const double r = std::sqrt((double)(di * di + dj * dj));
      offs.push_back({di, dj, di / r, dj / r});
    }
  const std::size_t full = offs.size();
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const long long p = (long long)j * g.nx + i;
      if (!f.valid[p]) continue;
      // mean velocity over S and P
      double      mu = f.u[p], mv = f.v[p];
      std::size_t n = 0;
      for (const Off &o : offs) {
        const int a = i + o.di, b = j + o.dj;
        if (a < 0 || b < 0 || a >= g.nx || b >= g.ny) continue;
        const long long m = (long long)b * g.nx + a;
        if (!f.valid[m]) continue;
        mu += f.u[m];
        mv += f.v[m];
        ++n;
      }
      if (2 * n < full) continue;
      mu /= (double)(n + 1);
      mv /= (double)(n + 1);
      double s1 = 0.0, s2 = 0.0;
      for (const Off &o : offs) {
        const int a = i + o.di, b = j + o.dj;
        if (a < 0 || b < 0 || a >= g.nx || b >= g.ny) continue;
        const long long m = (long long)b * g.nx + a;
        if (!f.valid[m]) continue;
        const double u = f.u[m], v = f.v[m];
        const double n1 = std::hypot(u, v);
        if (n1 > 0.0) s1 += (o.ex * v - o.ey * u) / n1;
        const double du = u - mu, dv = v - mv, n2 = std::hypot(du, dv);
        // a difference at round-off level of the field carries no direction
        if (n2 > 1e-12 * (std::hypot(mu, mv) + n1)) s2 += (o.ex * dv - o.ey * du) / n2;
      }
      out.gamma1[p] = s1 / (double)n;
      out.gamma2[p] = s2 / (double)n;
    }
  return out;
}

std::vector<Vortex> find_vortices(const Grid2D &g, const GammaFields &gam, double min_area, double d, int field)
{
  const double           threshold = 2.0 / M_PI;
  std::vector<int>       label(g.size(), -1);
  std::vector<long long> stack;
  std::vector<Vortex>    out;
  auto                   sign_at = [&](long long c) {
    const double v = gam.gamma2[c];
    return v > threshold ? 1 : (v < -threshold ? -1 : 0); // NaN gives 0
  };
  int next = 0;
  for (long long seed = 0; seed < g.size(); ++seed) {
    const int s = sign_at(seed);
    if (s == 0 || label[seed] >= 0) continue;
    Vortex vx;
    vx.field    = field;
    vx.sense    = s;
    double best = -1.0;
    stack.assign(1, seed);
    label[seed] = next;
    while (!stack.empty()) {
      const long long c = stack.back();
      stack.pop_back();
      ++vx.cells;
      const double a1 = std::fabs(gam.gamma1[c]);
      if (a1 > best) { // ties: first visited, deterministic
        best           = a1;
        vx.x           = g.xc((int)(c % g.nx));
        vx.y           = g.yc((int)(c / g.nx));
        vx.gamma1_peak = gam.gamma1[c];
      }
      const int ci = (int)(c % g.nx), cj = (int)(c / g.nx);
      const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
      for (int e = 0; e < 4; ++e) {
        const int a = ci + di[e], b = cj + dj[e];
        if (a < 0 || b < 0 || a >= g.nx || b >= g.ny) continue;
        const long long m = (long long)b * g.nx + a;
        if (label[m] < 0 && sign_at(m) == s) {
          label[m] = next;
          stack.push_back(m);
        }
      }
    }
    ++next;
    vx.area            = vx.cells * g.h * g.h;
    vx.area_over_grain = d > 0.0 ? vx.area / (M_PI * d * d / 4.0) : std::numeric_limits<double>::quiet_NaN();
    if (vx.area >= min_area) out.push_back(vx);
  }
  std::stable_sort(out.begin(), out.end(), [](const Vortex &a, const Vortex &b) { return a.area > b.area; });
  return out;
}

} // namespace tumbler::analysis
