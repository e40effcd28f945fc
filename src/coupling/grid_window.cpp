#include "tumbler/coupling/grid_window.hpp"

#include <algorithm>
#include <cstring>

namespace tumbler::coupling {

PetscErrorCode GridWindow::destroy()
{
  PetscFunctionBeginUser;
  PetscCall(VecScatterDestroy(&sc1_));
  PetscCall(VecScatterDestroy(&sc3_));
  PetscCall(VecDestroy(&w1_));
  PetscCall(VecDestroy(&w3_));
  n_ = 0;
  PetscFunctionReturn(0);
}

bool GridWindow::contains(const PetscInt lo[3], const PetscInt hi[3]) const
{
  if (!built()) return false;
  bool empty = false;
  for (int d = 0; d < 3; ++d) empty = empty || hi[d] <= lo[d];
  if (empty) return true;
  for (int d = 0; d < 3; ++d)
    if (lo[d] < lo_[d] || hi[d] > hi_[d]) return false;
  return true;
}

PetscErrorCode GridWindow::build(DM da, DM da_vec, const PetscInt lo[3], const PetscInt hi[3])
{
  PetscFunctionBeginUser;
  PetscCall(destroy());
  PetscInt N[3];
  PetscCall(DMDAGetInfo(da, nullptr, &N[0], &N[1], &N[2], nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  bool empty = false;
  for (int d = 0; d < 3; ++d) {
    lo_[d] = std::max<PetscInt>(0, lo[d]);
    hi_[d] = std::min<PetscInt>(N[d], hi[d]);
    empty  = empty || hi_[d] <= lo_[d];
  }
  if (empty)
    for (int d = 0; d < 3; ++d) lo_[d] = hi_[d] = 0;
  for (int d = 0; d < 3; ++d) m_[d] = hi_[d] - lo_[d];
  n_ = m_[0] * m_[1] * m_[2];
  std::vector<PetscInt> idx((size_t)n_);
  for (PetscInt k = lo_[2]; k < hi_[2]; ++k)
    for (PetscInt j = lo_[1]; j < hi_[1]; ++j)
      for (PetscInt i = lo_[0]; i < hi_[0]; ++i) idx[(size_t)index(i, j, k)] = (k * N[1] + j) * N[0] + i; // natural ordering
  AO ao;
  PetscCall(DMDAGetAO(da, &ao));
  PetscCall(AOApplicationToPetsc(ao, n_, idx.data()));
  // the 3-dof DMDA has the same ownership: its entry (cell, c) is 3 * (cell's scalar index) + c
  IS is1, is3;
  PetscCall(ISCreateGeneral(PETSC_COMM_SELF, n_, idx.data(), PETSC_COPY_VALUES, &is1));
  PetscCall(ISCreateBlock(PETSC_COMM_SELF, 3, n_, idx.data(), PETSC_COPY_VALUES, &is3));
  PetscCall(VecCreateSeq(PETSC_COMM_SELF, n_, &w1_));
  PetscCall(VecCreateSeq(PETSC_COMM_SELF, 3 * n_, &w3_));
  Vec g1, g3;
  PetscCall(DMGetGlobalVector(da, &g1));
  PetscCall(DMGetGlobalVector(da_vec, &g3));
  PetscCall(VecScatterCreate(w1_, nullptr, g1, is1, &sc1_));
  PetscCall(VecScatterCreate(w3_, nullptr, g3, is3, &sc3_));
  PetscCall(DMRestoreGlobalVector(da, &g1));
  PetscCall(DMRestoreGlobalVector(da_vec, &g3));
  PetscCall(ISDestroy(&is1));
  PetscCall(ISDestroy(&is3));
  PetscFunctionReturn(0);
}

PetscErrorCode GridWindow::add_to(const std::vector<double> &w, int bs, Vec global)
{
  PetscFunctionBeginUser;
  Vec        wv = bs == 1 ? w1_ : w3_;
  VecScatter sc = bs == 1 ? sc1_ : sc3_;
  PetscCheck(w.size() == (size_t)(bs * n_), PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "window values: %zu, expected %lld", w.size(), (long long)(bs * n_));
  PetscScalar *a;
  PetscCall(VecGetArray(wv, &a));
  if (n_) std::memcpy(a, w.data(), sizeof(double) * w.size());
  PetscCall(VecRestoreArray(wv, &a));
  PetscCall(VecScatterBegin(sc, wv, global, ADD_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(sc, wv, global, ADD_VALUES, SCATTER_FORWARD));
  PetscFunctionReturn(0);
}

PetscErrorCode GridWindow::read_from(Vec global, int bs, std::vector<double> *w)
{
  PetscFunctionBeginUser;
  Vec        wv = bs == 1 ? w1_ : w3_;
  VecScatter sc = bs == 1 ? sc1_ : sc3_;
  PetscCall(VecScatterBegin(sc, global, wv, INSERT_VALUES, SCATTER_REVERSE));
  PetscCall(VecScatterEnd(sc, global, wv, INSERT_VALUES, SCATTER_REVERSE));
  w->resize((size_t)(bs * n_));
  const PetscScalar *a;
  PetscCall(VecGetArrayRead(wv, &a));
  if (n_) std::memcpy(w->data(), a, sizeof(double) * w->size());
  PetscCall(VecRestoreArrayRead(wv, &a));
  PetscFunctionReturn(0);
}

} // namespace tumbler::coupling
