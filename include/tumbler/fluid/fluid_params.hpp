/// @file
/// @brief Parameters of the fluid phase and the one options block that reads them (-fluid_*).
///
/// The fluid module solves the locally averaged incompressible Navier-Stokes equations
/// (docs/physics.md section 2, the paper's Eq. 1-2) on a 3-D DMDA over the drum's bounding box.
/// It knows nothing of particles: the coupling hands it a fluid fraction eps and a
/// momentum source (beta, f) per cell.
#pragma once
#include <petscsys.h>
#include <string>

namespace tumbler::fluid {

/// Advection scheme of the momentum equation (explicit, conservative flux form).
enum class Advection {
  vanleer, ///< upwind-biased with van Leer limited slopes: 2nd order where smooth, TVD
  central, ///< 2nd-order central (needs enough viscosity: cell Peclet < 2)
  upwind,  ///< 1st-order donor cell
  none     ///< Stokes flow
};

/// Tangential condition on the end caps z = 0 and z = W.
enum class EndCaps {
  noslip, ///< the caps rotate with the drum: u = omega x r (the paper's drum)
  slip    ///< free slip (w = 0, du/dz = dv/dz = 0): a 2-D section, used by the annulus test
};

/// @brief Physical and numerical parameters of the fluid phase (SI units).
struct FluidParams {
  bool        enabled   = true;   ///< set by the scene's -fluid switch (read by the app): a dry scene builds no fluid object
  double      density   = 1000.0; ///< rho_f [kg/m3]
  double      viscosity = 1e-3;   ///< mu_f [Pa s]
  double      cell      = 0.0;    ///< CFD cell size [m]; 0 means 2 d_p of the largest species
  double      dt        = 1e-3;   ///< CFD step [s]
  double      cfl_max   = 0.5;    ///< start-up limit on omega R dt / h (explicit advection)
  Advection   advection = Advection::vanleer;
  EndCaps     end_caps  = EndCaps::noslip;
  bool        immersed_boundary = true; ///< false: no cylinder, the box walls are the boundary (tests)
  double      ib_stiffness = 1e4;       ///< direct-forcing penalty K: the IB rows carry K rho/dt [-]
  double      core_radius  = 0.0;       ///< fixed (non-rotating) immersed inner cylinder radius [m]; 0: none
  bool        deps_dt      = true;      ///< keep d(eps)/dt in the continuity equation
  bool        viscous_implicit = true;  ///< backward Euler viscosity (no limit); false: explicit, nu dt sum(1/h^2) <= 1/2
  /// The projection at the immersed boundary's rows (solid and forcing points). false ("whole"):
  /// the whole box is projected and the next predictor's penalty resets those rows; true
  /// ("closed"): they are fixed velocities the projection neither corrects nor lets phi through,
  /// so the pressure next to the wall does not accumulate the corrections the penalty discards.
  bool        ib_closed_projection = false;
  /// Pressure preconditioner lag: GAMG is built from the operator every N-th CFD step and
  /// preconditions the steps between (1: built every step, or as -pressure_ksp_* options say).
  /// The solve still converges to its tolerance; the lag trades set-up time for iterations. The
  /// count restarts whenever the solvers are rebuilt (at a checkpoint and on -restart), so a
  /// restarted run builds it at the same steps as an uninterrupted one. Default 10: on the paper
  /// drum the iterations per solve stay at 13 up to a lag of 20 while GAMG's set-up was about half
  /// of the pressure stage (bench/coupled_drum/pc_lag.md). (The momentum solve has no
  /// factorisation to lag: Jacobi, see FluidSolver::new_solvers.)
  PetscInt    pressure_pc_lag = 10;
  double      d_p_max      = 0.0;       ///< largest grain diameter the default cell was derived from [m]
};

/// @brief Reads every -fluid_* option (one PetscOptionsBegin block; -help shows units and ranges).
/// @param d_p_max diameter of the largest species [m]: the default cell is 2 d_p_max.
/// @param with_grains true for a submerged drum: the wall rows are then closed to the projection
/// by default (-fluid_ib_projection closed: with the whole-box projection the pressure next to the
/// wall drifts and grains there read it, docs/known-problems.md); the fluid alone keeps whole.
/// Range errors name the option, the value and the allowed range.
PetscErrorCode fluid_params_from_options(FluidParams *p, double d_p_max, bool with_grains = false);

/// Name of an advection scheme as used by -fluid_advection.
const char *advection_name(Advection a);

} // namespace tumbler::fluid
