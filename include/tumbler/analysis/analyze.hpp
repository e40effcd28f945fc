/// @file
/// @brief The tumbler-analyze pipeline as library calls: per-snapshot measures, series
/// averages, velocity fields and vortices, run-table fits; JSON and plot-data outputs.
///
/// Parallel over snapshots: rank r takes snapshots r, r + P, ... and the results are
/// combined exactly (per-snapshot values are owned by one rank; velocity sums are fixed
/// point), so 1 and P ranks give identical reports.
#pragma once
#include "tumbler/analysis/analysis_options.hpp"
#include "tumbler/analysis/contact_ratio.hpp"
#include "tumbler/analysis/gamma_vortex.hpp"
#include "tumbler/analysis/lacey.hpp"
#include "tumbler/analysis/mixing_fit.hpp"
#include "tumbler/analysis/particle_input.hpp"
#include "tumbler/analysis/vortex_naming.hpp"

#include <petscsys.h>
#include <string>
#include <vector>

namespace tumbler::analysis {

/// @brief Measures of one snapshot.
struct SnapshotMeasures {
  double        time   = 0;  ///< [s], NaN when unknown
  long long     step   = -1; ///< dump timestep, -1 when none
  long long     grains = 0;
  LaceyResult   lacey_3d{}, lacey_visible{}, lacey_front{}, lacey_back{};
  ContactRatios contacts{};
  /// The Lacey indices (3-D, visible layer) of the most segregated bed these positions allow:
  /// species 0 given to the grains nearest its own centroid in the x-y section (the heavy core
  /// of the paper's pictures), the others to the rest. What "nearly complete segregation" reads
  /// as with these cells on this bed: M above it is mixing, not the cells straddling the core's
  /// edge. It rises as the core narrows in cells (a smaller drum over the same 2 d cells).
  double              segregated_3d = 0, segregated_visible = 0;
  bool                averaged = false; ///< time >= -analysis_average_from (or no time)
  std::vector<double> zone_counts;      ///< [zone * nspecies + species]: grains in each -analysis_zones zone
};

/// Replaces the 0 ("from the data") defaults: cell 2 d, layers 1 d, grid 1 d, min area 4 h^2.
void resolve_defaults(double d, AnalysisParams *p);
/// Mean grain diameter [m] of a table.
double mean_diameter(const io::ParticleTable &t);
/// The largest of the per-species mean diameters [m]: the d of the defaults.
double reference_diameter(const io::ParticleTable &t);

/// Lacey (3-D, visible layer pooled and per cap) and contact ratios of one table. Serial.
void measure_snapshot(const io::ParticleTable &t, const AnalysisParams &p, SnapshotMeasures *m);

/// @brief A velocity field with its Gamma fields and cores; field -1 = all grains,
/// -2 = a field read from -velocity_field.
struct FieldResult {
  int                 field = -1;
  VectorField2D       velocity;
  GammaFields         gamma;
  std::vector<Vortex> vortices;
};

/// Gamma criteria and cores of @p f with the vortex parameters of @p p.
FieldResult analyse_field(const VectorField2D &f, int field, const AnalysisParams &p);

/// @brief Everything tumbler-analyze reports.
struct AnalysisReport {
  AnalysisParams                params; ///< with defaults resolved
  PetscMPIInt                   ranks          = 1;
  double                        grain_diameter = 0;
  int                           nspecies       = 0;
  std::vector<SnapshotRef>      snapshots;
  std::vector<SnapshotMeasures> series;
  int                           averaged = 0;
  double                        lacey_3d = 0, lacey_visible = 0, z_hh = 0, z_ll = 0, z_hl = 0; ///< means over averaged snapshots
  double                        segregated_3d = 0, segregated_visible = 0;                     ///< means of SnapshotMeasures::segregated_*
  std::vector<FieldResult>      fields; ///< species 0..n-1, then all grains (-1), then a given field (-2)
  std::vector<RunPoint>         runs;
  bool                          has_fit = false;
  SweepFit                      fit;
  /// Whether the cores of field @p f make N: the species fields (the paper's N counts the
  /// cores of heavy and light grains), or a -velocity_field when no particles were given.
  bool counted(int f) const;
  /// N, the number of counted cores.
  int n_vortices() const;
  /// The paper's names V1, V2, V3 of a binary mixture's cores (vortex_naming.hpp); field 0 is the
  /// heavy species' field, 1 the light one's. Empty with other than two species.
  VortexNames names;
  int         heavy_field = -1, light_field = -1; ///< indices into fields of the two named fields
};

/// Reads and measures @p files (collective on @p comm); fills series, averages, fields.
PetscErrorCode analyze_particle_files(MPI_Comm comm, const std::vector<std::string> &files, AnalysisReport *r);

/// Reads x,y,u,v on a regular grid (points in any order; missing points have no data).
/// Errors name the file and line: missing columns, duplicate or off-grid points.
PetscErrorCode read_velocity_field_csv(const std::string &path, VectorField2D *f);

/// Reads a run table: D, M and one of Re_g (also re, re_g), omega [rad/s], rpm; Re_g from
/// omega as rho_f omega R d / mu_f with the fit_ options, -drum_radius and @p d [m].
PetscErrorCode read_run_table(const std::string &path, const AnalysisParams &p, double d, std::vector<RunPoint> *runs);

/// The JSON report (keys lacey_3d, lacey_visible, z_hh, z_ll, z_hl, n_vortices, vortices,
/// series, fit, inputs).
PetscErrorCode report_json(const AnalysisReport &r, std::string *text);

/// Writes the plot inputs of tools/analysis_plots.py into @p dir: analysis.json,
/// section.csv (grains of @p last), velocity_<field>.csv, fit_runs.csv. Serial.
/// The zone counts per snapshot as CSV: snapshot, time, then <label>_s<species> columns (q1..q4, box1, ..).
PetscErrorCode write_zone_table(const AnalysisReport &r, const std::string &path);

PetscErrorCode write_plot_data(const AnalysisReport &r, const io::ParticleTable *last, const std::string &dir);

} // namespace tumbler::analysis
