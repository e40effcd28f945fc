// Random sequential insertion of the grains inside the drum, without overlap.
#include "tumbler/config/error.hpp"
#include "tumbler/dem/dem_solver.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>

namespace tumbler::dem {

PetscErrorCode DemSolver::insert_random(unsigned long long seed)
{
  io::ParticleTable t;
  long long         failed_at = -1, total = 0;
  const long        max_tries = 20000;
  PetscFunctionBeginUser;
  if (rank_ == 0) {
    std::mt19937_64  rng(seed);
    std::vector<int> order;
    for (size_t s = 0; s < p_.species.size(); ++s) order.insert(order.end(), p_.species[s].count, (int)s);
    std::shuffle(order.begin(), order.end(), rng); // species mixed along the insertion order
    const double h = 2.0 * p_.max_radius();
    // hash grid of placed grains: cell -> indices
    std::unordered_map<long long, std::vector<int>> cells;
    auto                                            key = [&](long long i, long long j, long long k) { return (i * 100003LL + j) * 100019LL + k; };
    std::uniform_real_distribution<double>          U(0.0, 1.0);
    t.resize(order.size());
    for (size_t n = 0; n < order.size(); ++n) {
      const int    s      = order[n];
      const double r      = p_.species[s].diameter / 2;
      bool         placed = false;
      for (long tries = 0; tries < max_tries && !placed; ++tries) {
        // uniform in the disc of radius R - r, and in z within the caps
        const double    rr = (drum_.radius - r) * std::sqrt(U(rng)), th = 2.0 * M_PI * U(rng);
        const double    x = drum_.cx + rr * std::cos(th), y = drum_.cy + rr * std::sin(th), z = r + (drum_.length - 2 * r) * U(rng);
        const long long ci = (long long)std::floor(x / h), cj = (long long)std::floor(y / h), ck = (long long)std::floor(z / h);
        bool            ok = true;
        for (long long a = ci - 1; a <= ci + 1 && ok; ++a)
          for (long long b = cj - 1; b <= cj + 1 && ok; ++b)
            for (long long c = ck - 1; c <= ck + 1 && ok; ++c) {
              auto it = cells.find(key(a, b, c));
              if (it == cells.end()) continue;
              for (int q : it->second) {
                const double dx = x - t.x[3 * q], dy = y - t.x[3 * q + 1], dz = z - t.x[3 * q + 2], rs = r + t.radius[q];
                if (dx * dx + dy * dy + dz * dz < rs * rs) {
                  ok = false;
                  break;
                }
              }
            }
        if (!ok) continue;
        t.id[n]        = (std::int64_t)n;
        t.species[n]   = s;
        t.radius[n]    = r;
        t.x[3 * n]     = x;
        t.x[3 * n + 1] = y;
        t.x[3 * n + 2] = z;
        cells[key(ci, cj, ck)].push_back((int)n);
        placed = true;
      }
      if (!placed) {
        failed_at = (long long)n;
        break;
      }
    }
    total = (long long)order.size();
    std::fill(t.v.begin(), t.v.end(), 0.0);
    std::fill(t.w.begin(), t.w.end(), 0.0);
  }
  PetscCallMPI(MPI_Bcast(&failed_at, 1, MPI_LONG_LONG, 0, comm_));
  PetscCallMPI(MPI_Bcast(&total, 1, MPI_LONG_LONG, 0, comm_));
  TUMBLER_CHECK_INPUT(
      failed_at < 0,
      "-species_count: could not place grain %lld of %lld without overlap after %ld random tries (random sequential insertion fills about a third "
      "of the drum at most); lower -species_count or enlarge -drum_radius / -drum_length",
      failed_at, total, max_tries);
  PetscCall(add(t));
  PetscFunctionReturn(0);
}

} // namespace tumbler::dem
