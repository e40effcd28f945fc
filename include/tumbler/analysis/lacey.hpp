/// @file
/// @brief Lacey mixing index M of a binary mixture (Lacey 1954; paper Eq. 7, names mended).
///
/// Grains are binned into identical cells (cubes of side `cell`, or squares in x-y when
/// two_d); cells holding fewer than min_count grains are left out. With N counted cells,
/// phi_i the tracer fraction of cell i, phi_m the tracer fraction of all grains in the
/// counted cells and n their mean grain count per cell:
///
///     sigma^2   = sum_i (phi_i - phi_m)^2 / (N - 1)
///     sigma_0^2 = phi_m (1 - phi_m)        (fully segregated)
///     sigma_r^2 = sigma_0^2 / n            (random mixture)
///     M         = (sigma_0^2 - sigma^2) / (sigma_0^2 - sigma_r^2)
///
/// so that M ~ 0 when segregated and M ~ 1 when randomly mixed. The paper prints Eq. 7
/// with sigma_0 and sigma_m exchanged in the difference; the form above is Lacey's.
/// One implementation serves the solver's monitors and tumbler-analyze.
#pragma once
#include <petscsys.h>
#include <vector>

namespace tumbler::analysis {

/// @brief Outcome of a Lacey evaluation. valid = false when fewer than 2 cells were counted,
/// phi_m is 0 or 1 (one species only), or n = 1 (sigma_r = sigma_0); M is then NaN.
struct LaceyResult {
  double    M;
  long long cells;  ///< N, counted cells
  double    n_mean; ///< mean grains per counted cell
  double    phi_m;  ///< tracer fraction over the counted cells
  double    sigma2, sigma0_2, sigmar_2;
  bool      valid;
};

/// @brief Dense cell counts (all grains, tracer grains) on a regular box.
///
/// Points outside [lo, hi] are put in the nearest boundary cell (grains that poke out of a
/// bounding box by round-off are kept). Memory: 2 counters per cell.
class LaceyBins {
public:
  /// @param lo,hi box corners [m] (z ignored when two_d)
  /// @param cell  cell side [m], > 0
  /// @param two_d square x-y cells, z ignored (the end-cap "visible layer" measure)
  LaceyBins(const double lo[3], const double hi[3], double cell, bool two_d);

  void clear();
  /// Adds one grain at @p x [m]; O(1), no allocation.
  void add(const double x[3], bool tracer)
  {
    const long long c = index(x);
    ++total_[c];
    if (tracer)
      ++tracer_[c];
  }
  /// Sums the counts over the ranks of @p comm (MPI_Allreduce on the dense arrays; collective).
  PetscErrorCode allreduce(MPI_Comm comm);
  /// Lacey M over the cells with at least @p min_count grains (min_count < 1 acts as 1).
  LaceyResult compute(long long min_count) const;

  long long                     cell_count() const { return (long long)total_.size(); }
  int                           dim(int d) const { return n_[d]; }
  double                        cell() const { return cell_; }
  const std::vector<long long> &total() const { return total_; }
  const std::vector<long long> &tracer() const { return tracer_; }
  /// Cell index of a point (clamped into the box).
  long long index(const double x[3]) const
  {
    long long c = 0;
    for (int d = 2; d >= 0; --d) {
      int i = 0;
      if (d < dims_) {
        const double s = (x[d] - lo_[d]) * inv_cell_;
        if (s > 0.0)
          i = s >= n_[d] ? n_[d] - 1 : (int)s; // NaN and s <= 0 land in cell 0
      }
      c = c * n_[d] + i;
    }
    return c;
  }

private:
  double                 lo_[3], cell_, inv_cell_;
  int                    n_[3], dims_;
  std::vector<long long> total_, tracer_;
};

/// @brief Lacey M pooled over the counted cells of several bin sets (e.g. the two end-cap
/// layers, which are distinct cells although they share x-y coordinates).
LaceyResult lacey_pooled(const std::vector<const LaceyBins *> &bins, long long min_count);

/// @brief Lacey M from explicit per-cell (total, tracer) counts; the kernel behind both.
LaceyResult lacey_from_counts(const long long *total, const long long *tracer, long long ncells, long long min_count);

} // namespace tumbler::analysis
