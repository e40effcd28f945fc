/// @file
/// @brief How one grain is spread over the fluid cells (volume, drag reaction) and how the
/// fluid is read at a grain: small stateless kernels on a uniform cell-centred grid.
///
/// Void-fraction kernels (-voidfrac_type):
/// - centre: the whole volume goes to the cell that holds the grain's centre (CFDEM "centre").
/// - trilinear: cloud-in-cell weights to the 8 cell centres around the grain's centre.
/// - divided: the sphere cut into 15 parts of known volume, each given to the cell holding its
///   centroid: the central ball of radius r/2 (1/8 of the volume) and 14 equal parts of the
///   outer shell (1/16 each) at the shell's centroid radius 0.8036 r along the 6 axis and
///   8 diagonal directions (the idea of CFDEM's "divided" model, our own division). A grain
///   across a cell face is split by volume instead of jumping from one cell to the next.
/// Only trilinear is continuous in the grain's position: with centre and divided a part that
/// crosses a cell face moves its volume within one CFD step, so the continuity equation's
/// d(eps)/dt grows as 1/dt_CFD and drives fluid the grains never pushed (in a bed of 2 mm grains
/// in a 0.03 Pa s liquid, grain Reynolds numbers 5 times the bound settling and the wall speed
/// allow at a CFD step of 1 ms, 20 times at 0.25 ms; docs/known-problems.md). Trilinear is the
/// default.
/// Interpolation kernels (-coupling_interpolation): cell (the value of the cell that holds the
/// grain's centre) or trilinear (the same weights as the trilinear deposition). The drag
/// reaction is spread with the interpolation weights: the fluid then receives exactly minus the
/// drag the grains felt at the frozen field (sum_c w_c K (v - u_c) = -K (u(x) - v)).
///
/// Weights always sum to 1 (to round-off) and stay inside the grid (points outside are clamped
/// to the boundary cells), so the deposited volume is conserved.
#pragma once
#include <petscsys.h>

namespace tumbler::coupling {

enum class VoidfracKernel { centre, trilinear, divided };
enum class Interpolation { cell, trilinear };

/// A uniform grid of n cells of size h from x0 (cell centres at x0 + (i + 1/2) h).
struct CellGrid {
  double   x0[3] = {0, 0, 0}, h[3] = {1, 1, 1};
  PetscInt n[3]  = {1, 1, 1};
  PetscInt cell_of(int d, double x) const
  {
    PetscInt i = (PetscInt)((x - x0[d]) / h[d]);
    if (x < x0[d]) i = 0;
    return i < 0 ? 0 : (i >= n[d] ? n[d] - 1 : i);
  }
  double volume() const { return h[0] * h[1] * h[2]; }
};

/// Cells and weights of one grain (at most 15 entries; a cell may repeat).
struct Stencil {
  static constexpr int max = 16;
  int      count = 0;
  PetscInt ijk[max][3];
  double   w[max];
  void     push(PetscInt i, PetscInt j, PetscInt k, double weight)
  {
    ijk[count][0] = i;
    ijk[count][1] = j;
    ijk[count][2] = k;
    w[count]      = weight;
    ++count;
  }
};

/// The cell that holds x, weight 1.
void stencil_centre(const CellGrid &g, const double x[3], Stencil *s);
/// Cloud-in-cell weights to the 8 cell centres around x (clamped at the grid's edges).
void stencil_trilinear(const CellGrid &g, const double x[3], Stencil *s);
/// The 15-part division of a sphere of radius r at x (see the file comment).
void stencil_divided(const CellGrid &g, const double x[3], double r, Stencil *s);
/// True if the kernel's weights are continuous in the grain's position (trilinear only).
bool continuous(VoidfracKernel k);
/// Dispatch on the void-fraction kernel.
void stencil_voidfrac(VoidfracKernel k, const CellGrid &g, const double x[3], double r, Stencil *s);
/// Dispatch on the interpolation kernel.
void stencil_interpolation(Interpolation k, const CellGrid &g, const double x[3], Stencil *s);

} // namespace tumbler::coupling
