#include "tumbler/analysis/lacey.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace tumbler::analysis {

LaceyBins::LaceyBins(const double lo[3], const double hi[3], double cell, bool two_d, std::vector<double> species_volume)
{
  bool differ = false;
  for (double v : species_volume) differ = differ || v != species_volume[0];
  if (differ) {
    ns_     = (int)species_volume.size();
    volume_ = std::move(species_volume);
  }
  cell_     = cell > 0.0 ? cell : 1.0;
  inv_cell_ = 1.0 / cell_;
  dims_     = two_d ? 2 : 3;
  for (int d = 0; d < 3; ++d) {
    lo_[d] = lo[d];
    n_[d]  = 1;
    if (d < dims_) {
      const double span = hi[d] - lo[d];
      n_[d]             = span > 0.0 ? std::max(1, (int)std::ceil(span * inv_cell_ - 1e-9)) : 1;
    }
  }
  const long long n = (long long)n_[0] * n_[1] * n_[2];
  total_.assign(n, 0);
  tracer_.assign(n, 0);
  by_species_.assign((size_t)(n * ns_ * 2), 0);
}

void LaceyBins::clear()
{
  std::fill(total_.begin(), total_.end(), 0);
  std::fill(tracer_.begin(), tracer_.end(), 0);
  std::fill(by_species_.begin(), by_species_.end(), 0);
}

PetscErrorCode LaceyBins::allreduce(MPI_Comm comm)
{
  PetscFunctionBeginUser;
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size == 1) PetscFunctionReturn(0);
  // Counts are integers: the sum is exact and independent of the rank count.
  const long long n     = (long long)total_.size();
  const long long chunk = 1 << 28; // MPI counts are int
  for (long long off = 0; off < n; off += chunk) {
    const int m = (int)std::min(chunk, n - off);
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, total_.data() + off, m, MPI_LONG_LONG, MPI_SUM, comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, tracer_.data() + off, m, MPI_LONG_LONG, MPI_SUM, comm));
  }
  const long long nb = (long long)by_species_.size();
  for (long long off = 0; off < nb; off += chunk)
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, by_species_.data() + off, (int)std::min(chunk, nb - off), MPI_LONG_LONG, MPI_SUM, comm));
  PetscFunctionReturn(0);
}

namespace {
struct Sums {
  long long cells = 0, grains = 0, tracers = 0;
};

void accumulate(const long long *total, const long long *tracer, long long ncells, long long min_count, Sums *s)
{
  for (long long c = 0; c < ncells; ++c)
    if (total[c] >= min_count) {
      ++s->cells;
      s->grains += total[c];
      s->tracers += tracer[c];
    }
}

double squares(const long long *total, const long long *tracer, long long ncells, long long min_count, double phi_m)
{
  double s = 0.0;
  for (long long c = 0; c < ncells; ++c)
    if (total[c] >= min_count) {
      const double e = (double)tracer[c] / (double)total[c] - phi_m;
      s += e * e;
    }
  return s;
}

LaceyResult finish(const Sums &s, double sum_sq)
{
  LaceyResult  r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.cells          = s.cells;
  r.n_mean         = s.cells > 0 ? (double)s.grains / (double)s.cells : nan;
  r.phi_m          = s.grains > 0 ? (double)s.tracers / (double)s.grains : nan;
  r.sigma2         = s.cells > 1 ? sum_sq / (double)(s.cells - 1) : nan;
  r.sigma0_2       = r.phi_m * (1.0 - r.phi_m);
  r.sigmar_2       = r.sigma0_2 / r.n_mean;
  r.valid          = s.cells >= 2 && s.tracers > 0 && s.tracers < s.grains && s.grains > s.cells;
  r.M              = r.valid ? (r.sigma0_2 - r.sigma2) / (r.sigma0_2 - r.sigmar_2) : nan;
  return r;
}
} // namespace

LaceyResult lacey_from_counts(const long long *total, const long long *tracer, long long ncells, long long min_count)
{
  min_count = std::max(1LL, min_count);
  Sums s;
  accumulate(total, tracer, ncells, min_count, &s);
  const double phi_m = s.grains > 0 ? (double)s.tracers / (double)s.grains : 0.0;
  return finish(s, squares(total, tracer, ncells, min_count, phi_m));
}

namespace {
// Solid volume and tracer volume of cell c of volume-mode bins.
void cell_volumes(const LaceyBins &b, long long c, double *v, double *vt)
{
  const auto &cnt = b.by_species();
  const auto &vol = b.species_volume();
  const int   ns  = (int)vol.size();
  *v = *vt = 0.0;
  for (int s = 0; s < ns; ++s) {
    const long long other = cnt[(c * ns + s) * 2], tracer = cnt[(c * ns + s) * 2 + 1];
    *v += (double)(other + tracer) * vol[s];
    *vt += (double)tracer * vol[s];
  }
}

// The volume-weighted form (header): two passes over the counted cells of every bin set.
LaceyResult lacey_by_volume(const std::vector<const LaceyBins *> &bins, long long min_count)
{
  long long cells = 0, grains = 0, tracers = 0;
  double    vol = 0, vol_t = 0;
  for (const LaceyBins *b : bins)
    for (long long c = 0; c < b->cell_count(); ++c)
      if (b->total()[c] >= min_count) {
        double v, vt;
        cell_volumes(*b, c, &v, &vt);
        ++cells;
        grains += b->total()[c];
        tracers += b->tracer()[c];
        vol += v;
        vol_t += vt;
      }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  LaceyResult  r;
  r.cells   = cells;
  r.n_mean  = cells > 0 ? (double)grains / (double)cells : nan;
  r.phi_m   = vol > 0 ? vol_t / vol : nan;
  double sq = 0;
  for (const LaceyBins *b : bins)
    for (long long c = 0; c < b->cell_count(); ++c)
      if (b->total()[c] >= min_count) {
        double v, vt;
        cell_volumes(*b, c, &v, &vt);
        const double e = vt / v - r.phi_m;
        sq += v * e * e;
      }
  r.valid          = cells >= 2 && tracers > 0 && tracers < grains && grains > cells;
  r.sigma2         = vol > 0 ? sq / vol : nan;
  r.sigma0_2       = r.phi_m * (1.0 - r.phi_m);
  const double v_t = tracers > 0 ? vol_t / (double)tracers : 0.0, v_o = grains > tracers ? (vol - vol_t) / (double)(grains - tracers) : 0.0;
  r.sigmar_2 = cells > 0 ? r.sigma0_2 * (r.phi_m * v_o + (1.0 - r.phi_m) * v_t) / (vol / (double)cells) : nan;
  r.M        = r.valid ? (r.sigma0_2 - r.sigma2) / (r.sigma0_2 - r.sigmar_2) : nan;
  return r;
}
} // namespace

LaceyResult lacey_pooled(const std::vector<const LaceyBins *> &bins, long long min_count)
{
  min_count = std::max(1LL, min_count);
  if (!bins.empty() && bins[0]->by_volume()) return lacey_by_volume(bins, min_count);
  Sums s;
  for (const LaceyBins *b : bins) accumulate(b->total().data(), b->tracer().data(), b->cell_count(), min_count, &s);
  const double phi_m = s.grains > 0 ? (double)s.tracers / (double)s.grains : 0.0;
  double       sq    = 0.0;
  for (const LaceyBins *b : bins) sq += squares(b->total().data(), b->tracer().data(), b->cell_count(), min_count, phi_m);
  return finish(s, sq);
}

LaceyResult LaceyBins::compute(long long min_count) const
{
  if (by_volume()) return lacey_by_volume({this}, std::max(1LL, min_count));
  return lacey_from_counts(total_.data(), tracer_.data(), cell_count(), min_count);
}

} // namespace tumbler::analysis
