/// @file
/// @brief Vortex cores by the Gamma1/Gamma2 criteria (Graftieaux, Michard & Grosjean 2001,
/// Meas. Sci. Technol. 12:1422).
///
/// At grid point P with neighbourhood S (N points M != P):
///
///     Gamma1(P) = 1/N sum_M  [PM x U_M]_z / (|PM| |U_M|)
///     Gamma2(P) = 1/N sum_M  [PM x (U_M - U~_P)]_z / (|PM| |U_M - U~_P|)
///
/// with U~_P the mean velocity over S and P. Terms with a zero velocity (difference) add 0
/// and still count in N. Gamma1 peaks (|Gamma1| -> 1) at a vortex centre; |Gamma2| > 2/pi
/// marks where rotation dominates strain (Graftieaux et al. show Gamma2 depends only on
/// Omega/mu in the small-neighbourhood limit, with |Gamma2| = 2/pi at |Omega| = mu, e.g.
/// pure shear; solid-body rotation gives 1). The 2/pi value is the mean |sin| over a circle:
/// a square neighbourhood of half-width k gives a slightly different shear value
/// (0.604 for k = 1, tending to 0.648), a disc neighbourhood tends to 2/pi.
/// Points whose neighbourhood holds fewer than half of its points with data are left
/// undefined (NaN), so that the free surface of the bed does not make spurious cores.
#pragma once
#include "tumbler/analysis/velocity_field.hpp"
#include "tumbler/config/registry.hpp"

#include <vector>

namespace tumbler::analysis {

/// @brief Shape of the neighbourhood S: square (2k+1)^2 points, or the points of that
/// square within distance k (in cells) of P.
enum class Neighbourhood { square, disc };
const Registry<Neighbourhood> &neighbourhood_registry();

/// @brief Gamma1 and Gamma2 per grid point (NaN where undefined), indexed like the field.
struct GammaFields {
  std::vector<double> gamma1, gamma2;
};

/// Computes Gamma1 and Gamma2 of @p f with neighbourhood half-width @p halfwidth cells (>= 1).
GammaFields gamma_criteria(const VectorField2D &f, int halfwidth, Neighbourhood shape);

/// |Gamma2| of a pure shear on this neighbourhood: the mean |sin| of the offsets. Above 2/pi
/// (square, k >= 4), shear layers would pass the core threshold.
double gamma2_pure_shear(int halfwidth, Neighbourhood shape);

/// @brief One vortex core: a 4-connected region where |Gamma2| > 2/pi with one sign.
struct Vortex {
  int       field = -1;            ///< species, or -1 for the all-grains field
  double    x = 0.0, y = 0.0;      ///< centre: cell with the largest |Gamma1| in the region [m]
  double    area            = 0.0; ///< cells x h^2 [m^2]
  double    area_over_grain = 0;   ///< area / (pi d^2 / 4)
  int       sense           = 0;   ///< +1 counter-clockwise seen from +z (the drum's sense), -1 clockwise
  long long cells           = 0;   ///< grid cells in the region
  double    gamma1_peak     = 0.0; ///< Gamma1 at the centre
};

/// @brief Labels the cores of @p g on @p grid; regions with area < @p min_area [m^2] are
/// dropped. Sorted by decreasing area. @p grain_diameter [m] normalises the area.
std::vector<Vortex> find_vortices(const Grid2D &grid, const GammaFields &g, double min_area, double grain_diameter, int field);

} // namespace tumbler::analysis
