/// @file
/// @brief Parameters of the fluid-grain coupling and the one options block that reads them
/// (-voidfrac_*, -coupling_*, -drag_*).
#pragma once
#include "tumbler/coupling/deposition_kernel.hpp"

#include <petscsys.h>
#include <string>

namespace tumbler::coupling {

struct CouplingParams {
  VoidfracKernel voidfrac      = VoidfracKernel::trilinear; ///< how a grain's volume is spread over cells (continuous: see deposition_kernel.hpp)
  std::string    voidfrac_name = "trilinear";
  double         smooth_length = 0.0;  ///< implicit diffusion length of the solid fraction [m]; 0 = off
  double         eps_min       = 0.3;  ///< fluid fraction bound [eps_min, 1]; the volume cut off is given to the other cells [-]
  Interpolation  interpolation = Interpolation::trilinear; ///< fluid fields at a grain; also the kernel of the drag reaction
  std::string    interpolation_name = "trilinear";
  std::string    drag_name     = "gidaspow";
  bool           drag_implicit = true; ///< the fluid's -beta u part implicit (exact exchange at the frozen field)
  bool           viscous_force = true; ///< grains feel V div(tau) besides -V grad p
  /// the pressure correction counts the grains' answer to it (their free acceleration by -grad phi
  /// moves solid volume, so the liquid moves less): the loop pressure -> grains -> eps -> pressure
  /// is then implicit in the grains' inertia (FluidSolver::set_solid_mobility)
  bool           solids_correction = true;
  bool           added_mass    = false; ///< added-mass force C rho_f V (Du_f/Dt - dv/dt), implicit in dv/dt
  double         added_mass_coefficient = 0.5; ///< C (0.5: a sphere in inviscid flow) [-]
  /// start-up limits (CFDEM's checkCouplingInterval): DEM step over the particle relaxation time,
  /// particle CFL v_p dt_CFD / h and cell volume over grain volume
  double         max_dt_over_relaxation = 0.1;
  /// the CFD step over the same relaxation time (bench/coupled_stability): with the solids
  /// correction every point of the map is stable up to 19.5, the largest tried; without it the
  /// drum is unstable from 1.8 (the grains answered the pressure one CFD step late), and the
  /// reader then takes max_cfd_dt_over_relaxation_without_correction unless the option is given
  double         max_cfd_dt_over_relaxation = 15.0;
  double         max_cfd_dt_over_relaxation_without_correction = 1.5;
  double         max_particle_cfl       = 0.5;
  double         min_cell_volume_ratio  = 1.0;
};

/// Reads the coupling options into @p p (its values are the defaults) and checks them:
/// unknown kernel, interpolation or drag names list the valid ones, -voidfrac_smooth_length
/// must be >= 0, -voidfrac_min in (0, 1) and -coupling_added_mass_coefficient in [0, 10].
PetscErrorCode coupling_params_from_options(CouplingParams *p);

} // namespace tumbler::coupling
