#include "tumbler/analysis/velocity_field.hpp"

#include <cmath>
#include <limits>

namespace tumbler::analysis {

static constexpr double kQuantum = 1e-9; // m/s per fixed-point unit

Grid2D Grid2D::covering_drum(const DrumGeometry &drum, double h)
{
  Grid2D g;
  g.h  = h;
  g.nx = g.ny = std::max(1, (int)std::ceil(2.0 * drum.radius / h - 1e-9));
  // centre the grid on the drum axis
  const double half = 0.5 * g.nx * h;
  g.x0              = drum.cx - half;
  g.y0              = drum.cy - half;
  return g;
}

void VectorField2D::resize(const Grid2D &g)
{
  grid = g;
  u.assign(g.size(), std::numeric_limits<double>::quiet_NaN());
  v.assign(g.size(), std::numeric_limits<double>::quiet_NaN());
  valid.assign(g.size(), 0);
}

const Registry<Frame> &frame_registry()
{
  static const Registry<Frame> r = [] {
    Registry<Frame> reg("velocity frame");
    reg.add("lab", "velocities as seen in the laboratory", Frame::lab);
    reg.add("drum", "velocities relative to the rotating drum (wall velocity subtracted)", Frame::drum);
    return reg;
  }();
  return r;
}

const Registry<Depth> &depth_registry()
{
  static const Registry<Depth> r = [] {
    Registry<Depth> reg("depth selection");
    reg.add("all", "all grains, averaged over the drum depth", Depth::all);
    reg.add("visible", "grains within the layer of either end cap (what a camera sees)", Depth::visible);
    return reg;
  }();
  return r;
}

VelocityAverager::VelocityAverager(const Grid2D &g, int nspecies) : grid_(g), nfields_(nspecies + 1)
{
  const long long n = (long long)nfields_ * g.size();
  su_.assign(n, 0);
  sv_.assign(n, 0);
  n_.assign(n, 0);
}

void VelocityAverager::add(double x, double y, int species, double u, double v)
{
  const double si = (x - grid_.x0) / grid_.h, sj = (y - grid_.y0) / grid_.h;
  if (!(si >= 0.0 && sj >= 0.0 && si < grid_.nx && sj < grid_.ny)) return;
  const long long    cell = (long long)(int)sj * grid_.nx + (int)si;
  const std::int64_t qu = std::llround(u / kQuantum), qv = std::llround(v / kQuantum);
  const int          all = nfields_ - 1;
  for (int f : {species, all}) {
    if (f < 0 || f > all || (f == all && species == all)) continue;
    const long long k = (long long)f * grid_.size() + cell;
    su_[k] += qu;
    sv_[k] += qv;
    ++n_[k];
  }
}

void VelocityAverager::add_table(const io::ParticleTable &t, const DrumGeometry &drum, Frame frame, Depth depth, double layer)
{
  const double om = frame == Frame::drum ? drum.omega() : 0.0;
  for (std::size_t p = 0; p < t.size(); ++p) {
    const double *x = &t.x[3 * p], *v = &t.v[3 * p];
    if (depth == Depth::visible && !(x[2] <= layer || x[2] >= drum.length - layer)) continue;
    double w[3];
    drum.wall_velocity(om, x[0], x[1], w);
    add(x[0], x[1], t.species[p], v[0] - w[0], v[1] - w[1]);
  }
}

PetscErrorCode VelocityAverager::allreduce(MPI_Comm comm)
{
  PetscFunctionBeginUser;
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size == 1) PetscFunctionReturn(0);
  static_assert(sizeof(std::int64_t) == sizeof(long long), "fixed-point sums use MPI_LONG_LONG");
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, su_.data(), (int)su_.size(), MPI_LONG_LONG, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sv_.data(), (int)sv_.size(), MPI_LONG_LONG, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, n_.data(), (int)n_.size(), MPI_LONG_LONG, MPI_SUM, comm));
  PetscFunctionReturn(0);
}

VectorField2D VelocityAverager::mean(int f, long long min_samples) const
{
  VectorField2D out;
  out.resize(grid_);
  out.samples.assign(grid_.size(), 0);
  if (min_samples < 1) min_samples = 1;
  for (long long c = 0; c < grid_.size(); ++c) {
    const long long k = (long long)f * grid_.size() + c;
    out.samples[c]    = n_[k];
    if (n_[k] < min_samples) continue;
    out.u[c]     = (double)su_[k] * kQuantum / (double)n_[k];
    out.v[c]     = (double)sv_[k] * kQuantum / (double)n_[k];
    out.valid[c] = 1;
  }
  return out;
}

} // namespace tumbler::analysis
