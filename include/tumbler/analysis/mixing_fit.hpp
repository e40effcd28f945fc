/// @file
/// @brief Fits of the paper's mixing law and of its parameters against Re_g.
///
///     M(D) = (1 - c) exp(b (D - 1)) + c          (paper Sec. 3.1, Fig. 3a; b < 0, 0 < c < 1)
///     c(Re_g) = c0 + c1 log10(Re_g)               (a line)
///     b(Re_g) = two lines in log10(Re_g) meeting at a fitted break point
///
/// The lines in log10(Re_g) weigh each rate's c or b by 1 / se^2, with se from that rate's
/// design (J^T J)^-1 and the residual variance pooled over all rates (every run's M carries
/// the same kind of noise: the bed's fluctuation about its steady state). A rate whose D values
/// pin c loosely (the curve still falling at the largest D) then counts for less, without a
/// rate whose three points happen to lie on the law (one degree of freedom) counting for more.
///
/// Nonlinear least squares by Levenberg-Marquardt (own code, Eigen for the 2x2 / 4x4
/// algebra) started from a profile scan (c, or the line coefficients, are linear once b, or
/// the break point, is fixed). Standard errors: sqrt(diag(s^2 (J^T J)^-1)) with
/// s^2 = SSR / (n - p), the usual asymptotic estimate.
#pragma once
#include <petscsys.h>
#include <vector>

namespace tumbler::analysis {

struct ExpFit {
  double b = 0, c = 0, se_b = 0, se_c = 0;
  double rms        = 0;                 ///< sqrt(SSR / n)
  double ssr        = 0;                 ///< sum of squared residuals
  double unit_var_b = 0, unit_var_c = 0; ///< diag (J^T J)^-1: variance of b, c per unit variance of M
  int    n = 0, iterations = 0;
  bool   valid = false; ///< n >= 3 and the normal matrix was regular
};

/// Fits M = (1 - c) exp(b (D - 1)) + c to the points (D_i, M_i).
ExpFit fit_mixing_law(const std::vector<double> &D, const std::vector<double> &M);

/// Value of the mixing law.
double mixing_law(double D, double b, double c);

struct LineFit {
  double a0 = 0, a1 = 0, se_a0 = 0, se_a1 = 0, rms = 0; ///< y = a0 + a1 x; rms of the unweighted residuals
  int    n        = 0;
  bool   valid    = false; ///< n >= 3 with two distinct x
  bool   weighted = false;
};
/// Least squares, weighted by w when given (w_i > 0, one per point; empty: all equal). The
/// standard errors scale (J^T W J)^-1 by the weighted SSR / (n - p), so they stay a measure of
/// the scatter the points actually have, not only of the weights' absolute size.
LineFit fit_line(const std::vector<double> &x, const std::vector<double> &y, const std::vector<double> &w = {});

/// @brief Continuous two-line fit: y = yb + s1 (x - xb) for x < xb, yb + s2 (x - xb) above.
struct BilinearFit {
  double xb = 0, yb = 0, s1 = 0, s2 = 0;
  double se_xb = 0, se_yb = 0, se_s1 = 0, se_s2 = 0, rms = 0;
  int    n        = 0;
  bool   valid    = false; ///< n >= 5, at least 2 distinct x on each side of the break
  bool   weighted = false;
};
/// As fit_line: weighted by w when given.
BilinearFit fit_bilinear(const std::vector<double> &x, const std::vector<double> &y, const std::vector<double> &w = {});

/// @brief One run of a sweep: effective density ratio, mixing index, global Reynolds number.
struct RunPoint {
  double D, M, Re_g;
};

/// @brief The mixing law fitted per Re_g group (runs with equal Re_g to 1e-6 relative),
/// then c and b against log10(Re_g), weighted by 1 / se_pooled^2 of each group's c or b
/// (unweighted if some group's is zero or not finite).
struct SweepFit {
  struct Group {
    double Re_g;
    ExpFit fit;
    double se_b_pooled = 0, se_c_pooled = 0; ///< with the residual variance pooled over the groups
  };
  std::vector<Group> groups;       ///< by increasing Re_g
  double             s_pooled = 0; ///< sqrt(sum SSR / sum (n - 2)) over the valid groups
  LineFit            c_vs_log_re;
  BilinearFit        b_vs_log_re;
};
SweepFit fit_sweep(const std::vector<RunPoint> &runs);

} // namespace tumbler::analysis
