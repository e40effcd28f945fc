// Fluid phase: MAC-grid projection method with a rotating-wall direct-forcing immersed boundary.
// The schemes and their orders are stated in include/tumbler/fluid/fluid_solver.hpp.
#include "tumbler/fluid/fluid_solver.hpp"
#include "tumbler/config/error.hpp"

#include <algorithm>
#include <cmath>

namespace tumbler::fluid {

namespace {

PetscClassId  fluid_classid = 0;
PetscLogStage stage_momentum = -1, stage_pressure = -1;
PetscLogEvent event_momentum = -1, event_pressure = -1, event_project = -1;

PetscErrorCode register_logging()
{
  PetscFunctionBeginUser;
  if (stage_momentum < 0) {
    PetscCall(PetscClassIdRegister("Fluid", &fluid_classid));
    PetscCall(PetscLogStageRegister("Fluid momentum", &stage_momentum));
    PetscCall(PetscLogStageRegister("Pressure solve", &stage_pressure));
    PetscCall(PetscLogEventRegister("FluidMomentum", fluid_classid, &event_momentum));
    PetscCall(PetscLogEventRegister("FluidPressure", fluid_classid, &event_pressure));
    PetscCall(PetscLogEventRegister("FluidProject", fluid_classid, &event_project));
  }
  PetscFunctionReturn(0);
}

/// van Leer limited slope from the differences on either side.
inline double van_leer(double a, double b) { return a * b > 0.0 ? 2.0 * a * b / (a + b) : 0.0; }

/// Advected value on the face between u0 and u1 (um1, u2: the next values outward).
inline double face_value(Advection s, double um1, double u0, double u1, double u2, double V)
{
  switch (s) {
  case Advection::central: return 0.5 * (u0 + u1);
  case Advection::upwind: return V >= 0.0 ? u0 : u1;
  case Advection::vanleer: return V >= 0.0 ? u0 + 0.5 * van_leer(u0 - um1, u1 - u0) : u1 - 0.5 * van_leer(u1 - u0, u2 - u1);
  case Advection::none: return 0.0;
  }
  return 0.0;
}

inline PetscInt clampi(PetscInt i, PetscInt n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }

} // namespace

// ---------------------------------------------------------------------------------------------
// geometry

void FluidSolver::position(int c, PetscInt i, PetscInt j, PetscInt k, double x[3]) const
{
  const PetscInt idx[3] = {i, j, k};
  for (int d = 0; d < 3; ++d) x[d] = x0_[d] + (idx[d] + (d == c ? 1.0 : 0.5)) * h_[d];
}

void FluidSolver::cell_centre(PetscInt i, PetscInt j, PetscInt k, double x[3]) const { position(-1, i, j, k, x); }

bool FluidSolver::in_fluid(double x, double y) const
{
  if (!p_.immersed_boundary) return true;
  const double r2 = (x - drum_.cx) * (x - drum_.cx) + (y - drum_.cy) * (y - drum_.cy);
  return r2 < drum_.radius * drum_.radius && r2 > p_.core_radius * p_.core_radius;
}

void FluidSolver::solid_velocity(double omega, const double x[3], double u[3]) const
{
  const double r2 = (x[0] - drum_.cx) * (x[0] - drum_.cx) + (x[1] - drum_.cy) * (x[1] - drum_.cy);
  if (p_.core_radius > 0.0 && r2 <= p_.core_radius * p_.core_radius) {
    u[0] = u[1] = u[2] = 0.0; // the fixed core
    return;
  }
  drum_.wall_velocity(omega, x[0], x[1], u);
}

void FluidSolver::boundary_value(double t, double omega, const double x[3], double u[3]) const
{
  if (boundary_fn_) boundary_fn_(t, omega, x, u);
  else solid_velocity(omega, x, u);
}

// ---------------------------------------------------------------------------------------------
// set-up

PetscErrorCode FluidSolver::setup(MPI_Comm comm, const DrumGeometry &drum, const FluidParams &p, const double gravity[3])
{
  PetscFunctionBeginUser;
  PetscCheck(p.enabled, comm, PETSC_ERR_ARG_WRONGSTATE, "FluidSolver::setup called with -fluid none: a dry scene builds no fluid objects");
  PetscCall(register_logging());
  comm_ = comm;
  drum_ = drum;
  p_    = p;
  for (int d = 0; d < 3; ++d) g_[d] = gravity[d];
  TUMBLER_CHECK_INPUT(p.cell > 0.0, "-fluid_cell = %g m: must be positive", p.cell);
  TUMBLER_CHECK_INPUT(p.core_radius < 0.9 * drum.radius, "-fluid_core_radius = %g m is out of range: allowed [0, %g) (0.9 R)", p.core_radius, 0.9 * drum.radius);
  const double L[3] = {2.0 * drum.radius, 2.0 * drum.radius, drum.length};
  x0_[0] = drum.cx - drum.radius;
  x0_[1] = drum.cy - drum.radius;
  x0_[2] = 0.0;
  xc_[0] = drum.cx;
  xc_[1] = drum.cy;
  xc_[2] = 0.5 * drum.length;
  for (int d = 0; d < 3; ++d) {
    n_[d] = (PetscInt)std::ceil(L[d] / p.cell - 1e-9);
    if (n_[d] < 2) n_[d] = 2;
    h_[d] = L[d] / n_[d];
  }
  TUMBLER_CHECK_INPUT(n_[0] >= 4 && n_[2] >= 2, "-fluid_cell = %g m gives a %" PetscInt_FMT "x%" PetscInt_FMT "x%" PetscInt_FMT " grid: too coarse (need >= 4 cells across and 2 along)", p.cell, n_[0], n_[1], n_[2]);
  const double hmin = std::min(h_[0], std::min(h_[1], h_[2]));
  // Start-up checks: the advection is explicit, so the wall CFL must stay below the limit. The
  // viscosity and the drag are implicit (backward Euler): no stability limit, the viscous number
  // is reported for accuracy only.
  const double omega = drum.omega(), uwall = std::fabs(omega) * drum.radius, cfl = uwall * p.dt / hmin;
  TUMBLER_CHECK_INPUT(cfl <= p.cfl_max, "-fluid_dt = %g s gives the wall CFL omega R dt / h = %g, above -fluid_cfl_max = %g (omega = %g rad/s, R = %g m, h = %g m): use -fluid_dt <= %g s", p.dt, cfl, p.cfl_max, omega, drum.radius, hmin, p.cfl_max * hmin / std::max(uwall, 1e-300));
  const double nu = p.viscosity / p.density, sih2 = 1.0 / (h_[0] * h_[0]) + 1.0 / (h_[1] * h_[1]) + 1.0 / (h_[2] * h_[2]), visc = nu * p.dt * sih2;
  TUMBLER_CHECK_INPUT(p.viscous_implicit || visc <= 0.5, "-fluid_dt = %g s with -fluid_viscous_scheme explicit gives the viscous number nu dt sum(1/h^2) = %g, above the stability limit 0.5 (nu = %g m2/s, h = %g m): use -fluid_dt <= %g s or the implicit scheme", p.dt, visc, nu, hmin, 0.5 / (nu * sih2));
  PetscCall(PetscInfo(nullptr, "fluid grid %" PetscInt_FMT "x%" PetscInt_FMT "x%" PetscInt_FMT ", h = %g m, wall CFL %g, viscous number nu dt sum(1/h^2) = %g (%s)\n", n_[0], n_[1], n_[2], hmin, cfl, visc, p.viscous_implicit ? "implicit" : "explicit"));

  // The section is split over ranks, not the axis: the drum is short (8 cells at the paper grid)
  // and the advection needs two cells per rank.
  PetscCall(DMDACreate3d(comm, DM_BOUNDARY_GHOSTED, DM_BOUNDARY_GHOSTED, DM_BOUNDARY_GHOSTED, DMDA_STENCIL_BOX, n_[0], n_[1], n_[2], PETSC_DECIDE, PETSC_DECIDE, 1, 1, 1, nullptr, nullptr, nullptr, &da_s_));
  PetscCall(DMSetUp(da_s_));
  const PetscInt *lx, *ly, *lz;
  PetscInt        m, nn, pp;
  PetscCall(DMDAGetInfo(da_s_, nullptr, nullptr, nullptr, nullptr, &m, &nn, &pp, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  PetscCall(DMDAGetOwnershipRanges(da_s_, &lx, &ly, &lz));
  for (PetscInt r = 0; r < m; ++r) TUMBLER_CHECK_INPUT(lx[r] >= 2, "fluid grid: a rank owns %" PetscInt_FMT " < 2 cells along x: too many ranks for %" PetscInt_FMT " cells", lx[r], n_[0]);
  for (PetscInt r = 0; r < nn; ++r) TUMBLER_CHECK_INPUT(ly[r] >= 2, "fluid grid: a rank owns %" PetscInt_FMT " < 2 cells along y: too many ranks for %" PetscInt_FMT " cells", ly[r], n_[1]);
  PetscCall(DMDACreate3d(comm, DM_BOUNDARY_GHOSTED, DM_BOUNDARY_GHOSTED, DM_BOUNDARY_GHOSTED, DMDA_STENCIL_BOX, n_[0], n_[1], n_[2], m, nn, pp, 3, 2, lx, ly, lz, &da_v_));
  PetscCall(DMSetUp(da_v_));
  PetscCall(DMDACreate3d(comm, DM_BOUNDARY_GHOSTED, DM_BOUNDARY_GHOSTED, DM_BOUNDARY_GHOSTED, DMDA_STENCIL_STAR, n_[0], n_[1], n_[2], m, nn, pp, 3, 1, lx, ly, lz, &da_m_));
  PetscCall(DMSetUp(da_m_));
  DM da_p;
  PetscCall(DMDACreate3d(comm, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DMDA_STENCIL_STAR, n_[0], n_[1], n_[2], m, nn, pp, 1, 1, lx, ly, lz, &da_p));
  PetscCall(DMSetUp(da_p));
  for (DM d : {da_s_, da_v_, da_m_, da_p}) PetscCall(DMDASetUniformCoordinates(d, x0_[0], x0_[0] + L[0], x0_[1], x0_[1] + L[1], x0_[2], x0_[2] + L[2]));
  PetscCall(DMDAGetCorners(da_s_, &xs_, &ys_, &zs_, &xm_, &ym_, &zm_));

  PetscCall(DMCreateGlobalVector(da_v_, &U_));
  PetscCall(PetscObjectSetName((PetscObject)U_, "u_faces"));
  PetscCall(VecDuplicate(U_, &Ustar_));
  PetscCall(VecDuplicate(U_, &bm_));
  PetscCall(VecDuplicate(U_, &f_));
  PetscCall(VecDuplicate(U_, &cellu_));
  PetscCall(PetscObjectSetName((PetscObject)cellu_, "u"));
  PetscCall(VecDuplicate(U_, &gradp_));
  PetscCall(PetscObjectSetName((PetscObject)gradp_, "grad_p"));
  PetscCall(DMCreateLocalVector(da_v_, &Uloc_));
  PetscCall(DMCreateLocalVector(da_v_, &floc_));
  PetscCall(DMCreateGlobalVector(da_s_, &P_));
  PetscCall(PetscObjectSetName((PetscObject)P_, "p"));
  for (Vec *v : {&Pdyn_, &phi_, &bp_, &div_, &eps_, &eps_old_, &beta_}) PetscCall(VecDuplicate(P_, v));
  PetscCall(PetscObjectSetName((PetscObject)eps_, "eps"));
  PetscCall(DMCreateLocalVector(da_s_, &Sloc_));
  PetscCall(DMCreateLocalVector(da_s_, &epsloc_));
  PetscCall(DMCreateLocalVector(da_s_, &betaloc_));
  PetscCall(VecSet(eps_, 1.0));
  PetscCall(VecSet(eps_old_, 1.0));
  PetscCall(VecSet(beta_, 0.0));
  PetscCall(VecSet(f_, 0.0));
  PetscCall(VecSet(U_, 0.0));
  PetscCall(VecSet(Pdyn_, 0.0));

  PetscCall(classify());

  PetscCall(DMSetMatType(da_m_, MATAIJ));
  PetscCall(DMCreateMatrix(da_m_, &Am_));
  PetscCall(MatSetOption(Am_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  PetscCall(DMSetMatType(da_p, MATAIJ));
  PetscCall(DMCreateMatrix(da_p, &Ap_));
  PetscCall(DMDestroy(&da_p));
  PetscCall(MatNullSpaceCreate(comm, PETSC_TRUE, 0, nullptr, &nullsp_));
  PetscCall(MatSetNullSpace(Ap_, nullsp_));

  PetscCall(KSPCreate(comm, &kspm_));
  PetscCall(KSPSetOptionsPrefix(kspm_, "momentum_"));
  PetscCall(KSPSetType(kspm_, KSPGMRES));
  PetscCall(KSPSetTolerances(kspm_, 1e-10, 1e-50, PETSC_DEFAULT, 500));
  PetscCall(KSPSetInitialGuessNonzero(kspm_, PETSC_TRUE));
  PetscCall(KSPCreate(comm, &kspp_));
  PetscCall(KSPSetOptionsPrefix(kspp_, "pressure_"));
  PetscCall(KSPSetType(kspp_, KSPCG));
  PC pc;
  PetscCall(KSPGetPC(kspp_, &pc));
  PetscCall(PCSetType(pc, PCGAMG)); // default: CG + smoothed-aggregation AMG (scales; options/ has others)
  PetscCall(KSPSetTolerances(kspp_, 1e-10, 1e-50, PETSC_DEFAULT, 1000));
  momentum_dirty_ = pressure_dirty_ = true;
  PetscCall(refresh_coefficients());
  PetscCall(assemble_momentum());
  PetscCall(assemble_pressure());
  PetscCall(KSPSetFromOptions(kspm_));
  PetscCall(KSPSetFromOptions(kspp_));
  PetscCall(update_pressure_total());
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::classify()
{
  PetscFunctionBeginUser;
  const size_t npts = (size_t)xm_ * ym_ * zm_ * 3;
  type_.assign(npts, FLUID);
  forcing_of_.assign(npts, -1);
  forcing_.clear();
  const double Ro = drum_.radius, Ri = p_.core_radius;
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          const PetscInt I[3] = {i, j, k};
          const size_t   l    = lidx(c, i, j, k);
          if (I[c] == n_[c] - 1) {
            type_[l] = WALL;
            continue;
          }
          if (!p_.immersed_boundary) continue;
          double x[3];
          position(c, i, j, k, x);
          if (!in_fluid(x[0], x[1])) {
            type_[l] = SOLID;
            continue;
          }
          // a fluid point with an in-plane neighbour in the solid is a forcing point; its wall point
          // is where the grid line to the nearest such neighbour crosses the cylinder
          double best = 1e300;
          Forcing fb{};
          for (int d = 0; d < 2; ++d)
            for (int s = -1; s <= 1; s += 2) {
              double y[3] = {x[0], x[1], x[2]};
              y[d] += s * h_[d];
              if (in_fluid(y[0], y[1])) continue;
              const double px = x[0] - drum_.cx, py = x[1] - drum_.cy;
              const double pe = d == 0 ? s * px : s * py, p2 = px * px + py * py;
              const double ry2   = (y[0] - drum_.cx) * (y[0] - drum_.cx) + (y[1] - drum_.cy) * (y[1] - drum_.cy);
              const bool   outer = ry2 >= Ro * Ro;
              double       delta = outer ? -pe + std::sqrt(std::max(0.0, pe * pe - p2 + Ro * Ro)) : -pe - std::sqrt(std::max(0.0, pe * pe - p2 + Ri * Ri));
              delta              = std::min(std::max(delta, 0.0), h_[d]);
              if (delta < best) {
                best = delta;
                for (int e = 0; e < 3; ++e) fb.di[e] = 0;
                fb.di[d] = -s;
                for (int e = 0; e < 3; ++e) fb.xw[e] = x[e];
                fb.xw[d] += s * delta;
                fb.outer = outer;
                // partner F one step away from the wall: must be a fluid point inside the box
                double       xf[3] = {x[0], x[1], x[2]};
                const PetscInt Fi[3] = {i - (d == 0 ? s : 0), j - (d == 1 ? s : 0), k};
                xf[d] -= s * h_[d];
                const bool ok = Fi[d] >= 0 && Fi[d] < n_[d] - (c == d ? 1 : 0) && in_fluid(xf[0], xf[1]);
                fb.w          = ok ? delta / (delta + h_[d]) : 0.0;
              }
            }
          if (best < 1e299) {
            type_[l]       = FORCING;
            forcing_of_[l] = (PetscInt)forcing_.size();
            forcing_.push_back(fb);
          }
        }
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------------------------------------
// inputs

PetscErrorCode FluidSolver::set_fluid_fraction(Vec eps)
{
  PetscFunctionBeginUser;
  PetscCall(VecCopy(eps, eps_));
  if (p_.immersed_boundary) { // the solid outside the drum holds no grains: eps = 1 there keeps the wall fluxes balanced
    PetscScalar ***e;
    PetscCall(DMDAVecGetArray(da_s_, eps_, &e));
    for (PetscInt k = zs_; k < zs_ + zm_; ++k)
      for (PetscInt j = ys_; j < ys_ + ym_; ++j)
        for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
          double x[3];
          cell_centre(i, j, k, x);
          const double r2 = (x[0] - drum_.cx) * (x[0] - drum_.cx) + (x[1] - drum_.cy) * (x[1] - drum_.cy);
          if (r2 >= drum_.radius * drum_.radius) e[k][j][i] = 1.0;
        }
    PetscCall(DMDAVecRestoreArray(da_s_, eps_, &e));
  }
  if (!stepped_) PetscCall(VecCopy(eps, eps_old_)); // before the first step there is no history: no d(eps)/dt
  PetscReal mn, mx;
  PetscCall(VecMin(eps_, nullptr, &mn));
  PetscCall(VecMax(eps_, nullptr, &mx));
  PetscCheck(mn > 0.0 && mx <= 1.0 + 1e-12, comm_, PETSC_ERR_ARG_OUTOFRANGE, "fluid fraction out of range: min %g, max %g (allowed (0, 1])", (double)mn, (double)mx);
  PetscCall(refresh_coefficients());
  momentum_dirty_ = pressure_dirty_ = true;
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::set_momentum_source(Vec beta, Vec f)
{
  PetscFunctionBeginUser;
  if (beta) PetscCall(VecCopy(beta, beta_));
  else PetscCall(VecSet(beta_, 0.0));
  if (f) PetscCall(VecCopy(f, f_));
  else PetscCall(VecSet(f_, 0.0));
  PetscCall(refresh_coefficients());
  momentum_dirty_ = pressure_dirty_ = true; // the drag also weights the pressure correction
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::set_boundary_velocity(VelocityFn fn)
{
  PetscFunctionBeginUser;
  boundary_fn_ = std::move(fn);
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::set_velocity(VelocityFn fn, double t, double omega)
{
  PetscFunctionBeginUser;
  PetscScalar ****u;
  t_last_     = t;
  omega_last_ = omega;
  PetscCall(DMDAVecGetArrayDOF(da_v_, U_, &u));
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          double x[3], v[3];
          position(c, i, j, k, x);
          fn(t, omega, x, v);
          u[k][j][i][c] = v[c];
        }
  PetscCall(DMDAVecRestoreArrayDOF(da_v_, U_, &u));
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------------------------------------
// ghosts: wall values and reflections outside the box

PetscErrorCode FluidSolver::fill_ghosts(Vec Uloc, double t, double omega)
{
  PetscFunctionBeginUser;
  PetscScalar ****a;
  PetscInt        gs[3], gm[3];
  PetscCall(DMDAGetGhostCorners(da_v_, &gs[0], &gs[1], &gs[2], &gm[0], &gm[1], &gm[2]));
  PetscCall(DMDAVecGetArrayDOF(da_v_, Uloc, &a));
  // pass d fills the ghosts outside the box along d; earlier passes' ghosts serve as mirrors
  for (int d = 0; d < 3; ++d) {
    PetscInt lo[3], hi[3];
    for (int e = 0; e < 3; ++e) {
      lo[e] = gs[e];
      hi[e] = gs[e] + gm[e];
      if (e > d) { // not yet filled: stay inside the box
        lo[e] = std::max<PetscInt>(lo[e], 0);
        hi[e] = std::min<PetscInt>(hi[e], n_[e]);
      }
    }
    const PetscInt n = n_[d];
    for (PetscInt k = lo[2]; k < hi[2]; ++k)
      for (PetscInt j = lo[1]; j < hi[1]; ++j)
        for (PetscInt i = lo[0]; i < hi[0]; ++i) {
          PetscInt I[3] = {i, j, k};
          if (I[d] >= 0 && I[d] < n) continue;
          auto at = [&](PetscInt id, int c) -> PetscScalar & {
            PetscInt J[3] = {i, j, k};
            J[d]          = id;
            return a[J[2]][J[1]][J[0]][c];
          };
          for (int c = 0; c < 3; ++c) {
            double x[3], ub[3];
            position(c, i, j, k, x);
            if (c == d) {
              if (I[d] == -1) {
                boundary_value(t, omega, x, ub);
                at(-1, c) = ub[c];
              } else if (I[d] < -1) at(I[d], c) = 2.0 * at(-1, c) - at(-2 - I[d], c);
              else at(I[d], c) = 2.0 * at(n - 1, c) - at(2 * (n - 1) - I[d], c);
            } else {
              const PetscInt mirror = I[d] < 0 ? -1 - I[d] : 2 * n - 1 - I[d];
              if (d == 2 && p_.end_caps == EndCaps::slip) {
                at(I[d], c) = at(mirror, c);
              } else {
                x[d] = I[d] < 0 ? x0_[d] : x0_[d] + n * h_[d];
                boundary_value(t, omega, x, ub);
                // first ghost: quadratic through the wall value and two interior points, so that
                // the wall-adjacent Laplacian is consistent (a linear reflection would leave an
                // O(1) truncation error there and a first-order pressure); further ghosts: reflection
                if (mirror == 0 || mirror == n - 1) at(I[d], c) = (8.0 * ub[c] - 6.0 * at(mirror, c) + at(mirror == 0 ? 1 : n - 2, c)) / 3.0;
                else at(I[d], c) = 2.0 * ub[c] - at(mirror, c);
              }
            }
          }
        }
  }
  PetscCall(DMDAVecRestoreArrayDOF(da_v_, Uloc, &a));
  PetscFunctionReturn(0);
}

/// Copies the nearest interior value into the ghosts outside the box (zero-gradient scalars).
static PetscErrorCode scalar_to_local(DM da, Vec g, Vec l)
{
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocal(da, g, INSERT_VALUES, l));
  PetscInt gs[3], gm[3], N[3];
  PetscCall(DMDAGetInfo(da, nullptr, &N[0], &N[1], &N[2], nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  PetscCall(DMDAGetGhostCorners(da, &gs[0], &gs[1], &gs[2], &gm[0], &gm[1], &gm[2]));
  PetscScalar ***a;
  PetscCall(DMDAVecGetArray(da, l, &a));
  for (PetscInt k = gs[2]; k < gs[2] + gm[2]; ++k)
    for (PetscInt j = gs[1]; j < gs[1] + gm[1]; ++j)
      for (PetscInt i = gs[0]; i < gs[0] + gm[0]; ++i)
        if (i < 0 || j < 0 || k < 0 || i >= N[0] || j >= N[1] || k >= N[2]) a[k][j][i] = a[clampi(k, N[2])][clampi(j, N[1])][clampi(i, N[0])];
  PetscCall(DMDAVecRestoreArray(da, l, &a));
  PetscFunctionReturn(0);
}

// eps and beta change only through setup and the two setters: their ghosted copies are
// refreshed there, once, for every assembly and step that reads them.
PetscErrorCode FluidSolver::refresh_coefficients()
{
  PetscFunctionBeginUser;
  PetscCall(scalar_to_local(da_s_, eps_, epsloc_));
  PetscCall(scalar_to_local(da_s_, beta_, betaloc_));
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------------------------------------
// operators

namespace {
/// How a viscous neighbour enters a fluid row.
enum NbKind { NB_UNKNOWN, NB_KNOWN, NB_REFLECT, NB_NONE };
struct Nb {
  double   a;       ///< coefficient mu eps / h^2 [kg/m3/s]
  NbKind   kind;
  PetscInt J[3];    ///< neighbour index
  double   xb[3];   ///< where the known / wall value is taken
};
} // namespace

#define VISCOUS_NEIGHBOURS(c, i, j, k, eps, nbs)                                                                   \
  do {                                                                                                           \
    const PetscInt I_[3] = {i, j, k};                                                                            \
    int            q_    = 0;                                                                                    \
    for (int d = 0; d < 3; ++d)                                                                                  \
      for (int s = -1; s <= 1; s += 2, ++q_) {                                                                   \
        Nb &nb = nbs[q_];                                                                                        \
        for (int e = 0; e < 3; ++e) nb.J[e] = I_[e];                                                             \
        nb.J[d] += s;                                                                                            \
        PetscInt C[3] = {I_[0], I_[1], I_[2]};                                                                   \
        double   ef;                                                                                             \
        if (d == c) {                                                                                            \
          if (s > 0) C[c] += 1;                                                                                  \
          ef = eps[C[2]][C[1]][C[0]];                                                                            \
        } else {                                                                                                 \
          PetscInt C2[3] = {I_[0], I_[1], I_[2]};                                                                \
          C2[c] += 1;                                                                                            \
          PetscInt C3[3] = {C[0], C[1], C[2]}, C4[3] = {C2[0], C2[1], C2[2]};                                    \
          C3[d] += s;                                                                                            \
          C4[d] += s;                                                                                            \
          ef = 0.25 * (eps[C[2]][C[1]][C[0]] + eps[C2[2]][C2[1]][C2[0]] + eps[C3[2]][C3[1]][C3[0]] + eps[C4[2]][C4[1]][C4[0]]); \
        }                                                                                                        \
        nb.a = p_.viscosity * ef / (h_[d] * h_[d]);                                                              \
        if (nb.J[d] < 0 || nb.J[d] >= n_[d]) {                                                                   \
          position(c, nb.J[0], nb.J[1], nb.J[2], nb.xb);                                                         \
          if (d == c) nb.kind = NB_KNOWN;                                                                        \
          else {                                                                                                 \
            nb.xb[d] = nb.J[d] < 0 ? x0_[d] : x0_[d] + n_[d] * h_[d];                                            \
            nb.kind  = (d == 2 && p_.end_caps == EndCaps::slip) ? NB_NONE : NB_REFLECT;                          \
          }                                                                                                      \
        } else if (d == c && nb.J[d] == n_[d] - 1) {                                                             \
          position(c, nb.J[0], nb.J[1], nb.J[2], nb.xb);                                                         \
          nb.kind = NB_KNOWN;                                                                                    \
        } else nb.kind = NB_UNKNOWN;                                                                             \
      }                                                                                                          \
  } while (0)

PetscErrorCode FluidSolver::assemble_momentum()
{
  PetscFunctionBeginUser;
  const PetscScalar ***eps, ***beta;
  PetscCall(DMDAVecGetArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecGetArrayRead(da_s_, betaloc_, &beta));
  PetscCall(MatZeroEntries(Am_));
  const double rho = p_.density, dt = p_.dt, bib = p_.ib_stiffness * rho / dt;
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          const size_t l  = lidx(c, i, j, k);
          MatStencil   row = {k, j, i, c}, cols[13];
          PetscScalar  vals[13];
          PetscInt     nc = 0;
          PetscInt     I2[3] = {i, j, k};
          I2[c] += 1;
          const double ef = 0.5 * (eps[k][j][i] + eps[I2[2]][I2[1]][I2[0]]);
          const double bf = 0.5 * (beta[k][j][i] + beta[I2[2]][I2[1]][I2[0]]);
          const double m  = rho * ef / dt;
          cols[0] = row;
          if (type_[l] == WALL) {
            vals[0] = 1.0;
            nc      = 1;
          } else if (type_[l] == SOLID) {
            vals[0] = m + bib;
            nc      = 1;
          } else if (type_[l] == FORCING) {
            const Forcing &fo = forcing_[forcing_of_[l]];
            vals[0]           = m + bib;
            nc                = 1;
            if (fo.w > 0.0) {
              cols[1] = {k + fo.di[2], j + fo.di[1], i + fo.di[0], c};
              vals[1] = -bib * fo.w;
              nc      = 2;
            }
          } else {
            Nb nbs[6];
            VISCOUS_NEIGHBOURS(c, i, j, k, eps, nbs);
            double diag = m + bf;
            nc          = 1;
            if (!p_.viscous_implicit) {
              vals[0] = diag; // explicit viscosity: only the mass and the drag are implicit
              PetscCall(MatSetValuesStencil(Am_, 1, &row, nc, cols, vals, ADD_VALUES));
              continue;
            }
            for (auto &nb : nbs) {
              if (nb.kind == NB_UNKNOWN) {
                diag += nb.a;
                cols[nc] = {nb.J[2], nb.J[1], nb.J[0], c};
                vals[nc] = -nb.a;
                ++nc;
              } else if (nb.kind == NB_KNOWN) diag += nb.a;
              else if (nb.kind == NB_REFLECT) {
                // quadratic ghost u_g = (8 u_b - 6 u_P + u_opp)/3, u_opp the neighbour away from the wall
                diag += 3.0 * nb.a;
                PetscInt O[3] = {i, j, k};
                for (int e = 0; e < 3; ++e) O[e] += (O[e] - nb.J[e]);
                cols[nc] = {O[2], O[1], O[0], c};
                vals[nc] = -nb.a / 3.0;
                ++nc;
              }
            }
            vals[0] = diag;
          }
          PetscCall(MatSetValuesStencil(Am_, 1, &row, nc, cols, vals, ADD_VALUES)); // ADD: a column may appear twice
        }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecRestoreArrayRead(da_s_, betaloc_, &beta));
  PetscCall(MatAssemblyBegin(Am_, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(Am_, MAT_FINAL_ASSEMBLY));
  PetscCall(KSPSetOperators(kspm_, Am_, Am_));
  momentum_dirty_ = false;
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::assemble_pressure()
{
  PetscFunctionBeginUser;
  const PetscScalar ***eps, ***beta;
  PetscCall(DMDAVecGetArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecGetArrayRead(da_s_, betaloc_, &beta));
  PetscCall(MatZeroEntries(Ap_));
  const double V = h_[0] * h_[1] * h_[2];
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
        MatStencil  row = {k, j, i, 0}, cols[7];
        PetscScalar vals[7];
        PetscInt    nc   = 1;
        double      diag = 0.0;
        for (int d = 0; d < 3; ++d)
          for (int s = -1; s <= 1; s += 2) {
            PetscInt J[3] = {i, j, k};
            J[d] += s;
            if (J[d] < 0 || J[d] >= n_[d]) continue; // box walls: the face velocity is given
            const double ef = 0.5 * (eps[k][j][i] + eps[J[2]][J[1]][J[0]]), bf = 0.5 * (beta[k][j][i] + beta[J[2]][J[1]][J[0]]);
            const double c  = ef * drag_factor(ef, bf) * V / (h_[d] * h_[d]);
            diag += c;
            cols[nc] = {J[2], J[1], J[0], 0};
            vals[nc] = -c;
            ++nc;
          }
        cols[0] = row;
        vals[0] = diag;
        PetscCall(MatSetValuesStencil(Ap_, 1, &row, nc, cols, vals, INSERT_VALUES));
      }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecRestoreArrayRead(da_s_, betaloc_, &beta));
  PetscCall(MatAssemblyBegin(Ap_, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(Ap_, MAT_FINAL_ASSEMBLY));
  PetscCall(KSPSetOperators(kspp_, Ap_, Ap_));
  pressure_dirty_ = false;
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::momentum_rhs(double t, double omega, Vec b)
{
  PetscFunctionBeginUser;
  // Uloc_ holds u^n with its ghosts filled; epsloc_, betaloc_ are current
  PetscCall(scalar_to_local(da_s_, Pdyn_, Sloc_));
  PetscCall(DMGlobalToLocal(da_v_, f_, INSERT_VALUES, floc_));
  const PetscScalar ***eps, ***pd, ****u, ****f;
  PetscScalar ****rhs;
  PetscCall(DMDAVecGetArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecGetArrayRead(da_s_, Sloc_, &pd));
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, floc_, &f));
  PetscCall(DMDAVecGetArrayDOF(da_v_, b, &rhs));
  const double rho = p_.density, dt = p_.dt, bib = p_.ib_stiffness * rho / dt, mu = p_.viscosity;
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          const size_t   l    = lidx(c, i, j, k);
          const PetscInt I[3] = {i, j, k};
          PetscInt       I2[3] = {i, j, k};
          I2[c] += 1;
          double x[3];
          position(c, i, j, k, x);
          const double ef = 0.5 * (eps[k][j][i] + eps[I2[2]][I2[1]][I2[0]]);
          const double m  = rho * ef / dt;
          const double un = u[k][j][i][c];
          if (type_[l] == WALL) {
            double ub[3];
            boundary_value(t + dt, omega, x, ub);
            rhs[k][j][i][c] = ub[c];
            continue;
          }
          if (type_[l] == SOLID) {
            double us[3];
            solid_velocity(omega, x, us);
            rhs[k][j][i][c] = m * un + bib * us[c];
            continue;
          }
          if (type_[l] == FORCING) {
            const Forcing &fo = forcing_[forcing_of_[l]];
            double         uw[3] = {0, 0, 0};
            if (fo.outer) drum_.wall_velocity(omega, fo.xw[0], fo.xw[1], uw);
            rhs[k][j][i][c] = m * un + bib * (1.0 - fo.w) * uw[c];
            continue;
          }
          // fluid point
          auto U = [&](int cc, PetscInt di, PetscInt dj, PetscInt dk) { return (double)u[k + dk][j + dj][i + di][cc]; };
          auto E = [&](PetscInt di, PetscInt dj, PetscInt dk) { return (double)eps[k + dk][j + dj][i + di]; };
          PetscInt ec[3] = {0, 0, 0};
          ec[c]          = 1;
          double r       = m * un - ef * (pd[I2[2]][I2[1]][I2[0]] - pd[k][j][i]) / h_[c];
          r += 0.5 * (f[k][j][i][c] + f[I2[2]][I2[1]][I2[0]][c]);
          double A = 0.0, T = 0.0;
          for (int d = 0; d < 3; ++d) {
            PetscInt ed[3] = {0, 0, 0};
            ed[d]          = 1;
            double Vp, Vm;
            if (d == c) {
              Vp = 0.5 * (un + U(c, ec[0], ec[1], ec[2]));
              Vm = 0.5 * (U(c, -ec[0], -ec[1], -ec[2]) + un);
            } else {
              Vp = 0.5 * (U(d, 0, 0, 0) + U(d, ec[0], ec[1], ec[2]));
              Vm = 0.5 * (U(d, -ed[0], -ed[1], -ed[2]) + U(d, ec[0] - ed[0], ec[1] - ed[1], ec[2] - ed[2]));
            }
            if (p_.advection != Advection::none) {
              const double um2 = U(c, -2 * ed[0], -2 * ed[1], -2 * ed[2]), um1 = U(c, -ed[0], -ed[1], -ed[2]);
              const double up1 = U(c, ed[0], ed[1], ed[2]), up2 = U(c, 2 * ed[0], 2 * ed[1], 2 * ed[2]);
              const double qp = face_value(p_.advection, um1, un, up1, up2, Vp);
              const double qm = face_value(p_.advection, um2, um1, un, up1, Vm);
              A += (Vp * qp - Vm * qm - un * (Vp - Vm)) / h_[d];
            }
            // explicit transpose part of div(eps tau): d/dx_d (eps mu du_d/dx_c)
            if (d == c) {
              T += (E(ec[0], ec[1], ec[2]) * (U(c, ec[0], ec[1], ec[2]) - un) - E(0, 0, 0) * (un - U(c, -ec[0], -ec[1], -ec[2]))) * mu / (h_[c] * h_[c]);
            } else {
              const double ep = 0.25 * (E(0, 0, 0) + E(ec[0], ec[1], ec[2]) + E(ed[0], ed[1], ed[2]) + E(ec[0] + ed[0], ec[1] + ed[1], ec[2] + ed[2]));
              const double em = 0.25 * (E(0, 0, 0) + E(ec[0], ec[1], ec[2]) + E(-ed[0], -ed[1], -ed[2]) + E(ec[0] - ed[0], ec[1] - ed[1], ec[2] - ed[2]));
              T += (ep * (U(d, ec[0], ec[1], ec[2]) - U(d, 0, 0, 0)) - em * (U(d, ec[0] - ed[0], ec[1] - ed[1], ec[2] - ed[2]) - U(d, -ed[0], -ed[1], -ed[2]))) * mu / (h_[c] * h_[d]);
            }
          }
          r += -rho * ef * A + T;
          if (!p_.viscous_implicit) {
            // explicit viscosity on u^n; the ghosts already hold the wall values (same quadratic
            // ghost as the implicit rows, so the steady states of the two schemes coincide)
            Nb nbs[6];
            VISCOUS_NEIGHBOURS(c, I[0], I[1], I[2], eps, nbs);
            for (auto &nb : nbs) r += nb.a * (u[nb.J[2]][nb.J[1]][nb.J[0]][c] - un);
            rhs[k][j][i][c] = r;
            continue;
          }
          // known wall values enter only next to the box walls and the caps
          const bool near_wall = I[0] == 0 || I[1] == 0 || I[2] == 0 || I[0] >= n_[0] - 2 || I[1] >= n_[1] - 2 || I[2] >= n_[2] - 2;
          if (!near_wall) {
            rhs[k][j][i][c] = r;
            continue;
          }
          Nb nbs[6];
          VISCOUS_NEIGHBOURS(c, I[0], I[1], I[2], eps, nbs);
          for (auto &nb : nbs) {
            if (nb.kind == NB_KNOWN || nb.kind == NB_REFLECT) {
              double ub[3];
              boundary_value(t + dt, omega, nb.xb, ub);
              r += (nb.kind == NB_KNOWN ? 1.0 : 8.0 / 3.0) * nb.a * ub[c];
            }
          }
          rhs[k][j][i][c] = r;
        }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecRestoreArrayRead(da_s_, Sloc_, &pd));
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, floc_, &f));
  PetscCall(DMDAVecRestoreArrayDOF(da_v_, b, &rhs));
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::divergence(Vec U, Vec div, double t, double omega)
{
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocal(da_v_, U, INSERT_VALUES, Uloc_));
  PetscCall(fill_ghosts(Uloc_, t, omega));
  const PetscScalar ***eps, ****u;
  PetscScalar ***dv;
  PetscCall(DMDAVecGetArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(DMDAVecGetArray(da_s_, div, &dv));
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
        double s = 0.0;
        for (int c = 0; c < 3; ++c) {
          PetscInt P[3] = {i, j, k}, M[3] = {i, j, k};
          P[c] += 1;
          M[c] -= 1;
          const double e0 = eps[k][j][i], ep = eps[P[2]][P[1]][P[0]], em = eps[M[2]][M[1]][M[0]];
          s += (0.5 * (e0 + ep) * u[k][j][i][c] - 0.5 * (e0 + em) * u[M[2]][M[1]][M[0]][c]) / h_[c];
        }
        dv[k][j][i] = s;
      }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(DMDAVecRestoreArray(da_s_, div, &dv));
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::check_ksp(KSP ksp, const char *name)
{
  PetscFunctionBeginUser;
  KSPConvergedReason reason;
  PetscCall(KSPGetConvergedReason(ksp, &reason));
  if (reason < 0) {
    KSPType  kt;
    PCType   pt;
    PC       pc;
    PetscInt its;
    PetscCall(KSPGetType(ksp, &kt));
    PetscCall(KSPGetPC(ksp, &pc));
    PetscCall(PCGetType(pc, &pt));
    PetscCall(KSPGetIterationNumber(ksp, &its));
    SETERRQ(comm_, PETSC_ERR_NOT_CONVERGED, "fluid %s solve (KSP prefix %s_, %s + %s) diverged: %s after %" PetscInt_FMT " iterations", name, name, kt, pt, KSPConvergedReasons[reason], its);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::update_pressure_total()
{
  PetscFunctionBeginUser;
  const PetscScalar ***pd;
  PetscScalar ***pt;
  PetscCall(DMDAVecGetArrayRead(da_s_, Pdyn_, &pd));
  PetscCall(DMDAVecGetArray(da_s_, P_, &pt));
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
        double x[3];
        cell_centre(i, j, k, x);
        double hyd = 0.0;
        for (int d = 0; d < 3; ++d) hyd += p_.density * g_[d] * (x[d] - xc_[d]);
        pt[k][j][i] = pd[k][j][i] + hyd;
      }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, Pdyn_, &pd));
  PetscCall(DMDAVecRestoreArray(da_s_, P_, &pt));
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------------------------------------
// the step

PetscErrorCode FluidSolver::step(double t, double omega)
{
  PetscFunctionBeginUser;
  const double rho = p_.density, dt = p_.dt, V = h_[0] * h_[1] * h_[2];
  t_last_     = t + dt;
  omega_last_ = omega;
  double w0 = MPI_Wtime();
  PetscCall(PetscLogStagePush(stage_momentum));
  PetscCall(PetscLogEventBegin(event_momentum, 0, 0, 0, 0));
  if (momentum_dirty_) PetscCall(assemble_momentum());
  PetscCall(DMGlobalToLocal(da_v_, U_, INSERT_VALUES, Uloc_));
  PetscCall(fill_ghosts(Uloc_, t + dt, omega));
  PetscCall(momentum_rhs(t, omega, bm_));
  PetscCall(VecCopy(U_, Ustar_));
  PetscCall(KSPSolve(kspm_, bm_, Ustar_));
  PetscCall(check_ksp(kspm_, "momentum"));
  PetscCall(KSPGetIterationNumber(kspm_, &stats_.momentum_its));
  PetscCall(PetscLogEventEnd(event_momentum, 0, 0, 0, 0));
  PetscCall(PetscLogStagePop());

  double w1 = MPI_Wtime();
  PetscCall(PetscLogStagePush(stage_pressure));
  PetscCall(PetscLogEventBegin(event_pressure, 0, 0, 0, 0));
  if (pressure_dirty_) PetscCall(assemble_pressure());
  PetscCall(divergence(Ustar_, div_, t + dt, omega));
  // rhs of -div(eps grad phi) V = -(rho/dt) V (div(eps u*) + d(eps)/dt)
  PetscCall(VecCopy(div_, bp_));
  if (p_.deps_dt) {
    PetscCall(VecAXPY(bp_, 1.0 / dt, eps_));
    PetscCall(VecAXPY(bp_, -1.0 / dt, eps_old_));
  }
  PetscCall(VecNorm(bp_, NORM_INFINITY, &stats_.div_star_max));
  PetscCall(VecScale(bp_, -rho * V / dt));
  PetscCall(MatNullSpaceRemove(nullsp_, bp_));
  PetscCall(VecSet(phi_, 0.0));
  PetscCall(KSPSolve(kspp_, bp_, phi_));
  PetscCall(check_ksp(kspp_, "pressure"));
  PetscCall(KSPGetIterationNumber(kspp_, &stats_.pressure_its));
  PetscCall(MatNullSpaceRemove(nullsp_, phi_));
  PetscCall(PetscLogEventEnd(event_pressure, 0, 0, 0, 0));

  PetscCall(PetscLogEventBegin(event_project, 0, 0, 0, 0));
  PetscCall(scalar_to_local(da_s_, phi_, Sloc_));
  {
    const PetscScalar ***ph, ****us, ***ep, ***be;
    PetscScalar ****u;
    PetscCall(DMDAVecGetArrayRead(da_s_, epsloc_, &ep));
    PetscCall(DMDAVecGetArrayRead(da_s_, betaloc_, &be));
    PetscCall(DMDAVecGetArrayRead(da_s_, Sloc_, &ph));
    PetscCall(DMDAVecGetArrayDOFRead(da_v_, Ustar_, &us));
    PetscCall(DMDAVecGetArrayDOF(da_v_, U_, &u));
    double cfl = 0.0;
    for (PetscInt k = zs_; k < zs_ + zm_; ++k)
      for (PetscInt j = ys_; j < ys_ + ym_; ++j)
        for (PetscInt i = xs_; i < xs_ + xm_; ++i)
          for (int c = 0; c < 3; ++c) {
            PetscInt I2[3] = {i, j, k};
            I2[c] += 1;
            double v = us[k][j][i][c];
            if (type_[lidx(c, i, j, k)] != WALL) {
              const double ef = 0.5 * (ep[k][j][i] + ep[I2[2]][I2[1]][I2[0]]), bf = 0.5 * (be[k][j][i] + be[I2[2]][I2[1]][I2[0]]);
              v -= dt / rho * drag_factor(ef, bf) * (ph[I2[2]][I2[1]][I2[0]] - ph[k][j][i]) / h_[c];
            }
            u[k][j][i][c] = v;
            cfl           = std::max(cfl, std::fabs(v) * dt / h_[c]);
          }
    PetscCall(DMDAVecRestoreArrayRead(da_s_, epsloc_, &ep));
    PetscCall(DMDAVecRestoreArrayRead(da_s_, betaloc_, &be));
    PetscCall(DMDAVecRestoreArrayRead(da_s_, Sloc_, &ph));
    PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, Ustar_, &us));
    PetscCall(DMDAVecRestoreArrayDOF(da_v_, U_, &u));
    PetscCall(MPIU_Allreduce(&cfl, &stats_.cfl, 1, MPI_DOUBLE, MPI_MAX, comm_));
  }
  PetscCall(VecAXPY(Pdyn_, 1.0, phi_));
  PetscCall(update_pressure_total());
  // divergence after projection, with the d(eps)/dt term: zero up to the KSP tolerance
  PetscCall(divergence(U_, div_, t + dt, omega));
  if (p_.deps_dt) {
    PetscCall(VecAXPY(div_, 1.0 / dt, eps_));
    PetscCall(VecAXPY(div_, -1.0 / dt, eps_old_));
  }
  PetscReal nmax, n2;
  PetscCall(VecNorm(div_, NORM_INFINITY, &nmax));
  PetscCall(VecNorm(div_, NORM_2, &n2));
  stats_.div_max = nmax;
  stats_.div_l2  = n2 * std::sqrt(V / (2.0 * drum_.radius * 2.0 * drum_.radius * drum_.length));
  PetscCall(VecCopy(eps_, eps_old_));
  stepped_ = true;
  PetscCall(PetscLogEventEnd(event_project, 0, 0, 0, 0));
  PetscCall(PetscLogStagePop());
  stats_.t_momentum = w1 - w0;
  stats_.t_pressure = MPI_Wtime() - w1;
  PetscCheck(std::isfinite(stats_.cfl) && stats_.cfl <= 1.0, comm_, PETSC_ERR_FP, "fluid step at t = %g s went unstable: CFL max|u| dt/h = %g > 1 (-fluid_dt = %g s); reduce -fluid_dt", t + dt, stats_.cfl, dt);
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------------------------------------
// derived fields and diagnostics

PetscErrorCode FluidSolver::cell_velocity(Vec *out)
{
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocal(da_v_, U_, INSERT_VALUES, Uloc_));
  PetscCall(fill_ghosts(Uloc_, t_last_, omega_last_));
  const PetscScalar ****u;
  PetscScalar ****cu;
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(DMDAVecGetArrayDOF(da_v_, cellu_, &cu));
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          PetscInt M[3] = {i, j, k};
          M[c] -= 1;
          cu[k][j][i][c] = 0.5 * (u[k][j][i][c] + u[M[2]][M[1]][M[0]][c]);
        }
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(DMDAVecRestoreArrayDOF(da_v_, cellu_, &cu));
  *out = cellu_;
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::pressure_gradient(Vec *out)
{
  PetscFunctionBeginUser;
  PetscCall(scalar_to_local(da_s_, Pdyn_, Sloc_));
  const PetscScalar ***pd;
  PetscScalar ****gp;
  PetscCall(DMDAVecGetArrayRead(da_s_, Sloc_, &pd));
  PetscCall(DMDAVecGetArrayDOF(da_v_, gradp_, &gp));
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          PetscInt P[3] = {i, j, k}, M[3] = {i, j, k};
          const PetscInt I[3] = {i, j, k};
          P[c] += 1;
          M[c] -= 1;
          // central inside, one-sided on the box walls
          const double span = (I[c] == 0 || I[c] == n_[c] - 1) ? h_[c] : 2.0 * h_[c];
          gp[k][j][i][c]    = (pd[P[2]][P[1]][P[0]] - pd[M[2]][M[1]][M[0]]) / span + p_.density * g_[c];
        }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, Sloc_, &pd));
  PetscCall(DMDAVecRestoreArrayDOF(da_v_, gradp_, &gp));
  *out = gradp_;
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::velocity_gradient(Vec *grad)
{
  PetscFunctionBeginUser;
  DM da9;
  PetscCall(DMDACreateCompatibleDMDA(da_s_, 9, &da9));
  PetscCall(DMCreateGlobalVector(da9, grad));
  PetscCall(DMDestroy(&da9)); // the Vec keeps its DM
  PetscCall(DMGlobalToLocal(da_v_, U_, INSERT_VALUES, Uloc_));
  PetscCall(fill_ghosts(Uloc_, t_last_, omega_last_));
  const PetscScalar ****u;
  PetscScalar       *g;
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(VecGetArray(*grad, &g));
  size_t q = 0;
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int a = 0; a < 3; ++a) {
          auto ucell = [&](PetscInt ii, PetscInt jj, PetscInt kk) {
            PetscInt M[3] = {ii, jj, kk};
            M[a] -= 1;
            return 0.5 * (u[kk][jj][ii][a] + u[M[2]][M[1]][M[0]][a]);
          };
          for (int b = 0; b < 3; ++b, ++q) {
            PetscInt P[3] = {i, j, k}, M[3] = {i, j, k};
            if (a == b) {
              M[a] -= 1;
              g[q] = (u[k][j][i][a] - u[M[2]][M[1]][M[0]][a]) / h_[a];
            } else {
              P[b] += 1;
              M[b] -= 1;
              g[q] = (ucell(P[0], P[1], P[2]) - ucell(M[0], M[1], M[2])) / (2.0 * h_[b]);
            }
          }
        }
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(VecRestoreArray(*grad, &g));
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::velocity_error(const VelocityFn &exact, double t, double omega, double *l2, double *linf, PetscInt *n)
{
  PetscFunctionBeginUser;
  const PetscScalar ****u;
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, U_, &u));
  double loc[3] = {0, 0, 0}; // sum of squares, count, max
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          const unsigned char ty = type_[lidx(c, i, j, k)];
          if (ty == SOLID || ty == WALL) continue;
          double x[3], ue[3];
          position(c, i, j, k, x);
          exact(t, omega, x, ue);
          const double e = u[k][j][i][c] - ue[c];
          loc[0] += e * e;
          loc[1] += 1.0;
          loc[2] = std::max(loc[2], std::fabs(e));
        }
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, U_, &u));
  double glob[2], gmax;
  PetscCall(MPIU_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_SUM, comm_));
  PetscCall(MPIU_Allreduce(&loc[2], &gmax, 1, MPI_DOUBLE, MPI_MAX, comm_));
  *l2   = std::sqrt(glob[0] / std::max(glob[1], 1.0));
  *linf = gmax;
  if (n) *n = (PetscInt)glob[1];
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::kinetic_energy(double *ke)
{
  PetscFunctionBeginUser;
  Vec cu;
  PetscCall(cell_velocity(&cu));
  const PetscScalar ****u, ***e;
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, cu, &u));
  PetscCall(DMDAVecGetArrayRead(da_s_, eps_, &e));
  double s = 0.0;
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
        double x[3];
        cell_centre(i, j, k, x);
        if (!in_fluid(x[0], x[1])) continue;
        s += 0.5 * p_.density * e[k][j][i] * (u[k][j][i][0] * u[k][j][i][0] + u[k][j][i][1] * u[k][j][i][1] + u[k][j][i][2] * u[k][j][i][2]);
      }
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, cu, &u));
  PetscCall(DMDAVecRestoreArrayRead(da_s_, eps_, &e));
  s *= h_[0] * h_[1] * h_[2];
  PetscCall(MPIU_Allreduce(&s, ke, 1, MPI_DOUBLE, MPI_SUM, comm_));
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::fluid_volume(double *vol)
{
  PetscFunctionBeginUser;
  const PetscScalar ***e;
  PetscCall(DMDAVecGetArrayRead(da_s_, eps_, &e));
  double s = 0.0;
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
        double x[3];
        cell_centre(i, j, k, x);
        if (in_fluid(x[0], x[1])) s += e[k][j][i];
      }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, eps_, &e));
  s *= h_[0] * h_[1] * h_[2];
  PetscCall(MPIU_Allreduce(&s, vol, 1, MPI_DOUBLE, MPI_SUM, comm_));
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::destroy()
{
  PetscFunctionBeginUser;
  for (Vec *v : {&U_, &Ustar_, &Uloc_, &bm_, &P_, &Pdyn_, &phi_, &bp_, &div_, &Sloc_, &eps_, &eps_old_, &epsloc_, &beta_, &betaloc_, &f_, &floc_, &cellu_, &gradp_}) PetscCall(VecDestroy(v));
  PetscCall(MatDestroy(&Am_));
  PetscCall(MatDestroy(&Ap_));
  PetscCall(MatNullSpaceDestroy(&nullsp_));
  PetscCall(KSPDestroy(&kspm_));
  PetscCall(KSPDestroy(&kspp_));
  PetscCall(DMDestroy(&da_s_));
  PetscCall(DMDestroy(&da_v_));
  PetscCall(DMDestroy(&da_m_));
  type_.clear();
  forcing_.clear();
  forcing_of_.clear();
  PetscFunctionReturn(0);
}

} // namespace tumbler::fluid
