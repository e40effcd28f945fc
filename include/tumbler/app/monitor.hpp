/// @file
/// @brief The time-series monitor of a DEM run: mixing, contacts, energy, overlap.
#pragma once
#include "tumbler/analysis/contact_ratio.hpp"
#include "tumbler/analysis/lacey.hpp"
#include "tumbler/app/run_params.hpp"
#include "tumbler/dem/dem_solver.hpp"

#include <vector>

namespace tumbler::app {

struct MonitorRow {
  double                  lacey_3d = 0, lacey_visible = 0;
  analysis::ContactRatios z{};
  double                  kinetic_energy = 0, max_overlap_ratio = 0;
  std::int64_t            max_overlap_grain = -1;
  std::vector<long long>  zone_counts; ///< [zone * species + s] for -monitor_zones
};

class Monitor {
public:
  /// heavy species: the densest one; tracer for Lacey: species 0 (paper).
  PetscErrorCode setup(const RunParams &r, const dem::DemParams &p);
  PetscErrorCode measure(const dem::DemSolver &dem, MonitorRow *row);
  int            heavy_species() const { return heavy_; }
  double         lacey_cell() const { return cell_; }
  double         lacey_layer() const { return layer_; }

private:
  RunParams                        r_;
  int                              heavy_ = 0, nspecies_ = 0;
  double                           cell_ = 0, layer_ = 0;
  std::vector<analysis::LaceyBins> bins_; ///< 3-D, low cap layer, high cap layer
};

} // namespace tumbler::app
