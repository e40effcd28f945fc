#include "tumbler/coupling/deposition_kernel.hpp"

#include <cmath>

namespace tumbler::coupling {

void stencil_centre(const CellGrid &g, const double x[3], Stencil *s)
{
  s->count = 0;
  s->push(g.cell_of(0, x[0]), g.cell_of(1, x[1]), g.cell_of(2, x[2]), 1.0);
}

void stencil_trilinear(const CellGrid &g, const double x[3], Stencil *s)
{
  PetscInt i0[3];
  double   t[3];
  for (int d = 0; d < 3; ++d) {
    const double q = (x[d] - g.x0[d]) / g.h[d] - 0.5; // in cell-centre units
    if (g.n[d] == 1) {
      i0[d] = 0;
      t[d]  = 0.0;
      continue;
    }
    PetscInt i = (PetscInt)q; // floor(q), without a call to floor() where the target has no rounding instruction
    if ((double)i > q) --i;
    i          = i < 0 ? 0 : (i > g.n[d] - 2 ? g.n[d] - 2 : i);
    double f   = q - (double)i;
    t[d]       = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
    i0[d]      = i;
  }
  s->count = 0;
  for (int c = 0; c < 8; ++c) {
    const int    a = c & 1, b = (c >> 1) & 1, e = (c >> 2) & 1;
    const double w = (a ? t[0] : 1.0 - t[0]) * (b ? t[1] : 1.0 - t[1]) * (e ? t[2] : 1.0 - t[2]);
    if (w == 0.0) continue;
    s->push(i0[0] + a, i0[1] + b, i0[2] + e, w);
  }
}

void stencil_divided(const CellGrid &g, const double x[3], double r, Stencil *s)
{
  // outer shell r/2..r: centroid radius (3/4)(r^4 - r^4/16)/(r^3 - r^3/8) = (45/56) r
  static const double rc = 45.0 / 56.0, q = 1.0 / std::sqrt(3.0);
  static const double dirs[14][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},   {0, -1, 0}, {0, 0, 1},   {0, 0, -1},   {q, q, q},
                                     {q, q, -q}, {q, -q, q}, {q, -q, -q}, {-q, q, q}, {-q, q, -q}, {-q, -q, q}, {-q, -q, -q}};
  s->count = 0;
  s->push(g.cell_of(0, x[0]), g.cell_of(1, x[1]), g.cell_of(2, x[2]), 0.125);
  for (const auto &dv : dirs) {
    const double p[3] = {x[0] + rc * r * dv[0], x[1] + rc * r * dv[1], x[2] + rc * r * dv[2]};
    s->push(g.cell_of(0, p[0]), g.cell_of(1, p[1]), g.cell_of(2, p[2]), 0.0625);
  }
}

bool continuous(VoidfracKernel k) { return k == VoidfracKernel::trilinear; }

void stencil_voidfrac(VoidfracKernel k, const CellGrid &g, const double x[3], double r, Stencil *s)
{
  switch (k) {
  case VoidfracKernel::centre: stencil_centre(g, x, s); return;
  case VoidfracKernel::trilinear: stencil_trilinear(g, x, s); return;
  case VoidfracKernel::divided: stencil_divided(g, x, r, s); return;
  }
}

void stencil_interpolation(Interpolation k, const CellGrid &g, const double x[3], Stencil *s)
{
  if (k == Interpolation::trilinear) stencil_trilinear(g, x, s);
  else stencil_centre(g, x, s);
}

} // namespace tumbler::coupling
