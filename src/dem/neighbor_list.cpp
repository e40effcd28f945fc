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
  const int nx = grid.ncell[0], ny = grid.ncell[1], nz = grid.ncell[2];
  // half stencil: the cell itself (later items only) and the 13 "forward" neighbours
  static const int stencil[13][3] = {{1, 0, 0},  {-1, 1, 0}, {0, 1, 0},  {1, 1, 0},  {-1, -1, 1}, {0, -1, 1}, {1, -1, 1},
                                     {-1, 0, 1}, {0, 0, 1},  {1, 0, 1},  {-1, 1, 1}, {0, 1, 1},   {1, 1, 1}};
  auto try_pair = [&](int i, int j) {
    if (i >= n_local && j >= n_local) return;
    const double dx = x[3 * i] - x[3 * j], dy = x[3 * i + 1] - x[3 * j + 1], dz = x[3 * i + 2] - x[3 * j + 2];
    const double c  = r[i] + r[j] + skin;
    if (dx * dx + dy * dy + dz * dz >= c * c) return;
    if (id[i] < id[j]) {
      out->a.push_back(i);
      out->b.push_back(j);
    } else {
      out->a.push_back(j);
      out->b.push_back(i);
    }
  };
  for (int cz = 0; cz < nz; ++cz)
    for (int cy = 0; cy < ny; ++cy)
      for (int cx = 0; cx < nx; ++cx) {
        const int c = (cz * ny + cy) * nx + cx;
        for (int p = grid.start[c]; p < grid.start[c + 1]; ++p) {
          const int i = grid.items[p];
          for (int q = p + 1; q < grid.start[c + 1]; ++q) try_pair(i, grid.items[q]);
          for (const auto &s : stencil) {
            const int ex = cx + s[0], ey = cy + s[1], ez = cz + s[2];
            if (ex < 0 || ey < 0 || ez < 0 || ex >= nx || ey >= ny || ez >= nz) continue;
            const int e = (ez * ny + ey) * nx + ex;
            for (int q = grid.start[e]; q < grid.start[e + 1]; ++q) try_pair(i, grid.items[q]);
          }
        }
      }
  make_room(out->stretch, 3 * out->a.size());
  make_room(out->held, out->a.size());
  out->clear_history();
}

} // namespace tumbler::dem
