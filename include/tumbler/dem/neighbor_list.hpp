/// @file
/// @brief Verlet half neighbour list built from cell lists.
///
/// Pairs closer than r_i + r_j + skin are listed once, in canonical orientation (the grain
/// with the smaller id first), so that a pair split over two ranks is computed identically
/// on both. Each pair carries its tangential history (3 doubles). The list stays valid
/// until some grain has moved more than skin/2 since the build.
#pragma once
#include <cstdint>
#include <vector>

namespace tumbler::dem {

struct PairList {
  std::vector<int>    a, b;    ///< grain indices (a has the smaller id); at least one is local
  std::vector<double> stretch; ///< tangential spring stretch, 3 per pair, in a's frame
  /// 1 where the pair may carry a non-zero stretch, 0 where it has none: the contact loop
  /// clears the stretch of a pair that came apart without reading the others' (a byte per
  /// pair stays in cache where the stretches, 24 B, would be streamed from memory each step)
  std::vector<unsigned char> held;
  std::size_t                size() const { return a.size(); }
  /// No pair carries a stretch (the pairs were listed anew).
  void clear_history()
  {
    stretch.assign(3 * size(), 0.0);
    held.assign(size(), 0);
  }
};

/// Cell lists over a box; reused between builds to avoid allocation.
class CellGrid {
public:
  /// Bins points x[0..n) into cubic cells of side >= h covering their bounding box.
  void                bin(const double *x, int n, double h);
  int                 ncell[3] = {0, 0, 0};
  double              lo[3]{}, inv_h = 0;
  std::vector<int>    start, items; ///< items of cell c: items[start[c] .. start[c+1])
  int                 cell_of(const double *p) const;
  std::vector<double> ordered; ///< x, y, z, radius of items[p] at 4 p (build_pairs' scratch)

private:
  std::vector<int> cell_, fill_;
};

/// Builds the half list of pairs among n_total grains (the first n_local are owned; the
/// rest are ghosts) with centre distance < r_a + r_b + skin; pairs of two ghosts are left out.
void build_pairs(const double *x, const double *r, const std::int64_t *id, int n_local, int n_total, double skin, double max_radius, CellGrid &grid,
                 PairList *out);

} // namespace tumbler::dem
