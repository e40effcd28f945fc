#include "tumbler/app/monitor.hpp"
#include "tumbler/config/error.hpp"

#include <cmath>

namespace tumbler::app {

PetscErrorCode Monitor::setup(const RunParams &r, const dem::DemParams &p)
{
  PetscFunctionBeginUser;
  r_        = r;
  heavy_    = 0;
  nspecies_ = (int)p.species.size();
  for (size_t s = 0; s < p.species.size(); ++s)
    if (p.species[s].density > p.species[heavy_].density) heavy_ = (int)s;
  const double d = 2.0 * p.max_radius();
  cell_          = r.lacey.cell > 0 ? r.lacey.cell : 2.0 * d;
  layer_         = r.lacey.layer > 0 ? r.lacey.layer : d;
  // the neighbour list must hold every pair the contact criterion counts
  TUMBLER_CHECK_INPUT(p.skin >= (r.contact_factor - 1.0) * d, "-dem_skin = %g m must be at least (-contact_count_factor - 1) d = %g m for the contact ratios",
                      p.skin, (r.contact_factor - 1.0) * d);
  const double        lo[3] = {r.drum.cx - r.drum.radius, r.drum.cy - r.drum.radius, 0.0};
  const double        hi[3] = {r.drum.cx + r.drum.radius, r.drum.cy + r.drum.radius, r.drum.length};
  std::vector<double> volume; // per species: the Lacey index weighs by volume when sizes differ
  for (const auto &sp : p.species) volume.push_back(M_PI / 6.0 * sp.diameter * sp.diameter * sp.diameter);
  bins_.clear();
  bins_.emplace_back(lo, hi, cell_, false, volume);
  bins_.emplace_back(lo, hi, cell_, true, volume);
  bins_.emplace_back(lo, hi, cell_, true, volume);
  PetscFunctionReturn(0);
}

PetscErrorCode Monitor::measure(const dem::DemSolver &dem, MonitorRow *row)
{
  dem::SwarmView s;
  PetscFunctionBeginUser;
  for (auto &b : bins_) b.clear();
  PetscCall(dem::swarm_get_view(dem.swarm(), &s));
  const PetscInt n = dem.local_count();
  const double   W = r_.drum.length;
  for (PetscInt i = 0; i < n; ++i) {
    const double *x      = s.x + 3 * i;
    const bool    tracer = s.species[i] == 0;
    const int     sp     = (int)s.species[i];
    bins_[0].add(x, tracer, sp);
    if (x[2] <= layer_) bins_[1].add(x, tracer, sp);
    if (x[2] >= W - layer_) bins_[2].add(x, tracer, sp);
  }
  row->zone_counts.assign(r_.zones.size() * (size_t)nspecies_, 0);
  analysis::count_in_zones(s.x, s.species, (size_t)n, r_.drum, r_.zones, nspecies_, row->zone_counts.data());
  analysis::ContactCounts cc;
  const auto             &P = dem.pairs();
  for (size_t k = 0; k < P.size(); ++k) {
    const int a = P.a[k], b = P.b[k];
    if (a >= n) continue; // a cross-rank pair is counted by the rank owning its smaller id
    const double dx = s.x[3 * a] - s.x[3 * b], dy = s.x[3 * a + 1] - s.x[3 * b + 1], dz = s.x[3 * a + 2] - s.x[3 * b + 2];
    if (analysis::is_contact(dx * dx + dy * dy + dz * dz, s.radius[a], s.radius[b], r_.contact_factor))
      analysis::count_contact((int)s.species[a], (int)s.species[b], heavy_, cc);
  }
  PetscCall(dem::swarm_restore_view(dem.swarm(), &s));
  MPI_Comm comm;
  PetscCall(PetscObjectGetComm((PetscObject)dem.swarm(), &comm));
  for (auto &b : bins_) PetscCall(b.allreduce(comm));
  if (!row->zone_counts.empty()) PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, row->zone_counts.data(), (int)row->zone_counts.size(), MPI_LONG_LONG, MPI_SUM, comm));
  long long c3[3] = {cc.hh, cc.ll, cc.hl};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, c3, 3, MPI_LONG_LONG, MPI_SUM, comm));
  cc.hh              = c3[0];
  cc.ll              = c3[1];
  cc.hl              = c3[2];
  row->z             = analysis::ratios_from_counts(cc);
  row->lacey_3d      = bins_[0].compute(r_.lacey.min_count).M;
  row->lacey_visible = analysis::lacey_pooled({&bins_[1], &bins_[2]}, r_.lacey.min_count).M;
  PetscCall(dem.kinetic_energy(&row->kinetic_energy));
  PetscCall(dem.max_overlap(&row->max_overlap_ratio, &row->max_overlap_grain));
  PetscFunctionReturn(0);
}

} // namespace tumbler::app
