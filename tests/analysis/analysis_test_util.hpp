// Helpers of the analysis tests: synthetic drums, a temporary folder shared by the ranks,
// and an error handler that keeps the first error message.
#pragma once
#include "test_util.hpp"
#include "tumbler/config/drum.hpp"
#include "tumbler/io/particle_table.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <petscsys.h>
#include <random>
#include <string>
#include <vector>

namespace tumbler::analysis::testing {

/// Shared helpers (tests/support/test_util.hpp), with the analysis prefix for temporary folders.
class TempDir : public tumbler::test_support::TempDir {
public:
  explicit TempDir(MPI_Comm comm = PETSC_COMM_WORLD) : tumbler::test_support::TempDir(comm, "analysis") {}
};
using tumbler::test_support::ErrorCapture;

/// A drum bed: grains on a jittered cubic lattice of spacing d inside the circle of radius
/// R - d/2 below y = cy + level, centres in [d/2, W - d/2]. species(x, y, z, rng) picks the
/// species; velocity(x, y, s, u) sets u[2] (uz = 0).
inline io::ParticleTable drum_bed(const DrumGeometry &drum, double d, double level, std::uint64_t seed,
                                  const std::function<int(const double *, std::mt19937_64 &)> &species,
                                  const std::function<void(const double *, int, double *)>    &velocity)
{
  io::ParticleTable                      t;
  std::mt19937_64                        rng(seed);
  std::uniform_real_distribution<double> jit(-0.05 * d, 0.05 * d);
  const int                              n  = (int)std::floor(2 * drum.radius / d);
  const int                              nz = (int)std::floor(drum.length / d);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        double x[3] = {drum.cx - drum.radius + (i + 0.5) * d + jit(rng), drum.cy - drum.radius + (j + 0.5) * d + jit(rng), (k + 0.5) * d + 0.5 * jit(rng)};
        if (std::hypot(x[0] - drum.cx, x[1] - drum.cy) > drum.radius - 0.5 * d || x[1] > drum.cy + level) continue;
        const std::size_t p = t.size();
        t.resize(p + 1);
        t.id[p]      = (std::int64_t)p + 1;
        t.radius[p]  = 0.5 * d * 0.98;
        t.species[p] = species(x, rng);
        for (int c = 0; c < 3; ++c) t.x[3 * p + c] = x[c];
        double u[2] = {0, 0};
        velocity(x, t.species[p], u);
        t.v[3 * p] = u[0], t.v[3 * p + 1] = u[1], t.v[3 * p + 2] = 0.0;
      }
  return t;
}

} // namespace tumbler::analysis::testing
