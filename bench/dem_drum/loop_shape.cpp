// The contact loop's floor on this core (issue 9, limit.md; outside ctest, run by loop_shape.sh):
// a loop of the same shape as DemSolver::forces on the same grains, pair list and layout, with the
// contact law taken out. Per step it does what forces() does to memory: sets every grain's force
// and torque, tests every listed pair (positions and radii of both grains) into the 32 lanes of a
// block, gathers the touching pairs' velocities, spins and stretch, runs a trivial kernel over
// the lanes (a few multiply-adds per output, vectorised), stores the stretch and adds forces and
// torques to both grains pair by pair, then tests every grain against the drum's cylinder. What
// that costs is the time of the loop's accesses alone; the real loop's time over it says how far
// the contact law adds to them. A STREAM-like triad over arrays as large as the loop's data and
// over 256 MB gives the core's bandwidth from the caches and from memory, against which the
// loop's bytes per step are set.
//   build/tests/dem/bench_loop_shape -bed BED [-reps 200] [-skin 4e-4] [-drum_radius 0.075]
// Prints "RESULT key=value" lines.
#include "tumbler/dem/neighbor_list.hpp"
#include "tumbler/io/particle_csv.hpp"

#include <petscsys.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

using namespace tumbler;

namespace {

struct Lanes {
  static constexpr int cap = 32;
  std::size_t          pair[cap];
  int                  a[cap], b[cap];
  alignas(64) double dx[cap], dy[cap], dz[cap], d2[cap], ra[cap], rb[cap];
  alignas(64) double vx[cap], vy[cap], vz[cap], wax[cap], way[cap], waz[cap], wbx[cap], wby[cap], wbz[cap], hx[cap], hy[cap], hz[cap];
  alignas(64) double fx[cap], fy[cap], fz[cap], tax[cap], tay[cap], taz[cap], tbx[cap], tby[cap], tbz[cap];
};

struct Bed {
  int                       n = 0;
  std::vector<double>       x, r, v, w, m, f, t, h;
  std::vector<std::int64_t> id;
  dem::PairList             pairs;
};

// the trivial kernel: each output a multiply-add or two of the lane's inputs (no law)
void lanes_kernel(Lanes &L, int n, double dt)
{
#pragma omp simd
  for (int l = 0; l < n; ++l) {
    const double s = L.d2[l] * 1e3 + (L.ra[l] + L.rb[l]);
    L.hx[l] += dt * L.vx[l], L.hy[l] += dt * L.vy[l], L.hz[l] += dt * L.vz[l];
    L.fx[l] = s * L.dx[l] - L.hx[l], L.fy[l] = s * L.dy[l] - L.hy[l], L.fz[l] = s * L.dz[l] - L.hz[l];
    L.tax[l] = L.ra[l] * L.wax[l] + L.fy[l], L.tay[l] = L.ra[l] * L.way[l] + L.fz[l], L.taz[l] = L.ra[l] * L.waz[l] + L.fx[l];
    L.tbx[l] = L.rb[l] * L.wbx[l] - L.fy[l], L.tby[l] = L.rb[l] * L.wby[l] - L.fz[l], L.tbz[l] = L.rb[l] * L.wbz[l] - L.fx[l];
  }
}

// one step of the loop's accesses; returns the number of touching pairs
std::size_t shape_step(Bed &B, Lanes &L, double R, double dt)
{
  const int n = B.n;
  double   *x = B.x.data(), *r = B.r.data(), *v = B.v.data(), *w = B.w.data(), *f = B.f.data(), *t = B.t.data(), *H = B.h.data();
  for (int i = 0; i < n; ++i) {
    f[3 * i] = 0.0, f[3 * i + 1] = 0.0, f[3 * i + 2] = -9.81 * B.m[i];
    t[3 * i] = t[3 * i + 1] = t[3 * i + 2] = 0.0;
  }
  const int     *A = B.pairs.a.data(), *Bb = B.pairs.b.data();
  unsigned char *held     = B.pairs.held.data();
  const size_t   np       = B.pairs.size();
  size_t         touching = 0;
  for (size_t k0 = 0; k0 < np;) {
    int m = 0;
    for (; k0 < np && m < Lanes::cap; ++k0) {
      const int           a = A[k0], b = Bb[k0];
      const double        ex = x[3 * a] - x[3 * b], ey = x[3 * a + 1] - x[3 * b + 1], ez = x[3 * a + 2] - x[3 * b + 2];
      const double        rs = r[a] + r[b], dd = ex * ex + ey * ey + ez * ez;
      const unsigned char touch = !(dd >= rs * rs);
      L.pair[m] = k0, L.a[m] = a, L.b[m] = b, L.dx[m] = ex, L.dy[m] = ey, L.dz[m] = ez, L.d2[m] = dd, L.ra[m] = r[a], L.rb[m] = r[b];
      m += touch;
      if (held[k0] > touch) H[3 * k0] = H[3 * k0 + 1] = H[3 * k0 + 2] = 0.0;
      held[k0] = touch;
    }
    for (int l = 0; l < m; ++l) {
      const int     a = L.a[l], b = L.b[l];
      const double *h = H + 3 * L.pair[l];
      L.vx[l] = v[3 * a] - v[3 * b], L.vy[l] = v[3 * a + 1] - v[3 * b + 1], L.vz[l] = v[3 * a + 2] - v[3 * b + 2];
      L.wax[l] = w[3 * a], L.way[l] = w[3 * a + 1], L.waz[l] = w[3 * a + 2], L.wbx[l] = w[3 * b], L.wby[l] = w[3 * b + 1], L.wbz[l] = w[3 * b + 2];
      L.hx[l] = h[0], L.hy[l] = h[1], L.hz[l] = h[2];
    }
    lanes_kernel(L, m, dt);
    for (int l = 0; l < m; ++l) {
      const int a = L.a[l], b = L.b[l];
      double   *h = H + 3 * L.pair[l];
      h[0] = L.hx[l], h[1] = L.hy[l], h[2] = L.hz[l];
      f[3 * a] += L.fx[l], f[3 * a + 1] += L.fy[l], f[3 * a + 2] += L.fz[l];
      t[3 * a] += L.tax[l], t[3 * a + 1] += L.tay[l], t[3 * a + 2] += L.taz[l];
      f[3 * b] -= L.fx[l], f[3 * b + 1] -= L.fy[l], f[3 * b + 2] -= L.fz[l];
      t[3 * b] += L.tbx[l], t[3 * b + 1] += L.tby[l], t[3 * b + 2] += L.tbz[l];
    }
    touching += (size_t)m;
  }
  for (int i = 0; i < n; ++i) { // the cylinder: a root and a test per grain
    const double rho = std::sqrt(x[3 * i] * x[3 * i] + x[3 * i + 1] * x[3 * i + 1]), gap = R - rho - r[i];
    if (gap < 0.0) f[3 * i] += gap * x[3 * i], f[3 * i + 1] += gap * x[3 * i + 1];
  }
  return touching;
}

template <class F> double best_seconds(int batches, int reps, F &&body)
{
  double best = 1e300;
  for (int k = 0; k < batches; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) body();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps);
  }
  return best;
}

// a[i] = b[i] + s c[i] over three arrays of n doubles: bytes per second (24 B per element, the
// store's read for ownership not counted, as STREAM does not)
double triad_rate(size_t n)
{
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const int           reps = std::max<int>(1, (int)(2e8 / (double)n));
  const double        s    = best_seconds(5, reps, [&] {
    double       *pa = a.data();
    const double *pb = b.data(), *pc = c.data();
#pragma omp simd
    for (size_t i = 0; i < n; ++i) pa[i] = pb[i] + 0.5 * pc[i];
    b[n / 2] = a[n / 3]; // each repetition depends on the one before
  });
  return 24.0 * (double)n / s;
}

} // namespace

int main(int argc, char **argv)
{
  PetscCall(PetscInitialize(&argc, &argv, nullptr, nullptr));
  char      bed_path[PETSC_MAX_PATH_LEN] = "";
  PetscInt  reps                         = 200;
  PetscReal skin = 4e-4, R = 0.075, dt = 5e-5;
  PetscBool set = PETSC_FALSE;
  PetscCall(PetscOptionsGetString(nullptr, nullptr, "-bed", bed_path, sizeof bed_path, &set));
  PetscCheck(set, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-bed BED_CSV is required (the shared bed of the paper drum benchmark)");
  PetscCall(PetscOptionsGetInt(nullptr, nullptr, "-reps", &reps, nullptr));
  PetscCall(PetscOptionsGetReal(nullptr, nullptr, "-skin", &skin, nullptr));
  PetscCall(PetscOptionsGetReal(nullptr, nullptr, "-drum_radius", &R, nullptr));
  PetscCheck(reps >= 1, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-reps %" PetscInt_FMT ": allowed [1, inf)", reps);

  io::ParticleTable tab;
  PetscCall(io::read_particle_csv(bed_path, &tab));
  Bed B;
  B.n = (int)tab.size();
  // the grains in cell order, as the solver sorts them (DemSolver::sort_local: by cell, then id)
  const double  rmax = *std::max_element(tab.radius.begin(), tab.radius.end()), cut = 2 * rmax + skin;
  dem::CellGrid grid;
  grid.bin(tab.x.data(), B.n, cut);
  std::vector<int> perm(B.n);
  std::iota(perm.begin(), perm.end(), 0);
  std::vector<std::pair<int, std::int64_t>> key(B.n);
  for (int i = 0; i < B.n; ++i) key[i] = {grid.cell_of(tab.x.data() + 3 * i), tab.id[i]};
  std::sort(perm.begin(), perm.end(), [&](int a, int b) { return key[a] < key[b]; });
  for (int i : perm) {
    B.id.push_back(tab.id[i]);
    B.r.push_back(tab.radius[i]);
    B.m.push_back(4.19e-9 * 7803.0);
    for (int d = 0; d < 3; ++d) {
      B.x.push_back(tab.x[3 * i + d]);
      B.v.push_back(tab.v[3 * i + d]);
      B.w.push_back(tab.has_omega ? tab.w[3 * i + d] : 0.0);
    }
  }
  B.f.assign(3 * B.n, 0.0);
  B.t.assign(3 * B.n, 0.0);
  dem::build_pairs(B.x.data(), B.r.data(), B.id.data(), B.n, B.n, skin, rmax, grid, &B.pairs);
  B.h.assign(3 * B.pairs.size(), 0.0);
  Lanes        L;
  std::size_t  touching = shape_step(B, L, R, dt);
  const double s_step   = best_seconds(5, (int)reps, [&] { touching = shape_step(B, L, R, dt); });
  const double np = (double)B.pairs.size(), nt = (double)touching, n = B.n;
  // bytes the step must move at least once (each datum once per step): per listed pair its two
  // indices and held byte; per touching pair its stretch read and written; per grain x, r, v, w
  // read, f and t written twice (reset, then the sums), mass read
  const double bytes = np * 9.0 + nt * 48.0 + n * (24 + 8 + 24 + 24 + 8 + 2 * 48.0);
  double       sum   = 0.0;
  for (double q : B.f) sum += q;
  const double rate_cache = triad_rate((size_t)(bytes / 24.0)), rate_mem = triad_rate((size_t(256) << 20) / 24);
  PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                        "RESULT grains=%d listed_pairs=%.0f touching_pairs=%.0f shape_seconds_per_step=%.6g bytes_per_step=%.4g "
                        "shape_bytes_per_second=%.4g triad_cache_bytes_per_second=%.4g triad_memory_bytes_per_second=%.4g checksum=%.6g\n",
                        B.n, np, nt, s_step, bytes, bytes / s_step, rate_cache, rate_mem, sum));
  PetscCall(PetscFinalize());
  return 0;
}
