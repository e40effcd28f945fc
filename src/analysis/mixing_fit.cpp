#include "tumbler/analysis/mixing_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace tumbler::analysis {

double mixing_law(double D, double b, double c) { return (1.0 - c) * std::exp(b * (D - 1.0)) + c; }

namespace {

/// Generic Levenberg-Marquardt on a small parameter vector. f(p, r, J) fills residuals
/// (data - model) and the Jacobian of the model. Returns iterations.
template <class F> int levenberg_marquardt(F f, Eigen::VectorXd &p, int max_iter = 200)
{
  const int       np = (int)p.size();
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  f(p, r, J);
  double ssr    = r.squaredNorm();
  double lambda = 1e-3;
  int    it     = 0;
  for (; it < max_iter; ++it) {
    Eigen::MatrixXd A        = J.transpose() * J;
    Eigen::VectorXd g        = J.transpose() * r;
    bool            improved = false;
    for (int tries = 0; tries < 30; ++tries) {
      Eigen::MatrixXd Al = A;
      for (int k = 0; k < np; ++k) Al(k, k) += lambda * std::max(A(k, k), 1e-300);
      Eigen::VectorXd step = Al.ldlt().solve(g);
      if (!step.allFinite()) {
        lambda *= 10;
        continue;
      }
      Eigen::VectorXd pt = p + step, rt;
      Eigen::MatrixXd Jt;
      f(pt, rt, Jt);
      const double st = rt.squaredNorm();
      if (std::isfinite(st) && st <= ssr) {
        const bool small = ssr - st <= 1e-15 * (ssr + 1e-300) && step.norm() <= 1e-12 * (p.norm() + 1e-12);
        p = pt, r = rt, J = Jt;
        ssr      = st;
        lambda   = std::max(lambda / 10, 1e-12);
        improved = !small;
        break;
      }
      lambda *= 10;
    }
    if (!improved) break;
  }
  return it;
}

/// Standard errors from the Jacobian at the optimum; false when J^T J is singular. unit (if
/// given) receives diag (J^T J)^-1, the variances per unit variance of the data.
bool standard_errors(const Eigen::MatrixXd &J, double ssr, int n, Eigen::VectorXd *se, Eigen::VectorXd *unit = nullptr)
{
  const int p = (int)J.cols();
  if (n <= p) return false;
  Eigen::MatrixXd                   A = J.transpose() * J;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (lu.rank() < p) return false;
  const Eigen::VectorXd diag = lu.inverse().diagonal().cwiseMax(0.0);
  *se                        = (diag * (ssr / (n - p))).cwiseSqrt();
  if (unit) *unit = diag;
  return true;
}

/// sqrt(w_i), or all ones when w is empty; false when w has the wrong size or a weight <= 0.
bool root_weights(const std::vector<double> &w, int n, Eigen::VectorXd *sw)
{
  *sw = Eigen::VectorXd::Ones(n);
  if (w.empty()) return true;
  if ((int)w.size() < n) return false;
  for (int i = 0; i < n; ++i) {
    if (!(w[i] > 0) || !std::isfinite(w[i])) return false;
    (*sw)[i] = std::sqrt(w[i]);
  }
  return true;
}

} // namespace

ExpFit fit_mixing_law(const std::vector<double> &D, const std::vector<double> &M)
{
  ExpFit    out;
  const int n = (int)std::min(D.size(), M.size());
  out.n       = n;
  if (n < 3) return out;
  // Profile scan over b: for fixed b the model is e + c (1 - e) with e = exp(b (D - 1)), linear in c.
  double best = std::numeric_limits<double>::infinity(), b0 = -0.1, c0 = 0.0;
  for (int k = 0; k <= 400; ++k) {
    const double b   = -std::pow(10.0, -4.0 + 6.0 * k / 400.0); // -1e-4 .. -1e2
    double       sxx = 0, sxy = 0;
    for (int i = 0; i < n; ++i) {
      const double e = std::exp(b * (D[i] - 1.0));
      sxx += (1 - e) * (1 - e);
      sxy += (1 - e) * (M[i] - e);
    }
    if (sxx <= 0) continue;
    const double c = sxy / sxx;
    double       s = 0;
    for (int i = 0; i < n; ++i) {
      const double e = M[i] - mixing_law(D[i], b, c);
      s += e * e;
    }
    if (s < best) best = s, b0 = b, c0 = c;
  }
  auto model = [&](const Eigen::VectorXd &p, Eigen::VectorXd &r, Eigen::MatrixXd &J) {
    r.resize(n);
    J.resize(n, 2);
    for (int i = 0; i < n; ++i) {
      const double e = std::exp(p[0] * (D[i] - 1.0));
      r[i]           = M[i] - ((1 - p[1]) * e + p[1]);
      J(i, 0)        = (1 - p[1]) * (D[i] - 1.0) * e;
      J(i, 1)        = 1 - e;
    }
  };
  Eigen::VectorXd p(2);
  p << b0, c0;
  out.iterations = levenberg_marquardt(model, p);
  Eigen::VectorXd r, se, unit;
  Eigen::MatrixXd J;
  model(p, r, J);
  out.b     = p[0];
  out.c     = p[1];
  out.ssr   = r.squaredNorm();
  out.rms   = std::sqrt(out.ssr / n);
  out.valid = standard_errors(J, out.ssr, n, &se, &unit) && p.allFinite();
  if (out.valid) out.se_b = se[0], out.se_c = se[1], out.unit_var_b = unit[0], out.unit_var_c = unit[1];
  return out;
}

LineFit fit_line(const std::vector<double> &x, const std::vector<double> &y, const std::vector<double> &w)
{
  LineFit   out;
  const int n = (int)std::min(x.size(), y.size());
  out.n       = n;
  Eigen::VectorXd sw;
  if (n < 3 || !root_weights(w, n, &sw)) return out;
  out.weighted = !w.empty();
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) A(i, 0) = sw[i], A(i, 1) = sw[i] * x[i], b[i] = sw[i] * y[i];
  Eigen::VectorXd       p = A.colPivHouseholderQr().solve(b);
  Eigen::VectorXd       se;
  const Eigen::VectorXd r = b - A * p;
  out.valid               = standard_errors(A, r.squaredNorm(), n, &se);
  out.a0 = p[0], out.a1 = p[1], out.rms = std::sqrt(r.cwiseQuotient(sw).squaredNorm() / n);
  if (out.valid) out.se_a0 = se[0], out.se_a1 = se[1];
  return out;
}

BilinearFit fit_bilinear(const std::vector<double> &x, const std::vector<double> &y, const std::vector<double> &w)
{
  BilinearFit out;
  const int   n = (int)std::min(x.size(), y.size());
  out.n         = n;
  Eigen::VectorXd sw;
  if (n < 5 || !root_weights(w, n, &sw)) return out;
  out.weighted = !w.empty();
  std::vector<double> xs(x.begin(), x.begin() + n);
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  const int nd = (int)xs.size();
  if (nd < 4) return out;
  // break strictly between the 2nd and the (nd-1)th distinct x: two distinct points per side
  const double lo = xs[1], hi = xs[nd - 2];
  if (!(hi > lo)) return out;
  auto design = [&](double xb, Eigen::MatrixXd &A) {
    A.resize(n, 3);
    for (int i = 0; i < n; ++i) {
      const double t = x[i] - xb;
      A(i, 0) = sw[i], A(i, 1) = sw[i] * std::min(t, 0.0), A(i, 2) = sw[i] * std::max(t, 0.0);
    }
  };
  Eigen::VectorXd yv(n);
  for (int i = 0; i < n; ++i) yv[i] = sw[i] * y[i];
  double          best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd p(4);
  for (int k = 0; k <= 400; ++k) {
    const double    xb = lo + (hi - lo) * k / 400.0;
    Eigen::MatrixXd A;
    design(xb, A);
    Eigen::VectorXd q   = A.colPivHouseholderQr().solve(yv);
    const double    ssr = (yv - A * q).squaredNorm();
    if (ssr < best) best = ssr, p << xb, q[0], q[1], q[2];
  }
  auto model = [&](const Eigen::VectorXd &q, Eigen::VectorXd &r, Eigen::MatrixXd &J) {
    r.resize(n);
    J.resize(n, 4);
    for (int i = 0; i < n; ++i) {
      const double t    = x[i] - q[0];
      const bool   left = t < 0.0;
      r[i]              = sw[i] * (y[i] - (q[1] + (left ? q[2] : q[3]) * t));
      J(i, 0)           = -sw[i] * (left ? q[2] : q[3]);
      J(i, 1)           = sw[i];
      J(i, 2)           = left ? sw[i] * t : 0.0;
      J(i, 3)           = left ? 0.0 : sw[i] * t;
    }
  };
  levenberg_marquardt(model, p);
  if (p[0] < lo || p[0] > hi) { // keep two points per side; fall back to the scan optimum
    p[0] = std::min(std::max(p[0], lo), hi);
  }
  Eigen::VectorXd r, se;
  Eigen::MatrixXd J;
  model(p, r, J);
  out.xb = p[0], out.yb = p[1], out.s1 = p[2], out.s2 = p[3];
  out.rms   = std::sqrt(r.cwiseQuotient(sw).squaredNorm() / n);
  out.valid = standard_errors(J, r.squaredNorm(), n, &se) && p.allFinite();
  if (out.valid) out.se_xb = se[0], out.se_yb = se[1], out.se_s1 = se[2], out.se_s2 = se[3];
  return out;
}

SweepFit fit_sweep(const std::vector<RunPoint> &runs)
{
  SweepFit              out;
  std::vector<RunPoint> s = runs;
  std::stable_sort(s.begin(), s.end(), [](const RunPoint &a, const RunPoint &b) { return a.Re_g < b.Re_g; });
  for (std::size_t i = 0; i < s.size();) {
    std::size_t         j = i;
    std::vector<double> D, M;
    while (j < s.size() && std::fabs(s[j].Re_g - s[i].Re_g) <= 1e-6 * std::fabs(s[i].Re_g)) {
      D.push_back(s[j].D);
      M.push_back(s[j].M);
      ++j;
    }
    out.groups.push_back({s[i].Re_g, fit_mixing_law(D, M)});
    i = j;
  }
  double ssr = 0;
  int    dof = 0;
  for (const auto &g : out.groups)
    if (g.fit.valid) ssr += g.fit.ssr, dof += g.fit.n - 2;
  out.s_pooled = dof > 0 ? std::sqrt(ssr / dof) : 0.0;
  std::vector<double> lx, cs, bs, wc, wb;
  bool                weigh = true;
  for (auto &g : out.groups)
    if (g.fit.valid && g.Re_g > 0) {
      g.se_b_pooled = std::sqrt(g.fit.unit_var_b) * out.s_pooled;
      g.se_c_pooled = std::sqrt(g.fit.unit_var_c) * out.s_pooled;
      lx.push_back(std::log10(g.Re_g));
      cs.push_back(g.fit.c);
      bs.push_back(g.fit.b);
      wc.push_back(1.0 / (g.se_c_pooled * g.se_c_pooled));
      wb.push_back(1.0 / (g.se_b_pooled * g.se_b_pooled));
      weigh = weigh && std::isfinite(wc.back()) && std::isfinite(wb.back());
    }
  if (!weigh) wc.clear(), wb.clear();
  out.c_vs_log_re = fit_line(lx, cs, wc);
  out.b_vs_log_re = fit_bilinear(lx, bs, wb);
  return out;
}

} // namespace tumbler::analysis
