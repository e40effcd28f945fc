// MatrixSlots (in-place assembly of the fluid's operators): after one recorded assembly through
// MatSetValuesStencil, writing new values into their slots gives the same matrix, to the bit, as
// assembling those values through MatSetValuesStencil again (ADD_VALUES, a column given twice in a
// row included, columns owned by the other rank included), the solvers see the new values, and an
// entry outside the pattern is refused.
#include <catch2/catch.hpp>
#include "tumbler/fluid/matrix_slots.hpp"

#include <petscksp.h>

#include <cmath>
#include <vector>

using tumbler::fluid::MatrixSlots;

namespace {

// a 3-dof, star-stencil DMDA like the fluid's momentum operator
PetscErrorCode make_da(DM *da)
{
  PetscFunctionBeginUser;
  PetscCall(DMDACreate3d(PETSC_COMM_WORLD, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DMDA_STENCIL_STAR, 9, 7, 4, PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE, 3, 1, nullptr, nullptr, nullptr, da));
  PetscCall(DMSetUp(*da));
  PetscCall(DMSetMatType(*da, MATAIJ));
  PetscFunctionReturn(0);
}

// every owned row: the diagonal, its in-box star neighbours of the same component, the diagonal once
// more (a column twice in one call) and the next component of the same point; values from @p seed
PetscErrorCode assemble(DM da, Mat A, MatrixSlots *slots, double seed)
{
  PetscFunctionBeginUser;
  PetscInt xs, ys, zs, xm, ym, zm, N[3];
  PetscCall(DMDAGetCorners(da, &xs, &ys, &zs, &xm, &ym, &zm));
  PetscCall(DMDAGetInfo(da, nullptr, &N[0], &N[1], &N[2], nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  if (slots) PetscCall(slots->begin(A));
  else PetscCall(MatZeroEntries(A));
  for (PetscInt k = zs; k < zs + zm; ++k)
    for (PetscInt j = ys; j < ys + ym; ++j)
      for (PetscInt i = xs; i < xs + xm; ++i)
        for (PetscInt c = 0; c < 3; ++c) {
          MatStencil  row = {k, j, i, c}, cols[9];
          PetscScalar vals[9];
          PetscInt    n   = 0;
          auto        val = [&](PetscInt q) { return std::sin(seed * (1.0 + (double)q) + 0.1 * (double)(i + 3 * j + 7 * k + 11 * c)); };
          cols[n] = row, vals[n] = 10.0 + val(n), ++n;
          for (int d = 0; d < 3; ++d)
            for (int s = -1; s <= 1; s += 2) {
              PetscInt J[3] = {i, j, k};
              J[d] += s;
              if (J[d] < 0 || J[d] >= N[d]) continue;
              cols[n] = {J[2], J[1], J[0], c}, vals[n] = val(n), ++n;
            }
          cols[n] = row, vals[n] = val(n), ++n;                       // the diagonal again: added to the first
          cols[n] = {k, j, i, (c + 1) % 3}, vals[n] = val(n), ++n;    // another component of the point
          if (slots) PetscCall(slots->set(A, row, n, cols, vals, ADD_VALUES));
          else PetscCall(MatSetValuesStencil(A, 1, &row, n, cols, vals, ADD_VALUES));
        }
  if (slots) PetscCall(slots->end(A));
  else {
    PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
  }
  PetscFunctionReturn(0);
}

// the largest |A - B| entry (exactly 0 when the two are the same to the bit)
PetscErrorCode max_difference(Mat A, Mat B, double *d)
{
  PetscFunctionBeginUser;
  Mat D;
  PetscCall(MatDuplicate(A, MAT_COPY_VALUES, &D));
  PetscCall(MatAXPY(D, -1.0, B, SAME_NONZERO_PATTERN));
  PetscReal n;
  PetscCall(MatNorm(D, NORM_MAX, &n));
  *d = n;
  PetscCall(MatDestroy(&D));
  PetscFunctionReturn(0);
}

} // namespace

TEST_CASE("in-place assembly gives the matrix MatSetValuesStencil gives, bit for bit", "[verification][fluid]")
{
  DM  da;
  Mat A, B;
  REQUIRE(make_da(&da) == 0);
  REQUIRE(DMCreateMatrix(da, &A) == 0);
  REQUIRE(DMCreateMatrix(da, &B) == 0);
  MatrixSlots slots;
  REQUIRE(assemble(da, A, &slots, 1.0) == 0); // recorded
  REQUIRE(slots.ready());
  // a solver on A, set up once: it must see A's new values. Jacobi alone (no Krylov iterations to
  // make up for a stale preconditioner): x = b / diag(A) exactly when its set-up followed the values
  KSP ksp;
  PC  pc;
  Vec x, b;
  REQUIRE(KSPCreate(PETSC_COMM_WORLD, &ksp) == 0);
  REQUIRE(KSPSetType(ksp, KSPPREONLY) == 0);
  REQUIRE(KSPGetPC(ksp, &pc) == 0);
  REQUIRE(PCSetType(pc, PCJACOBI) == 0);
  REQUIRE(KSPSetOperators(ksp, A, A) == 0);
  REQUIRE(MatCreateVecs(A, &x, &b) == 0);
  REQUIRE(VecSet(b, 1.0) == 0);
  REQUIRE(KSPSolve(ksp, b, x) == 0);
  for (double seed : {2.0, 3.5}) {
    REQUIRE(assemble(da, A, &slots, seed) == 0);   // in place
    REQUIRE(assemble(da, B, nullptr, seed) == 0);  // through MatSetValuesStencil
    double d = -1;
    REQUIRE(max_difference(A, B, &d) == 0);
    CHECK(d == 0.0);
    // the preconditioner follows the in-place values: diag(B) x = b
    REQUIRE(KSPSetOperators(ksp, A, A) == 0);
    REQUIRE(KSPSolve(ksp, b, x) == 0);
    Vec r;
    REQUIRE(VecDuplicate(b, &r) == 0);
    REQUIRE(MatGetDiagonal(B, r) == 0);
    REQUIRE(VecPointwiseMult(r, r, x) == 0);
    REQUIRE(VecAXPY(r, -1.0, b) == 0);
    PetscReal rn;
    REQUIRE(VecNorm(r, NORM_INFINITY, &rn) == 0);
    CHECK(rn < 1e-14);
    REQUIRE(VecDestroy(&r) == 0);
  }
  // a different seed through the slots and a different matrix: they differ (the test can fail)
  REQUIRE(assemble(da, A, &slots, 5.0) == 0);
  double d = 0;
  REQUIRE(max_difference(A, B, &d) == 0);
  CHECK(d > 0.1);
  REQUIRE(VecDestroy(&x) == 0);
  REQUIRE(VecDestroy(&b) == 0);
  REQUIRE(KSPDestroy(&ksp) == 0);
  REQUIRE(MatDestroy(&A) == 0);
  REQUIRE(MatDestroy(&B) == 0);
  REQUIRE(DMDestroy(&da) == 0);
}

TEST_CASE("an entry outside the matrix's pattern is refused when the slots are built", "[verification][fluid]")
{
  DM  da;
  Mat A;
  REQUIRE(make_da(&da) == 0);
  REQUIRE(DMCreateMatrix(da, &A) == 0);
  REQUIRE(assemble(da, A, nullptr, 1.0) == 0);
  // an entry the star stencil has no room for (a diagonal neighbour): PETSc drops it (new nonzeros
  // ignored), and building the slots at the assembly's end finds no place for it
  REQUIRE(MatSetOption(A, MAT_NEW_NONZERO_LOCATIONS, PETSC_FALSE) == 0);
  PetscInt xs, ys, zs;
  REQUIRE(DMDAGetCorners(da, &xs, &ys, &zs, nullptr, nullptr, nullptr) == 0);
  MatrixSlots       slots;
  const MatStencil  row = {zs, ys, xs, 0}, col = {zs + 1, ys + 1, xs, 0};
  const PetscScalar v   = 1.0;
  REQUIRE(slots.begin(A) == 0);
  REQUIRE(slots.set(A, row, 1, &col, &v, ADD_VALUES) == 0);
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode err = slots.end(A);
  PetscPopErrorHandler();
  CHECK(err != 0);
  CHECK(!slots.ready());
  REQUIRE(MatDestroy(&A) == 0);
  REQUIRE(DMDestroy(&da) == 0);
}
