/// @file
/// @brief The fluid-grain coupling: void fraction and drag reaction from the grains to the
/// fluid's DMDA, fluid fields from the DMDA to the grains, and the force on each grain.
///
/// Unresolved CFD-DEM after CFDEM's model A (docs/physics.md section 2): the fluid keeps -eps grad p
/// and receives only the drag reaction; a grain of volume V feels
///   f = K (u_f - v) + V (-grad p + div tau)
/// with K from the drag law (-drag_type; a law that gives the total fluid-grain force, the
/// Gidaspow forms, is multiplied by eps, as CFDEM's model A does by not dividing by eps: a fixed
/// bed then gives Ergun's pressure drop), u_f, grad p (hydrostatic part included, so the
/// buoyancy is in it) and div tau interpolated to the grain once per CFD step and frozen over
/// the DEM sub-steps; K (u_f - v) is recomputed at every sub-step from the grain's current
/// velocity. Lift is not modelled.
///
/// Added mass (-coupling_added_mass, coefficient C = -coupling_added_mass_coefficient, 0.5 for a
/// sphere): f_am = C rho_f V (a_f - dv/dt), with m_a = C rho_f V. It is implicit in dv/dt: the
/// grain's equation (m + m_a) dv/dt = F + m_a a_f, F every other force on it (contacts, gravity,
/// drag, frozen force), is integrated by handing the DEM the force m (F + m_a a_f) / (m + m_a), so
/// that light grains (m_a > m) stay stable at any step where the explicit form (dv/dt lagged one
/// step) blows up. The fluid acceleration a_f is the rate of change of the fluid velocity along
/// the grain's path, (u_f^n - u_f^(n-1)) / T from the grain's last two reads (0 until it has two),
/// which equals Du_f/Dt to first order in the slip; in a drum in solid-body rotation it is the
/// centripetal acceleration. Like the pressure-gradient and viscous forces (model A) it is not fed
/// back to the fluid. The start-up relaxation and collision-time checks use m alone: with m_a
/// the grain responds more slowly, so they stay conservative.
///
/// Exchange over one CFD step of length T (N DEM sub-steps of dt): each grain accumulates its
/// drag impulse J = sum K (u_f - v) dt and A = sum K dt. With Kbar = A/T and Fbar = J/T the
/// fluid receives, spread with the interpolation weights w_c of the grain where it read u_f
/// (the position at the last interpolate(), kept with the grain),
///   explicit: f_c = -sum w_c Fbar / V_c                         (exactly -J over the step)
///   implicit: beta_c = sum w_c Kbar / V_c, f_c = sum w_c (Kbar u_f - Fbar) / V_c,
/// so that the fluid's source f - beta u equals -Fbar at the frozen field u_f and its -beta u
/// part is implicit (dense beds and light grains do not limit the CFD step); the exchange then
/// differs from -J by Kbar (u^{n+1} - u_f) T, first order in T.
///
/// Ranks: each rank deposits and interpolates its own grains through a GridWindow (a box of
/// fluid cells around its grains with a VecScatter to the DMDA global vectors), so the DEM's
/// slabs and the fluid's section split need not agree, and the result does not depend on how
/// many ranks there are beyond the order of the sums. Cells cut by the wall keep the grains'
/// volume (moving with the wall, it is carried consistently with the solid velocity), the band
/// the closed projection's wall rows cut off included (FluidSolver::holds_grains); cells wholly
/// outside give theirs to the nearest cell that keeps it; no volume is lost. The fluid is read, and
/// the drag reaction given back, at cells whose centre is inside the drum; the fluid then puts each
/// cell's reaction on its momentum rows (FluidSolver::momentum_sources), the wall rows' share on the
/// fluid rows next to them, so the liquid receives all of it with the immersed boundary on
/// (tests/coupling/test_momentum.cpp).
#pragma once
#include "tumbler/config/drum.hpp"
#include "tumbler/config/log_phase.hpp"
#include "tumbler/coupling/coupling_params.hpp"
#include "tumbler/coupling/deposition_kernel.hpp"
#include "tumbler/coupling/drag_law.hpp"
#include "tumbler/coupling/grid_window.hpp"
#include "tumbler/dem/dem_solver.hpp"
#include "tumbler/dem/grain_force.hpp"
#include "tumbler/fluid/fluid_solver.hpp"

#include <string>
#include <vector>

namespace tumbler::coupling {

/// The per-grain swarm fields the coupling keeps on the grains.
namespace field {
inline constexpr const char *fluid_velocity = "cpl_fluid_velocity"; ///< real, 3: u_f at the grain, frozen over the sub-steps [m/s]
inline constexpr const char *fixed_force    = "cpl_fixed_force";    ///< real, 3: V (-grad p + div tau), frozen [N]
inline constexpr const char *eps            = "cpl_eps";            ///< real, 1: fluid fraction at the grain [-]
inline constexpr const char *drag_impulse   = "cpl_drag_impulse";   ///< real, 3: sum K (u_f - v) dt since the last deposit [N s]
inline constexpr const char *drag_kdt       = "cpl_drag_kdt";       ///< real, 1: sum K dt since the last deposit [kg]
inline constexpr const char *frozen_at      = "cpl_frozen_at";      ///< real, 3: where the grain was when u_f was read [m]
inline constexpr const char *fluid_accel    = "cpl_fluid_accel";    ///< real, 3: a_f, fluid acceleration along the grain's path (added mass only) [m/s2]
inline constexpr const char *fluid_reads    = "cpl_fluid_reads";    ///< real, 1: reads of u_f since the grain was reset, up to 2 (added mass only) [-]
} // namespace field

/// Start-up numbers of the coupling (printed and written to summary.json).
struct CouplingDerived {
  PetscInt            n_sub = 1;             ///< DEM sub-steps per CFD step
  double              cell_volume_ratio = 0; ///< cell volume over the largest grain volume
  double              particle_cfl = 0;      ///< v_p dt_CFD / h_min, v_p = max(wall speed, terminal speeds)
  double              dt_over_relaxation = 0;///< DEM step over the smallest dense-bed relaxation time
  double              cfd_dt_over_relaxation = 0; ///< CFD step over the smallest dense-bed relaxation time
  double              acceleration_number = 0; ///< CFD step over the smallest Stokes relaxation time (CFDEM's check: < ~0.005)
  double              D = 1;                 ///< (rho_h - rho_f)/(rho_l - rho_f) over the densest and lightest species
  double              Re_g = 0;              ///< rho_f omega R d / mu_f with d the largest diameter
  std::vector<double> terminal_velocity;     ///< lone-sphere settling speed per species, this drag law [m/s]
  std::vector<double> relaxation_stokes;     ///< rho_p d^2 / (18 mu_f) per species [s]
  std::vector<double> relaxation_dense;      ///< m / K at eps = 0.4 and zero slip per species [s]
  std::vector<double> stokes_number;         ///< relaxation_stokes * omega per species
  std::vector<double> archimedes;            ///< rho_f (rho_p - rho_f) |g| d^3 / mu_f^2 per species
};

/// Diagnostics since the last call to take_stats() (global over ranks).
struct CouplingStats {
  double   eps_min = 1;
  double   max_reynolds = 0;            ///< largest grain Reynolds number rho_f eps d |u_f - v| / mu_f over the grains and sub-steps since the last take_stats()
  double   max_reynolds_at[3] = {0, 0, 0}; ///< where that grain was [m]
  double   reynolds_p99 = 0;            ///< the grains' 99th percentile of it at the take_stats() call (one grain against the population)
  double   solid_volume = 0;       ///< the grains' volume the last deposit kept in the fluid fraction, sum (1 - eps) V_c [m3]
  double   solid_volume_error = 0; ///< largest |kept - grains' volume| / grains' volume over the deposits since the last take_stats()
  PetscInt64 clamped_cells = 0;
};

/// Settling speed of a lone sphere (eps = 1) under drag law @p fn: (rho_p - rho_f) V g = K v [m/s].
double terminal_velocity(DragFn fn, double d, double rho_p, double rho_f, double mu_f, double g);
/// The largest terminal_velocity() over the species of @p dp in the liquid (rho_f, mu_f) under the
/// drag law @p cp names (its error lists the laws), for the DEM's step check.
PetscErrorCode largest_terminal_velocity(const CouplingParams &cp, double rho_f, double mu_f, const dem::DemParams &dp, double *v);

class Coupling : public dem::GrainForce {
public:
  /// Adds the per-grain fields the coupling @p cp needs to @p p (before DemSolver::setup).
  static void request_fields(dem::DemParams *p, const CouplingParams &cp);
  /// Checks the coupling against the grains and the grid (errors name option, value, range) and
  /// builds the smoothing solver. The solvers are not owned.
  PetscErrorCode setup(MPI_Comm comm, const CouplingParams &p, fluid::FluidSolver *fluid, dem::DemSolver *dem, const DrumGeometry &drum, const double gravity[3]);
  PetscErrorCode destroy();

  /// Clears the coupling's fields of the local grains (new grains: no fluid seen, no impulse, eps = 1).
  PetscErrorCode reset_grains();
  /// Grains -> fluid: fluid fraction and drag reaction of the sub-steps since the last call;
  /// resets the accumulated impulses.
  PetscErrorCode deposit();
  /// Fluid -> grains: u_f, eps and V (-grad p + div tau) at each grain, frozen until the next call.
  PetscErrorCode interpolate();
  /// dem::GrainForce: drag at the current velocity plus the frozen force, on each local grain.
  PetscErrorCode add(DM sw, dem::SwarmView &s, PetscInt n_local) override;
  /// Impulses are accumulated only while true (off for the force evaluation of DemSolver::initialize).
  void set_accumulate(bool on) { accumulate_ = on; }

  /// Total solid volume of the local grains, sum pi d^3 / 6 (global) [m3].
  PetscErrorCode grain_volume(double *v) const;
  /// The drag reaction last given to the fluid (on dm() / dm_vector() of the fluid); nullptr before the first deposit.
  Vec reaction_beta() const { return beta_; }
  Vec reaction_force() const { return f_; }
  /// The solid volume per cell of the last deposit, before smoothing and clamping [m3].
  Vec solid_volume() const { return vs_; }
  PetscErrorCode take_stats(CouplingStats *st);
  const CouplingDerived &derived() const { return derived_; }
  const CouplingParams  &params() const { return p_; }
  const DragLaw         &drag() const { return law_; }
  /// The drag coefficient a grain feels here (model A): K of the law, times eps for a law that
  /// gives the total force [kg/s].
  double coefficient(const DragInput &in) const { return law_.total_force ? in.eps * law_.coefficient(in) : law_.coefficient(in); }
  LogPhase               log_deposit, log_interpolate, log_drag;

private:
  PetscErrorCode build_remap();
  PetscErrorCode build_smoother();
  PetscErrorCode smooth(Vec phi);
  PetscErrorCode clamp_conservative(Vec phi_to_eps, PetscInt64 *clamped, double *solid);
  PetscErrorCode rebuild_window(const std::vector<PetscInt> &bbox);
  bool           in_window(const Stencil &st) const;
  static void    grow_box(const Stencil &st, std::vector<PetscInt> *bbox);
  void           remap(Stencil *s, const std::vector<PetscInt> &table_ij) const; ///< each cell through remap_ij_ or remap_vf_ij_
  PetscErrorCode checks(const DrumGeometry &drum, const double gravity[3]);

  MPI_Comm              comm_ = MPI_COMM_NULL;
  CouplingParams        p_;
  CouplingDerived       derived_;
  fluid::FluidSolver   *fluid_ = nullptr;
  dem::DemSolver       *dem_   = nullptr;
  DragLaw               law_;
  CellGrid              grid_;
  std::vector<PetscInt> remap_;    ///< per section cell (i + nx j): the cell read instead (itself if its centre is inside the drum)
  std::vector<PetscInt> remap_vf_; ///< per section cell: the cell that takes its grain volume (itself if it may hold grains)
  std::vector<PetscInt> remap_ij_, remap_vf_ij_; ///< the two maps as (i, j) pairs, 2 entries per section cell
  GridWindow            window_;
  Vec                   vs_ = nullptr, eps_ = nullptr, beta_ = nullptr, f_ = nullptr;
  Vec                   mob_ = nullptr; ///< sum_i w_ci V_i^2 / m_i / V_c (m_i with the added mass if on): the solid volume a unit of -dt grad p moves (solids_correction)
  Mat                   Asmooth_ = nullptr;
  KSP                   ksp_smooth_ = nullptr;
  Vec                   rhs_smooth_ = nullptr;
  bool                  accumulate_ = true;
  double                dt_dem_ = 0, rho_f_ = 0, mu_f_ = 0;
  CouplingStats         stats_;
  double                max_re_local_ = 0;
  double                max_re_at_[3] = {0, 0, 0};
  std::vector<double>   wv_, wb_, wf_, wm_; ///< window buffers of the deposit (kept: no allocation per step)
};

} // namespace tumbler::coupling
