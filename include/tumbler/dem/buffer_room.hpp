/// @file
/// @brief Room in a work array whose values are about to be rewritten, without two buffers alive.
///
/// The pair arrays and the contact-history store are rewritten at every neighbour rebuild and
/// keep their capacity from one rebuild to the next. When one must grow, std::vector would
/// allocate the larger buffer and copy while the old one is still held: for a moment the
/// largest arrays of the DEM exist twice, and that moment is the run's peak memory. Here the
/// old buffer is given back first (its values are dead) and the new one gets 10 % headroom.
#pragma once
#include <cstddef>
#include <vector>

namespace tumbler::dem {

template <class T> void make_room(std::vector<T> &v, std::size_t n)
{
  if (n <= v.capacity()) return;
  std::vector<T>().swap(v);
  v.reserve(n + n / 10);
}

} // namespace tumbler::dem
