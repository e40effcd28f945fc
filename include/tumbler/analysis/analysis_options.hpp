/// @file
/// @brief Parameters of tumbler-analyze and the one place that reads them from options.
///
/// Lengths given as 0 take their default from the data: d is the mean diameter of the
/// largest species in the first snapshot, as the solver's "d of the largest species" (or
/// -analysis_grain_diameter when given).
#pragma once
#include "tumbler/analysis/gamma_vortex.hpp"
#include "tumbler/analysis/velocity_field.hpp"
#include "tumbler/analysis/zones.hpp"
#include "tumbler/config/drum.hpp"

#include <petscsys.h>
#include <string>
#include <vector>

namespace tumbler::analysis {

struct LaceyParams {
  double   cell      = 0.0; ///< -lacey_cell [m]; 0: 2 d
  PetscInt min_count = 3;   ///< -lacey_min_count
  double   layer     = 0.0; ///< -lacey_layer [m]; 0: 1 d
};

struct VortexParams {
  double        grid        = 0.0;                   ///< -vortex_grid [m]; 0: 1 d
  PetscInt      halfwidth   = 2;                     ///< -vortex_halfwidth [cells]
  Neighbourhood shape       = Neighbourhood::square; ///< -vortex_neighbourhood
  Frame         frame       = Frame::lab;            ///< -vortex_frame
  Depth         depth       = Depth::all;            ///< -vortex_depth
  double        layer       = 0.0;                   ///< -vortex_layer [m]; 0: the Lacey layer
  double        min_area    = 0.0;                   ///< -vortex_min_area [m^2]; 0: the Gamma2 neighbourhood, (2 halfwidth + 1)^2 grid cells
  PetscInt      min_samples = 5;                     ///< -vortex_min_samples [grains per cell]
};

struct FitParams {
  std::string table;                  ///< -analyze_fit FILE.csv (columns D, M and Re_g, omega [rad/s] or rpm)
  double      fluid_density   = 1000; ///< -fit_fluid_density [kg/m^3], for Re_g from omega
  double      fluid_viscosity = 1e-3; ///< -fit_fluid_viscosity [Pa s]
};

struct AnalysisParams {
  DrumGeometry      drum;
  LaceyParams       lacey;
  VortexParams      vortex;
  FitParams         fit;
  PetscInt          heavy_species  = 0;      ///< -analysis_heavy_species, or the densest of -species_density
  double            contact_factor = 1.05;   ///< -contact_count_factor (the solver's name, so one options file serves both)
  double            grain_diameter = 0.0;    ///< -analysis_grain_diameter [m]; 0: from the data
  double            average_from   = -1e300; ///< -analysis_average_from [s]
  std::vector<int>  type_to_species;         ///< -analyze_type_map
  std::string       output;                  ///< -o FILE ("" = stdout)
  std::string       png_dir;                 ///< -analyze_png_dir DIR
  std::string       velocity_field;          ///< -velocity_field FILE.csv
  std::vector<Zone> zones;                   ///< -analysis_zones (zones.hpp)
  std::string       zones_csv;               ///< -analysis_zones_csv FILE: the counts per snapshot as a table
};

/// Reads -lacey_cell, -lacey_min_count, -lacey_layer (one reader for the solver's monitor
/// and tumbler-analyze) and checks them.
PetscErrorCode lacey_set_from_options(LaceyParams *p);

/// Reads every block of the tool (drum_ through tumbler::drum_set_from_options, lacey_, vortex_, analysis_/analyze_, fit_) and checks ranges.
PetscErrorCode analysis_set_from_options(AnalysisParams *p);

} // namespace tumbler::analysis
