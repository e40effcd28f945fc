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
///
/// Grains of different sizes (bins built with the species' grain volumes): concentrations
/// by volume and cells weighted by the solid volume V_i they hold, as the size-segregation
/// literature measures them. With phi_i the tracer volume fraction of cell i, phi_m the
/// tracer volume fraction of all counted grains, v_t and v_o the mean grain volumes of the
/// tracer and the other grains, and V the mean solid volume per counted cell:
///
///     sigma^2   = sum_i V_i (phi_i - phi_m)^2 / sum_i V_i
///     sigma_0^2 = phi_m (1 - phi_m)
///     sigma_r^2 = phi_m (1 - phi_m) (phi_m v_o + (1 - phi_m) v_t) / V
///
/// sigma_r^2 is the variance of the volume fraction of a random mixture (Poole, Taylor &
/// Wall 1964, Trans. Instn Chem. Engrs 42, T305), and with the weights sigma^2 <= sigma_0^2,
/// so that M stays in [0, 1] up to noise: a fully segregated bed gives M = 0 whatever the size
/// ratio (the count form gives M = -1.27 on the DEM2020 drum's 2:1 bed), a random one ~1. For
/// equal sizes v_o = v_t = V/n, but the count form (the paper's) is used there unchanged.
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
/// bounding box by round-off are kept). Memory: 2 counters per cell, and 2 per species per
/// cell more when the bins weigh by volume (integer counts: sums over ranks stay exact).
class LaceyBins {
public:
  /// @param lo,hi box corners [m] (z ignored when two_d)
  /// @param cell  cell side [m], > 0
  /// @param two_d square x-y cells, z ignored (the end-cap "visible layer" measure)
  /// @param species_volume grain volume per species [m3]: empty (or all equal) counts grains
  ///        (the paper's form); sizes that differ weigh by volume (see above)
  LaceyBins(const double lo[3], const double hi[3], double cell, bool two_d, std::vector<double> species_volume = {});

  void clear();
  /// Adds one grain of @p species at @p x [m]; O(1), no allocation.
  void add(const double x[3], bool tracer, int species = 0)
  {
    const long long c = index(x);
    ++total_[c];
    if (tracer) ++tracer_[c];
    if (ns_ > 0) ++by_species_[(c * ns_ + species) * 2 + (tracer ? 1 : 0)];
  }
  bool by_volume() const { return ns_ > 0; }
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
        if (s > 0.0) i = s >= n_[d] ? n_[d] - 1 : (int)s; // NaN and s <= 0 land in cell 0
      }
      c = c * n_[d] + i;
    }
    return c;
  }

  /// Volume mode: counts per cell, species and tracer flag, and the species' grain volumes.
  const std::vector<long long> &by_species() const { return by_species_; }
  const std::vector<double>    &species_volume() const { return volume_; }

private:
  double                 lo_[3], cell_, inv_cell_;
  int                    n_[3], dims_;
  int                    ns_ = 0; ///< species counted apart (volume mode), else 0
  std::vector<long long> total_, tracer_, by_species_;
  std::vector<double>    volume_;
};

/// @brief Lacey M pooled over the counted cells of several bin sets (e.g. the two end-cap
/// layers, which are distinct cells although they share x-y coordinates); all in the same mode.
LaceyResult lacey_pooled(const std::vector<const LaceyBins *> &bins, long long min_count);

/// @brief Lacey M from explicit per-cell (total, tracer) counts; the kernel behind the count form.
LaceyResult lacey_from_counts(const long long *total, const long long *tracer, long long ncells, long long min_count);

} // namespace tumbler::analysis
