#include "tumbler/fluid/fluid_params.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/config/options.hpp"
#include "tumbler/config/registry.hpp"

namespace tumbler::fluid {

static const Registry<Advection> &advection_registry()
{
  static Registry<Advection> r = [] {
    Registry<Advection> reg("advection scheme");
    reg.add("vanleer", "upwind-biased, van Leer limited slopes (2nd order where smooth, TVD)", Advection::vanleer);
    reg.add("central", "2nd-order central (needs cell Peclet < 2)", Advection::central);
    reg.add("upwind", "1st-order donor cell", Advection::upwind);
    reg.add("none", "no advection (Stokes flow)", Advection::none);
    return reg;
  }();
  return r;
}

const char *advection_name(Advection a)
{
  switch (a) {
  case Advection::vanleer: return "vanleer";
  case Advection::central: return "central";
  case Advection::upwind: return "upwind";
  case Advection::none: return "none";
  }
  return "?";
}

PetscErrorCode fluid_params_from_options(FluidParams *p, double d_p_max, bool with_grains)
{
  using options::help;
  using options::Range;
  PetscFunctionBeginUser;
  char      adv[64], caps[64];
  PetscCall(PetscStrncpy(adv, advection_name(p->advection), sizeof adv));
  PetscCall(PetscStrncpy(caps, p->end_caps == EndCaps::slip ? "slip" : "noslip", sizeof caps));
  p->d_p_max = d_p_max;
  if (with_grains) p->ib_closed_projection = true; // the default with grains (the header says why)
  char visc[32], ibp[32];
  PetscCall(PetscStrncpy(ibp, p->ib_closed_projection ? "closed" : "whole", sizeof ibp));
  PetscCall(PetscStrncpy(visc, p->viscous_implicit ? "implicit" : "explicit", sizeof visc));
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Fluid phase (locally averaged Navier-Stokes, projection method)", "fluid");
  PetscCall(PetscOptionsReal("-fluid_density", help("Fluid density rho_f", "kg/m3").c_str(), "", p->density, &p->density, nullptr));
  PetscCall(PetscOptionsReal("-fluid_viscosity", help("Dynamic viscosity mu_f", "Pa s").c_str(), "", p->viscosity, &p->viscosity, nullptr));
  PetscCall(PetscOptionsReal("-fluid_cell", help("CFD cell size (0: 2 d_p of the largest species)", "m").c_str(), "", p->cell, &p->cell, nullptr));
  PetscCall(PetscOptionsReal("-fluid_dt", help("CFD time step", "s").c_str(), "", p->dt, &p->dt, nullptr));
  PetscCall(PetscOptionsReal("-fluid_cfl_max", help("Start-up limit on the wall CFL number omega R dt / h", "-").c_str(), "", p->cfl_max, &p->cfl_max, nullptr));
  PetscCall(PetscOptionsString("-fluid_advection", ("Advection scheme: " + advection_registry().names()).c_str(), "", adv, adv, sizeof adv, nullptr));
  PetscCall(PetscOptionsString("-fluid_end_caps", "End caps: noslip (rotate with the drum) or slip", "", caps, caps, sizeof caps, nullptr));
  // PetscOptionsBool leaves its value untouched when the option is absent: start it at the default
  PetscBool ib = p->immersed_boundary ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscOptionsBool("-fluid_immersed_boundary", "Rotating-cylinder immersed boundary (false: plain box, for tests)", "", ib, &ib, nullptr));
  p->immersed_boundary = ib == PETSC_TRUE;
  PetscCall(PetscOptionsReal("-fluid_ib_stiffness", help("Direct-forcing penalty K (IB rows carry K rho/dt)", "-").c_str(), "", p->ib_stiffness, &p->ib_stiffness, nullptr));
  PetscCall(PetscOptionsReal("-fluid_core_radius", help("Radius of a fixed immersed inner cylinder (0: none)", "m").c_str(), "", p->core_radius, &p->core_radius, nullptr));
  PetscBool deps = p->deps_dt ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscOptionsBool("-fluid_deps_dt", "Keep d(eps)/dt in the continuity equation", "", deps, &deps, nullptr));
  p->deps_dt = deps == PETSC_TRUE;
  PetscCall(PetscOptionsString("-fluid_ib_projection", "Projection at the immersed boundary: whole (the whole box, the penalty resets the wall rows) or closed (wall rows fixed, phi does not cross them)", "", ibp, ibp, sizeof ibp, nullptr));
  PetscCall(PetscOptionsInt("-fluid_pressure_pc_lag", "Build the pressure preconditioner every N-th CFD step (1: every step)", "", p->pressure_pc_lag, &p->pressure_pc_lag, nullptr));
  PetscCall(PetscOptionsString("-fluid_viscous_scheme", "Viscous term: implicit (backward Euler, no step limit) or explicit (limit nu dt sum 1/h^2 <= 1/2)", "", visc, visc, sizeof visc, nullptr));
  PetscOptionsEnd();
  std::string vs(visc);
  TUMBLER_CHECK_INPUT(vs == "implicit" || vs == "explicit", "-fluid_viscous_scheme = '%s' is not valid: allowed implicit, explicit", visc);
  const std::string ipj = ibp;
  TUMBLER_CHECK_INPUT(ipj == "whole" || ipj == "closed", "-fluid_ib_projection = '%s' is not valid: allowed whole, closed", ibp);
  p->ib_closed_projection = ipj == "closed";
  p->viscous_implicit = vs == "implicit";

  const Advection *a = nullptr;
  PetscCall(advection_registry().find("-fluid_advection", adv, &a));
  p->advection = *a;
  std::string c(caps);
  TUMBLER_CHECK_INPUT(c == "noslip" || c == "slip", "-fluid_end_caps = '%s' is not valid: allowed noslip, slip", caps);
  p->end_caps = c == "slip" ? EndCaps::slip : EndCaps::noslip;
  PetscCall(options::check_range("-fluid_density", p->density, Range::positive(), "kg/m3"));
  PetscCall(options::check_range("-fluid_viscosity", p->viscosity, Range::positive(), "Pa s"));
  PetscCall(options::check_range("-fluid_cell", p->cell, Range::non_negative(), "m"));
  PetscCall(options::check_range("-fluid_dt", p->dt, Range::positive(), "s"));
  PetscCall(options::check_range("-fluid_cfl_max", p->cfl_max, Range::open_closed(0.0, 1.0), "-"));
  PetscCall(options::check_range("-fluid_ib_stiffness", p->ib_stiffness, Range::closed(1.0, 1e12), "-"));
  PetscCall(options::check_range("-fluid_core_radius", p->core_radius, Range::non_negative(), "m"));
  PetscCall(options::check_range("-fluid_pressure_pc_lag", (double)p->pressure_pc_lag, Range::closed(1.0, 10000.0), "CFD steps"));
  if (p->cell == 0.0) {
    TUMBLER_CHECK_INPUT(d_p_max > 0.0, "-fluid_cell = 0 asks for 2 d_p, but no grain diameter is known (d_p = %g m): give -fluid_cell", d_p_max);
    p->cell = 2.0 * d_p_max;
  }
  PetscFunctionReturn(0);
}

} // namespace tumbler::fluid
