#include "tumbler/coupling/coupling_params.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/config/options.hpp"
#include "tumbler/config/registry.hpp"
#include "tumbler/coupling/drag_law.hpp"

namespace tumbler::coupling {

static const Registry<VoidfracKernel> &voidfrac_kernels()
{
  static const Registry<VoidfracKernel> r = [] {
    Registry<VoidfracKernel> reg("void-fraction kernel");
    reg.add("centre", "the whole grain to the cell of its centre", VoidfracKernel::centre);
    reg.add("trilinear", "cloud-in-cell weights to the 8 nearest cell centres", VoidfracKernel::trilinear);
    reg.add("divided", "the sphere cut into 15 parts, each to the cell of its centroid (deposition_kernel.hpp)", VoidfracKernel::divided);
    return reg;
  }();
  return r;
}

static const Registry<Interpolation> &interpolations()
{
  static const Registry<Interpolation> r = [] {
    Registry<Interpolation> reg("interpolation");
    reg.add("cell", "the value of the cell that holds the grain", Interpolation::cell);
    reg.add("trilinear", "trilinear between the 8 nearest cell centres", Interpolation::trilinear);
    return reg;
  }();
  return r;
}

PetscErrorCode coupling_params_from_options(CouplingParams *p)
{
  using options::help;
  using options::Range;
  PetscFunctionBeginUser;
  char      vf[64], ip[64], drag[64];
  PetscBool set;
  PetscCall(PetscStrncpy(vf, p->voidfrac_name.c_str(), sizeof vf));
  PetscCall(PetscStrncpy(ip, p->interpolation_name.c_str(), sizeof ip));
  PetscCall(PetscStrncpy(drag, p->drag_name.c_str(), sizeof drag));
  PetscBool implicit = p->drag_implicit ? PETSC_TRUE : PETSC_FALSE, visc = p->viscous_force ? PETSC_TRUE : PETSC_FALSE;
  PetscBool am = p->added_mass ? PETSC_TRUE : PETSC_FALSE, sc = p->solids_correction ? PETSC_TRUE : PETSC_FALSE;
  PetscBool cfd_limit_set = PETSC_FALSE;
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Fluid-grain coupling (void fraction, interpolation, drag)", "coupling");
  PetscCall(PetscOptionsString("-voidfrac_type", ("Void-fraction kernel: " + voidfrac_kernels().names()).c_str(), "", vf, vf, sizeof vf, nullptr));
  PetscCall(PetscOptionsReal("-voidfrac_smooth_length", help("Smoothing of the solid fraction by implicit diffusion over this length (KSP prefix voidfrac_; 0 = off)", "m").c_str(), "",
                             p->smooth_length, &p->smooth_length, nullptr));
  PetscCall(PetscOptionsReal("-voidfrac_min", help("Lower clamp of the fluid fraction, in (0, 1)", "-").c_str(), "", p->eps_min, &p->eps_min, nullptr));
  PetscCall(PetscOptionsString("-coupling_interpolation", ("Fluid fields at a grain and kernel of the drag reaction: " + interpolations().names()).c_str(), "", ip, ip, sizeof ip,
                               &set));
  PetscCall(PetscOptionsString("-drag_type", ("Drag law: " + drag_laws().names()).c_str(), "", drag, drag, sizeof drag, nullptr));
  PetscCall(PetscOptionsBool("-coupling_drag_implicit", "Fluid side of the drag implicit in u (false: explicit, the exchange is then exact)", "", implicit, &implicit, nullptr));
  PetscCall(PetscOptionsBool("-coupling_viscous_force", "Grains feel V div(tau) besides the pressure gradient", "", visc, &visc, nullptr));
  PetscCall(PetscOptionsBool("-coupling_solids_correction", "The pressure correction counts the solid volume the grains' answer to it moves (false: the liquid alone carries it)", "", sc, &sc, nullptr));
  PetscCall(PetscOptionsBool("-coupling_added_mass", "Grains feel the added-mass force C rho_f V (Du_f/Dt - dv/dt), implicit in dv/dt (coupling.hpp)", "", am, &am, nullptr));
  PetscCall(PetscOptionsReal("-coupling_added_mass_coefficient", help("Added-mass coefficient C (0.5: a sphere)", "-").c_str(), "", p->added_mass_coefficient,
                             &p->added_mass_coefficient, nullptr));
  PetscCall(PetscOptionsReal("-coupling_max_dt_over_relaxation", help("Start-up limit on the DEM step over the smallest particle relaxation time", "-").c_str(), "",
                             p->max_dt_over_relaxation, &p->max_dt_over_relaxation, nullptr));
  PetscCall(PetscOptionsReal("-coupling_max_cfd_dt_over_relaxation",
                             help("Start-up limit on the CFD step over the smallest particle relaxation time (default 1.5 with -coupling_solids_correction false)", "-").c_str(), "",
                             p->max_cfd_dt_over_relaxation, &p->max_cfd_dt_over_relaxation, &cfd_limit_set));
  PetscCall(PetscOptionsReal("-coupling_max_particle_cfl", help("Start-up limit on the particle CFL v_p dt_CFD / h (v_p: wall speed or settling speed)", "-").c_str(), "",
                             p->max_particle_cfl, &p->max_particle_cfl, nullptr));
  PetscCall(PetscOptionsReal("-coupling_min_cell_volume_ratio", help("Start-up limit on the cell volume over the largest grain volume", "-").c_str(), "",
                             p->min_cell_volume_ratio, &p->min_cell_volume_ratio, nullptr));
  PetscOptionsEnd();
  const VoidfracKernel *k;
  PetscCall(voidfrac_kernels().find("-voidfrac_type", vf, &k));
  p->voidfrac      = *k;
  p->voidfrac_name = vf;
  const Interpolation *it;
  PetscCall(interpolations().find("-coupling_interpolation", ip, &it));
  p->interpolation      = *it;
  p->interpolation_name = ip;
  const DragLaw *fn;
  PetscCall(drag_laws().find("-drag_type", drag, &fn));
  p->drag_name     = drag;
  p->drag_implicit = implicit;
  p->viscous_force = visc;
  p->added_mass    = am;
  p->solids_correction = sc;
  if (!sc && !cfd_limit_set) p->max_cfd_dt_over_relaxation = p->max_cfd_dt_over_relaxation_without_correction;
  PetscCall(options::check_range("-voidfrac_smooth_length", p->smooth_length, Range::non_negative(), "m"));
  PetscCall(options::check_range("-voidfrac_min", p->eps_min, Range{0.0, 1.0, true, true}, "-"));
  PetscCall(options::check_range("-coupling_added_mass_coefficient", p->added_mass_coefficient, Range::closed(0.0, 10.0), "-"));
  PetscCall(options::check_range("-coupling_max_dt_over_relaxation", p->max_dt_over_relaxation, Range::positive(), "-"));
  PetscCall(options::check_range("-coupling_max_cfd_dt_over_relaxation", p->max_cfd_dt_over_relaxation, Range::positive(), "-"));
  PetscCall(options::check_range("-coupling_max_particle_cfl", p->max_particle_cfl, Range::positive(), "-"));
  PetscCall(options::check_range("-coupling_min_cell_volume_ratio", p->min_cell_volume_ratio, Range::positive(), "-"));
  PetscFunctionReturn(0);
}

} // namespace tumbler::coupling
