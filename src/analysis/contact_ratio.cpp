#include "tumbler/analysis/contact_ratio.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tumbler::analysis {

ContactRatios ratios_from_counts(const ContactCounts &c)
{
  ContactRatios r;
  r.counts       = c;
  const double n = (double)c.total();
  const double q = std::numeric_limits<double>::quiet_NaN();
  r.z_hh         = n > 0 ? c.hh / n : q;
  r.z_ll         = n > 0 ? c.ll / n : q;
  r.z_hl         = n > 0 ? c.hl / n : q;
  return r;
}

ContactRatios contact_ratios(const io::ParticleTable &t, int heavy_species, double factor)
{
  ContactCounts     counts;
  const std::size_t n = t.size();
  if (n < 2) return ratios_from_counts(counts);
  double lo[3], hi[3], rmax = 0.0;
  for (int d = 0; d < 3; ++d) lo[d] = hi[d] = t.x[d];
  for (std::size_t p = 0; p < n; ++p) {
    rmax = std::max(rmax, t.radius[p]);
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], t.x[3 * p + d]);
      hi[d] = std::max(hi[d], t.x[3 * p + d]);
    }
  }
  // Any contact has l <= factor * 2 rmax: with cells at least that wide, partners lie in
  // the 27 neighbouring cells. Cap the cell count near the grain count (sparse data).
  double cell = std::max(factor * 2.0 * rmax, 1e-300);
  int    nc[3];
  for (;;) {
    long long cells = 1;
    for (int d = 0; d < 3; ++d) {
      nc[d] = std::max(1, (int)std::floor((hi[d] - lo[d]) / cell) + 1);
      cells *= nc[d];
    }
    if (cells <= 8LL * (long long)n + 64) break;
    cell *= 1.5;
  }
  const long long        ncell = (long long)nc[0] * nc[1] * nc[2];
  std::vector<long long> head(ncell, -1), next(n, -1);
  std::vector<int>       cid(3 * n);
  for (std::size_t p = 0; p < n; ++p) {
    long long c = 0;
    for (int d = 2; d >= 0; --d) {
      int i          = (int)((t.x[3 * p + d] - lo[d]) / cell);
      i              = std::min(std::max(i, 0), nc[d] - 1);
      cid[3 * p + d] = i;
      c              = c * nc[d] + i;
    }
    next[p] = head[c];
    head[c] = (long long)p;
  }
  for (std::size_t p = 0; p < n; ++p) {
    const double *xp = &t.x[3 * p];
    for (int dz = -1; dz <= 1; ++dz) {
      const int k = cid[3 * p + 2] + dz;
      if (k < 0 || k >= nc[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int j = cid[3 * p + 1] + dy;
        if (j < 0 || j >= nc[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int i = cid[3 * p + 0] + dx;
          if (i < 0 || i >= nc[0]) continue;
          for (long long q = head[((long long)k * nc[1] + j) * nc[0] + i]; q >= 0; q = next[q]) {
            if ((std::size_t)q <= p) continue; // each pair once
            const double *xq = &t.x[3 * q];
            const double  ex = xq[0] - xp[0], ey = xq[1] - xp[1], ez = xq[2] - xp[2];
            if (is_contact(ex * ex + ey * ey + ez * ez, t.radius[p], t.radius[q], factor)) count_contact(t.species[p], t.species[q], heavy_species, counts);
          }
        }
      }
    }
  }
  return ratios_from_counts(counts);
}

} // namespace tumbler::analysis
