#include "tumbler/analysis/analyze.hpp"
#include "tumbler/analysis/numeric_table.hpp"
#include "tumbler/analysis/particle_checks.hpp"
#include "tumbler/config/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace tumbler::analysis {

static const double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean_diameter(const io::ParticleTable &t)
{
  double s = 0;
  for (double r : t.radius) s += 2 * r;
  return t.size() ? s / (double)t.size() : kNaN;
}

double reference_diameter(const io::ParticleTable &t)
{
  std::vector<double>    sum;
  std::vector<long long> n;
  for (std::size_t p = 0; p < t.size(); ++p) {
    const std::size_t s = (std::size_t)std::max(0, t.species[p]);
    if (s >= sum.size()) sum.resize(s + 1, 0.0), n.resize(s + 1, 0);
    sum[s] += 2 * t.radius[p];
    ++n[s];
  }
  double d = kNaN;
  for (std::size_t s = 0; s < sum.size(); ++s)
    if (n[s] > 0 && (std::isnan(d) || sum[s] / n[s] > d)) d = sum[s] / n[s];
  return d;
}

void resolve_defaults(double d, AnalysisParams *p)
{
  if (p->lacey.cell <= 0) p->lacey.cell = 2 * d;
  if (p->lacey.layer <= 0) p->lacey.layer = d;
  if (p->vortex.grid <= 0) p->vortex.grid = d;
  if (p->vortex.layer <= 0) p->vortex.layer = p->lacey.layer;
  // The default floor is the Gamma2 neighbourhood's own area, (2k+1)^2 grid cells: Gamma2 at a point
  // averages over that neighbourhood, so a core smaller than it is below the criterion's
  // resolution (a few grains turning together, not a circulation of the bed). With the defaults
  // (2 d grid, k = 2) that is 25 cells, about 32 grain areas; it was 4 cells (5 grain areas), which
  // let cores of a few grains through at paper scale.
  if (p->vortex.min_area <= 0) {
    const double side  = (double)(2 * p->vortex.halfwidth + 1) * p->vortex.grid;
    p->vortex.min_area = side * side * (1 - 1e-12);
  }
  if (p->grain_diameter <= 0) p->grain_diameter = d;
}

namespace {

// Grain volume of each species of the table, from its first grain (a species has one size;
// the Lacey bins weigh by volume when they differ). Species absent here take a present one's.
std::vector<double> species_volumes(const io::ParticleTable &t)
{
  std::vector<double> v;
  std::vector<char>   seen;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::size_t s = (std::size_t)std::max(0, t.species[i]);
    if (s >= v.size()) v.resize(s + 1, 0.0), seen.resize(s + 1, 0);
    if (!seen[s]) v[s] = M_PI * 4.0 / 3.0 * t.radius[i] * t.radius[i] * t.radius[i], seen[s] = 1;
  }
  for (std::size_t s = 0; s < v.size(); ++s)
    if (!seen[s])
      for (std::size_t k = 0; k < v.size(); ++k)
        if (seen[k]) {
          v[s] = v[k];
          break;
        }
  return v;
}

// Lacey 3-D, front, back and pooled visible layer of the table with grain i a tracer when tracer[i].
void lacey_of(const io::ParticleTable &t, const std::vector<char> &tracer, const AnalysisParams &p, LaceyResult *l3, LaceyResult *lf, LaceyResult *lb,
              LaceyResult *lv)
{
  const DrumGeometry       &dr    = p.drum;
  const double              lo[3] = {dr.cx - dr.radius, dr.cy - dr.radius, 0.0}, hi[3] = {dr.cx + dr.radius, dr.cy + dr.radius, dr.length};
  const std::vector<double> volume = species_volumes(t);
  LaceyBins                 b3(lo, hi, p.lacey.cell, false, volume), front(lo, hi, p.lacey.cell, true, volume), back(lo, hi, p.lacey.cell, true, volume);
  const double              layer = p.lacey.layer;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double *x  = &t.x[3 * i];
    const int     sp = t.species[i];
    b3.add(x, tracer[i], sp);
    if (x[2] <= layer) front.add(x, tracer[i], sp);
    if (x[2] >= dr.length - layer) back.add(x, tracer[i], sp);
  }
  *l3 = b3.compute(p.lacey.min_count);
  if (lf) *lf = front.compute(p.lacey.min_count);
  if (lb) *lb = back.compute(p.lacey.min_count);
  *lv = lacey_pooled({&front, &back}, p.lacey.min_count);
}

} // namespace

void measure_snapshot(const io::ParticleTable &t, const AnalysisParams &p, SnapshotMeasures *m)
{
  std::vector<char> tracer(t.size());
  double            c[2]  = {0, 0};
  std::size_t       nt    = 0;
  const int         heavy = (int)p.heavy_species;
  for (std::size_t i = 0; i < t.size(); ++i) {
    tracer[i] = t.species[i] == 0;
    if (t.species[i] == heavy) c[0] += t.x[3 * i], c[1] += t.x[3 * i + 1], ++nt;
  }
  lacey_of(t, tracer, p, &m->lacey_3d, &m->lacey_front, &m->lacey_back, &m->lacey_visible);
  m->grains   = (long long)t.size();
  m->contacts = contact_ratios(t, (int)p.heavy_species, p.contact_factor);
  // the segregated reference: the heavy species on the nt grains nearest its centroid in x-y (ties
  // by index), the others on the rest (a binary mixture: which is the tracer does not change M)
  if (nt > 0 && nt < t.size()) {
    c[0] /= nt, c[1] /= nt;
    std::vector<std::size_t> order(t.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto r2 = [&](std::size_t i) { return (t.x[3 * i] - c[0]) * (t.x[3 * i] - c[0]) + (t.x[3 * i + 1] - c[1]) * (t.x[3 * i + 1] - c[1]); };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return r2(a) < r2(b); });
    std::vector<char> core(t.size(), heavy != 0);
    for (std::size_t k = 0; k < nt; ++k) core[order[k]] = heavy == 0;
    LaceyResult s3, sv;
    lacey_of(t, core, p, &s3, nullptr, nullptr, &sv);
    m->segregated_3d      = s3.M;
    m->segregated_visible = sv.M;
  } else m->segregated_3d = m->segregated_visible = kNaN;
}

FieldResult analyse_field(const VectorField2D &f, int field, const AnalysisParams &p)
{
  FieldResult r;
  r.field    = field;
  r.velocity = f;
  r.gamma    = gamma_criteria(f, (int)p.vortex.halfwidth, p.vortex.shape);
  r.vortices = find_vortices(f.grid, r.gamma, p.vortex.min_area, p.grain_diameter, field);
  return r;
}

bool AnalysisReport::counted(int f) const { return f >= 0 || (f == -2 && nspecies == 0); }

int AnalysisReport::n_vortices() const
{
  int n = 0;
  for (const FieldResult &f : fields)
    if (counted(f.field)) n += (int)f.vortices.size();
  return n;
}

// Per-snapshot results travel as a fixed row of doubles; a snapshot's row is non-zero on
// its owner only, so a sum over ranks reproduces it exactly.
static constexpr int kLaceyVals = 8, kRow = 4 + 4 * kLaceyVals + 8;

static void pack_lacey(const LaceyResult &l, double *o)
{
  o[0] = l.M, o[1] = (double)l.cells, o[2] = l.n_mean, o[3] = l.phi_m, o[4] = l.sigma2, o[5] = l.sigma0_2, o[6] = l.sigmar_2, o[7] = l.valid ? 1 : 0;
}
static LaceyResult unpack_lacey(const double *o)
{
  LaceyResult l;
  l.M = o[0], l.cells = (long long)o[1], l.n_mean = o[2], l.phi_m = o[3], l.sigma2 = o[4], l.sigma0_2 = o[5], l.sigmar_2 = o[6], l.valid = o[7] != 0;
  return l;
}
static void pack(const SnapshotMeasures &m, double *o)
{
  o[0] = m.time, o[1] = (double)m.step, o[2] = (double)m.grains, o[3] = m.averaged ? 1 : 0;
  pack_lacey(m.lacey_3d, o + 4);
  pack_lacey(m.lacey_visible, o + 4 + kLaceyVals);
  pack_lacey(m.lacey_front, o + 4 + 2 * kLaceyVals);
  pack_lacey(m.lacey_back, o + 4 + 3 * kLaceyVals);
  double *c = o + 4 + 4 * kLaceyVals;
  c[0] = m.contacts.z_hh, c[1] = m.contacts.z_ll, c[2] = m.contacts.z_hl;
  c[3] = (double)m.contacts.counts.hh, c[4] = (double)m.contacts.counts.ll, c[5] = (double)m.contacts.counts.hl;
  c[6] = m.segregated_3d, c[7] = m.segregated_visible;
}
static SnapshotMeasures unpack(const double *o)
{
  SnapshotMeasures m;
  m.time = o[0], m.step = (long long)o[1], m.grains = (long long)o[2], m.averaged = o[3] != 0;
  m.lacey_3d      = unpack_lacey(o + 4);
  m.lacey_visible = unpack_lacey(o + 4 + kLaceyVals);
  m.lacey_front   = unpack_lacey(o + 4 + 2 * kLaceyVals);
  m.lacey_back    = unpack_lacey(o + 4 + 3 * kLaceyVals);
  const double *c = o + 4 + 4 * kLaceyVals;
  m.contacts.z_hh = c[0], m.contacts.z_ll = c[1], m.contacts.z_hl = c[2];
  m.contacts.counts.hh = (long long)c[3], m.contacts.counts.ll = (long long)c[4], m.contacts.counts.hl = (long long)c[5];
  m.segregated_3d = c[6], m.segregated_visible = c[7];
  return m;
}

// Reads and checks one snapshot; species beyond the first snapshot's count are an error.
static PetscErrorCode load(const SnapshotRef &ref, const AnalysisParams &p, int nspecies, Snapshot *s)
{
  PetscFunctionBeginUser;
  PetscCall(read_snapshot(ref, p.type_to_species, s));
  RowLabels label;
  label.path  = ref.path;
  label.note  = ref.kind == FileKind::lammps_dump ? " (frame " + std::to_string((long long)ref.frame) + ")" : "";
  label.lines = s->lines;
  PetscCall(check_particles(s->particles, p.drum, label));
  if (nspecies > 0) {
    const int ns = 1 + *std::max_element(s->particles.species.begin(), s->particles.species.end());
    PetscCheck(ns == nspecies, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: %d species, the first snapshot has %d", label.where().c_str(), ns, nspecies);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode analyze_particle_files(MPI_Comm comm, const std::vector<std::string> &files, AnalysisReport *r)
{
  PetscFunctionBeginUser;
  PetscMPIInt rank, size;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  r->ranks = size;
  if (files.empty()) PetscFunctionReturn(0);
  // Every rank lists the snapshots (cheap: dumps are scanned for frame headers only).
  PetscCall(list_snapshots(files, &r->snapshots));
  const std::size_t n = r->snapshots.size();

  // The first snapshot fixes d (for the defaults) and the species count: rank 0 reads it.
  Snapshot       first;
  double         info[3] = {0, 0, 0}; // error, d, nspecies
  PetscErrorCode ierr    = 0;
  if (rank == 0) {
    ierr = load(r->snapshots[0], r->params, 0, &first);
    if (!ierr) {
      info[1] = reference_diameter(first.particles);
      info[2] = 1 + *std::max_element(first.particles.species.begin(), first.particles.species.end());
    }
    info[0] = ierr;
  }
  PetscCallMPI(MPI_Bcast(info, 3, MPI_DOUBLE, 0, comm));
  PetscCheck(info[0] == 0, comm, PETSC_ERR_USER_INPUT, "%s could not be analysed (see the message above)", r->snapshots[0].path.c_str());
  r->nspecies = (int)info[2];
  resolve_defaults(r->params.grain_diameter > 0 ? r->params.grain_diameter : info[1], &r->params);
  r->grain_diameter = r->params.grain_diameter;
  PetscCheck(r->params.heavy_species < r->nspecies, comm, PETSC_ERR_USER_INPUT,
             "-analysis_heavy_species = %" PetscInt_FMT " is out of range: allowed [0, %d] (species in %s)", r->params.heavy_species, r->nspecies - 1,
             r->snapshots[0].path.c_str());

  const AnalysisParams &p = r->params;
  {
    // dense bins: refuse sizes that would exhaust memory, naming the option
    const double nxy = std::ceil(2 * p.drum.radius / p.lacey.cell), nz = std::ceil(p.drum.length / p.lacey.cell),
                 ng = std::ceil(2 * p.drum.radius / p.vortex.grid);
    PetscCheck(nxy * nxy * nz <= 2e8, comm, PETSC_ERR_USER_INPUT, "-lacey_cell = %g m gives %.3g cells in the drum (at most 2e8 allowed)", p.lacey.cell,
               nxy * nxy * nz);
    PetscCheck(ng * ng * (r->nspecies + 1) <= 2e8, comm, PETSC_ERR_USER_INPUT, "-vortex_grid = %g m gives %.3g grid cells (at most 2e8 allowed)", p.vortex.grid,
               ng * ng * (r->nspecies + 1));
  }
  VelocityAverager    avg(Grid2D::covering_drum(p.drum, p.vortex.grid), r->nspecies);
  std::vector<double> rows(n * kRow, 0.0);
  const std::size_t   nzs = p.zones.size() * (std::size_t)r->nspecies; // zone counts per snapshot
  std::vector<double> zones(n * nzs, 0.0);
  for (std::size_t k = (std::size_t)rank; k < n && !ierr; k += (std::size_t)size) {
    Snapshot  other;
    Snapshot *s = &first;
    if (k != 0) {
      ierr = load(r->snapshots[k], p, r->nspecies, &other);
      if (ierr) break;
      s = &other;
    }
    SnapshotMeasures m;
    measure_snapshot(s->particles, p, &m);
    m.time     = s->time;
    m.step     = s->step;
    m.averaged = !(s->time < p.average_from); // NaN time: averaged
    if (m.averaged) avg.add_table(s->particles, p.drum, p.vortex.frame, p.vortex.depth, p.vortex.layer);
    pack(m, &rows[k * kRow]);
    count_in_zones(s->particles, p.drum, p.zones, r->nspecies, zones.data() + k * nzs);
  }
  PetscErrorCode gerr = 0;
  PetscCallMPI(MPI_Allreduce(&ierr, &gerr, 1, MPI_INT, MPI_MAX, comm));
  PetscCheck(!gerr, comm, PETSC_ERR_USER_INPUT, "a snapshot could not be analysed (see the message above)");
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, rows.data(), (int)rows.size(), MPI_DOUBLE, MPI_SUM, comm));
  PetscCall(avg.allreduce(comm));
  if (!zones.empty()) PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, zones.data(), (int)zones.size(), MPI_DOUBLE, MPI_SUM, comm)); // integer counts: exact

  r->series.resize(n);
  double sums[7] = {0, 0, 0, 0, 0, 0, 0};
  int    cnt[7]  = {0, 0, 0, 0, 0, 0, 0};
  r->averaged    = 0;
  for (std::size_t k = 0; k < n; ++k) {
    r->series[k] = unpack(&rows[k * kRow]);
    r->series[k].zone_counts.assign(zones.begin() + (std::ptrdiff_t)(k * nzs), zones.begin() + (std::ptrdiff_t)((k + 1) * nzs));
    const SnapshotMeasures &m = r->series[k];
    if (!m.averaged) continue;
    ++r->averaged;
    const double v[7] = {m.lacey_3d.M, m.lacey_visible.M, m.contacts.z_hh, m.contacts.z_ll, m.contacts.z_hl, m.segregated_3d, m.segregated_visible};
    for (int j = 0; j < 7; ++j)
      if (std::isfinite(v[j])) sums[j] += v[j], ++cnt[j];
  }
  double *out[7] = {&r->lacey_3d, &r->lacey_visible, &r->z_hh, &r->z_ll, &r->z_hl, &r->segregated_3d, &r->segregated_visible};
  for (int j = 0; j < 7; ++j) *out[j] = cnt[j] ? sums[j] / cnt[j] : kNaN;

  for (int f = 0; f <= r->nspecies; ++f) r->fields.push_back(analyse_field(avg.mean(f, p.vortex.min_samples), f == r->nspecies ? -1 : f, p));
  if (r->nspecies == 2) { // the paper's names: V1 heavy, V2 light, V3 light near the top centre of the bed
    r->heavy_field = (int)p.heavy_species;
    r->light_field = 1 - (int)p.heavy_species;
    r->names       = name_vortices(r->fields[r->heavy_field].vortices, r->fields[r->light_field].vortices, p.drum.cx, p.drum.cy);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode read_velocity_field_csv(const std::string &path, VectorField2D *f)
{
  PetscFunctionBeginUser;
  NumericTable t;
  PetscCall(read_numeric_csv(path, &t));
  const int cx = t.column({"x"}), cy = t.column({"y"}), cu = t.column({"u", "vx"}), cv = t.column({"v", "vy"});
  TUMBLER_CHECK_INPUT(cx >= 0 && cy >= 0 && cu >= 0 && cv >= 0, "%s: a velocity field needs the columns x, y, u, v (or vx, vy); the header has %zu columns",
                      path.c_str(), t.names.size());
  TUMBLER_CHECK_INPUT(t.rows.size() >= 4, "%s: %zu points; a 2-D grid needs at least 2 x 2", path.c_str(), t.rows.size());
  std::vector<double> xs, ys;
  for (const auto &row : t.rows) xs.push_back(row[cx]), ys.push_back(row[cy]);
  auto axis = [&](std::vector<double> v, const char *name, double *o, double *h, int *nn) -> PetscErrorCode {
    PetscFunctionBeginUser;
    std::sort(v.begin(), v.end());
    const double span = v.back() - v.front();
    v.erase(std::unique(v.begin(), v.end(), [&](double a, double b) { return std::fabs(a - b) <= 1e-9 * (span + 1e-300); }), v.end());
    TUMBLER_CHECK_INPUT(v.size() >= 2, "%s: all points share one %s; a 2-D grid needs two or more", path.c_str(), name);
    double hmin = 1e300;
    for (std::size_t i = 1; i < v.size(); ++i) hmin = std::min(hmin, v[i] - v[i - 1]);
    const double steps = span / hmin;
    // a stray value (a digit lost or added) spans a grid far larger than the points: refused before
    // any cell is made (the points fill at least 1/16 of their grid: a drum section's bed fills ~1/3)
    TUMBLER_CHECK_INPUT(steps + 1 <= 16.0 * t.rows.size(),
                        "%s: the %s values span %g m in steps of %g m: %.3g grid lines for %zu points (a value off the grid?)", path.c_str(), name, span, hmin,
                        steps + 1, t.rows.size());
    TUMBLER_CHECK_INPUT(std::fabs(steps - std::round(steps)) < 1e-6 * std::max(1.0, steps),
                        "%s: the %s values are not on a regular grid (smallest spacing %g m does not divide the span %g m)", path.c_str(), name, hmin, span);
    *o  = v.front();
    *nn = (int)std::lround(steps) + 1;
    *h  = span / (*nn - 1);
    PetscFunctionReturn(0);
  };
  double ox, oy, hx, hy;
  int    nx, ny;
  PetscCall(axis(xs, "x", &ox, &hx, &nx));
  PetscCall(axis(ys, "y", &oy, &hy, &ny));
  TUMBLER_CHECK_INPUT(std::fabs(hx - hy) <= 1e-6 * hx, "%s: grid spacings differ (x: %g m, y: %g m); the Gamma criteria need square cells", path.c_str(), hx,
                      hy);
  TUMBLER_CHECK_INPUT((double)nx * ny <= 16.0 * t.rows.size(),
                      "%s: the points span a grid of %d x %d cells, more than 16 per point (%zu points): a value off the grid?", path.c_str(), nx, ny,
                      t.rows.size());
  Grid2D g;
  g.h = hx, g.nx = nx, g.ny = ny, g.x0 = ox - 0.5 * hx, g.y0 = oy - 0.5 * hx;
  f->resize(g);
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const double si = (t.rows[k][cx] - ox) / hx, sj = (t.rows[k][cy] - oy) / hx;
    const long   i = std::lround(si), j = std::lround(sj);
    TUMBLER_CHECK_INPUT(std::fabs(si - i) < 1e-6 && std::fabs(sj - j) < 1e-6, "%s:%ld: point (%g, %g) is off the grid (spacing %g m)", path.c_str(), t.lines[k],
                        t.rows[k][cx], t.rows[k][cy], hx);
    const long long c = (long long)j * nx + i;
    TUMBLER_CHECK_INPUT(!f->valid[c], "%s:%ld: point (%g, %g) appears twice", path.c_str(), t.lines[k], t.rows[k][cx], t.rows[k][cy]);
    f->u[c] = t.rows[k][cu], f->v[c] = t.rows[k][cv], f->valid[c] = 1;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode read_run_table(const std::string &path, const AnalysisParams &p, double d, std::vector<RunPoint> *runs)
{
  PetscFunctionBeginUser;
  NumericTable t;
  PetscCall(read_numeric_csv(path, &t));
  const int cD = t.column({"d"}), cM = t.column({"m"}), cRe = t.column({"re_g", "reg", "re"}), cOm = t.column({"omega"}), cRpm = t.column({"rpm", "omega_rpm"});
  TUMBLER_CHECK_INPUT(cD >= 0 && cM >= 0, "%s: a run table needs the columns D and M", path.c_str());
  TUMBLER_CHECK_INPUT(cRe >= 0 || cOm >= 0 || cRpm >= 0, "%s: a run table needs Re_g, omega [rad/s] or rpm", path.c_str());
  runs->clear();
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const auto &row = t.rows[k];
    double      re;
    if (cRe >= 0) re = row[cRe];
    else {
      const double om = cOm >= 0 ? row[cOm] : row[cRpm] * 2 * M_PI / 60;
      re              = p.fit.fluid_density * om * p.drum.radius * d / p.fit.fluid_viscosity;
    }
    TUMBLER_CHECK_INPUT(re > 0, "%s:%ld: Re_g = %g is not positive", path.c_str(), t.lines[k], re);
    TUMBLER_CHECK_INPUT(row[cD] >= 1, "%s:%ld: D = %g: the effective density ratio of heavy over light is >= 1", path.c_str(), t.lines[k], row[cD]);
    runs->push_back({row[cD], row[cM], re});
  }
  TUMBLER_CHECK_INPUT(!runs->empty(), "%s: no runs", path.c_str());
  PetscFunctionReturn(0);
}

} // namespace tumbler::analysis
