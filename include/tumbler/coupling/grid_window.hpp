/// @file
/// @brief A rank's private box of fluid cells, joined to the fluid's DMDA global vectors.
///
/// The DEM owns x-slabs balanced by grain count; the fluid DMDA splits the section its own
/// way. The coupling does not need the two to agree: each rank keeps a window, a box of
/// global cells [lo, hi) that covers every cell its grains touch (deposition and interpolation
/// stencils), as a plain array on the rank, and a VecScatter between the window and the DMDA
/// global vector (built from the DMDA's application ordering). Deposition adds the window into
/// the global vector (ADD_VALUES, forward), so grains of different ranks that touch one cell
/// are summed there; interpolation fills the window from the global vector (INSERT_VALUES,
/// reverse). Both are exact: a cell value is moved, never recomputed. The window is rebuilt
/// (collectively) only when the grains leave it; it is grown by a margin when it is.
#pragma once
#include <petscdmda.h>

#include <vector>

namespace tumbler::coupling {

class GridWindow {
public:
  /// Collective on the DMDA: the window [lo, hi) of the scalar DMDA @p da (hi > lo per
  /// direction, or an empty window when any hi <= lo). @p da_vec: the same cells with 3 dof.
  PetscErrorCode build(DM da, DM da_vec, const PetscInt lo[3], const PetscInt hi[3]);
  PetscErrorCode destroy();

  bool     contains(const PetscInt lo[3], const PetscInt hi[3]) const;
  bool     built() const { return sc1_ != nullptr; }
  PetscInt size() const { return n_; }
  /// Index of global cell (i, j, k) in the window arrays (the cell must lie in the window).
  PetscInt index(PetscInt i, PetscInt j, PetscInt k) const { return ((k - lo_[2]) * m_[1] + (j - lo_[1])) * m_[0] + (i - lo_[0]); }
  const PetscInt *lo() const { return lo_; }
  const PetscInt *hi() const { return hi_; }

  /// Collective: adds the window values @p w (size() * bs entries, bs = 1 or 3) into @p global.
  PetscErrorCode add_to(const std::vector<double> &w, int bs, Vec global);
  /// Collective: the window values of @p global (bs = 1 or 3) into @p w (resized).
  PetscErrorCode read_from(Vec global, int bs, std::vector<double> *w);

private:
  PetscInt   lo_[3] = {0, 0, 0}, hi_[3] = {0, 0, 0}, m_[3] = {0, 0, 0}, n_ = 0;
  Vec        w1_ = nullptr, w3_ = nullptr;
  VecScatter sc1_ = nullptr, sc3_ = nullptr;
};

} // namespace tumbler::coupling
