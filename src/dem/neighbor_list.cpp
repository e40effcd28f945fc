#include "tumbler/dem/neighbor_list.hpp"
#include "tumbler/dem/buffer_room.hpp"

#include <algorithm>
#include <cmath>

namespace tumbler::dem {

void CellGrid::bin(const double *x, int n, double h)
{
  double hi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = n ? x[d] : 0.0;
    hi[d] = lo[d];
  }
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], x[3 * i + d]);
      hi[d] = std::max(hi[d], x[3 * i + d]);
    }
  inv_h = 1.0 / h;
  for (int d = 0; d < 3; ++d) ncell[d] = std::max(1, (int)std::floor((hi[d] - lo[d]) * inv_h) + 1);
  const int nc = ncell[0] * ncell[1] * ncell[2];
  start.assign(nc + 1, 0);
  cell_.resize(n);
  for (int i = 0; i < n; ++i) {
    cell_[i] = cell_of(x + 3 * i);
    ++start[cell_[i] + 1];
  }
  for (int c = 0; c < nc; ++c) start[c + 1] += start[c];
  fill_.assign(start.begin(), start.end() - 1);
  items.resize(n);
  for (int i = 0; i < n; ++i) items[fill_[cell_[i]]++] = i;
}

int CellGrid::cell_of(const double *p) const
{
  int c[3];
  for (int d = 0; d < 3; ++d) c[d] = std::min(ncell[d] - 1, std::max(0, (int)((p[d] - lo[d]) * inv_h)));
  return (c[2] * ncell[1] + c[1]) * ncell[0] + c[0];
}

void build_pairs(const double *x, const double *r, const std::int64_t *id, int n_local, int n_total, double skin, double max_radius, CellGrid &grid,
                 PairList *out)
{
  grid.bin(x, n_total, 2.0 * max_radius + skin);
  out->a.clear();
  out->b.clear();
  const int  nx = grid.ncell[0], ny = grid.ncell[1], nz = grid.ncell[2];
  const int *start = grid.start.data(), *items = grid.items.data();
  // the grains' positions and radii in cell order: a grain's candidates are then a few
  // contiguous runs of this copy (the cells of a row of the stencil follow each other)
  std::vector<double> &xr = grid.ordered;
  xr.resize(4 * (size_t)n_total);
  for (int p = 0; p < n_total; ++p) {
    const int i = items[p];
    xr[4 * p] = x[3 * i], xr[4 * p + 1] = x[3 * i + 1], xr[4 * p + 2] = x[3 * i + 2], xr[4 * p + 3] = r[i];
  }
  // The half stencil: the cell itself (later items only), the next cell along x, and the rows
  // (y, z) + (1, 0), (-1, 1), (0, 1), (1, 1) of three cells each, x - 1 .. x + 1: the 13
  // forward neighbours in the order of a cell-by-cell scan, so the pairs are listed in the
  // same order as a scan cell by cell would list them.
  static const int rows[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  const auto       scan       = [&](int p, int q0, int q1) {
    const int    i     = items[p];
    const bool   ghost = i >= n_local;
    const double xi = xr[4 * p], yi = xr[4 * p + 1], zi = xr[4 * p + 2], ri = xr[4 * p + 3];
    for (int q = q0; q < q1; ++q) {
      const double dx = xi - xr[4 * q], dy = yi - xr[4 * q + 1], dz = zi - xr[4 * q + 2];
      const double c = ri + xr[4 * q + 3] + skin;
      if (dx * dx + dy * dy + dz * dz >= c * c) continue;
      const int j = items[q];
      if (ghost && j >= n_local) continue; // two ghosts: no rank owns the pair here
      const bool i_first = id[i] < id[j];
      out->a.push_back(i_first ? i : j);
      out->b.push_back(i_first ? j : i);
    }
  };
  for (int cz = 0; cz < nz; ++cz)
    for (int cy = 0; cy < ny; ++cy)
      for (int cx = 0; cx < nx; ++cx) {
        const int c = (cz * ny + cy) * nx + cx;
        if (start[c] == start[c + 1]) continue;
        int run[4][2], nrun = 0; // [first, end) of each row of the stencil inside the grid
        for (const auto &w : rows) {
          const int ey = cy + w[0], ez = cz + w[1];
          if (ey < 0 || ey >= ny || ez >= nz) continue;
          const int e  = (ez * ny + ey) * nx;
          run[nrun][0] = start[e + std::max(cx - 1, 0)];
          run[nrun][1] = start[e + std::min(cx + 1, nx - 1) + 1];
          ++nrun;
        }
        const int own_end = start[c + 1 + (cx + 1 < nx ? 1 : 0)]; // this cell's later items and the next along x
        for (int p = start[c]; p < start[c + 1]; ++p) {
          scan(p, p + 1, own_end);
          for (int k = 0; k < nrun; ++k) scan(p, run[k][0], run[k][1]);
        }
      }
  make_room(out->stretch, 3 * out->a.size());
  make_room(out->held, out->a.size());
  out->clear_history();
}

} // namespace tumbler::dem
