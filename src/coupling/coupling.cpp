// Fluid-grain coupling: deposition, interpolation and the force on each grain.
// The model and the exchange are stated in include/tumbler/coupling/coupling.hpp.
#include "tumbler/coupling/coupling.hpp"
#include "tumbler/config/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tumbler::coupling {

namespace {

struct ExtraFields {
  double *u = nullptr, *fixed = nullptr, *eps = nullptr, *J = nullptr, *A = nullptr, *xf = nullptr;
  double *af = nullptr, *reads = nullptr; // added mass only
};

PetscErrorCode get_extra(DM sw, bool added_mass, ExtraFields *e)
{
  PetscFunctionBeginUser;
  if (added_mass) {
    PetscCall(DMSwarmGetField(sw, field::fluid_accel, nullptr, nullptr, (void **)&e->af));
    PetscCall(DMSwarmGetField(sw, field::fluid_reads, nullptr, nullptr, (void **)&e->reads));
  }
  PetscCall(DMSwarmGetField(sw, field::fluid_velocity, nullptr, nullptr, (void **)&e->u));
  PetscCall(DMSwarmGetField(sw, field::fixed_force, nullptr, nullptr, (void **)&e->fixed));
  PetscCall(DMSwarmGetField(sw, field::eps, nullptr, nullptr, (void **)&e->eps));
  PetscCall(DMSwarmGetField(sw, field::drag_impulse, nullptr, nullptr, (void **)&e->J));
  PetscCall(DMSwarmGetField(sw, field::drag_kdt, nullptr, nullptr, (void **)&e->A));
  PetscCall(DMSwarmGetField(sw, field::frozen_at, nullptr, nullptr, (void **)&e->xf));
  PetscFunctionReturn(0);
}

PetscErrorCode restore_extra(DM sw, ExtraFields *e)
{
  PetscFunctionBeginUser;
  if (e->af) {
    PetscCall(DMSwarmRestoreField(sw, field::fluid_accel, nullptr, nullptr, (void **)&e->af));
    PetscCall(DMSwarmRestoreField(sw, field::fluid_reads, nullptr, nullptr, (void **)&e->reads));
  }
  PetscCall(DMSwarmRestoreField(sw, field::fluid_velocity, nullptr, nullptr, (void **)&e->u));
  PetscCall(DMSwarmRestoreField(sw, field::fixed_force, nullptr, nullptr, (void **)&e->fixed));
  PetscCall(DMSwarmRestoreField(sw, field::eps, nullptr, nullptr, (void **)&e->eps));
  PetscCall(DMSwarmRestoreField(sw, field::drag_impulse, nullptr, nullptr, (void **)&e->J));
  PetscCall(DMSwarmRestoreField(sw, field::drag_kdt, nullptr, nullptr, (void **)&e->A));
  PetscCall(DMSwarmRestoreField(sw, field::frozen_at, nullptr, nullptr, (void **)&e->xf));
  PetscFunctionReturn(0);
}

inline double sphere_volume(double r) { return 4.0 / 3.0 * PETSC_PI * r * r * r; }

// The q-quantile of values spread over the ranks (collective): the smallest v with at least
// ceil(q N) values <= v, found by bisection on v (each step one count summed over the ranks).
PetscErrorCode global_quantile(MPI_Comm comm, std::vector<double> &x, double q, double *out)
{
  PetscFunctionBeginUser;
  std::sort(x.begin(), x.end());
  double     range[2] = {x.empty() ? 0.0 : -x.front(), x.empty() ? 0.0 : x.back()}; // -min, max
  long long  n = (long long)x.size(), N;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, range, 2, MPI_DOUBLE, MPI_MAX, comm));
  PetscCallMPI(MPI_Allreduce(&n, &N, 1, MPI_LONG_LONG, MPI_SUM, comm));
  *out = 0.0;
  if (N == 0) PetscFunctionReturn(0);
  const long long want = std::max(1LL, (long long)std::ceil(q * (double)N - 1e-9));
  double          lo = -range[0], hi = range[1];
  for (int it = 0; it < 200 && hi > lo && hi - lo > 1e-12 * std::fabs(hi); ++it) {
    const double    mid = 0.5 * (lo + hi);
    long long       c   = (long long)(std::upper_bound(x.begin(), x.end(), mid) - x.begin()), C;
    PetscCallMPI(MPI_Allreduce(&c, &C, 1, MPI_LONG_LONG, MPI_SUM, comm));
    (C >= want ? hi : lo) = mid;
  }
  *out = hi;
  PetscFunctionReturn(0);
}

} // namespace

double terminal_velocity(DragFn fn, double d, double rho_p, double rho_f, double mu_f, double g)
{
  const double W = std::fabs(rho_p - rho_f) * PETSC_PI * d * d * d / 6.0 * std::fabs(g);
  if (W == 0.0) return 0.0;
  auto   excess = [&](double v) { return fn(DragInput{1.0, d, v, rho_f, mu_f}) * v - W; };
  double lo = 0.0, hi = 1e-3;
  while (excess(hi) < 0.0 && hi < 1e6) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

PetscErrorCode largest_terminal_velocity(const CouplingParams &cp, double rho_f, double mu_f, const dem::DemParams &dp, double *v)
{
  PetscFunctionBeginUser;
  const DragLaw *law;
  PetscCall(drag_laws().find("-drag_type", cp.drag_name, &law));
  const double g = std::sqrt(dp.gravity[0] * dp.gravity[0] + dp.gravity[1] * dp.gravity[1] + dp.gravity[2] * dp.gravity[2]);
  *v             = 0.0;
  for (const auto &s : dp.species) *v = std::max(*v, terminal_velocity(law->coefficient, s.diameter, s.density, rho_f, mu_f, g));
  PetscFunctionReturn(0);
}

void Coupling::request_fields(dem::DemParams *p, const CouplingParams &cp)
{
  std::vector<std::pair<const char *, int>> want{{field::fluid_velocity, 3}, {field::fixed_force, 3}, {field::eps, 1},
                                                 {field::drag_impulse, 3},   {field::drag_kdt, 1},    {field::frozen_at, 3}};
  if (cp.added_mass) {
    want.emplace_back(field::fluid_accel, 3);
    want.emplace_back(field::fluid_reads, 1);
  }
  for (auto f : want) {
    bool have = false;
    for (auto &e : p->extra_fields) have = have || e.first == f.first;
    if (!have) p->extra_fields.emplace_back(f.first, (PetscInt)f.second);
  }
  p->extra_fields_setting = std::string("-fluid navier_stokes -coupling_added_mass ") + (cp.added_mass ? "true" : "false");
}

PetscErrorCode Coupling::setup(MPI_Comm comm, const CouplingParams &p, fluid::FluidSolver *fluid, dem::DemSolver *dem, const DrumGeometry &drum, const double gravity[3])
{
  PetscFunctionBeginUser;
  comm_  = comm;
  p_     = p;
  fluid_ = fluid;
  dem_   = dem;
  const DragLaw *law;
  PetscCall(drag_laws().find("-drag_type", p.drag_name, &law));
  law_    = *law;
  dt_dem_ = dem->params().dt;
  rho_f_  = fluid->params().density;
  mu_f_   = fluid->params().viscosity;
  PetscInt n[3];
  double   h[3];
  fluid->grid_size(n);
  fluid->spacing(h);
  double c0[3];
  fluid->cell_centre(0, 0, 0, c0);
  for (int d = 0; d < 3; ++d) {
    grid_.n[d]  = n[d];
    grid_.h[d]  = h[d];
    grid_.x0[d] = c0[d] - 0.5 * h[d];
  }
  PetscCall(log_deposit.registered("Coupling deposit", "CplDeposit"));
  PetscCall(log_interpolate.registered("Coupling interpolate", "CplInterp"));
  PetscCall(log_drag.registered("Coupling drag", "CplDrag"));
  PetscCall(checks(drum, gravity));
  PetscCall(build_remap());
  for (Vec *v : {&vs_, &eps_, &beta_}) PetscCall(DMCreateGlobalVector(fluid->dm(), v));
  PetscCall(DMCreateGlobalVector(fluid->dm_vector(), &f_));
  PetscCall(PetscObjectSetName((PetscObject)vs_, "solid_volume"));
  if (p_.solids_correction && fluid->params().deps_dt) PetscCall(DMCreateGlobalVector(fluid->dm(), &mob_));
  if (p_.smooth_length > 0.0) PetscCall(build_smoother());
  PetscFunctionReturn(0);
}

PetscErrorCode Coupling::checks(const DrumGeometry &drum, const double gravity[3])
{
  PetscFunctionBeginUser;
  const auto  &dp = dem_->params();
  const auto  &fp = fluid_->params();
  const double dt_cfd = fp.dt, ratio = dt_cfd / dt_dem_;
  const PetscInt nsub = (PetscInt)std::llround(ratio);
  TUMBLER_CHECK_INPUT(nsub >= 1 && std::fabs(ratio - (double)nsub) <= 1e-9 * ratio,
                      "-fluid_dt = %g s is not an integer multiple of -dem_dt = %g s (ratio %.9g): the DEM sub-cycles the CFD step; use -fluid_dt = %" PetscInt_FMT " x -dem_dt = %g s",
                      dt_cfd, dt_dem_, ratio, std::max<PetscInt>(1, nsub), std::max<PetscInt>(1, nsub) * dt_dem_);
  derived_.n_sub = nsub;
  const double hmin = std::min(grid_.h[0], std::min(grid_.h[1], grid_.h[2]));
  double       dmax = 0.0;
  for (auto &s : dp.species) dmax = std::max(dmax, s.diameter);
  TUMBLER_CHECK_INPUT(hmin >= dmax, "-fluid_cell: the CFD cell (%g m along its shortest side) is smaller than the largest grain (d = %g m); allowed: a cell of at least one grain diameter (2-3 d is usual)",
                      hmin, dmax);
  derived_.cell_volume_ratio = grid_.volume() / (PETSC_PI * dmax * dmax * dmax / 6.0);
  TUMBLER_CHECK_INPUT(derived_.cell_volume_ratio >= p_.min_cell_volume_ratio,
                      "-fluid_cell: the cell volume is %.3g grain volumes, below -coupling_min_cell_volume_ratio = %g; use a larger cell", derived_.cell_volume_ratio,
                      p_.min_cell_volume_ratio);
  const double g = std::sqrt(gravity[0] * gravity[0] + gravity[1] * gravity[1] + gravity[2] * gravity[2]), omega = std::fabs(drum.omega());
  double       rho_h = dp.species[0].density, rho_l = rho_h, vmax = omega * drum.radius, tau_min = 1e300, tau_dense_min = 1e300;
  derived_.terminal_velocity.clear();
  derived_.relaxation_stokes.clear();
  derived_.relaxation_dense.clear();
  derived_.stokes_number.clear();
  derived_.archimedes.clear();
  for (auto &s : dp.species) {
    rho_h = std::max(rho_h, s.density);
    rho_l = std::min(rho_l, s.density);
    const double vt = terminal_velocity(law_.coefficient, s.diameter, s.density, rho_f_, mu_f_, g);
    const double m  = s.density * PETSC_PI * s.diameter * s.diameter * s.diameter / 6.0;
    const double ts = s.density * s.diameter * s.diameter / (18.0 * mu_f_);
    const double td = m / coefficient(DragInput{0.4, s.diameter, 0.0, rho_f_, mu_f_});
    derived_.terminal_velocity.push_back(vt);
    derived_.relaxation_stokes.push_back(ts);
    derived_.relaxation_dense.push_back(td);
    derived_.stokes_number.push_back(ts * omega);
    derived_.archimedes.push_back(rho_f_ * std::fabs(s.density - rho_f_) * g * s.diameter * s.diameter * s.diameter / (mu_f_ * mu_f_));
    vmax          = std::max(vmax, vt);
    tau_min       = std::min(tau_min, ts);
    tau_dense_min = std::min(tau_dense_min, td);
  }
  derived_.D    = rho_l != rho_f_ ? (rho_h - rho_f_) / (rho_l - rho_f_) : std::numeric_limits<double>::infinity();
  derived_.Re_g = rho_f_ * omega * drum.radius * dmax / mu_f_;
  derived_.particle_cfl        = vmax * dt_cfd / hmin;
  derived_.dt_over_relaxation  = dt_dem_ / tau_dense_min;
  derived_.cfd_dt_over_relaxation = dt_cfd / tau_dense_min;
  derived_.acceleration_number = dt_cfd / tau_min;
  TUMBLER_CHECK_INPUT(derived_.particle_cfl <= p_.max_particle_cfl,
                      "-fluid_dt = %g s: the particle CFL v_p dt / h is %.3g (v_p = %.3g m/s, the larger of the wall speed and the terminal speeds; h = %g m), above "
                      "-coupling_max_particle_cfl = %g; use -fluid_dt <= %.3g s",
                      dt_cfd, derived_.particle_cfl, vmax, hmin, p_.max_particle_cfl, p_.max_particle_cfl * hmin / vmax);
  TUMBLER_CHECK_INPUT(derived_.dt_over_relaxation <= p_.max_dt_over_relaxation,
                      "-dem_dt = %g s is %.3g of the smallest particle relaxation time in a packed bed (%.3g s, m/K at eps = 0.4 with -drag_type %s), above "
                      "-coupling_max_dt_over_relaxation = %g: the drag is explicit in the DEM; use -dem_dt <= %.3g s",
                      dt_dem_, derived_.dt_over_relaxation, tau_dense_min, p_.drag_name.c_str(), p_.max_dt_over_relaxation, p_.max_dt_over_relaxation * tau_dense_min);
  TUMBLER_CHECK_INPUT(derived_.cfd_dt_over_relaxation <= p_.max_cfd_dt_over_relaxation,
                      "-fluid_dt = %g s is %.3g times the smallest particle relaxation time in a packed bed (%.3g s, m/K at eps = 0.4 with -drag_type %s), above "
                      "-coupling_max_cfd_dt_over_relaxation = %g: grains and liquid exchange momentum once per CFD step, and the coupled drum was measured stable up to "
                      "19.5 times with -coupling_solids_correction, unstable from 1.8 times without it (bench/coupled_stability); use -fluid_dt <= %.3g s",
                      dt_cfd, derived_.cfd_dt_over_relaxation, tau_dense_min, p_.drag_name.c_str(), p_.max_cfd_dt_over_relaxation, p_.max_cfd_dt_over_relaxation * tau_dense_min);
  PetscFunctionReturn(0);
}

// Two maps of the section's cells. Volume (remap_vf_): a cell that keeps grain volume
// (FluidSolver::holds_grains) keeps its share, even if the wall cuts it; cells wholly outside the
// drum (no grain reaches them) give theirs to the nearest cell that keeps it (the fluid holds
// eps = 1 in them). Reading the
// fluid (remap_, also where the drag reaction goes): from cells whose centre is inside the drum,
// so that a grain at the wall reads the fluid next to it, not the inside of the wall.
PetscErrorCode Coupling::build_remap()
{
  PetscFunctionBeginUser;
  const PetscInt nx = grid_.n[0], ny = grid_.n[1];
  remap_.resize((size_t)(nx * ny));
  remap_vf_.resize((size_t)(nx * ny));
  const bool   ib = fluid_->params().immersed_boundary;
  // the drum centre is the middle of the grid's box, the radius its half width
  const double cx = grid_.x0[0] + 0.5 * nx * grid_.h[0], cy = grid_.x0[1] + 0.5 * ny * grid_.h[1];
  const double R = 0.5 * nx * grid_.h[0], step = 0.25 * std::min(grid_.h[0], grid_.h[1]);
  auto centre_inside = [&](PetscInt i, PetscInt j) {
    if (!fluid_->holds_grains(i, j)) return false;
    const double x = grid_.x0[0] + (i + 0.5) * grid_.h[0] - cx, y = grid_.x0[1] + (j + 0.5) * grid_.h[1] - cy;
    return x * x + y * y < R * R;
  };
  auto may_hold = [&](PetscInt i, PetscInt j) { return fluid_->holds_grains(i, j); };
  auto walk = [&](PetscInt i, PetscInt j, auto ok) {
    PetscInt ti = i, tj = j;
    double   x = grid_.x0[0] + (i + 0.5) * grid_.h[0], y = grid_.x0[1] + (j + 0.5) * grid_.h[1];
    for (int it = 0; it < 100000 && !ok(ti, tj); ++it) {
      const double dx = x - cx, dy = y - cy, r = std::sqrt(dx * dx + dy * dy);
      x -= step * dx / r;
      y -= step * dy / r;
      ti = grid_.cell_of(0, x);
      tj = grid_.cell_of(1, y);
    }
    return ti + nx * tj;
  };
  for (PetscInt j = 0; j < ny; ++j)
    for (PetscInt i = 0; i < nx; ++i) {
      remap_[(size_t)(i + nx * j)]    = ib ? walk(i, j, centre_inside) : i + nx * j;
      remap_vf_[(size_t)(i + nx * j)] = ib ? walk(i, j, may_hold) : i + nx * j;
    }
  // the same maps as (i, j) pairs, for the per-grain stencils (no division per cell)
  for (auto [from, to] : {std::pair{&remap_, &remap_ij_}, std::pair{&remap_vf_, &remap_vf_ij_}}) {
    to->resize(2 * from->size());
    for (size_t q = 0; q < from->size(); ++q) {
      (*to)[2 * q]     = (*from)[q] % nx;
      (*to)[2 * q + 1] = (*from)[q] / nx;
    }
  }
  PetscFunctionReturn(0);
}

void Coupling::remap(Stencil *s, const std::vector<PetscInt> &table_ij) const
{
  const PetscInt nx = grid_.n[0];
  for (int a = 0; a < s->count; ++a) {
    const PetscInt *t = &table_ij[2 * (size_t)(s->ijk[a][0] + nx * s->ijk[a][1])];
    s->ijk[a][0]      = t[0];
    s->ijk[a][1]      = t[1];
  }
}

// (I - L^2 Lap) phi_s = phi over the cells inside the drum, no flux through the wall or the box:
// the operator's columns sum to one, so the solid volume is kept (to the KSP tolerance).
PetscErrorCode Coupling::build_smoother()
{
  PetscFunctionBeginUser;
  DM da = fluid_->dm();
  PetscCall(DMSetMatType(da, MATAIJ));
  PetscCall(DMCreateMatrix(da, &Asmooth_));
  PetscInt xs, ys, zs, xm, ym, zm;
  PetscCall(DMDAGetCorners(da, &xs, &ys, &zs, &xm, &ym, &zm));
  const PetscInt nx = grid_.n[0], ny = grid_.n[1], nz = grid_.n[2];
  const double   L2 = p_.smooth_length * p_.smooth_length;
  auto           in = [&](PetscInt i, PetscInt j) { return remap_vf_[(size_t)(i + nx * j)] == i + nx * j; };
  for (PetscInt k = zs; k < zs + zm; ++k)
    for (PetscInt j = ys; j < ys + ym; ++j)
      for (PetscInt i = xs; i < xs + xm; ++i) {
        MatStencil  row{k, j, i, 0}, col[7];
        PetscScalar v[7];
        int         nc   = 0;
        double      diag = 1.0;
        if (in(i, j)) {
          const PetscInt nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k}, {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
          for (int q = 0; q < 6; ++q) {
            const PetscInt a = nb[q][0], b = nb[q][1], c = nb[q][2];
            if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz || !in(a, b)) continue;
            const double hq = grid_.h[q / 2], coef = L2 / (hq * hq);
            col[nc] = MatStencil{c, b, a, 0};
            v[nc++] = -coef;
            diag += coef;
          }
        }
        col[nc] = row;
        v[nc++] = diag;
        PetscCall(MatSetValuesStencil(Asmooth_, 1, &row, nc, col, v, INSERT_VALUES));
      }
  PetscCall(MatAssemblyBegin(Asmooth_, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(Asmooth_, MAT_FINAL_ASSEMBLY));
  PetscCall(KSPCreate(comm_, &ksp_smooth_));
  PetscCall(KSPSetOptionsPrefix(ksp_smooth_, "voidfrac_"));
  PetscCall(KSPSetType(ksp_smooth_, KSPCG));
  PC pc;
  PetscCall(KSPGetPC(ksp_smooth_, &pc));
  PetscCall(PCSetType(pc, PCJACOBI));
  PetscCall(KSPSetTolerances(ksp_smooth_, 1e-12, 1e-50, PETSC_DEFAULT, 1000));
  PetscCall(KSPSetOperators(ksp_smooth_, Asmooth_, Asmooth_));
  PetscCall(KSPSetFromOptions(ksp_smooth_));
  PetscCall(VecDuplicate(vs_, &rhs_smooth_));
  PetscFunctionReturn(0);
}

PetscErrorCode Coupling::smooth(Vec phi)
{
  PetscFunctionBeginUser;
  PetscCall(VecCopy(phi, rhs_smooth_));
  PetscCall(KSPSolve(ksp_smooth_, rhs_smooth_, phi));
  KSPConvergedReason reason;
  PetscCall(KSPGetConvergedReason(ksp_smooth_, &reason));
  PetscCheck(reason > 0, comm_, PETSC_ERR_NOT_CONVERGED, "void-fraction smoothing (KSP prefix voidfrac_) diverged: %s", KSPConvergedReasons[reason]);
  PetscFunctionReturn(0);
}

// Collective: every rank's window becomes its box of touched cells grown by a margin of two
// cells (so that grains drift for many steps before the next rebuild).
PetscErrorCode Coupling::rebuild_window(const std::vector<PetscInt> &bbox)
{
  PetscFunctionBeginUser;
  PetscInt lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    const bool empty = bbox[3 + d] <= bbox[d];
    lo[d]            = empty ? 0 : bbox[d] - 2;
    hi[d]            = empty ? 0 : bbox[3 + d] + 2;
  }
  PetscCall(window_.build(fluid_->dm(), fluid_->dm_vector(), lo, hi));
  PetscFunctionReturn(0);
}

bool Coupling::in_window(const Stencil &st) const
{
  const PetscInt *lo = window_.lo(), *hi = window_.hi();
  for (int a = 0; a < st.count; ++a)
    for (int d = 0; d < 3; ++d)
      if (st.ijk[a][d] < lo[d] || st.ijk[a][d] >= hi[d]) return false;
  return true;
}

void Coupling::grow_box(const Stencil &st, std::vector<PetscInt> *bbox)
{
  for (int a = 0; a < st.count; ++a)
    for (int d = 0; d < 3; ++d) {
      (*bbox)[d]     = std::min((*bbox)[d], st.ijk[a][d]);
      (*bbox)[3 + d] = std::max((*bbox)[3 + d], st.ijk[a][d] + 1);
    }
}

// eps = 1 - phi with phi the solid fraction: cells above the packing bound 1 - eps_min are cut
// back to it and the volume cut is given to the other cells that hold grains, in proportion to
// what they hold, pass after pass until no cell is above the bound (each pass fills at least one
// more cell or ends it; a scaled cell that lands within round-off above the bound is cut on the next
// pass). The total solid volume stays exact: the fluid's pressure problem is pure Neumann, and a
// fluid volume that changed without a flux through the boundary would make its right-hand side
// incompatible (the projection would then leave a divergence everywhere). Only a bed denser than
// the bound in every cell cannot be kept; *solid returns the volume fraction sum kept (global), so
// that the caller reports any loss (solid_volume_error).
PetscErrorCode Coupling::clamp_conservative(Vec phi_to_eps, PetscInt64 *clamped, double *solid)
{
  PetscFunctionBeginUser;
  const double pmax = 1.0 - p_.eps_min;
  PetscScalar *a;
  PetscInt     nloc;
  PetscCall(VecGetLocalSize(phi_to_eps, &nloc));
  PetscCall(VecGetArray(phi_to_eps, &a));
  std::vector<char> full((size_t)nloc, 0);
  PetscInt64        nfull = 0;
  for (PetscInt pass = 0; pass < std::max<PetscInt>(8, 2 * nloc + 8); ++pass) { // bounded: a pass that fills no new cell leaves no excess
    double sums[2] = {0.0, 0.0}; // excess, held by the cells below the bound
    for (PetscInt c = 0; c < nloc; ++c) {
      if (a[c] > pmax) {
        sums[0] += a[c] - pmax;
        a[c]    = pmax;
        if (!full[(size_t)c]) ++nfull;
        full[(size_t)c] = 1;
      } else if (!full[(size_t)c]) sums[1] += a[c];
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, comm_));
    if (sums[0] == 0.0 || sums[1] == 0.0) break;
    const double scale = 1.0 + sums[0] / sums[1];
    for (PetscInt c = 0; c < nloc; ++c)
      if (!full[(size_t)c]) a[c] *= scale;
  }
  double kept = 0.0;
  for (PetscInt c = 0; c < nloc; ++c) {
    a[c] = std::min(1.0, std::max(p_.eps_min, 1.0 - a[c]));
    kept += 1.0 - a[c];
  }
  PetscCall(VecRestoreArray(phi_to_eps, &a));
  PetscCallMPI(MPI_Allreduce(&nfull, clamped, 1, MPIU_INT64, MPI_SUM, comm_));
  PetscCallMPI(MPI_Allreduce(&kept, solid, 1, MPI_DOUBLE, MPI_SUM, comm_));
  PetscFunctionReturn(0);
}

PetscErrorCode Coupling::deposit()
{
  PetscFunctionBeginUser;
  PetscCall(log_deposit.begin());
  DM            sw = dem_->swarm();
  dem::SwarmView s;
  ExtraFields   e;
  PetscCall(dem::swarm_get_view(sw, &s));
  PetscCall(get_extra(sw, p_.added_mass, &e));
  const PetscInt n = dem_->local_count();
  const double   T = (double)derived_.n_sub * dt_dem_;
  double         grain_volume_local = 0.0;
  // One pass deposits into the window; a grain whose stencil leaves it (grains moved far since the
  // window was built) stops the pass, every rank then finds the box its grains touch, rebuilds and
  // deposits again.
  for (PetscInt i = 0; i < n; ++i) grain_volume_local += sphere_volume(s.radius[i]);
  // grain i's volume stencil at its position and its reaction stencil where it read u_f (the exchange is exact)
  auto stencils = [&](PetscInt i, Stencil *sv, Stencil *si) {
    stencil_voidfrac(p_.voidfrac, grid_, s.x + 3 * i, s.radius[i], sv);
    stencil_interpolation(p_.interpolation, grid_, e.xf + 3 * i, si);
    remap(sv, remap_vf_ij_);
    remap(si, remap_ij_);
  };
  for (int attempt = 0;; ++attempt) {
    const PetscInt m = window_.size();
    wv_.assign((size_t)m, 0.0);
    wb_.assign((size_t)m, 0.0);
    wf_.assign((size_t)(3 * m), 0.0);
    if (mob_) wm_.assign((size_t)m, 0.0);
    int     miss = !window_.built();
    Stencil sv, si;
    for (PetscInt i = 0; i < n && !miss; ++i) {
      stencils(i, &sv, &si);
      if (!in_window(sv) || !in_window(si)) {
        miss = 1;
        break;
      }
      const double V = sphere_volume(s.radius[i]);
      // the solid volume a unit push moves: V / rho_p, the added mass (if on) with the grain's own
      const double Vm = V * V / (s.mass[i] + (p_.added_mass ? p_.added_mass_coefficient * rho_f_ * V : 0.0));
      for (int a = 0; a < sv.count; ++a) {
        const size_t c = (size_t)window_.index(sv.ijk[a][0], sv.ijk[a][1], sv.ijk[a][2]);
        wv_[c] += sv.w[a] * V;
        if (mob_) wm_[c] += sv.w[a] * Vm;
      }
      const double Kbar = e.A[i] / T;
      if (Kbar > 0.0) {
        double src[3];
        for (int d = 0; d < 3; ++d) {
          const double Fbar = e.J[3 * i + d] / T;
          src[d]            = p_.drag_implicit ? Kbar * e.u[3 * i + d] - Fbar : -Fbar;
        }
        for (int a = 0; a < si.count; ++a) {
          const size_t c = (size_t)window_.index(si.ijk[a][0], si.ijk[a][1], si.ijk[a][2]);
          if (p_.drag_implicit) wb_[c] += si.w[a] * Kbar;
          for (int d = 0; d < 3; ++d) wf_[3 * c + d] += si.w[a] * src[d];
        }
      }
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &miss, 1, MPI_INT, MPI_LOR, comm_));
    if (!miss) break;
    PetscCheck(attempt == 0, comm_, PETSC_ERR_PLIB, "coupling window rebuilt but still missed cells");
    std::vector<PetscInt> bbox{PETSC_MAX_INT, PETSC_MAX_INT, PETSC_MAX_INT, -1, -1, -1};
    for (PetscInt i = 0; i < n; ++i) {
      stencils(i, &sv, &si);
      grow_box(sv, &bbox);
      grow_box(si, &bbox);
    }
    if (n == 0) bbox = {0, 0, 0, 0, 0, 0};
    PetscCall(rebuild_window(bbox));
  }
  for (PetscInt i = 0; i < n; ++i) {
    e.A[i] = 0.0;
    for (int d = 0; d < 3; ++d) e.J[3 * i + d] = 0.0;
  }
  PetscCall(restore_extra(sw, &e));
  PetscCall(dem::swarm_restore_view(sw, &s));
  const double Vc = grid_.volume();
  for (Vec v : {vs_, beta_, f_}) PetscCall(VecSet(v, 0.0));
  PetscCall(window_.add_to(wv_, 1, vs_));
  if (mob_) {
    PetscCall(VecSet(mob_, 0.0));
    PetscCall(window_.add_to(wm_, 1, mob_));
    PetscCall(VecScale(mob_, 1.0 / Vc));
  }
  PetscCall(window_.add_to(wb_, 1, beta_));
  PetscCall(window_.add_to(wf_, 3, f_));
  PetscCall(VecScale(beta_, 1.0 / Vc));
  PetscCall(VecScale(f_, 1.0 / Vc));
  // fluid fraction: 1 - solid fraction (smoothed), clamped to [eps_min, 1]
  PetscCall(VecCopy(vs_, eps_));
  PetscCall(VecScale(eps_, 1.0 / Vc));
  if (ksp_smooth_) PetscCall(smooth(eps_));
  PetscInt64 clamped = 0;
  double     kept = 0.0, grains = grain_volume_local;
  PetscCall(clamp_conservative(eps_, &clamped, &kept));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &grains, 1, MPI_DOUBLE, MPI_SUM, comm_));
  kept *= Vc;
  if (grains > 0.0) stats_.solid_volume_error = std::max(stats_.solid_volume_error, std::fabs(kept - grains) / grains);
  stats_.solid_volume = kept;
  PetscCall(fluid_->set_fluid_fraction(eps_));
  PetscCall(fluid_->set_momentum_source(p_.drag_implicit ? beta_ : nullptr, f_));
  if (mob_) PetscCall(fluid_->set_solid_mobility(mob_));
  PetscReal emin;
  PetscCall(VecMin(fluid_->fluid_fraction(), nullptr, &emin));
  stats_.eps_min = std::min(stats_.eps_min, (double)emin);
  stats_.clamped_cells = std::max(stats_.clamped_cells, clamped);
  PetscCall(log_deposit.end());
  PetscFunctionReturn(0);
}

PetscErrorCode Coupling::interpolate()
{
  PetscFunctionBeginUser;
  PetscCall(log_interpolate.begin());
  Vec u, gp, dtau = nullptr;
  PetscCall(fluid_->cell_velocity(&u));
  PetscCall(fluid_->pressure_gradient(&gp));
  if (p_.viscous_force) PetscCall(fluid_->viscous_stress_divergence(&dtau));
  std::vector<double> wu, wg, wt, we;
  DM                  sw = dem_->swarm();
  dem::SwarmView      s;
  PetscCall(dem::swarm_get_view(sw, &s));
  const PetscInt n = dem_->local_count();
  ExtraFields    e;
  PetscCall(get_extra(sw, p_.added_mass, &e));
  const double T = dt_dem_ * derived_.n_sub;
  // The window of the last deposit holds these cells unless grains moved since: one pass reads the
  // fluid at every grain whose stencil lies in the window; if a grain's does not, every rank rebuilds
  // its window around all of its grains and a second pass does the grains the first one left (a
  // window's cell values are moved from the fluid's vectors, never recomputed: the same numbers).
  std::vector<char> done((size_t)n, 0);
  auto              read = [&]() -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(window_.read_from(u, 3, &wu));
    PetscCall(window_.read_from(gp, 3, &wg));
    if (dtau) PetscCall(window_.read_from(dtau, 3, &wt));
    PetscCall(window_.read_from(fluid_->fluid_fraction(), 1, &we));
    PetscFunctionReturn(0);
  };
  auto pass = [&]() {
    int     miss = 0;
    Stencil si;
    for (PetscInt i = 0; i < n; ++i) {
      if (done[(size_t)i]) continue;
      stencil_interpolation(p_.interpolation, grid_, s.x + 3 * i, &si);
      remap(&si, remap_ij_);
      if (!in_window(si)) {
        miss = 1;
        continue;
      }
      done[(size_t)i] = 1;
      double uf[3] = {0, 0, 0}, g[3] = {0, 0, 0}, t[3] = {0, 0, 0}, ep = 0.0;
      for (int a = 0; a < si.count; ++a) {
        const size_t c = (size_t)window_.index(si.ijk[a][0], si.ijk[a][1], si.ijk[a][2]);
        ep += si.w[a] * we[c];
        for (int d = 0; d < 3; ++d) {
          uf[d] += si.w[a] * wu[3 * c + d];
          g[d] += si.w[a] * wg[3 * c + d];
          if (dtau) t[d] += si.w[a] * wt[3 * c + d];
        }
      }
      const double V = sphere_volume(s.radius[i]);
      if (e.af) { // the fluid acceleration along the grain's path, from its last two reads
        const bool two = e.reads[i] >= 1.0;
        for (int d = 0; d < 3; ++d) e.af[3 * i + d] = two ? (uf[d] - e.u[3 * i + d]) / T : 0.0;
        e.reads[i] = std::min(2.0, e.reads[i] + 1.0);
      }
      e.eps[i] = std::max(p_.eps_min, std::min(1.0, ep));
      for (int d = 0; d < 3; ++d) e.xf[3 * i + d] = s.x[3 * i + d];
      for (int d = 0; d < 3; ++d) {
        e.u[3 * i + d]     = uf[d];
        e.fixed[3 * i + d] = V * (-g[d] + t[d]);
      }
    }
    return miss;
  };
  auto rebuild = [&]() -> PetscErrorCode {
    PetscFunctionBeginUser;
    std::vector<PetscInt> bbox{PETSC_MAX_INT, PETSC_MAX_INT, PETSC_MAX_INT, -1, -1, -1};
    Stencil               si;
    for (PetscInt i = 0; i < n; ++i) {
      stencil_interpolation(p_.interpolation, grid_, s.x + 3 * i, &si);
      remap(&si, remap_ij_);
      grow_box(si, &bbox);
    }
    if (n == 0) bbox = {0, 0, 0, 0, 0, 0};
    PetscCall(rebuild_window(bbox));
    PetscCall(read());
    PetscFunctionReturn(0);
  };
  if (!window_.built()) PetscCall(rebuild()); // the same on every rank (windows are built together)
  else PetscCall(read());
  int miss = pass();
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &miss, 1, MPI_INT, MPI_LOR, comm_));
  if (miss) {
    PetscCall(rebuild());
    PetscCheck(!pass(), PETSC_COMM_SELF, PETSC_ERR_PLIB, "coupling window rebuilt but still missed cells");
  }
  PetscCall(restore_extra(sw, &e));
  PetscCall(dem::swarm_restore_view(sw, &s));
  PetscCall(log_interpolate.end());
  PetscFunctionReturn(0);
}

PetscErrorCode Coupling::add(DM sw, dem::SwarmView &s, PetscInt n)
{
  PetscFunctionBeginUser;
  PetscCall(log_drag.begin());
  ExtraFields e;
  PetscCall(get_extra(sw, p_.added_mass, &e));
  const double dt = dt_dem_, rho = rho_f_, mu = mu_f_, C_am = p_.added_mass_coefficient;
  double       remax = max_re_local_;
  for (PetscInt i = 0; i < n; ++i) {
    const double d = 2.0 * s.radius[i];
    double       slip[3];
    for (int c = 0; c < 3; ++c) slip[c] = e.u[3 * i + c] - s.v[3 * i + c];
    const double us = std::sqrt(slip[0] * slip[0] + slip[1] * slip[1] + slip[2] * slip[2]);
    const double K  = coefficient(DragInput{e.eps[i], d, us, rho, mu});
    for (int c = 0; c < 3; ++c) {
      const double F = K * slip[c];
      s.f[3 * i + c] += F + e.fixed[3 * i + c];
      if (accumulate_) e.J[3 * i + c] += F * dt;
    }
    if (accumulate_) e.A[i] += K * dt;
    if (e.af) { // (m + m_a) dv/dt = F + m_a a_f, handed to the DEM as the force on a grain of mass m
      const double m = s.mass[i], ma = C_am * rho * sphere_volume(s.radius[i]), scale = m / (m + ma);
      for (int c = 0; c < 3; ++c) s.f[3 * i + c] = scale * (s.f[3 * i + c] + ma * e.af[3 * i + c]);
    }
    const double re = rho * e.eps[i] * d * us / mu;
    if (re > remax) {
      remax = re;
      for (int c = 0; c < 3; ++c) max_re_at_[c] = s.x[3 * i + c];
    }
  }
  max_re_local_ = remax;
  PetscCall(restore_extra(sw, &e));
  PetscCall(log_drag.end());
  PetscFunctionReturn(0);
}

PetscErrorCode Coupling::reset_grains()
{
  PetscFunctionBeginUser;
  ExtraFields e;
  PetscInt    n;
  PetscCall(DMSwarmGetLocalSize(dem_->swarm(), &n));
  PetscCall(get_extra(dem_->swarm(), p_.added_mass, &e));
  dem::SwarmView s;
  PetscCall(dem::swarm_get_view(dem_->swarm(), &s));
  for (PetscInt i = 0; i < n; ++i) {
    e.eps[i] = 1.0;
    e.A[i]   = 0.0;
    if (e.af) {
      e.reads[i] = 0.0;
      for (int d = 0; d < 3; ++d) e.af[3 * i + d] = 0.0;
    }
    for (int d = 0; d < 3; ++d) {
      e.u[3 * i + d] = e.fixed[3 * i + d] = e.J[3 * i + d] = 0.0;
      e.xf[3 * i + d] = s.x[3 * i + d];
    }
  }
  PetscCall(dem::swarm_restore_view(dem_->swarm(), &s));
  PetscCall(restore_extra(dem_->swarm(), &e));
  PetscFunctionReturn(0);
}

PetscErrorCode Coupling::grain_volume(double *v) const
{
  PetscFunctionBeginUser;
  dem::SwarmView s;
  PetscCall(dem::swarm_get_view(dem_->swarm(), &s));
  double sum = 0.0;
  for (PetscInt i = 0; i < dem_->local_count(); ++i) sum += sphere_volume(s.radius[i]);
  PetscCall(dem::swarm_restore_view(dem_->swarm(), &s));
  PetscCallMPI(MPI_Allreduce(&sum, v, 1, MPI_DOUBLE, MPI_SUM, comm_));
  PetscFunctionReturn(0);
}

PetscErrorCode Coupling::take_stats(CouplingStats *st)
{
  PetscFunctionBeginUser;
  struct {
    double v;
    int    rank;
  } mine{max_re_local_, 0}, top{0, 0};
  PetscCallMPI(MPI_Comm_rank(comm_, &mine.rank));
  PetscCallMPI(MPI_Allreduce(&mine, &top, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm_));
  *st              = stats_;
  st->max_reynolds = top.v;
  for (int c = 0; c < 3; ++c) st->max_reynolds_at[c] = max_re_at_[c];
  PetscCallMPI(MPI_Bcast(st->max_reynolds_at, 3, MPI_DOUBLE, top.rank, comm_));
  { // the population now: each grain's Reynolds number at its current velocity and frozen fluid
    DM             sw = dem_->swarm();
    dem::SwarmView s;
    ExtraFields    e;
    PetscCall(dem::swarm_get_view(sw, &s));
    PetscCall(get_extra(sw, p_.added_mass, &e));
    std::vector<double> re((size_t)dem_->local_count());
    for (PetscInt i = 0; i < dem_->local_count(); ++i) {
      double u2 = 0.0;
      for (int c = 0; c < 3; ++c) u2 += (e.u[3 * i + c] - s.v[3 * i + c]) * (e.u[3 * i + c] - s.v[3 * i + c]);
      re[(size_t)i] = rho_f_ * e.eps[i] * 2.0 * s.radius[i] * std::sqrt(u2) / mu_f_;
    }
    PetscCall(restore_extra(sw, &e));
    PetscCall(dem::swarm_restore_view(sw, &s));
    PetscCall(global_quantile(comm_, re, 0.99, &st->reynolds_p99));
  }
  stats_           = CouplingStats{};
  max_re_local_    = 0.0;
  PetscFunctionReturn(0);
}

PetscErrorCode Coupling::destroy()
{
  PetscFunctionBeginUser;
  PetscCall(window_.destroy());
  for (Vec *v : {&vs_, &eps_, &beta_, &f_, &mob_, &rhs_smooth_}) PetscCall(VecDestroy(v));
  PetscCall(MatDestroy(&Asmooth_));
  PetscCall(KSPDestroy(&ksp_smooth_));
  PetscFunctionReturn(0);
}

} // namespace tumbler::coupling
