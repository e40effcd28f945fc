/// @file
/// @brief The paper's names of the vortex cores of a binary mixture (Chen et al., Fig. 1b, 4):
/// V1 in the heavy grains, V2 in the light grains, V3 near the top centre of the bed in the light
/// grains; not a ranking by size (the paper reports A_V2 < A_V3 at D = 5).
///
/// From the cores of the heavy species' field and of the light species' field (find_vortices, each
/// above the area floor):
/// - V1: the largest core of the heavy field;
/// - V3: when the light field has two or more cores, the one nearest the drum axis: the bed's free
///   surface passes below the axis, so the top centre of the bed is its part nearest the axis;
/// - V2: the largest core of the light field other than V3.
/// Further cores count in N but get no name. A field without cores leaves its names empty.
#pragma once
#include "tumbler/analysis/gamma_vortex.hpp"

#include <array>
#include <string>
#include <vector>

namespace tumbler::analysis {

/// @brief Where each name points: field (0 heavy, 1 light) and index into that field's cores, or -1.
struct VortexNames {
  std::array<int, 3> field{-1, -1, -1}; ///< V1, V2, V3
  std::array<int, 3> index{-1, -1, -1};
  /// The name of core @p i of field @p f ("V1", "V2", "V3" or "").
  std::string name_of(int f, int i) const;
};

/// Names the cores of @p heavy and @p light (each sorted by decreasing area, as find_vortices
/// returns them) about the drum axis (@p axis_x, @p axis_y) [m].
VortexNames name_vortices(const std::vector<Vortex> &heavy, const std::vector<Vortex> &light, double axis_x, double axis_y);

} // namespace tumbler::analysis
