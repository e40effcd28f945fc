/// @file
/// @brief Particle velocities averaged on a 2-D x-y grid (the input of the Gamma criteria).
///
/// Grain velocities are binned by centre on a regular grid of square cells, separately per
/// species and for all grains, summed over a snapshot series and over the drum depth (or
/// only the end-cap layers), then divided by the number of samples per cell. In the drum
/// frame the wall velocity omega x (r - c) of the rigid drum at the grain's lab position
/// is subtracted, so that the bed's circulation relative to the drum shows; positions stay
/// in the lab frame (the bed's steady shape is fixed in the lab).
///
/// Sums are kept in 64-bit fixed point (quantum 1e-9 m/s): additions are exact, so the
/// averages do not depend on the order of the grains, the snapshots or the MPI ranks.
#pragma once
#include "tumbler/config/drum.hpp"
#include "tumbler/config/registry.hpp"
#include "tumbler/io/particle_table.hpp"

#include <cstdint>
#include <petscsys.h>
#include <vector>

namespace tumbler::analysis {

/// @brief Regular grid of nx x ny square cells of side h [m]; cell (i, j) is centred at
/// (x0 + (i + 1/2) h, y0 + (j + 1/2) h); arrays are indexed j * nx + i.
struct Grid2D {
  double    x0 = 0.0, y0 = 0.0, h = 1.0;
  int       nx = 0, ny = 0;
  double    xc(int i) const { return x0 + (i + 0.5) * h; }
  double    yc(int j) const { return y0 + (j + 0.5) * h; }
  long long size() const { return (long long)nx * ny; }
  /// The square [cx - R, cx + R]^2 covering the drum section, cells of side h.
  static Grid2D covering_drum(const DrumGeometry &drum, double h);
};

/// @brief A 2-D vector field on a grid; cells without data have valid = 0 (u, v = NaN).
struct VectorField2D {
  Grid2D                     grid;
  std::vector<double>        u, v;
  std::vector<unsigned char> valid;
  std::vector<long long>     samples; ///< grains averaged per cell (empty for given fields)
  void                       resize(const Grid2D &g);
};

/// @brief Reference frame of the averaged velocities.
enum class Frame { lab, drum };
/// Registry of frames, for -vortex_frame.
const Registry<Frame> &frame_registry();

/// @brief Which grains enter the average.
enum class Depth { all, visible };
const Registry<Depth> &depth_registry();

/// @brief Sums grain velocities per cell for nspecies species and all grains.
/// Field f in [0, nspecies) is species f; field nspecies is all grains.
class VelocityAverager {
public:
  VelocityAverager(const Grid2D &g, int nspecies);
  int           fields() const { return nfields_; }
  int           nspecies() const { return nfields_ - 1; }
  const Grid2D &grid() const { return grid_; }
  /// Adds one grain (species outside [0, nspecies) counts in "all" only). O(1).
  void add(double x, double y, int species, double u, double v);
  /// Adds the grains of @p t selected by @p depth (layer [m] from either end cap).
  void add_table(const io::ParticleTable &t, const DrumGeometry &drum, Frame frame, Depth depth, double layer);
  /// Sums over the ranks of @p comm (exact; collective).
  PetscErrorCode allreduce(MPI_Comm comm);
  /// Mean field @p f; cells with fewer than @p min_samples grains are invalid.
  VectorField2D mean(int f, long long min_samples) const;
  long long     samples(int f, long long cell) const { return n_[(long long)f * grid_.size() + cell]; }

private:
  Grid2D                    grid_;
  int                       nfields_;
  std::vector<std::int64_t> su_, sv_;
  std::vector<long long>    n_;
};

} // namespace tumbler::analysis
