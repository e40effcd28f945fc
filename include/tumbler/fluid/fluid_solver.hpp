/// @file
/// @brief The fluid phase of the drum: locally averaged incompressible Navier-Stokes on a DMDA
/// over the drum's bounding box, with a rotating-wall immersed boundary.
///
/// Equations (docs/physics.md section 2; paper Eq. 1-2), with eps the fluid fraction:
///   d(eps)/dt + div(eps u) = 0
///   eps rho (du/dt + u.grad u) = -eps grad p + div(eps tau) + eps rho g + f - beta u
/// with the Newtonian stress tau = mu (grad u + grad u^T - (2/3) (div u) I) (the interstitial u is not
/// solenoidal where eps varies). f [N/m3] and beta [kg/m3/s] come from the coupling (set_momentum_source); the coupling
/// puts beta u_p into f, so the fluid sees beta (u_p - u) with the -beta u part implicit.
///
/// Discretisation:
/// - MAC (staggered) grid: p, eps, beta at cell centres, u_x, u_y, u_z at the faces; 2nd order
///   in space on the interior.
/// - Time: incremental pressure-correction projection (Van Kan / Goda). Predictor: backward
///   Euler for viscosity (div(eps mu grad u), implicit, KSP prefix momentum_; -fluid_viscous_scheme
///   explicit puts it on u^n under the limit nu dt sum(1/h^2) <= 1/2, checked at set-up) and for the drag
///   beta; the transpose and dilatation parts div(eps mu grad u^T) - (2/3) grad(eps mu div u) (non-zero
///   only where eps varies) and the
///   advection are explicit. Projection: div(eps a grad phi) = rho/dt (div(eps u*) + d(eps)/dt),
///   KSP prefix pressure_, constant null space attached; u = u* - a dt/rho grad phi, p += phi, with
///   a = 1/(1 + beta dt/(eps rho)) on each face: the implicit drag also resists the correction, so
///   that a stiff drag (dense bed) does not limit the step (a = 1 without drag: div(eps grad phi)).
///   The beta in a is that of the face's own two cells: the wall band's, which its nearest fluid rows
///   take into their momentum equation (build_source_map), does not resist the liquid that crosses them.
///   First order in time; the steady states the tests check carry no time error.
/// - Advection: conservative flux form minus u div(u), upwind-biased face values with van Leer
///   limited slopes by default (-fluid_advection).
/// - Gravity enters through the pressure: the solver carries p_dyn = p - rho g.(x - x_c), so a
///   fluid at rest under gravity stays at rest exactly; pressure() returns p = p_dyn + rho g.(x - x_c)
///   with x_c the drum centre (0, 0, W/2 in the drum frame).
/// - Immersed boundary: sharp-interface direct forcing (Fadlun et al. 2000, J. Comput. Phys. 161):
///   at each velocity point inside the fluid with a grid neighbour in the solid, the velocity is
///   the linear interpolation between the wall point (where the grid line crosses the cylinder,
///   wall velocity omega x r) and the next fluid point: second order in space. Points in the solid
///   follow the solid velocity (omega x r outside the drum, 0 in a fixed core). Both are imposed
///   implicitly as a stiff penalty K rho/dt in the predictor (K = -fluid_ib_stiffness), which keeps
///   the whole-box projection consistent (a steady state exists, the divergence is at the KSP
///   tolerance in every cell). With grains the projection is closed (-fluid_ib_projection closed): the
///   wall rows are fixed velocities it neither corrects nor lets phi through; there the forcing takes
///   its fluid partner's projected velocity of the last step (explicit: built from the predicted one,
///   the wall flux and the pressure fed each other and some grids amplified it), and each cell the
///   wall rows cut off hands its continuity defect to the nearest cell of the liquid, so that the
///   pressure problem is compatible and mass is kept to the solver's tolerance. End caps: no-slip walls moving with omega x r, through a quadratic
///   ghost value (second order, also for the pressure next to the wall).
/// - Observed orders (tests/fluid): steady Taylor-Green box, velocity ~4 (superconvergent on that
///   symmetric field) and pressure 2.2-2.4; Taylor-Couette between two immersed cylinders 1.4-2.0
///   pairwise, 1.7 over a factor 4 in h. Solid-body rotation is reproduced exactly.
///   viscous_stress_divergence: 1.94-1.98 (max norm, off the box walls) on three plane waves.
/// - Cells wholly outside the drum hold eps = 1 (set_fluid_fraction enforces it: no grain reaches
///   them); cells cut by the wall keep the fluid fraction they are given. The box's side walls lie
///   in the rotating solid: their faces take eps = 1 in div(eps u), so that the rigid velocity's
///   fluxes through them balance whatever the grains in the cells beside them.
#pragma once
#include "tumbler/config/drum.hpp"
#include "tumbler/fluid/fluid_params.hpp"
#include "tumbler/fluid/matrix_slots.hpp"

#include <petscdmda.h>
#include <petscksp.h>

#include <functional>
#include <string>
#include <vector>

namespace tumbler::fluid {

/// Velocity field u(x) [m/s] at time t with wall speed omega.
using VelocityFn = std::function<void(double t, double omega, const double x[3], double u[3])>;

/// Diagnostics of the last step.
struct StepStats {
  PetscInt pressure_its = 0, momentum_its = 0;
  double   div_max = 0;   ///< max over cells of |div(eps u) + d(eps)/dt| after projection [1/s] (on the steps that compute it: set_residual_wanted)
  double   div_l2  = 0;   ///< volume-weighted L2 norm of the same [1/s]
  double   div_star_max = 0; ///< the same for the predicted velocity u*, before projection [1/s]
  double   cfl     = 0;   ///< max |u_c| dt / h_c after the step
  double   cfl_at[3] = {0, 0, 0}; ///< where: the centre of the face with the largest CFL [m]
  double   cfl_speed = 0;         ///< the velocity component there [m/s]
  int      cfl_component = 0;     ///< which component (0, 1, 2: x, y, z)
  double   t_momentum = 0, t_pressure = 0; ///< wall time of the predictor and of the pressure solve + projection [s]
};

class FluidSolver {
public:
  FluidSolver() = default;
  FluidSolver(const FluidSolver &)            = delete;
  FluidSolver &operator=(const FluidSolver &) = delete;
  ~FluidSolver() = default; // no PETSc work here: call destroy()

  /// Builds the grid (cell -fluid_cell over the bounding box [cx-R, cx+R] x [cy-R, cy+R] x [0, W]),
  /// the operators and the solvers; checks the CFL (omega R dt/h <= cfl_max, omega from drum.rpm).
  PetscErrorCode setup(MPI_Comm comm, const DrumGeometry &drum, const FluidParams &p, const double gravity[3]);
  /// Cell-centred fluid fraction on dm() (copied; set to 1 in the cells outside the drum, which hold
  /// no grains). Default: uniform 1. Set it before step(); d(eps)/dt uses the value of the last step.
  PetscErrorCode set_fluid_fraction(Vec eps);
  /// Per-cell drag coefficient beta [kg/m3/s] on dm() and force density f [N/m3] on dm_vector()
  /// (copied; either may be nullptr for zero). The fluid feels f - beta u, -beta u implicit, on its
  /// momentum rows: each cell's share on its two faces, wholly on the fluid rows (momentum_sources()).
  PetscErrorCode set_momentum_source(Vec beta, Vec f);
  /// The grains' answer to the pressure correction, per cell q = sum_i w_ci V_i^2 / m_i / V_c [m3/kg]
  /// on dm() (copied; the coupling's deposit): a grain that -grad phi accelerates freely over the
  /// step moves solid volume dt q grad phi, so the correction solves
  /// div((eps a + rho q) grad phi) = rho/dt (div(eps u*) + d(eps)/dt) and the liquid carries only its
  /// own share. Without it the liquid alone carries the volume the grains move, the grains answer
  /// one CFD step late and a dense cell with few open faces can overshoot (docs/physics.md, section
  /// 3). Never set: q = 0, the liquid alone.
  PetscErrorCode set_solid_mobility(Vec q);
  /// Velocity on the box walls when the immersed boundary is off (tests); default omega x r.
  PetscErrorCode set_boundary_velocity(VelocityFn fn);
  /// Sets the (staggered) velocity from a function, e.g. an initial condition.
  PetscErrorCode set_velocity(VelocityFn fn, double t, double omega);
  /// One CFD step from t to t + dt; omega [rad/s] is the wall angular speed at t + dt.
  PetscErrorCode step(double t, double omega);
  /// Whether the steps compute the continuity residual after the projection (stats' div_max and
  /// div_l2): a statistic that nothing in the step uses, so a caller that reads it only now and then
  /// (the time series' rows) asks for it on those steps; the other steps leave the last values. On
  /// by default.
  void set_residual_wanted(bool on) { residual_wanted_ = on; }

  DM  dm() const { return da_s_; }         ///< cell-centred scalar DMDA (eps, beta, p)
  DM  dm_vector() const { return da_v_; }  ///< same cells, 3 components (f, cell velocity, grad p)
  Vec velocity() const { return U_; }      ///< staggered: component c at the face (i,j,k) + e_c/2 [m/s]
  Vec pressure() const { return P_; }      ///< absolute pressure p at cell centres [Pa]
  Vec fluid_fraction() const { return eps_; }
  /// The coupling's force density f [N/m3] and drag coefficient beta [kg/m3/s] as the momentum rows
  /// receive them (staggered like velocity(); zero on the rows that are not fluid_row()): each cell's
  /// share on its fluid faces, every cell's total kept (see build_source_map). Owned by the solver.
  void momentum_sources(Vec *f, Vec *beta) const { *f = fface_, *beta = bface_; }
  /// True if velocity point (c; i, j, k) carries a momentum equation: inside the box's faces, not a wall row.
  bool fluid_row(int c, PetscInt i, PetscInt j, PetscInt k) const;
  /// Velocity interpolated to cell centres (on dm_vector()) [m/s].
  PetscErrorCode cell_velocity(Vec *u);
  /// grad p at cell centres including the hydrostatic part rho g (on dm_vector()) [Pa/m].
  PetscErrorCode pressure_gradient(Vec *gp);
  /// Velocity gradient at cell centres, 9 components d u_a / d x_b stored at a*3+b [1/s]; owned by the caller.
  PetscErrorCode velocity_gradient(Vec *grad);
  /// Divergence of the Newtonian viscous stress tau = mu (grad u + grad u^T - (2/3) (div u) I) at cell
  /// centres [N/m3] (on dm_vector()), div tau = mu (laplacian u + (1/3) grad(div u)) for a uniform mu;
  /// the coupling's grains feel V div tau. Owned by the solver (like pressure_gradient).
  ///
  /// Why the deviatoric form: the interstitial velocity of the averaged equations is not solenoidal
  /// (div(eps u) = -d(eps)/dt), and a Newtonian liquid with no bulk viscosity (Stokes' hypothesis) has
  /// a traceless viscous stress; mu (grad u + grad u^T) alone adds a spurious isotropic stress
  /// 2 mu div u. CFDEMcoupling's momentum equation writes the same deviatoric stress (its dev2 of
  /// grad u^T), so the grains feel what its users would compute. The fluid's own momentum equation
  /// carries the same stress (div(eps tau)): with the two forms apart, a fixed bed's force balance
  /// missed the drag law's by 1.7e-4 (tests/coupling/test_fluidization.cpp asserts 1e-4).
  ///
  /// Computed on the faces with the MAC stencils of the momentum equation (eps = 1: the stress of the
  /// fluid, not its locally averaged flux), then averaged to the cell centre: 2nd order inside. Box walls:
  /// the neighbours outside the box are the ghosts the momentum operator uses (wall value along the normal,
  /// quadratic reflection across; mirror on a slip cap), and a wall face itself, which carries no equation,
  /// is extrapolated linearly from the two faces inside; the wall-adjacent cells are 1st order (the
  /// quadratic ghost's O(h^3) over h^2). Immersed boundary: zero in the cells whose centre is in the solid
  /// (it moves rigidly: no stress); fluid cells next to it use the velocity the forcing holds in the solid,
  /// like velocity_gradient (low order within a cell of the wall).
  PetscErrorCode viscous_stress_divergence(Vec *out);

  const StepStats &stats() const { return stats_; }
  /// The relative tolerances the momentum and pressure solves run with (after their options: the
  /// run's record, summary.json, keeps them with the other inputs that change the answer).
  PetscErrorCode solver_tolerances(double *momentum_rtol, double *pressure_rtol) const;

  /// What a restart needs to continue exactly: the staggered velocity, the dynamic pressure
  /// p - rho g.(x - x_c) the projection increments, the fluid fraction of the last step (the
  /// d(eps)/dt history) and the time and wall speed of the velocity field. The vectors are the
  /// solver's own (read them, do not keep them).
  struct State {
    Vec    velocity = nullptr, dynamic_pressure = nullptr, fluid_fraction = nullptr;
    double time = 0.0, omega = 0.0;
    bool   stepped = false;
  };
  State state() const { return {U_, Pdyn_, eps_old_, t_last_, omega_last_, stepped_}; }
  /// Sets the state (vectors copied, on dm_vector() / dm() / dm()); the next step continues as if
  /// this solver had computed it.
  PetscErrorCode restore_state(const State &s);
  /// Drops what the solvers' preconditioners kept from earlier set-ups (GAMG reuses its
  /// interpolation while the pressure matrix changes), so that the next step builds them afresh,
  /// as a run restarted here does: a checkpoint calls it to make the restart exact.
  PetscErrorCode reset_preconditioners();
  /// Continuity residual div(eps u) + d(eps)/dt per cell after the last step (on dm()) [1/s].
  Vec continuity_residual() const { return div_; }
  /// L2 (RMS over points) and max error of the velocity against @p exact over the velocity points that
  /// are fluid unknowns (not solid, not on the box walls); all components; also the point count.
  PetscErrorCode velocity_error(const VelocityFn &exact, double t, double omega, double *l2, double *linf, PetscInt *n);
  /// Kinetic energy of the fluid inside the drum, sum 0.5 rho eps |u|^2 V [J].
  PetscErrorCode kinetic_energy(double *ke);
  /// Fluid volume sum eps V over the cells inside the drum [m3].
  PetscErrorCode fluid_volume(double *vol);
  /// True if the point (x, y) lies in the fluid region (inside the drum, outside the core).
  bool in_fluid(double x, double y) const;
  /// True if section cell (i, j) keeps the grains' volume (its fluid fraction is kept): part of it
  /// lies inside the drum (the coupling gives the volume of the others to the nearest cell that
  /// keeps it). Always true without the wall.
  bool holds_grains(PetscInt i, PetscInt j) const;
  /// Cell centre of global cell (i, j, k) [m].
  void cell_centre(PetscInt i, PetscInt j, PetscInt k, double x[3]) const;
  void grid_size(PetscInt n[3]) const { n[0] = n_[0]; n[1] = n_[1]; n[2] = n_[2]; }
  void spacing(double h[3]) const { h[0] = h_[0]; h[1] = h_[1]; h[2] = h_[2]; }
  const FluidParams &params() const { return p_; }

  /// HDF5 snapshot dir/fluid_<index>.h5 (eps, u at cell centres, p) with fluid_<index>.xmf beside it;
  /// both written to a temporary name and renamed.
  PetscErrorCode write_hdf5(const std::string &dir, PetscInt index, double time);
  /// The XDMF Grid element of snapshot @p index (what fluid_<index>.xmf wraps), for indices that list it.
  std::string xdmf_grid(PetscInt index, double time) const;
  PetscErrorCode destroy();

private:
  enum PointType : unsigned char { FLUID = 0, FORCING = 1, SOLID = 2, WALL = 3 };
  struct Forcing {
    PetscInt di[3]; ///< offset from P to the fluid partner F (one grid step away from the wall)
    double   w;     ///< u_P = w u_F + (1 - w) u_W
    double   xw[3]; ///< wall point
    bool     outer; ///< true: drum wall (omega x r); false: fixed core (0)
  };

  /// The implicit drag also resists the pressure correction: u = u* - dt/rho grad(phi) / (1 + beta dt/(eps rho)).
  double drag_factor(double eps, double beta) const { return 1.0 / (1.0 + beta * p_.dt / (eps * p_.density)); }
  struct ViscousNeighbour; // src/fluid/fluid_stencil.hpp
  void position(int c, PetscInt i, PetscInt j, PetscInt k, double x[3]) const;
  void viscous_neighbours(int c, PetscInt i, PetscInt j, PetscInt k, const PetscScalar *epc, const PetscInt st[3], ViscousNeighbour nbs[6]) const;
  void solid_velocity(double omega, const double x[3], double u[3]) const;
  void boundary_value(double t, double omega, const double x[3], double u[3]) const;
  PetscErrorCode classify();
  PetscErrorCode subtract_solids_flux(Vec div);
  void           classify_grain_cells(); ///< fills holds_ (after classify: needs the wall rows)
  PetscErrorCode new_solvers(KSP *momentum, KSP *pressure) const;
  PetscErrorCode create_solvers();
  PetscErrorCode read_lazy_solver_options(); ///< sets up a throwaway copy of the solvers so that every option they take is read
  PetscErrorCode build_pressure_nullspace();
  PetscErrorCode build_defect_transfer();
  /// Per cell, the nearest cell of its section plane with @p seed (breadth first; -1 if none).
  std::vector<PetscInt> nearest_in_plane(const std::function<bool(PetscInt, PetscInt, PetscInt)> &seed) const;
  PetscErrorCode build_source_map();
  /// True if the velocity point (component c, cell (i, j, k)) is an immersed-boundary row (solid or
  /// forcing), from the geometry as classify() decides it (also for points other ranks own).
  bool penalised(int c, PetscInt i, PetscInt j, PetscInt k) const
  {
    const PetscInt I[3] = {i, j, k};
    if (!p_.immersed_boundary || I[c] < 0 || I[c] >= n_[c] - 1) return false; // box walls: given velocities, not penalised
    if (i < 0 || j < 0 || i >= n_[0] || j >= n_[1]) return penalised_at(c, i, j, k);
    return penalised_[(size_t)c * n_[0] * n_[1] + (size_t)(i + n_[0] * j)];
  }
  bool penalised_at(int c, PetscInt i, PetscInt j, PetscInt k) const; ///< penalised() from the geometry (it does not depend on k)
  size_t cell_index(PetscInt i, PetscInt j, PetscInt k) const { return ((size_t)k * n_[1] + (size_t)j) * n_[0] + (size_t)i; }
  /// fn(d, J, F) for each face of cell (i, j, k) that the pressure problem couples: inside the box
  /// and, in the closed projection, not a wall row (phi does not cross those); J the cell across it,
  /// F the face's velocity point (component d). The one rule of the operator, its solids term and
  /// decoupled_cell().
  template <class Fn>
  void for_each_coupled_face(PetscInt i, PetscInt j, PetscInt k, Fn &&fn) const
  {
    for (int d = 0; d < 3; ++d)
      for (int s = -1; s <= 1; s += 2) {
        PetscInt J[3] = {i, j, k};
        J[d] += s;
        if (J[d] < 0 || J[d] >= n_[d]) continue; // box walls: the face velocity is given
        PetscInt F[3] = {i, j, k};               // the face between the two cells
        if (s < 0) F[d] -= 1;
        if (p_.ib_closed_projection && penalised(d, F[0], F[1], F[2])) continue;
        fn(d, J, F);
      }
  }
  /// In the closed projection: the pressure unknowns the wall rows cut off (identity rows, phi = 0).
  bool decoupled_cell(PetscInt i, PetscInt j, PetscInt k) const;
  PetscErrorCode fill_ghosts(Vec Uloc, double t, double omega);
  PetscErrorCode refresh_coefficients(); ///< ghosted eps and beta from the global vectors
  PetscErrorCode assemble_momentum();
  PetscErrorCode assemble_pressure();
  PetscErrorCode momentum_rhs(double t, double omega, Vec b);
  PetscErrorCode predict(double t, double omega); ///< u* from u^n (momentum stage)
  PetscErrorCode project(double t, double omega); ///< pressure solve, u from u*, p += phi, the stats (pressure stage)
  PetscErrorCode divergence(Vec U, Vec div, double t, double omega); // div(eps u) [1/s] per cell
  PetscErrorCode update_pressure_total();
  PetscErrorCode check_ksp(KSP ksp, const char *name);
  size_t lidx(int c, PetscInt i, PetscInt j, PetscInt k) const
  {
    return (((size_t)(k - zs_) * ym_ + (size_t)(j - ys_)) * xm_ + (size_t)(i - xs_)) * 3 + c;
  }

  MPI_Comm    comm_ = MPI_COMM_NULL;
  DrumGeometry drum_;
  FluidParams p_;
  double      g_[3] = {0, 0, 0};
  double      t_last_ = 0.0, omega_last_ = 0.0; ///< time and wall speed of the current velocity field
  PetscInt    n_[3] = {0, 0, 0};
  double      h_[3] = {0, 0, 0}, x0_[3] = {0, 0, 0}, xc_[3] = {0, 0, 0};
  PetscInt    xs_ = 0, ys_ = 0, zs_ = 0, xm_ = 0, ym_ = 0, zm_ = 0;
  DM          da_s_ = nullptr, da_v_ = nullptr, da_m_ = nullptr;
  Vec         U_ = nullptr, Ustar_ = nullptr, Uloc_ = nullptr, bm_ = nullptr;
  Vec         P_ = nullptr, Pdyn_ = nullptr, phi_ = nullptr, bp_ = nullptr, div_ = nullptr, Sloc_ = nullptr;
  Vec         eps_ = nullptr, eps_old_ = nullptr, epsloc_ = nullptr, beta_ = nullptr, f_ = nullptr;
  Vec         beta3_ = nullptr;                                        ///< beta_ in each of 3 components (the map's input)
  Vec         fface_ = nullptr, bface_ = nullptr, bfaceloc_ = nullptr; ///< f and beta on the fluid rows (build_source_map); bface ghosted
  Vec         mob_ = nullptr, mobloc_ = nullptr;                       ///< set_solid_mobility (mobloc ghosted); nullptr: never set
  Vec         bcorr_ = nullptr, bcorrloc_ = nullptr;                   ///< beta weighting the pressure correction: a face's own cells only (bcorrloc ghosted)
  Mat         source_map_ = nullptr;                                   ///< cells -> fluid rows, each column summing to 1
  Mat         own_map_    = nullptr;                                   ///< the part of source_map_ on each cell's own faces
  Vec         cellu_ = nullptr, gradp_ = nullptr, divtau_ = nullptr;
  Mat         Am_ = nullptr, Ap_ = nullptr;
  MatNullSpace nullsp_ = nullptr;
  Vec          coupled_ = nullptr; ///< closed projection: 1 on the cells the pressure problem couples, 0 on those the wall rows cut off
  Mat          Dtransfer_ = nullptr; ///< closed projection: hands each cut-off cell's continuity defect to its liquid cell (build_defect_transfer)
  Vec          defect_ = nullptr;    ///< work vector of the same layout as coupled_
  KSP         kspm_ = nullptr, kspp_ = nullptr;
  PetscInt    pressure_solves_ = 0; ///< since the solvers were built (the preconditioner lag counts from here)
  bool        stepped_ = false, momentum_dirty_ = true, pressure_dirty_ = true, eps_changed_ = false, residual_wanted_ = true;
  std::vector<unsigned char> type_;
  std::vector<unsigned char> holds_; ///< per section cell i + nx j: holds_grains()
  std::vector<unsigned char> penalised_; ///< per component and section cell (c nx ny + i + nx j): penalised_at(), once (it is read per face in every assembly and gradient)
  MatrixSlots                mslots_, pslots_; ///< the momentum and pressure operators' value slots (in-place assembly after the first)
  std::vector<Forcing>       forcing_;
  std::vector<PetscInt>      forcing_of_; // index into forcing_ per owned point, -1 if none
  VelocityFn  boundary_fn_;
  StepStats   stats_;
  PetscLogStage stage_mom_ = -1, stage_p_ = -1;
  PetscLogEvent ev_mom_ = -1, ev_p_ = -1, ev_proj_ = -1;
};

} // namespace tumbler::fluid
