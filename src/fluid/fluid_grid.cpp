// Fluid grid: set-up (DMDAs, vectors, solvers), geometry, immersed-boundary classification, inputs, tear-down.
// The schemes and their orders are stated in include/tumbler/fluid/fluid_solver.hpp.
#include "fluid_stencil.hpp"
#include "tumbler/config/error.hpp"

#include <algorithm>
#include <cmath>

namespace tumbler::fluid {

using namespace detail;

// ---------------------------------------------------------------------------------------------
// geometry

void FluidSolver::position(int c, PetscInt i, PetscInt j, PetscInt k, double x[3]) const
{
  const PetscInt idx[3] = {i, j, k};
  for (int d = 0; d < 3; ++d) x[d] = x0_[d] + (idx[d] + (d == c ? 1.0 : 0.5)) * h_[d];
}

void FluidSolver::cell_centre(PetscInt i, PetscInt j, PetscInt k, double x[3]) const { position(-1, i, j, k, x); }

bool FluidSolver::holds_grains(PetscInt i, PetscInt j) const
{
  if (!p_.immersed_boundary) return true;
  return holds_[(size_t)(i + n_[0] * j)] != 0;
}

// Which section cells keep the grains' volume: those part of which lies inside the drum. In the
// closed projection this includes the cells the wall rows cut off: they are a band about a cell
// and a half thick along the wall, where the first layers of grains lie, and moving their volume
// inward packed a resting bed of the reduced drum to the -voidfrac_min clamp in every cell (and its
// clamped d(eps)/dt drove the fluid unstable with light grains). Their d(eps)/dt is masked out of
// the projection; grains there move with the wall, so it is small.
void FluidSolver::classify_grain_cells()
{
  holds_.assign((size_t)(n_[0] * n_[1]), 1);
  if (!p_.immersed_boundary) return;
  for (PetscInt j = 0; j < n_[1]; ++j)
    for (PetscInt i = 0; i < n_[0]; ++i) {
      // the point of the cell's section nearest the axis
      const double xl = x0_[0] + i * h_[0], yl = x0_[1] + j * h_[1];
      const double px = std::min(std::max(drum_.cx, xl), xl + h_[0]), py = std::min(std::max(drum_.cy, yl), yl + h_[1]);
      const bool   part_inside = (px - drum_.cx) * (px - drum_.cx) + (py - drum_.cy) * (py - drum_.cy) < drum_.radius * drum_.radius;
      holds_[(size_t)(i + n_[0] * j)] = part_inside;
    }
}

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
  PetscCall(detail::register_logging());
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
  PetscCall(VecDuplicate(U_, &divtau_));
  PetscCall(PetscObjectSetName((PetscObject)divtau_, "div_tau"));
  PetscCall(DMCreateLocalVector(da_v_, &Uloc_));
  PetscCall(VecDuplicate(U_, &fface_));
  PetscCall(VecDuplicate(U_, &bface_));
  PetscCall(VecDuplicate(U_, &bcorr_));
  PetscCall(VecDuplicate(U_, &beta3_));
  PetscCall(DMCreateLocalVector(da_v_, &bfaceloc_));
  PetscCall(DMCreateLocalVector(da_v_, &bcorrloc_));
  PetscCall(DMCreateGlobalVector(da_s_, &P_));
  PetscCall(PetscObjectSetName((PetscObject)P_, "p"));
  for (Vec *v : {&Pdyn_, &phi_, &bp_, &div_, &eps_, &eps_old_, &beta_}) PetscCall(VecDuplicate(P_, v));
  PetscCall(PetscObjectSetName((PetscObject)eps_, "eps"));
  PetscCall(DMCreateLocalVector(da_s_, &Sloc_));
  PetscCall(DMCreateLocalVector(da_s_, &epsloc_));
  PetscCall(VecSet(eps_, 1.0));
  PetscCall(VecSet(eps_old_, 1.0));
  PetscCall(VecSet(beta_, 0.0));
  PetscCall(VecSet(f_, 0.0));
  PetscCall(VecSet(fface_, 0.0));
  PetscCall(VecSet(bface_, 0.0));
  PetscCall(VecSet(bcorr_, 0.0));
  PetscCall(VecSet(U_, 0.0));
  PetscCall(VecSet(Pdyn_, 0.0));

  penalised_.assign((size_t)3 * n_[0] * n_[1], 0);
  for (int c = 0; c < 3; ++c)
    for (PetscInt j = 0; j < n_[1]; ++j)
      for (PetscInt i = 0; i < n_[0]; ++i) penalised_[(size_t)c * n_[0] * n_[1] + (size_t)(i + n_[0] * j)] = penalised_at(c, i, j, c == 2 ? 0 : n_[2] / 2);
  PetscCall(classify());
  classify_grain_cells();
  PetscCall(build_source_map());

  PetscCall(DMSetMatType(da_m_, MATAIJ));
  PetscCall(DMCreateMatrix(da_m_, &Am_));
  PetscCall(MatSetOption(Am_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  PetscCall(DMSetMatType(da_p, MATAIJ));
  PetscCall(DMCreateMatrix(da_p, &Ap_));
  PetscCall(DMDestroy(&da_p));
  PetscCall(build_pressure_nullspace());

  PetscCall(create_solvers());
  PetscCall(read_lazy_solver_options());
  PetscCall(update_pressure_total());
  PetscFunctionReturn(0);
}

// A momentum and a pressure KSP, configured from their prefixes (not yet given operators).
PetscErrorCode FluidSolver::new_solvers(KSP *m, KSP *p) const
{
  PetscFunctionBeginUser;
  PetscCall(KSPCreate(comm_, m));
  PetscCall(KSPSetOptionsPrefix(*m, "momentum_"));
  PetscCall(KSPSetType(*m, KSPGMRES));
  PetscCall(KSPSetTolerances(*m, 1e-10, 1e-50, PETSC_DEFAULT, 500));
  PetscCall(KSPSetInitialGuessNonzero(*m, PETSC_TRUE));
  // Jacobi: the momentum operator is the mass rho eps / dt plus the drag on its diagonal and only the
  // viscous coupling off it (mu eps / h^2: 1e-4 of the diagonal in water on 4 mm cells, 0.1 in a
  // 0.1 Pa s liquid), so a diagonal preconditioner converges in a few iterations and costs no
  // factorisation per CFD step (ILU's was a quarter of the momentum stage on the paper drum)
  PC pcm;
  PetscCall(KSPGetPC(*m, &pcm));
  PetscCall(PCSetType(pcm, PCJACOBI));
  PetscCall(KSPCreate(comm_, p));
  PetscCall(KSPSetOptionsPrefix(*p, "pressure_"));
  PetscCall(KSPSetType(*p, KSPCG));
  PC pc;
  PetscCall(KSPGetPC(*p, &pc));
  PetscCall(PCSetType(pc, PCGAMG)); // default: CG + smoothed-aggregation AMG (scales; options/ has others)
  if (p_.ib_closed_projection) {      // the wall rows cut off cells (identity rows): measured 33 -> 13 iterations
    PetscReal threshold = 0.02;
    PetscCall(PCGAMGSetThreshold(pc, &threshold, 1));
  }
  PetscCall(KSPSetTolerances(*p, 1e-10, 1e-50, PETSC_DEFAULT, 1000));
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::solver_tolerances(double *momentum_rtol, double *pressure_rtol) const
{
  PetscFunctionBeginUser;
  PetscReal rm = 0, rp = 0;
  PetscCall(KSPGetTolerances(kspm_, &rm, nullptr, nullptr, nullptr));
  PetscCall(KSPGetTolerances(kspp_, &rp, nullptr, nullptr, nullptr));
  *momentum_rtol = rm, *pressure_rtol = rp;
  PetscFunctionReturn(0);
}

// The two KSPs; the operators are (re)assembled and handed to them.
PetscErrorCode FluidSolver::create_solvers()
{
  PetscFunctionBeginUser;
  PetscCall(new_solvers(&kspm_, &kspp_));
  pressure_solves_ = 0;
  momentum_dirty_ = pressure_dirty_ = true;
  PetscCall(refresh_coefficients());
  PetscCall(assemble_momentum());
  PetscCall(assemble_pressure());
  PetscCall(KSPSetFromOptions(kspm_));
  PetscCall(KSPSetFromOptions(kspp_));
  PetscFunctionReturn(0);
}

// Some preconditioners read their options only when they are set up (block Jacobi its
// -pressure_sub_*), and the app refuses options nobody read right after set-up, before any work: a
// shipped recipe (options/pressure_cg_icc.opts) was refused. A throwaway pair of solvers is set up on
// the operators so that every option a recipe gives is read; the solvers the steps use are left as
// they are (a preconditioner set up once more would carry that set-up into its next ones, and a
// restarted run would then differ from an uninterrupted one).
PetscErrorCode FluidSolver::read_lazy_solver_options()
{
  PetscFunctionBeginUser;
  KSP m, p;
  PetscCall(new_solvers(&m, &p));
  PetscCall(KSPSetOperators(m, Am_, Am_));
  PetscCall(KSPSetOperators(p, Ap_, Ap_));
  PetscCall(KSPSetFromOptions(m));
  PetscCall(KSPSetFromOptions(p));
  PetscCall(KSPSetUp(m));
  PetscCall(KSPSetUp(p));
  PetscCall(KSPDestroy(&m));
  PetscCall(KSPDestroy(&p));
  PetscFunctionReturn(0);
}

bool FluidSolver::penalised_at(int c, PetscInt i, PetscInt j, PetscInt k) const
{
  const PetscInt I[3] = {i, j, k};
  if (!p_.immersed_boundary || I[c] < 0 || I[c] >= n_[c] - 1) return false; // box walls: given velocities, not penalised
  double x[3];
  position(c, i, j, k, x);
  if (!in_fluid(x[0], x[1])) return true;
  for (int d = 0; d < 2; ++d)
    for (int s = -1; s <= 1; s += 2) {
      double y[2] = {x[0], x[1]};
      y[d] += s * h_[d];
      if (!in_fluid(y[0], y[1])) return true;
    }
  return false;
}

bool FluidSolver::decoupled_cell(PetscInt i, PetscInt j, PetscInt k) const
{
  if (!p_.ib_closed_projection) return false;
  int faces = 0;
  for_each_coupled_face(i, j, k, [&](int, const PetscInt *, const PetscInt *) { ++faces; });
  return faces == 0;
}

// The pressure problem is pure Neumann: its null space is the constant over the cells it couples
// (all of them, or in the closed projection those the wall rows do not cut off).
PetscErrorCode FluidSolver::build_pressure_nullspace()
{
  PetscFunctionBeginUser;
  if (!p_.ib_closed_projection) {
    PetscCall(MatNullSpaceCreate(comm_, PETSC_TRUE, 0, nullptr, &nullsp_));
  } else {
    // coupled_ is kept: the projection masks its right-hand side and its residual with it
    Vec          z;
    PetscScalar ***a;
    PetscCall(DMCreateGlobalVector(da_s_, &coupled_));
    PetscCall(DMDAVecGetArray(da_s_, coupled_, &a));
    for (PetscInt k = zs_; k < zs_ + zm_; ++k)
      for (PetscInt j = ys_; j < ys_ + ym_; ++j)
        for (PetscInt i = xs_; i < xs_ + xm_; ++i) a[k][j][i] = decoupled_cell(i, j, k) ? 0.0 : 1.0;
    PetscCall(DMDAVecRestoreArray(da_s_, coupled_, &a));
    PetscCall(VecDuplicate(coupled_, &z));
    PetscCall(VecCopy(coupled_, z));
    PetscCall(VecNormalize(z, nullptr));
    PetscCall(MatNullSpaceCreate(comm_, PETSC_FALSE, 1, &z, &nullsp_));
    PetscCall(VecDestroy(&z));
    PetscCall(build_defect_transfer());
  }
  PetscCall(MatSetNullSpace(Ap_, nullsp_));
  PetscFunctionReturn(0);
}

// For every cell of the grid (cell_index), the natural index of the nearest cell of its section plane
// that has @p seed (itself if it has), by a breadth-first search from all such cells at once; -1 in a
// plane with none. Geometry only: every rank computes it for the whole grid.
std::vector<PetscInt> FluidSolver::nearest_in_plane(const std::function<bool(PetscInt, PetscInt, PetscInt)> &seed) const
{
  const PetscInt        nx = n_[0], ny = n_[1];
  std::vector<PetscInt> nearest((size_t)nx * ny * n_[2], -1), queue;
  for (PetscInt k = 0; k < n_[2]; ++k) {
    queue.clear();
    for (PetscInt j = 0; j < ny; ++j)
      for (PetscInt i = 0; i < nx; ++i)
        if (seed(i, j, k)) {
          const PetscInt q    = (PetscInt)cell_index(i, j, k);
          nearest[(size_t)q] = q;
          queue.push_back(q);
        }
    for (size_t h = 0; h < queue.size(); ++h) {
      const PetscInt q = queue[h], i = q % nx, j = (q / nx) % ny;
      const PetscInt nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (auto &b : nb) {
        if (b[0] < 0 || b[1] < 0 || b[0] >= nx || b[1] >= ny) continue;
        const size_t r = cell_index(b[0], b[1], k);
        if (nearest[r] >= 0) continue;
        nearest[r] = nearest[(size_t)q];
        queue.push_back((PetscInt)r);
      }
    }
  }
  return nearest;
}

// The closed projection keeps mass: the band's cells (cut off by the wall rows, not projected) carry
// fixed velocities and the grains' d(eps)/dt, so their continuity defect div(eps u) + d(eps)/dt is
// not zero; and since the box as a whole neither gains nor loses volume (its walls move rigidly with
// eps = 1 on them, the grains' volume is kept), the liquid's cells together carry exactly minus the
// band's defect. Each band cell hands its defect to the nearest cell of the liquid (the same
// section plane, breadth first over the section: the liquid the wall band displaces enters next to
// it), which makes the pressure problem compatible to round-off: the null-space removal then takes
// nothing away and the residual falls with the solver's tolerance (before, the sum was spread over
// the liquid as a uniform source). Dtransfer_ maps a cell vector to the liquid's: 1 on each liquid
// cell, 1 from each band cell to its receiver, zero rows on the band.
PetscErrorCode FluidSolver::build_defect_transfer()
{
  PetscFunctionBeginUser;
  // natural index of the receiving liquid cell, per cell
  const std::vector<PetscInt> receiver = nearest_in_plane([&](PetscInt i, PetscInt j, PetscInt k) { return !decoupled_cell(i, j, k); });
  PetscInt nloc;
  PetscCall(VecGetLocalSize(coupled_, &nloc));
  PetscCall(MatCreateAIJ(comm_, nloc, nloc, PETSC_DETERMINE, PETSC_DETERMINE, 4, nullptr, 4, nullptr, &Dtransfer_));
  PetscCall(MatSetOption(Dtransfer_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
  AO ao;
  PetscCall(DMDAGetAO(da_s_, &ao));
  std::vector<PetscInt> rows, cols;
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
        const PetscInt q = (PetscInt)cell_index(i, j, k);
        if (receiver[(size_t)q] < 0) continue; // a plane without liquid (no fluid at all): nothing to keep
        rows.push_back(receiver[(size_t)q]);
        cols.push_back(q);
      }
  PetscCall(AOApplicationToPetsc(ao, (PetscInt)rows.size(), rows.data()));
  PetscCall(AOApplicationToPetsc(ao, (PetscInt)cols.size(), cols.data()));
  for (size_t e = 0; e < rows.size(); ++e) PetscCall(MatSetValue(Dtransfer_, rows[e], cols[e], 1.0, ADD_VALUES));
  PetscCall(MatAssemblyBegin(Dtransfer_, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(Dtransfer_, MAT_FINAL_ASSEMBLY));
  PetscCall(VecDuplicate(coupled_, &defect_));
  PetscFunctionReturn(0);
}

bool FluidSolver::fluid_row(int c, PetscInt i, PetscInt j, PetscInt k) const
{
  const PetscInt I[3] = {i, j, k};
  return I[c] >= 0 && I[c] <= n_[c] - 2 && !penalised(c, i, j, k);
}

// The coupling hands the fluid a force density f and a drag coefficient beta per cell; the momentum
// rows live on the faces. Each cell's share goes to its own two faces of each component, half each,
// but only to faces that are fluid rows: a wall row (solid, forcing) or a box wall carries no momentum
// equation, and what landed there was dropped (up to a few per cent of the grains' drag next to the
// wall). A cell with one fluid face of a component gives that face all of it; a cell with none (the
// wall band: its grains read the liquid next to it) gives it to the nearest cell of its section plane
// that has one (breadth first). Every column of source_map_ sums to one, so the liquid receives the
// cell totals exactly (tests/coupling/test_momentum.cpp); the same map carries beta into the momentum
// rows, so that the implicit drag a face feels goes with the force it receives.
// The pressure correction's drag weight (own_map_) counts only a face's own cells: the liquid the
// correction moves across a face flows through the grains of the two cells it joins, not through the
// band's. Weighted with the band's beta too, a face next to the wall resisted the correction with the
// drag of up to three cells while the band's d(eps)/dt, handed to the same cell
// (build_defect_transfer), had to leave through it: the pressure that pushed it out grew with both,
// pushed the grains, whose motion changed eps, and that loop grew one cell in from the wall of the
// paper-scale POM-steel drum (bench/coupled_stability/pom_steel_blowup).
PetscErrorCode FluidSolver::build_source_map()
{
  PetscFunctionBeginUser;
  const PetscInt nx = n_[0], ny = n_[1];
  // donor[c][cell]: the cell whose faces of component c take this cell's share (itself if it has a fluid face)
  std::vector<PetscInt> donor[3];
  for (int c = 0; c < 3; ++c)
    donor[c] = nearest_in_plane([&](PetscInt i, PetscInt j, PetscInt k) {
      PetscInt L[3] = {i, j, k};
      L[c] -= 1;
      return fluid_row(c, i, j, k) || fluid_row(c, L[0], L[1], L[2]);
    });
  PetscInt nloc;
  PetscCall(VecGetLocalSize(U_, &nloc));
  std::vector<PetscInt>    rows[2], cols[2]; // [0] every cell's share, [1] the shares on a cell's own faces
  std::vector<PetscScalar> vals[2];
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          const PetscInt q = (PetscInt)cell_index(i, j, k), dq = donor[c][(size_t)q];
          if (dq < 0) continue; // a plane without a fluid row of this component: nothing can take it
          const PetscInt D[3] = {dq % nx, (dq / nx) % ny, dq / (nx * ny)};
          PetscInt       L[3] = {D[0], D[1], D[2]};
          L[c] -= 1;
          const bool up = fluid_row(c, D[0], D[1], D[2]), down = fluid_row(c, L[0], L[1], L[2]);
          const double w = up && down ? 0.5 : 1.0;
          for (int m = 0; m < (dq == q ? 2 : 1); ++m) {
            if (up) rows[m].push_back(3 * dq + c), cols[m].push_back(3 * q + c), vals[m].push_back(w);
            if (down) rows[m].push_back(3 * (PetscInt)cell_index(L[0], L[1], L[2]) + c), cols[m].push_back(3 * q + c), vals[m].push_back(w);
          }
        }
  AO ao;
  PetscCall(DMDAGetAO(da_v_, &ao));
  for (int m = 0; m < 2; ++m) {
    Mat *A = m == 0 ? &source_map_ : &own_map_;
    PetscCall(MatCreateAIJ(comm_, nloc, nloc, PETSC_DETERMINE, PETSC_DETERMINE, 4, nullptr, 4, nullptr, A));
    PetscCall(MatSetOption(*A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
    PetscCall(AOApplicationToPetsc(ao, (PetscInt)rows[m].size(), rows[m].data()));
    PetscCall(AOApplicationToPetsc(ao, (PetscInt)cols[m].size(), cols[m].data()));
    for (size_t e = 0; e < rows[m].size(); ++e) PetscCall(MatSetValue(*A, rows[m][e], cols[m][e], vals[m][e], ADD_VALUES));
    PetscCall(MatAssemblyBegin(*A, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(*A, MAT_FINAL_ASSEMBLY));
  }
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
  if (p_.immersed_boundary) {
    // eps = 1 where no grain's volume is kept (holds_grains): cells wholly outside the drum. Cells
    // cut by the wall keep the grains' share: grains there move with the wall, so their d(eps)/dt is what the solid
    // velocity carries and the projection stays consistent.
    PetscScalar ***e;
    PetscCall(DMDAVecGetArray(da_s_, eps_, &e));
    for (PetscInt k = zs_; k < zs_ + zm_; ++k)
      for (PetscInt j = ys_; j < ys_ + ym_; ++j)
        for (PetscInt i = xs_; i < xs_ + xm_; ++i)
          if (!holds_grains(i, j)) e[k][j][i] = 1.0;
    PetscCall(DMDAVecRestoreArray(da_s_, eps_, &e));
  }
  if (!stepped_) PetscCall(VecCopy(eps_, eps_old_)); // before the first step there is no history: no d(eps)/dt (eps_: with the cells outside the drum at 1)
  PetscReal mn, mx;
  PetscCall(VecMin(eps_, nullptr, &mn));
  PetscCall(VecMax(eps_, nullptr, &mx));
  PetscCheck(mn > 0.0 && mx <= 1.0 + 1e-12, comm_, PETSC_ERR_ARG_OUTOFRANGE, "fluid fraction out of range: min %g, max %g (allowed (0, 1])", (double)mn, (double)mx);
  PetscCall(refresh_coefficients());
  momentum_dirty_ = pressure_dirty_ = true;
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::restore_state(const State &st)
{
  PetscFunctionBeginUser;
  PetscCall(VecCopy(st.velocity, U_));
  PetscCall(VecCopy(st.dynamic_pressure, Pdyn_));
  PetscCall(VecCopy(st.fluid_fraction, eps_old_));
  PetscCall(VecCopy(st.fluid_fraction, eps_));
  t_last_     = st.time;
  omega_last_ = st.omega;
  stepped_    = st.stepped;
  PetscCall(refresh_coefficients());
  momentum_dirty_ = pressure_dirty_ = true;
  PetscCall(update_pressure_total());
  PetscFunctionReturn(0);
}

// GAMG keeps its interpolation (and the state of its random eigenvalue estimates) across
// set-ups; only new solvers are built exactly as those of a fresh run.
PetscErrorCode FluidSolver::reset_preconditioners()
{
  PetscFunctionBeginUser;
  PetscCall(KSPDestroy(&kspm_));
  PetscCall(KSPDestroy(&kspp_));
  PetscCall(create_solvers());
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::set_momentum_source(Vec beta, Vec f)
{
  PetscFunctionBeginUser;
  if (beta) PetscCall(VecCopy(beta, beta_));
  else PetscCall(VecSet(beta_, 0.0));
  if (f) PetscCall(VecCopy(f, f_));
  else PetscCall(VecSet(f_, 0.0));
  PetscCall(MatMult(source_map_, f_, fface_)); // onto the fluid rows (build_source_map)
  for (PetscInt c = 0; c < 3; ++c) PetscCall(VecStrideScatter(beta_, c, beta3_, INSERT_VALUES));
  PetscCall(MatMult(source_map_, beta3_, bface_));
  PetscCall(MatMult(own_map_, beta3_, bcorr_)); // the pressure correction's weight: the face's own cells
  PetscCall(refresh_coefficients());
  momentum_dirty_ = pressure_dirty_ = true; // the drag also weights the pressure correction
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::set_solid_mobility(Vec q)
{
  PetscFunctionBeginUser;
  if (!mob_) {
    PetscCall(VecDuplicate(eps_, &mob_));
    PetscCall(DMCreateLocalVector(da_s_, &mobloc_));
  }
  PetscCall(VecCopy(q, mob_));
  PetscCall(scalar_to_local(da_s_, mob_, mobloc_));
  pressure_dirty_ = true;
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

// eps and beta change only through setup and the two setters: their ghosted copies are
// refreshed there, once, for every assembly and step that reads them.
PetscErrorCode FluidSolver::refresh_coefficients()
{
  PetscFunctionBeginUser;
  PetscCall(scalar_to_local(da_s_, eps_, epsloc_));
  PetscCall(DMGlobalToLocal(da_v_, bface_, INSERT_VALUES, bfaceloc_));
  PetscCall(DMGlobalToLocal(da_v_, bcorr_, INSERT_VALUES, bcorrloc_));
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------------------------------------
// tear-down

PetscErrorCode FluidSolver::destroy()
{
  PetscFunctionBeginUser;
  for (Vec *v : {&U_, &Ustar_, &Uloc_, &bm_, &P_, &Pdyn_, &phi_, &bp_, &div_, &Sloc_, &eps_, &eps_old_, &epsloc_, &beta_, &beta3_, &bface_, &bfaceloc_, &bcorr_, &bcorrloc_, &mob_, &mobloc_, &f_, &fface_, &cellu_, &gradp_, &divtau_}) PetscCall(VecDestroy(v));
  PetscCall(MatDestroy(&Am_));
  PetscCall(MatDestroy(&Ap_));
  PetscCall(MatDestroy(&source_map_));
  PetscCall(MatDestroy(&own_map_));
  PetscCall(MatNullSpaceDestroy(&nullsp_));
  PetscCall(VecDestroy(&coupled_));
  PetscCall(VecDestroy(&defect_));
  PetscCall(MatDestroy(&Dtransfer_));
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
