#include "tumbler/analysis/analysis_options.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/config/options.hpp"

#include <algorithm>
#include <cstring>

namespace tumbler::analysis {

using options::check_range;
using options::help;
using options::Range;

// Takes the block's PetscOptionsObject so that the PetscOptions* macros work inside.
template <class E> static PetscErrorCode choose(PetscOptionItems *PetscOptionsObject, const char *opt, const char *text, const Registry<E> &reg, E *value)
{
  PetscFunctionBeginUser;
  std::vector<const char *> names = reg.c_names();
  PetscInt                  cur   = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const E *e = nullptr;
    PetscCall(reg.find(opt, names[i], &e));
    if (*e == *value) cur = (PetscInt)i;
  }
  char      buf[64];
  PetscBool set = PETSC_FALSE;
  std::snprintf(buf, sizeof buf, "%s", names[cur]);
  PetscCall(PetscOptionsString(opt, (std::string(text) + " (" + reg.names() + ")").c_str(), "", buf, buf, sizeof buf, &set));
  if (set) {
    const E *e = nullptr;
    PetscCall(reg.find(opt, buf, &e));
    *value = *e;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode lacey_set_from_options(LaceyParams *p)
{
  PetscFunctionBeginUser;
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Lacey mixing index (tracer = species 0)", "analysis");
  PetscCall(
      PetscOptionsReal("-lacey_cell", help("side of the cubic (3-D) and square (visible layer) cells; 0 = 2 d", "m").c_str(), "", p->cell, &p->cell, nullptr));
  PetscCall(PetscOptionsInt("-lacey_min_count", help("cells with fewer grains are left out", "grains").c_str(), "", p->min_count, &p->min_count, nullptr));
  PetscCall(PetscOptionsReal("-lacey_layer", help("visible layer: grain centres within this distance of either end cap; 0 = 1 d", "m").c_str(), "", p->layer,
                             &p->layer, nullptr));
  PetscOptionsEnd();
  PetscCall(check_range("-lacey_cell", p->cell, Range::non_negative(), "m"));
  PetscCall(check_range("-lacey_layer", p->layer, Range::non_negative(), "m"));
  PetscCall(options::check_int_range("-lacey_min_count", p->min_count, 1, PETSC_MAX_INT));
  PetscFunctionReturn(0);
}

PetscErrorCode analysis_set_from_options(AnalysisParams *p)
{
  PetscFunctionBeginUser;
  PetscCall(tumbler::drum_set_from_options(&p->drum));

  PetscCall(lacey_set_from_options(&p->lacey));

  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Averaged velocity fields and Gamma1/Gamma2 vortex cores (Graftieaux et al. 2001)", "analysis");
  PetscCall(PetscOptionsReal("-vortex_grid", help("spacing of the x-y grid of the averaged velocity; 0 = 1 d", "m").c_str(), "", p->vortex.grid,
                             &p->vortex.grid, nullptr));
  PetscCall(PetscOptionsInt("-vortex_halfwidth", help("half-width k of the Gamma neighbourhood", "grid cells").c_str(), "", p->vortex.halfwidth,
                            &p->vortex.halfwidth, nullptr));
  PetscCall(choose(PetscOptionsObject, "-vortex_neighbourhood", "shape of the Gamma neighbourhood", neighbourhood_registry(), &p->vortex.shape));
  PetscCall(choose(PetscOptionsObject, "-vortex_frame", "frame of the averaged velocities", frame_registry(), &p->vortex.frame));
  PetscCall(choose(PetscOptionsObject, "-vortex_depth", "grains that enter the velocity average", depth_registry(), &p->vortex.depth));
  PetscCall(PetscOptionsReal("-vortex_layer", help("layer for -vortex_depth visible; 0 = -lacey_layer", "m").c_str(), "", p->vortex.layer, &p->vortex.layer,
                             nullptr));
  PetscCall(PetscOptionsReal("-vortex_min_area",
                             help("cores smaller than this are dropped; 0 = the Gamma2 neighbourhood, (2 halfwidth + 1)^2 grid cells", "m^2").c_str(), "",
                             p->vortex.min_area, &p->vortex.min_area, nullptr));
  PetscCall(PetscOptionsInt("-vortex_min_samples", help("grid cells with fewer grain samples (over all snapshots) have no velocity", "grains").c_str(), "",
                            p->vortex.min_samples, &p->vortex.min_samples, nullptr));
  PetscOptionsEnd();
  PetscCall(check_range("-vortex_grid", p->vortex.grid, Range::non_negative(), "m"));
  PetscCall(options::check_int_range("-vortex_halfwidth", p->vortex.halfwidth, 1, 50));
  PetscCall(check_range("-vortex_layer", p->vortex.layer, Range::non_negative(), "m"));
  PetscCall(check_range("-vortex_min_area", p->vortex.min_area, Range::non_negative(), "m^2"));
  PetscCall(options::check_int_range("-vortex_min_samples", p->vortex.min_samples, 1, PETSC_MAX_INT));

  char      out[PETSC_MAX_PATH_LEN] = "", png[PETSC_MAX_PATH_LEN] = "", vf[PETSC_MAX_PATH_LEN] = "", tmap[1024] = "", fit[PETSC_MAX_PATH_LEN] = "";
  PetscBool tmap_set = PETSC_FALSE, heavy_set = PETSC_FALSE, rho_set = PETSC_FALSE;
  char      rho[1024] = "", zones[4096] = "", zones_csv[PETSC_MAX_PATH_LEN] = "";
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "tumbler-analyze: inputs, contacts and outputs", "analysis");
  PetscCall(PetscOptionsInt("-analysis_heavy_species", "species counted as heavy in z_hh, z_hl (0-based; default: the densest of -species_density, else 0)", "",
                            p->heavy_species, &p->heavy_species, &heavy_set));
  PetscCall(PetscOptionsString("-species_density", help("grain density per species (as the solver's); picks the heavy species", "kg/m3").c_str(), "", "", rho,
                               sizeof rho, &rho_set));
  PetscCall(PetscOptionsReal("-contact_count_factor", help("contact when the centre distance <= factor (r_i + r_j); the paper's 1.05 d_p", "-").c_str(), "",
                             p->contact_factor, &p->contact_factor, nullptr));
  PetscCall(PetscOptionsReal(
      "-analysis_grain_diameter",
      help("grain diameter d for the defaults and area / (pi d^2/4); 0 = mean diameter of the largest species in the first snapshot", "m").c_str(), "",
      p->grain_diameter, &p->grain_diameter, nullptr));
  PetscCall(PetscOptionsReal("-analysis_average_from",
                             help("average M, z and velocities over snapshots at or after this time (snapshots without a time always count)", "s").c_str(), "",
                             p->average_from, &p->average_from, nullptr));
  PetscCall(PetscOptionsString("-analyze_type_map",
                               "species of LAMMPS types 1,2,...: e.g. 1,0 maps type 1 to species 1 and type 2 to species 0 (default: type - 1)", "", tmap, tmap,
                               sizeof tmap, &tmap_set));
  PetscCall(PetscOptionsString("-analysis_zones",
                               "count the grains of each species per snapshot in these zones of the lab frame: q1..q4 (quadrants about the axis) or "
                               "box:x0,x1,y0,y1[,z0,z1] [m], separated by ';'",
                               "", zones, zones, sizeof zones, nullptr));
  PetscCall(PetscOptionsString("-analysis_zones_csv", "write the zone counts per snapshot to this CSV (t, then zone_species columns)", "", zones_csv, zones_csv,
                               sizeof zones_csv, nullptr));
  PetscCall(PetscOptionsString("-o", "write the JSON report to this file instead of stdout", "", out, out, sizeof out, nullptr));
  PetscCall(PetscOptionsString("-analyze_png_dir", "write CSV/JSON for tools/analysis_plots.py (section, velocity field, fit) into this folder", "", png, png,
                               sizeof png, nullptr));
  PetscCall(PetscOptionsString("-velocity_field", "analyse a velocity field x,y,u,v [m, m/s] on a regular 2-D grid (CSV)", "", vf, vf, sizeof vf, nullptr));
  PetscCall(PetscOptionsString("-analyze_fit", "fit M = (1-c) exp(b (D-1)) + c to a CSV of runs (columns D, M and Re_g, omega [rad/s] or rpm)", "", fit, fit,
                               sizeof fit, nullptr));
  PetscOptionsEnd();
  if (rho_set && !heavy_set) { // the solver's convention: heavy = the densest species
    std::vector<double> r;
    PetscCall(options::parse_real_list("-species_density", rho, &r));
    p->heavy_species = (PetscInt)(std::max_element(r.begin(), r.end()) - r.begin());
  }
  PetscCall(options::check_int_range("-analysis_heavy_species", p->heavy_species, 0, 1000));
  PetscCall(check_range("-contact_count_factor", p->contact_factor, Range::closed(1.0, 2.0), "-"));
  PetscCall(check_range("-analysis_grain_diameter", p->grain_diameter, Range::non_negative(), "m"));
  if (tmap_set) {
    std::vector<PetscInt> m;
    PetscCall(options::parse_int_list("-analyze_type_map", tmap, &m));
    p->type_to_species.clear();
    for (PetscInt s : m) {
      TUMBLER_CHECK_INPUT(s >= 0 && s <= 1000, "-analyze_type_map = %s: species %" PetscInt_FMT " out of range: allowed [0, 1000]", tmap, s);
      p->type_to_species.push_back((int)s);
    }
  }
  PetscCall(parse_zones("-analysis_zones", zones, &p->zones));
  TUMBLER_CHECK_INPUT(zones_csv[0] == '\0' || !p->zones.empty(), "-analysis_zones_csv = %s needs -analysis_zones", zones_csv);
  p->zones_csv      = zones_csv;
  p->output         = out;
  p->png_dir        = png;
  p->velocity_field = vf;
  p->fit.table      = fit;

  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Fluid for Re_g = rho_f omega R d / mu_f when the run table gives omega", "analysis");
  PetscCall(PetscOptionsReal("-fit_fluid_density", help("fluid density rho_f", "kg/m^3").c_str(), "", p->fit.fluid_density, &p->fit.fluid_density, nullptr));
  PetscCall(
      PetscOptionsReal("-fit_fluid_viscosity", help("fluid viscosity mu_f", "Pa s").c_str(), "", p->fit.fluid_viscosity, &p->fit.fluid_viscosity, nullptr));
  PetscOptionsEnd();
  PetscCall(check_range("-fit_fluid_density", p->fit.fluid_density, Range::positive(), "kg/m^3"));
  PetscCall(check_range("-fit_fluid_viscosity", p->fit.fluid_viscosity, Range::positive(), "Pa s"));
  PetscFunctionReturn(0);
}

} // namespace tumbler::analysis
