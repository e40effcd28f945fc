/// @file
/// @brief Rewriting an assembled AIJ matrix's values in place on its fixed nonzero pattern.
///
/// The fluid's two operators keep their nonzero pattern for the whole run (the cell types do not change);
/// only their values follow eps and the drag, every CFD step. Assembling them through
/// MatSetValuesStencil costs an index conversion and a search of the row per entry, more than the
/// values themselves: on the paper drum (38 x 38 x 8 cells) this with two smaller leaks (a face's wall
/// test and a row's position computed where nothing used them) was a fifth of the momentum stage.
/// MatrixSlots remembers, from one assembly through MatSetValuesStencil, where each entry landed in the
/// matrix's value arrays (the diagonal and off-diagonal blocks of an MPIAIJ matrix, or the one SeqAIJ
/// block); later assemblies that write the same entries in the same order add the values there
/// directly. The sums are taken in the same order as MatSetValues (ADD_VALUES) takes them, from
/// zeroed arrays, so the matrix is the same to the bit.
#pragma once
#include <petscdmda.h>
#include <petscmat.h>

#include <vector>

namespace tumbler::fluid {

/// One assembly of A: begin(A), then set() for every row, in the same order each time, then end(A).
/// The first assembly goes through MatSetValuesStencil (with @p mode) and records where its entries
/// land; every later one adds the values at those places. INSERT_VALUES is for rows whose columns do
/// not repeat (in place, every value is added to a zeroed entry).
class MatrixSlots {
public:
  bool           ready() const { return ready_; }
  PetscErrorCode begin(Mat A);
  PetscErrorCode set(Mat A, const MatStencil &row, PetscInt n, const MatStencil *cols, const PetscScalar *vals, InsertMode mode)
  {
    if (!ready_) return record(A, row, n, cols, vals, mode);
    for (PetscInt a = 0; a < n; ++a) add(vals[a]); // the hot path: no error stack per row
    return 0;
  }
  PetscErrorCode end(Mat A);

private:
  PetscErrorCode record(Mat A, const MatStencil &row, PetscInt n, const MatStencil *cols, const PetscScalar *vals, InsertMode mode);
  PetscErrorCode build(Mat A); ///< after the first assembly: every recorded entry's place in the value arrays
  void           add(PetscScalar v) { (slot_[next_] >= 0 ? vd_[slot_[next_]] : vo_[-1 - slot_[next_]]) += v, ++next_; }

  bool                    ready_ = false;
  std::vector<MatStencil> rows_, cols_; // while recording
  std::vector<PetscInt>   slot_;        // >= 0: index into the diagonal block's values; < 0: -1 - index into the off-diagonal block's
  size_t                  next_ = 0, nzd_ = 0, nzo_ = 0;
  Mat                     Ad_ = nullptr, Ao_ = nullptr;
  PetscScalar            *vd_ = nullptr, *vo_ = nullptr;
};

} // namespace tumbler::fluid
