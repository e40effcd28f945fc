#include "tumbler/analysis/lacey.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tumbler::analysis {

LaceyBins::LaceyBins(const double lo[3], const double hi[3], double cell, bool two_d)
{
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
}

void LaceyBins::clear()
{
  std::fill(total_.begin(), total_.end(), 0);
  std::fill(tracer_.begin(), tracer_.end(), 0);
}

PetscErrorCode LaceyBins::allreduce(MPI_Comm comm)
{
  PetscFunctionBeginUser;
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size == 1)
    PetscFunctionReturn(0);
  // Counts are integers: the sum is exact and independent of the rank count.
  const long long n     = (long long)total_.size();
  const long long chunk = 1 << 28; // MPI counts are int
  for (long long off = 0; off < n; off += chunk) {
    const int m = (int)std::min(chunk, n - off);
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, total_.data() + off, m, MPI_LONG_LONG, MPI_SUM, comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, tracer_.data() + off, m, MPI_LONG_LONG, MPI_SUM, comm));
  }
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

LaceyResult lacey_pooled(const std::vector<const LaceyBins *> &bins, long long min_count)
{
  min_count = std::max(1LL, min_count);
  Sums s;
  for (const LaceyBins *b : bins)
    accumulate(b->total().data(), b->tracer().data(), b->cell_count(), min_count, &s);
  const double phi_m = s.grains > 0 ? (double)s.tracers / (double)s.grains : 0.0;
  double       sq    = 0.0;
  for (const LaceyBins *b : bins)
    sq += squares(b->total().data(), b->tracer().data(), b->cell_count(), min_count, phi_m);
  return finish(s, sq);
}

LaceyResult LaceyBins::compute(long long min_count) const
{
  return lacey_from_counts(total_.data(), tracer_.data(), cell_count(), min_count);
}

} // namespace tumbler::analysis
