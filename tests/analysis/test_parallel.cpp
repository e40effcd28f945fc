#include "analysis_test_util.hpp"
#include "tumbler/analysis/analyze.hpp"
#include "tumbler/io/particle_csv.hpp"
#include "tumbler/io/particle_snapshot.hpp"
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>

using namespace tumbler;
using namespace tumbler::analysis;

static int rank_of(MPI_Comm c)
{
  int r;
  MPI_Comm_rank(c, &r);
  return r;
}
static int size_of(MPI_Comm c)
{
  int s;
  MPI_Comm_size(c, &s);
  return s;
}

TEST_CASE("Lacey bins and velocity sums: split over ranks equals serial, bit for bit", "[mpi][analysis]")
{
  const int    rank = rank_of(PETSC_COMM_WORLD), size = size_of(PETSC_COMM_WORLD);
  const double lo[3] = {-0.02, -0.02, 0}, hi[3] = {0.02, 0.02, 0.01};
  LaceyBins    all(lo, hi, 2e-3, false), part(lo, hi, 2e-3, false);
  Grid2D       g;
  g.x0 = g.y0 = -0.02, g.h = 1e-3, g.nx = g.ny = 40;
  VelocityAverager                       vall(g, 2), vpart(g, 2);
  std::mt19937_64                        rng(99);
  std::uniform_real_distribution<double> u(-0.02, 0.02), w(0, 0.01), vel(-0.3, 0.3);
  for (int i = 0; i < 20000; ++i) {
    const double x[3] = {u(rng), u(rng), w(rng)}, a = vel(rng), b = vel(rng);
    const bool   tr = (rng() % 3) == 0;
    all.add(x, tr);
    vall.add(x[0], x[1], tr ? 0 : 1, a, b);
    if (i % size == rank) part.add(x, tr), vpart.add(x[0], x[1], tr ? 0 : 1, a, b);
  }
  REQUIRE(part.allreduce(PETSC_COMM_WORLD) == 0);
  REQUIRE(vpart.allreduce(PETSC_COMM_WORLD) == 0);
  const LaceyResult s = all.compute(3), p = part.compute(3);
  CHECK(p.M == s.M); // exact
  CHECK(p.cells == s.cells);
  CHECK(p.sigma2 == s.sigma2);
  for (int f = 0; f < 3; ++f) {
    VectorField2D A = vall.mean(f, 1), B = vpart.mean(f, 1);
    CHECK(A.valid == B.valid);
    bool same = true;
    for (long long c = 0; c < g.size(); ++c)
      if (A.valid[c]) same = same && A.u[c] == B.u[c] && A.v[c] == B.v[c];
    CHECK(same);
  }
}

static std::string without_ranks(std::string j)
{
  const std::string key = "\"ranks\": ";
  const auto        at  = j.find(key);
  if (at != std::string::npos) j.replace(at + key.size(), j.find_first_of(",\n", at) - at - key.size(), "?");
  return j;
}

TEST_CASE("tumbler-analyze pipeline: 1 rank and all ranks give the same report", "[mpi][analysis][pipeline]")
{
  testing::TempDir tmp(PETSC_COMM_WORLD);
  const int        rank = rank_of(PETSC_COMM_WORLD), size = size_of(PETSC_COMM_WORLD);
  AnalysisParams   p;
  p.drum.radius = 0.025, p.drum.length = 0.008, p.drum.rpm = 20;
  std::vector<std::string> files;
  // three CSV snapshots (from segregated to mixed) and one HDF5 snapshot written by all ranks
  for (int k = 0; k < 3; ++k) {
    io::ParticleTable t = testing::drum_bed(
        p.drum, 1e-3, 0.002, 10 + k, [k](const double *x, std::mt19937_64 &g) { return (g() % 3 < (unsigned)k) ? (int)(g() & 1) : (x[1] < -0.01 ? 0 : 1); },
        [](const double *x, int s, double *u) { u[0] = -(s ? 1.5 : 2.0) * (x[1] + 0.01), u[1] = (s ? 1.5 : 2.0) * x[0]; });
    const std::string f = tmp.file("snap" + std::to_string(k) + ".csv");
    if (rank == 0) REQUIRE(io::write_particle_csv(PETSC_COMM_SELF, f, t) == 0);
    files.push_back(f);
  }
  {
    io::ParticleTable t = testing::drum_bed(
        p.drum, 1e-3, 0.0, 20, [](const double *, std::mt19937_64 &g) { return (int)(g() & 1); },
        [](const double *x, int, double *u) { u[0] = -x[1], u[1] = x[0]; });
    io::ParticleTable mine;
    for (std::size_t i = 0; i < t.size(); ++i)
      if ((int)(i % size) == rank) {
        const std::size_t n = mine.size();
        mine.resize(n + 1);
        mine.id[n] = t.id[i], mine.species[n] = t.species[i], mine.radius[n] = t.radius[i];
        for (int c = 0; c < 3; ++c) mine.x[3 * n + c] = t.x[3 * i + c], mine.v[3 * n + c] = t.v[3 * i + c];
      }
    io::ParticleSnapshotWriter w;
    REQUIRE(w.open(PETSC_COMM_WORLD, tmp.file("h5")) == 0);
    REQUIRE(w.write(1.5, 30, mine) == 0);
    files.push_back(w.snapshot_path(0));
  }
  MPI_Barrier(PETSC_COMM_WORLD);

  AnalysisReport par, ser;
  par.params = ser.params = p;
  REQUIRE(analyze_particle_files(PETSC_COMM_WORLD, files, &par) == 0);
  REQUIRE(analyze_particle_files(PETSC_COMM_SELF, files, &ser) == 0);
  REQUIRE(par.series.size() == 4);
  CHECK(par.series[3].time == 1.5);
  CHECK(par.series[3].step == 30);
  CHECK(par.series[3].lacey_3d.M == Approx(1.0).margin(0.08));
  CHECK(par.series[0].lacey_3d.M < 0.15);
  std::string a, b;
  REQUIRE(report_json(par, &a) == 0);
  REQUIRE(report_json(ser, &b) == 0);
  CHECK(par.ranks == size);
  const bool same = without_ranks(a) == without_ranks(b);
  if (!same) INFO(a.substr(0, 3000) << "\n----\n" << b.substr(0, 3000));
  CHECK(same);
  CHECK(par.n_vortices() == ser.n_vortices());
}
