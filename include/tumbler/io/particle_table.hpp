/// @file
/// @brief A plain table of grains: what importers produce and exporters consume.
///
/// Structure of arrays; vectors x, v, w hold 3 entries per grain (x0,y0,z0,x1,...).
/// SI units: m, m/s, rad/s. Species are 0-based.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tumbler::io {

struct ParticleTable {
  std::vector<std::int64_t> id;
  std::vector<int>          species;
  std::vector<double>       radius;
  std::vector<double>       x, v, w;
  bool                      has_omega = false; ///< input carried wx,wy,wz

  std::size_t size() const { return id.size(); }
  /// Every array has its length for size() grains (w only needed when has_omega).
  bool consistent() const
  {
    const std::size_t n = size();
    return species.size() == n && radius.size() == n && x.size() == 3 * n && v.size() == 3 * n && (!has_omega || w.size() == 3 * n);
  }
  void resize(std::size_t n)
  {
    id.resize(n);
    species.resize(n);
    radius.resize(n);
    x.resize(3 * n);
    v.resize(3 * n);
    w.resize(3 * n);
  }
};

} // namespace tumbler::io
