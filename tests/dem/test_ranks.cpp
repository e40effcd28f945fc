// The same small drum on 1 and on P ranks gives the same grains, with each decomposition
// (rcb, slab). Run under mpiexec -n P (registered with 2 and 8): the scene runs on
// PETSC_COMM_WORLD (boxes, ghosts, migration, rebalancing) and again on a communicator
// holding rank 0 alone; rank 0 compares the two, sorted by id. On 8 ranks the bisection boxes
// meet at edges and corners (ghosts from up to 7 other ranks, checked), the slabs of this
// 40 mm drum are 5 mm wide (ghosts from the next slab but one when narrower than the cut).
//
// The two runs are not bitwise equal: the force on a grain is summed over its contacts in
// the order of the pair list, which on P ranks follows each rank's own cell grid (local
// grains and ghosts), so the sums differ in the last bit and the difference then grows
// with the chaotic dynamics of the packing. Checked: the 600 grains are the same ones; after
// 200 steps the states agree within 1e-9 m and 1e-9 m/s (measured: bitwise equal, since
// the grains are still falling freely or touch one partner, and a + b = b + a); later, as
// the bed forms at the bottom of the drum (across the boxes' boundaries), the
// difference must stay within 1e3 times that of a control: the 1-rank run restarted from
// positions moved by one ulp, which measures how fast this scene amplifies round-off by
// itself. Measured (1 vs 2 ranks / control): 400 steps 0 / 1.2e-14 m, 600 steps 0 /
// 7.1e-12 m, 800 steps 6.7e-15 / 6.1e-7 m, 1000 steps 8.9e-10 / 1.8e-4 m. A wrong ghost,
// migration or carried-over contact history shows at its first contact as a difference of
// a contact force times dt^2 / m (>= 1e-9 m here), far above the control at 400-600 steps.
#include "dem_test_util.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

using namespace demtest;
using tumbler::dem::DecompositionType;

namespace {

struct Snapshot {
  std::vector<std::int64_t> id;
  std::vector<double>       x, v; // 3 per grain, sorted by id
};

DemParams ranks_params(DecompositionType how = DecompositionType::rcb)
{
  DemParams p;
  p.decomposition        = how;
  p.species              = {{7803.0, 2e-3, 300}, {1382.0, 2e-3, 300}}; // steel and POM, 2 mm
  p.material.young       = 5e6;
  p.material.poisson     = 0.3;
  p.material.restitution = 0.5;
  p.material.friction    = 0.3;
  p.material.rolling     = 0.0002;
  p.rolling              = RollingModel::cdt;
  p.rolling_name         = "cdt";
  p.dt                   = 5e-5;
  p.gravity[0] = 0.0, p.gravity[1] = -9.81, p.gravity[2] = 0.0;
  return p;
}

// Gathers the grains on rank 0 of @p comm, sorted by id.
Snapshot gather(MPI_Comm comm, const ParticleTable &t)
{
  int rank, size;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const int        n = (int)t.size();
  std::vector<int> counts(size), displ(size + 1, 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  for (int r = 0; r < size; ++r) displ[r + 1] = displ[r] + counts[r];
  const int                 total = displ[size];
  std::vector<std::int64_t> id(rank == 0 ? total : 0);
  std::vector<double>       x(rank == 0 ? 3 * total : 0), v(rank == 0 ? 3 * total : 0);
  MPI_Gatherv(t.id.data(), n, MPI_INT64_T, id.data(), counts.data(), displ.data(), MPI_INT64_T, 0, comm);
  std::vector<int> c3(size), d3(size);
  for (int r = 0; r < size; ++r) c3[r] = 3 * counts[r], d3[r] = 3 * displ[r];
  MPI_Gatherv(t.x.data(), 3 * n, MPI_DOUBLE, x.data(), c3.data(), d3.data(), MPI_DOUBLE, 0, comm);
  MPI_Gatherv(t.v.data(), 3 * n, MPI_DOUBLE, v.data(), c3.data(), d3.data(), MPI_DOUBLE, 0, comm);
  Snapshot s;
  if (rank == 0) {
    std::vector<int> order(total);
    for (int k = 0; k < total; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return id[a] < id[b]; });
    for (int k : order) {
      s.id.push_back(id[k]);
      for (int d = 0; d < 3; ++d) {
        s.x.push_back(x[3 * k + d]);
        s.v.push_back(v[3 * k + d]);
      }
    }
  }
  return s;
}

// The random packing, made once by insert_random on rank 0 alone (the runs add it back).
ParticleTable initial_grains()
{
  const DemParams p    = ranks_params();
  const auto      drum = make_drum(0.02, 0.01, 5.0);
  DemSolver       dem;
  ParticleTable   t;
  REQUIRE(dem.setup(PETSC_COMM_SELF, p, drum) == 0);
  REQUIRE(dem.insert_random(2026) == 0);
  REQUIRE(dem.local_table(&t) == 0);
  dem.destroy();
  return t;
}

struct RunInfo {
  long        rebuilds = 0, ghosts = 0, min_owned = 0, max_neighbours = 0;
  std::string cuts;
};

// Runs the scene on @p comm from @p t (given on its rank 0) and returns the grains (on its
// rank 0) at each checkpoint.
std::map<long, Snapshot> run(MPI_Comm comm, const ParticleTable &t0, const std::vector<long> &checkpoints, RunInfo *info,
                             DecompositionType how = DecompositionType::rcb)
{
  const DemParams p    = ranks_params(how);
  const auto      drum = make_drum(0.02, 0.01, 5.0);
  DemSolver       dem;
  int             rank;
  MPI_Comm_rank(comm, &rank);
  REQUIRE(dem.setup(comm, p, drum) == 0);
  REQUIRE(dem.add(rank == 0 ? t0 : ParticleTable{}) == 0);
  REQUIRE(dem.initialize() == 0);
  std::map<long, Snapshot> out;
  long                     n = 0;
  ParticleTable            t;
  for (long c : checkpoints) {
    for (; n < c; ++n) REQUIRE(dem.step(drum.omega()) == 0);
    REQUIRE(dem.local_table(&t) == 0);
    out[c] = gather(comm, t);
  }
  REQUIRE(dem.check_state(n) == 0);
  info->rebuilds = (long)dem.rebuilds();
  PetscInt nsw   = 0;
  REQUIRE(DMSwarmGetLocalSize(dem.swarm(), &nsw) == 0);
  long ghosts = (long)(nsw - dem.local_count()), owned = (long)dem.local_count(), nbrs = (long)dem.ghost_neighbours().size();
  MPI_Allreduce(&ghosts, &info->ghosts, 1, MPI_LONG, MPI_SUM, comm);
  MPI_Allreduce(&owned, &info->min_owned, 1, MPI_LONG, MPI_MIN, comm);
  MPI_Allreduce(&nbrs, &info->max_neighbours, 1, MPI_LONG, MPI_MAX, comm);
  info->cuts = dem.decomposition().text();
  dem.destroy();
  return out;
}

struct Diff {
  double dx = 0, dv = 0, vmax = 0;
  bool   same_ids = true;
};

Diff compare(const Snapshot &a, const Snapshot &b)
{
  Diff d;
  if (a.id != b.id || a.id.size() != 600) {
    d.same_ids = false;
    return d;
  }
  for (size_t k = 0; k < a.x.size(); ++k) {
    d.dx   = std::max(d.dx, std::abs(a.x[k] - b.x[k]));
    d.dv   = std::max(d.dv, std::abs(a.v[k] - b.v[k]));
    d.vmax = std::max(d.vmax, std::abs(a.v[k]));
  }
  return d;
}

} // namespace

TEST_CASE("a small drum settles the same on 1 and on P ranks, boxes by bisection and by slabs", "[mpi][dem]")
{
  int rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  REQUIRE(size >= 2);
  const std::vector<long> checkpoints{200, 400, 600, 800, 1000};
  ParticleTable           t0;
  if (rank == 0) t0 = initial_grains();
  MPI_Comm solo;
  MPI_Comm_split(PETSC_COMM_WORLD, rank == 0 ? 0 : MPI_UNDEFINED, 0, &solo);
  RunInfo                  info1, info1p;
  std::map<long, Snapshot> one, ctrl;
  if (rank == 0) {
    one = run(solo, t0, checkpoints, &info1);
    // control: the same 1-rank run from positions moved by one ulp, to show how fast any
    // round-off difference grows in this scene by itself
    ParticleTable tp = t0;
    for (double &x : tp.x) x = std::nextafter(x, 1.0);
    ctrl = run(solo, tp, checkpoints, &info1p);
    MPI_Comm_free(&solo);
  }
  for (DecompositionType how : {DecompositionType::rcb, DecompositionType::slab}) {
    const char *name = how == DecompositionType::rcb ? "rcb" : "slab";
    INFO("decomposition " << name << " on " << size << " ranks");
    RunInfo    info;
    const auto many = run(PETSC_COMM_WORLD, t0, checkpoints, &info, how);
    // rank 0 compares; the verdicts go to every rank so that all assert the same
    double verdict[4] = {0, 0, 1, 1};
    if (rank == 0) {
      std::printf("1 vs %d ranks (%s: cuts %s): rebuilds %ld / %ld, ghosts %ld, at most %ld neighbours, fewest grains on a rank %ld\n", size, name,
                  info.cuts.c_str(), info1.rebuilds, info.rebuilds, info.ghosts, info.max_neighbours, info.min_owned);
      for (long c : checkpoints) {
        const Diff d = compare(one.at(c), many.at(c)), e = compare(one.at(c), ctrl.at(c));
        std::printf(
            "  after %5ld steps: 1 vs %d ranks max |dx| = %.3e m, |dv| = %.3e m/s; 1 rank vs 1 ulp moved: |dx| = %.3e m, |dv| = %.3e m/s (max |v| %.3e m/s)\n",
            c, size, d.dx, d.dv, e.dx, e.dv, d.vmax);
        if (!d.same_ids) verdict[2] = 0;
        if (c == 200) verdict[0] = d.dx, verdict[1] = d.dv;
        // beyond 200 steps: the 1-vs-P-rank difference must look like round-off grown by
        // the scene's own chaos (the control), not like a systematic error
        if (c > 200 && d.dx > 1e3 * e.dx + 1e-12) verdict[3] = 0;
      }
    }
    MPI_Bcast(verdict, 4, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
    // every rank holds grains and ghosts cross the boxes' faces (the P-rank path was used)
    CHECK(info.min_owned > 0);
    CHECK(info.ghosts > 0);
    if (how == DecompositionType::slab) CHECK(info.cuts.find("1:") == std::string::npos); // every cut along x
    if (how == DecompositionType::slab) CHECK(info.cuts.find("2:") == std::string::npos);
    // 8 bisection boxes of this bed meet at edges and corners: more than the 2 face neighbours of a slab
    if (how == DecompositionType::rcb && size >= 8) CHECK(info.max_neighbours > 2);
    CHECK(verdict[2] == 1.0); // the same 600 grains on both, none lost or duplicated
    // 1e-9 m after 200 steps (the brief's tolerance); measured: 0 (bitwise equal)
    CHECK(verdict[0] < 1e-9);
    CHECK(verdict[1] < 1e-9);
    CHECK(verdict[3] == 1.0);
  }
}
