/// @file
/// @brief Fits of the paper's mixing law and of its parameters against Re_g.
///
///     M(D) = (1 - c) exp(b (D - 1)) + c          (paper Sec. 3.1, Fig. 3a; b < 0, 0 < c < 1)
///     c(Re_g) = c0 + c1 log10(Re_g)               (a line)
///     b(Re_g) = two lines in log10(Re_g) meeting at a fitted break point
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
  double rms = 0; ///< sqrt(SSR / n)
  int    n = 0, iterations = 0;
  bool   valid = false; ///< n >= 3 and the normal matrix was regular
};

/// Fits M = (1 - c) exp(b (D - 1)) + c to the points (D_i, M_i).
ExpFit fit_mixing_law(const std::vector<double> &D, const std::vector<double> &M);

/// Value of the mixing law.
double mixing_law(double D, double b, double c);

struct LineFit {
  double a0 = 0, a1 = 0, se_a0 = 0, se_a1 = 0, rms = 0; ///< y = a0 + a1 x
  int    n     = 0;
  bool   valid = false; ///< n >= 3 with two distinct x
};
LineFit fit_line(const std::vector<double> &x, const std::vector<double> &y);

/// @brief Continuous two-line fit: y = yb + s1 (x - xb) for x < xb, yb + s2 (x - xb) above.
struct BilinearFit {
  double xb = 0, yb = 0, s1 = 0, s2 = 0;
  double se_xb = 0, se_yb = 0, se_s1 = 0, se_s2 = 0, rms = 0;
  int    n     = 0;
  bool   valid = false; ///< n >= 5, at least 2 distinct x on each side of the break
};
BilinearFit fit_bilinear(const std::vector<double> &x, const std::vector<double> &y);

/// @brief One run of a sweep: effective density ratio, mixing index, global Reynolds number.
struct RunPoint {
  double D, M, Re_g;
};

/// @brief The mixing law fitted per Re_g group (runs with equal Re_g to 1e-6 relative),
/// then c and b against log10(Re_g).
struct SweepFit {
  struct Group {
    double Re_g;
    ExpFit fit;
  };
  std::vector<Group> groups; ///< by increasing Re_g
  LineFit            c_vs_log_re;
  BilinearFit        b_vs_log_re;
};
SweepFit fit_sweep(const std::vector<RunPoint> &runs);

} // namespace tumbler::analysis
