#include "tumbler/fluid/matrix_slots.hpp"

#include <algorithm>

namespace tumbler::fluid {

namespace {

// The place of (row, global column gc) in a SeqAIJ block's value array, -1 if the pattern lacks it.
PetscInt find_in_row(const PetscInt *ia, const PetscInt *ja, PetscInt r, PetscInt col)
{
  const PetscInt *b = ja + ia[r], *e = ja + ia[r + 1];
  const PetscInt *p = std::lower_bound(b, e, col);
  return p != e && *p == col ? (PetscInt)(p - ja) : -1;
}

} // namespace

PetscErrorCode MatrixSlots::record(Mat A, const MatStencil &row, PetscInt n, const MatStencil *cols, const PetscScalar *vals, InsertMode mode)
{
  PetscFunctionBeginUser;
  for (PetscInt a = 0; a < n; ++a) {
    rows_.push_back(row);
    cols_.push_back(cols[a]);
  }
  PetscCall(MatSetValuesStencil(A, 1, &row, n, cols, vals, mode));
  PetscFunctionReturn(0);
}

PetscErrorCode MatrixSlots::build(Mat A)
{
  PetscFunctionBeginUser;
  DM dm;
  PetscCall(MatGetDM(A, &dm));
  PetscCheck(dm, PetscObjectComm((PetscObject)A), PETSC_ERR_ARG_WRONGSTATE, "MatrixSlots: the matrix has no DMDA");
  PetscInt gs[3], gm[3], dof;
  PetscCall(DMDAGetGhostCorners(dm, &gs[0], &gs[1], &gs[2], &gm[0], &gm[1], &gm[2]));
  PetscCall(DMDAGetInfo(dm, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &dof, nullptr, nullptr, nullptr, nullptr, nullptr));
  ISLocalToGlobalMapping map;
  PetscCall(MatGetLocalToGlobalMapping(A, &map, nullptr));
  // the ghosted local numbering MatSetValuesStencil uses, then the global one
  auto local = [&](const MatStencil &s) { return (((s.k - gs[2]) * gm[1] + (s.j - gs[1])) * gm[0] + (s.i - gs[0])) * dof + (dof > 1 ? s.c : 0); };
  const size_t          n = rows_.size();
  std::vector<PetscInt> r(n), c(n);
  for (size_t e = 0; e < n; ++e) {
    r[e] = local(rows_[e]);
    c[e] = local(cols_[e]);
  }
  PetscCall(ISLocalToGlobalMappingApply(map, (PetscInt)n, r.data(), r.data()));
  PetscCall(ISLocalToGlobalMappingApply(map, (PetscInt)n, c.data(), c.data()));

  PetscBool mpi;
  PetscCall(PetscObjectBaseTypeCompare((PetscObject)A, MATMPIAIJ, &mpi));
  const PetscInt *colmap = nullptr;
  if (mpi) PetscCall(MatMPIAIJGetSeqAIJ(A, &Ad_, &Ao_, &colmap));
  else {
    PetscBool seq;
    PetscCall(PetscObjectBaseTypeCompare((PetscObject)A, MATSEQAIJ, &seq));
    PetscCheck(seq, PetscObjectComm((PetscObject)A), PETSC_ERR_SUP, "MatrixSlots: an AIJ matrix is needed");
    Ad_ = A;
    Ao_ = nullptr;
  }
  PetscInt rstart, cstart, cend;
  PetscCall(MatGetOwnershipRange(A, &rstart, nullptr));
  PetscCall(MatGetOwnershipRangeColumn(A, &cstart, &cend));
  const PetscInt *iad, *jad, *iao = nullptr, *jao = nullptr;
  PetscInt        nr;
  PetscBool       done;
  PetscCall(MatGetRowIJ(Ad_, 0, PETSC_FALSE, PETSC_FALSE, &nr, &iad, &jad, &done));
  PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "MatrixSlots: no row structure of the diagonal block");
  PetscInt no = 0;
  if (Ao_) {
    PetscCall(MatGetRowIJ(Ao_, 0, PETSC_FALSE, PETSC_FALSE, &nr, &iao, &jao, &done));
    PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "MatrixSlots: no row structure of the off-diagonal block");
    PetscCall(MatGetSize(Ao_, nullptr, &no));
  }
  slot_.resize(n);
  bool missing = false;
  for (size_t e = 0; e < n && !missing; ++e) {
    const PetscInt lr = r[e] - rstart;
    PetscInt       p  = -1;
    if (c[e] >= cstart && c[e] < cend) {
      p        = find_in_row(iad, jad, lr, c[e] - cstart);
      slot_[e] = p;
    } else if (Ao_) {
      const PetscInt *q = std::lower_bound(colmap, colmap + no, c[e]); // the off-diagonal block's columns, ascending
      if (q != colmap + no && *q == c[e]) p = find_in_row(iao, jao, lr, (PetscInt)(q - colmap));
      slot_[e] = -1 - p;
    }
    missing = p < 0;
  }
  PetscCall(MatRestoreRowIJ(Ad_, 0, PETSC_FALSE, PETSC_FALSE, &nr, &iad, &jad, &done));
  if (Ao_) PetscCall(MatRestoreRowIJ(Ao_, 0, PETSC_FALSE, PETSC_FALSE, &nr, &iao, &jao, &done));
  PetscCheck(!missing, PETSC_COMM_SELF, PETSC_ERR_PLIB, "MatrixSlots: an entry outside the matrix's nonzero pattern");
  MatInfo info;
  PetscCall(MatGetInfo(Ad_, MAT_LOCAL, &info));
  nzd_ = (size_t)info.nz_used;
  nzo_ = 0;
  if (Ao_) {
    PetscCall(MatGetInfo(Ao_, MAT_LOCAL, &info));
    nzo_ = (size_t)info.nz_used;
  }
  rows_.clear();
  rows_.shrink_to_fit();
  cols_.clear();
  cols_.shrink_to_fit();
  ready_ = true;
  PetscFunctionReturn(0);
}

PetscErrorCode MatrixSlots::begin(Mat A)
{
  PetscFunctionBeginUser;
  if (!ready_) {
    rows_.clear();
    cols_.clear();
    PetscCall(MatZeroEntries(A));
    PetscFunctionReturn(0);
  }
  PetscCall(MatSeqAIJGetArray(Ad_, &vd_));
  std::fill(vd_, vd_ + nzd_, 0.0);
  if (Ao_) {
    PetscCall(MatSeqAIJGetArray(Ao_, &vo_));
    std::fill(vo_, vo_ + nzo_, 0.0);
  }
  next_ = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode MatrixSlots::end(Mat A)
{
  PetscFunctionBeginUser;
  if (!ready_) {
    PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
    PetscCall(build(A));
    PetscFunctionReturn(0);
  }
  PetscCheck(next_ == slot_.size(), PETSC_COMM_SELF, PETSC_ERR_PLIB, "MatrixSlots: %zu entries written, %zu recorded", next_, slot_.size());
  PetscCall(MatSeqAIJRestoreArray(Ad_, &vd_));
  if (Ao_) PetscCall(MatSeqAIJRestoreArray(Ao_, &vo_));
  // an assembly of a matrix whose pattern did not change: no stash to move, no new nonzeros; it marks
  // the matrix changed, so that the solvers set up their preconditioners again
  PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
  PetscFunctionReturn(0);
}

} // namespace tumbler::fluid
