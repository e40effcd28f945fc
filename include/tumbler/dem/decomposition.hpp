/// @file
/// @brief Which rank owns which grains: a tree of axis-aligned cuts (recursive bisection).
///
/// A node of the tree holds the ranks [r0, r0 + n); its cut sends the points below it to the
/// ranks [r0, r0 + n/2) and the rest to [r0 + n/2, r0 + n); a leaf is one rank's box. The
/// tree's shape follows from the rank count alone, so the cuts (axis and position, breadth
/// first) are the whole layout: checkpoints store them and a restart continues on the same
/// boxes. The outermost boxes reach to infinity, so every point has an owner.
///
/// Each cut divides its node's grain weight in the ratio of the node's ranks: a histogram of
/// the node's grains along the axis (64-512 bins over their extent, about 16 grains a bin,
/// summed over the ranks, integer weights so that the sums are exact), the cut interpolated in
/// the bin where the running sum crosses the target. One level of the tree costs two
/// reductions, all nodes of the level at once: log2(P) levels, independent of the grain count.
///
/// Strategies (-dem_decomposition, by name): `rcb` cuts each node across the longest extent
/// of its grains (boxes tend to cubes as P grows: ghost surface ~ P^(1/3) per rank); `slab` cuts
/// every node along x (the one-dimensional split of earlier versions, kept to compare against).
#pragma once
#include "tumbler/config/registry.hpp"

#include <mpi.h>
#include <petscsys.h>

#include <string>
#include <vector>

namespace tumbler::dem {

enum class DecompositionType { rcb, slab };

/// The -dem_decomposition registry.
const Registry<DecompositionType> &decomposition_types();

class Decomposition {
public:
  /// The tree's shape for @p size ranks, no cuts yet (built() false).
  void reset(int size);
  bool built() const { return built_; }
  int  size() const { return size_; }

  /// Collective: cuts for the grains, @p n local ones at @p x (3 per grain) with weights @p w
  /// (>= 0; nullptr: 1 each). Every rank ends with the same tree.
  PetscErrorCode build(MPI_Comm comm, DecompositionType type, PetscInt n, const double *x, const PetscInt64 *w);

  /// The rank whose box holds @p x (a point on a cut belongs to the box above it).
  int owner(const double *x) const;
  /// Rank @p r's box (infinite where it reaches the outside).
  void box(int r, double lo[3], double hi[3]) const;
  /// Distance squared from @p x to rank @p r's box (0 inside).
  double distance2(int r, const double *x) const;
  /// The other ranks whose boxes come closer than @p cut to rank @p r's box, ascending.
  std::vector<int> neighbours(int r, double cut) const;

  /// The cuts as text ("axis:position" breadth first, positions round-trip exact).
  std::string text() const;
  /// Restores text() for @p size ranks; false if it does not fit (count, axis, number).
  bool parse(const std::string &s, int size);

private:
  struct Node {
    int    r0 = 0, n = 1, depth = 0;
    int    child[2] = {-1, -1};
    int    axis     = 0;
    double cut      = 0;
  };
  void boxes_from_cuts();

  int                 size_  = 1;
  bool                built_ = false;
  std::vector<Node>   nodes_;   ///< breadth first; internal nodes have n > 1
  std::vector<double> lo_, hi_; ///< 3 per rank, from the cuts
};

} // namespace tumbler::dem
