/// @file
/// @brief How many contact-history slots a grain needs: the most grains that can touch it.
///
/// A grain of radius r touching one of radius R takes a cap of half-angle theta on it,
/// sin(theta) = r/(R + r), of solid angle 2 pi (1 - cos theta). Caps cannot cover the
/// sphere more densely than circles the plane (pi/(2 sqrt 3) = 0.9069), so at most
/// 0.9069 * 2/(1 - cos theta) grains touch: 13.5 for equal sizes (the kissing number is 12),
/// 31.7 for a grain twice the size of its neighbours. Slots are that bound for the largest
/// species among the smallest, 15 % over it for overlapping soft contacts, and never fewer
/// than 16 (the mono-sized value, so mono-sized checkpoints keep their layout).
#pragma once
#include "tumbler/dem/dem_params.hpp"

#include <petscsys.h>
#include <vector>

namespace tumbler::dem {

/// Upper estimate of how many grains of radius @p r can touch a grain of radius @p big at once.
double touching_bound(double big, double r);

/// History slots per grain for these species (the automatic -dem_history_slots).
PetscInt history_slots_for(const std::vector<Species> &species);

} // namespace tumbler::dem
