#include "io_test_util.hpp"
#include "tumbler/io/particle_csv.hpp"
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

using namespace tumbler::io;
using tumbler::io::testing::ErrorCapture;
using tumbler::io::testing::TempDir;

namespace {

bool same_bits(const std::vector<double> &a, const std::vector<double> &b)
{
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Grain k of a global table of n with awkward values: subnormals, -0, thirds, large ids.
void fill_grain(ParticleTable *t, std::size_t i, std::int64_t k)
{
  t->id[i]      = 1000000007LL * (k % 7) + k; // not in order of k
  t->species[i] = static_cast<int>(k % 3);
  t->radius[i]  = 1e-3 * (1.0 + k / 3.0);
  for (int d = 0; d < 3; ++d) {
    t->x[3 * i + d] = (k % 5 == 0 && d == 0) ? -0.0 : std::sin(1.0 + k + d) / 3.0;
    t->v[3 * i + d] = (k % 4 == 1) ? 4.9406564584124654e-324 * (d + 1) : std::cos(k * 0.7 + d) * 1e-7;
    t->w[3 * i + d] = (k + d) / 7.0 - 1e300 * (k == 3 && d == 2);
  }
}

} // namespace

TEST_CASE("particle CSV round trip is bit-exact and sorted by id", "[unit][mpi][io]")
{
  int rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  TempDir            dir;
  const std::int64_t n = 41;
  for (bool omega : {true, false}) {
    ParticleTable global, local;
    global.resize(n);
    for (std::int64_t k = 0; k < n; ++k) fill_grain(&global, k, k);
    // rank r holds every size-th grain; rank 1 of 2 also holds none of the first few
    std::size_t m = 0;
    for (std::int64_t k = rank; k < n; k += size) ++m;
    local.resize(m);
    m = 0;
    for (std::int64_t k = rank; k < n; k += size) fill_grain(&local, m++, k);
    local.has_omega        = omega;
    const std::string path = dir.file(omega ? "with_omega.csv" : "no_omega.csv");
    REQUIRE(write_particle_csv(PETSC_COMM_WORLD, path, local) == 0);
    ParticleTable back;
    REQUIRE(read_particle_csv(path, &back) == 0);
    REQUIRE(back.size() == static_cast<std::size_t>(n));
    CHECK(back.has_omega == omega);
    // expected: the global table sorted by id
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return global.id[a] < global.id[b]; });
    ParticleTable want;
    want.resize(n);
    for (std::int64_t k = 0; k < n; ++k) fill_grain(&want, k, static_cast<std::int64_t>(order[k]));
    if (!omega) std::fill(want.w.begin(), want.w.end(), 0.0);
    CHECK(back.id == want.id);
    CHECK(back.species == want.species);
    CHECK(same_bits(back.radius, want.radius));
    CHECK(same_bits(back.x, want.x));
    CHECK(same_bits(back.v, want.v));
    CHECK(same_bits(back.w, want.w));
    CHECK(std::signbit(back.x[3 * 0]) == std::signbit(want.x[0]));
  }
}

TEST_CASE("ranks without angular velocities contribute zeros", "[unit][mpi][io]")
{
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  TempDir       dir;
  ParticleTable t;
  t.resize(1);
  t.id[0]     = rank;
  t.radius[0] = 1e-3;
  t.w         = {7, 8, 9}; // ignored unless has_omega
  t.has_omega = rank == 0;
  REQUIRE(write_particle_csv(PETSC_COMM_WORLD, dir.file("mixed.csv"), t) == 0);
  ParticleTable back;
  REQUIRE(read_particle_csv(dir.file("mixed.csv"), &back) == 0);
  CHECK(back.has_omega);
  for (std::size_t i = 0; i < back.size(); ++i)
    for (int d = 0; d < 3; ++d) CHECK(back.w[3 * i + d] == (back.id[i] == 0 ? 7.0 + d : 0.0));
}

TEST_CASE("particle CSV columns come in any order, extra columns and comments are skipped", "[unit][io]")
{
  TempDir           dir(PETSC_COMM_SELF);
  const std::string p = dir.file("in.csv");
  testing::write_text(p, "# packing from a generator\r\n"
                         "Z, y ,x,mass,radius,species,id,vz,vy,vx\r\n"
                         "\r\n"
                         "0.3,0.2,0.1,9,1e-3,1,17,-3,-2,-1\r\n"
                         "# comment between rows\n"
                         "6,5,4,9,2e-3,0,3,-6,-5,-4\n");
  ParticleTable t;
  REQUIRE(read_particle_csv(p, &t) == 0);
  REQUIRE(t.size() == 2);
  CHECK_FALSE(t.has_omega);
  CHECK(t.id == std::vector<std::int64_t>{17, 3});
  CHECK(t.species == std::vector<int>{1, 0});
  CHECK(t.radius == std::vector<double>{1e-3, 2e-3});
  CHECK(t.x == std::vector<double>{0.1, 0.2, 0.3, 4, 5, 6});
  CHECK(t.v == std::vector<double>{-1, -2, -3, -4, -5, -6});
  CHECK(t.w == std::vector<double>(6, 0.0));
}

TEST_CASE("bad particle CSV input is rejected with file, line and problem", "[unit][io]")
{
  TempDir           dir(PETSC_COMM_SELF);
  const std::string head = "id,species,radius,x,y,z,vx,vy,vz\n";
  const std::string good = "1,0,0.001,0,0,0,0,0,0\n";
  struct Case {
    const char *what;
    std::string text;
    const char *message; // must appear in the error message
  };
  const Case cases[] = {
      {"missing column", "id,species,radius,x,y,vx,vy,vz\n1,0,0.001,0,0,0,0,0\n", "bad.csv:1: missing column 'z'"},
      {"repeated column", "id,species,radius,x,y,z,vx,vy,vz,x\n", "bad.csv:1: column 'x' appears twice"},
      {"partial omega", "id,species,radius,x,y,z,vx,vy,vz,wx,wy\n", "all of wx,wy,wz or none"},
      {"empty file", "# nothing\n\n", "no header row"},
      {"unreadable number", head + good + "2,0,0.001,0,abc,0,0,0,0\n", "bad.csv:3: column 'y': cannot read 'abc' as a number"},
      {"empty field", head + "2,0,0.001,0,,0,0,0,0\n", "bad.csv:2: column 'y': cannot read '' as a number"},
      {"nan", head + good + good.substr(0, 0) + "2,0,0.001,nan,0,0,0,0,0\n", "bad.csv:3: column 'x': 'nan' is not a finite number"},
      {"inf", head + "2,0,0.001,0,0,0,0,-inf,0\n", "bad.csv:2: column 'vy': '-inf' is not a finite number"},
      {"zero radius", head + "2,0,0,0,0,0,0,0,0\n", "bad.csv:2: radius = 0 m must be > 0"},
      {"negative radius", head + "2,0,-1e-3,0,0,0,0,0,0\n", "bad.csv:2: radius = -1e-3 m must be > 0"},
      {"negative species", head + "2,-1,1e-3,0,0,0,0,0,0\n", "bad.csv:2: species = -1 must be >= 0"},
      {"fractional species", head + "2,1.5,1e-3,0,0,0,0,0,0\n", "bad.csv:2: column 'species': cannot read '1.5' as an integer"},
      {"bad id", head + "x2,1,1e-3,0,0,0,0,0,0\n", "bad.csv:2: column 'id': cannot read 'x2' as an integer"},
      {"duplicate id", head + good + "\n" + "7,0,0.001,0,0,0,0,0,0\n" + good, "bad.csv:5: duplicate id 1 (first on line 2)"},
      {"too few fields", head + good + "2,0,0.001,0,0,0,0,0\n", "bad.csv:3: 8 fields, but the header has 9 columns"},
      {"too many fields", head + "2,0,0.001,0,0,0,0,0,0,0\n", "bad.csv:2: 10 fields, but the header has 9 columns"},
  };
  ErrorCapture err;
  for (const Case &c : cases) {
    INFO(c.what);
    const std::string p = dir.file("bad.csv");
    testing::write_text(p, c.text);
    ParticleTable t;
    err.clear();
    const PetscErrorCode rc = read_particle_csv(p, &t);
    INFO("message: " << err.message());
    CHECK(rc == PETSC_ERR_USER_INPUT);
    CHECK(err.message().find(c.message) != std::string::npos);
    CHECK(err.message().find(p) != std::string::npos);
  }
  ParticleTable t;
  err.clear();
  CHECK(read_particle_csv(dir.file("absent.csv"), &t) == PETSC_ERR_FILE_OPEN);
  CHECK(err.message().find("absent.csv") != std::string::npos);
}

TEST_CASE("writing a table with a repeated id fails on every rank", "[unit][mpi][io]")
{
  TempDir       dir;
  ParticleTable t;
  t.resize(1);
  t.id[0]     = 5;
  t.radius[0] = 1e-3;
  ErrorCapture err;
  int          size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  t.resize(2);
  t.id[1]     = 5;
  t.radius[1] = 1e-3;
  CHECK(write_particle_csv(PETSC_COMM_WORLD, dir.file("dup.csv"), t) != 0);
  CHECK_FALSE(std::filesystem::exists(dir.file("dup.csv")));
  t.x.pop_back();
  CHECK(write_particle_csv(PETSC_COMM_WORLD, dir.file("bad.csv"), t) == PETSC_ERR_ARG_SIZ);
}
