#include "io_test_util.hpp"
#include "tumbler/io/checkpoint.hpp"
#include "tumbler/io/particle_snapshot.hpp"
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

using namespace tumbler::io;
using tumbler::io::testing::ErrorCapture;
using tumbler::io::testing::TempDir;

namespace {

double from_bits(std::uint64_t b)
{
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

// Value k of the global float64 array: the awkward ones first, then thirds.
double awkward(std::int64_t k)
{
  const double special[] = {-0.0,
                            std::numeric_limits<double>::denorm_min(),
                            -std::numeric_limits<double>::min() / 3, // subnormal
                            from_bits(0x7ff8000000000abcULL),        // NaN with a payload
                            HUGE_VAL,
                            -HUGE_VAL,
                            std::numeric_limits<double>::max(),
                            from_bits(0x000fffffffffffffULL)}; // largest subnormal
  return k < 8 ? special[k] : 1.0 / (3.0 + k);
}

// Rows [first, first + n) of the global arrays (3 components for positions).
std::vector<double> positions(std::int64_t first, std::int64_t n)
{
  std::vector<double> v;
  for (std::int64_t r = first; r < first + n; ++r)
    for (int d = 0; d < 3; ++d) v.push_back(awkward(3 * r + d));
  return v;
}
std::vector<std::int64_t> ids(std::int64_t first, std::int64_t n)
{
  std::vector<std::int64_t> v;
  for (std::int64_t r = first; r < first + n; ++r)
    v.push_back(r == 0 ? std::numeric_limits<std::int64_t>::min() : r == 1 ? std::numeric_limits<std::int64_t>::max() : 10 * r);
  return v;
}
std::vector<std::int32_t> species(std::int64_t first, std::int64_t n)
{
  std::vector<std::int32_t> v;
  for (std::int64_t r = first; r < first + n; ++r) v.push_back(static_cast<std::int32_t>(r % 2 ? -r : r));
  return v;
}

template <class T> bool same_bits(const std::vector<T> &a, const std::vector<T> &b)
{
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Rank r of a size-rank run holds 3 + 2 r rows (rank 0 of "halo" holds none).
std::int64_t rows_of(int r) { return 3 + 2 * r; }
std::int64_t first_of(int r)
{
  std::int64_t f = 0;
  for (int q = 0; q < r; ++q) f += rows_of(q);
  return f;
}

PetscErrorCode fill(CheckpointWriter *w, int rank)
{
  PetscFunctionBeginUser;
  const std::int64_t f = first_of(rank), n = rows_of(rank);
  PetscCall(w->add_array("position", positions(f, n), 3));
  PetscCall(w->add_array("id", ids(f, n)));
  const std::vector<std::int32_t> s = species(f, n);
  PetscCall(w->add_array("species", s.data(), static_cast<PetscInt>(n), 1));
  const std::vector<double> halo = rank == 0 ? std::vector<double>() : positions(100 + rank, 2);
  PetscCall(w->add_array("halo", halo, 3));
  PetscCall(w->add_attribute("time", 1.0 / 3.0));
  PetscCall(w->add_attribute("step", static_cast<std::int64_t>(1) << 40));
  PetscCall(w->add_attribute("scene", "paper_pom_glass \xce\xb1"));
  PetscCall(w->add_attribute("empty", ""));
  PetscFunctionReturn(0);
}

} // namespace

TEST_CASE("checkpoints give every rank its own rows back, bit for bit", "[unit][mpi][io]")
{
  int rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  TempDir           dir;
  const std::string p = dir.file("restart.h5");
  CheckpointWriter  w;
  REQUIRE(fill(&w, rank) == 0);
  REQUIRE(w.write(PETSC_COMM_WORLD, p) == 0);
  REQUIRE(w.write(PETSC_COMM_WORLD, p) == 0); // over an existing one
  CHECK_FALSE(std::filesystem::exists(dir.file(".restart.h5.tmp")));

  CheckpointReader r;
  REQUIRE(r.open(PETSC_COMM_WORLD, p) == 0);
  CHECK(r.writer_ranks() == size);
  CHECK(r.same_layout());
  CHECK(r.array_names() == std::vector<std::string>{"halo", "id", "position", "species"});
  const std::int64_t  f = first_of(rank), n = rows_of(rank);
  std::vector<double> x;
  PetscInt            comps = 0, rows = 0;
  REQUIRE(r.read_array("position", &x, &comps) == 0);
  CHECK(comps == 3);
  CHECK(same_bits(x, positions(f, n)));
  CHECK(std::signbit(rank == 0 ? x[0] : -1.0));
  std::vector<std::int64_t> id;
  REQUIRE(r.read_array("id", &id) == 0);
  CHECK(id == ids(f, n));
  std::vector<std::int32_t> sp;
  REQUIRE(r.read_array("species", &sp) == 0);
  CHECK(sp == species(f, n));
  std::vector<double> halo;
  REQUIRE(r.read_array("halo", &halo) == 0);
  CHECK(same_bits(halo, rank == 0 ? std::vector<double>() : positions(100 + rank, 2)));
  REQUIRE(r.array_shape("position", &rows, &comps) == 0);
  CHECK(rows == first_of(size));
  double       t    = 0;
  std::int64_t step = 0;
  std::string  scene, empty = "x";
  REQUIRE(r.read_attribute("time", &t) == 0);
  REQUIRE(r.read_attribute("step", &step) == 0);
  REQUIRE(r.read_attribute("scene", &scene) == 0);
  REQUIRE(r.read_attribute("empty", &empty) == 0);
  CHECK(t == 1.0 / 3.0);
  CHECK(step == (static_cast<std::int64_t>(1) << 40));
  CHECK(scene == "paper_pom_glass \xce\xb1");
  CHECK(empty.empty());
  CHECK(r.has_attribute("time"));
  CHECK_FALSE(r.has_attribute("dt"));

  ErrorCapture err;
  CHECK(r.read_array("id", &x) == PETSC_ERR_FILE_UNEXPECTED);
  CHECK(err.message().find("array 'id' is not stored as float64") != std::string::npos);
  err.clear();
  CHECK(r.read_array("velocity", &x) == PETSC_ERR_USER_INPUT);
  CHECK(err.message().find("has no array 'velocity'") != std::string::npos);
  err.clear();
  CHECK(r.read_attribute("dt", &t) == PETSC_ERR_USER_INPUT);
  CHECK(err.message().find("has no attribute 'dt'") != std::string::npos);
  CHECK(r.read_attribute("scene", &t) != 0);
  REQUIRE(r.close() == 0);
}

TEST_CASE("a checkpoint read on another rank count is split evenly in order", "[mpi][io]")
{
  int rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size < 2) {
    WARN("needs 2 or more ranks: covered by the _np2 test");
    return;
  }
  TempDir dir;
  // written by all ranks, read by each rank alone: all rows, in writer-rank order
  {
    CheckpointWriter w;
    REQUIRE(fill(&w, rank) == 0);
    REQUIRE(w.write(PETSC_COMM_WORLD, dir.file("many.h5")) == 0);
    CheckpointReader r;
    REQUIRE(r.open(PETSC_COMM_SELF, dir.file("many.h5")) == 0);
    CHECK_FALSE(r.same_layout());
    CHECK(r.writer_ranks() == size);
    std::vector<double> x;
    REQUIRE(r.read_array("position", &x) == 0);
    CHECK(same_bits(x, positions(0, first_of(size))));
    std::vector<std::int64_t> id;
    REQUIRE(r.read_array("id", &id) == 0);
    CHECK(id == ids(0, first_of(size)));
    REQUIRE(r.close() == 0);
  }
  // written by rank 0 alone (7 rows), read by all: 7 rows split 4, 3 on 2 ranks
  {
    const std::int64_t total = 7;
    if (rank == 0) {
      CheckpointWriter w;
      REQUIRE(w.add_array("position", positions(0, total), 3) == 0);
      REQUIRE(w.add_array("id", ids(0, total)) == 0);
      REQUIRE(w.write(PETSC_COMM_SELF, dir.file("one.h5")) == 0);
    }
    MPI_Barrier(PETSC_COMM_WORLD);
    CheckpointReader r;
    REQUIRE(r.open(PETSC_COMM_WORLD, dir.file("one.h5")) == 0);
    CHECK(r.writer_ranks() == 1);
    CHECK_FALSE(r.same_layout());
    const std::int64_t  base = total / size, extra = total % size;
    const std::int64_t  n = base + (rank < extra), f = rank * base + std::min<std::int64_t>(rank, extra);
    std::vector<double> x;
    REQUIRE(r.read_array("position", &x) == 0);
    CHECK(same_bits(x, positions(f, n)));
    std::vector<std::int64_t> id;
    REQUIRE(r.read_array("id", &id) == 0);
    CHECK(id == ids(f, n));
    long long got = static_cast<long long>(id.size()), sum = 0;
    MPI_Allreduce(&got, &sum, 1, MPI_LONG_LONG, MPI_SUM, PETSC_COMM_WORLD);
    CHECK(sum == total);
  }
}

TEST_CASE("checkpoint misuse is caught before anything is written", "[unit][mpi][io]")
{
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  TempDir                   dir;
  const std::string         p = dir.file("c.h5");
  ErrorCapture              err;
  CheckpointWriter          w;
  const std::vector<double> x(6, 1.0);
  CHECK(w.add_array("x", x, 4) == PETSC_ERR_ARG_SIZ);
  REQUIRE(w.add_array("x", x, 3) == 0);
  CHECK(w.add_array("x", x, 3) == PETSC_ERR_ARG_WRONG);
  CHECK(w.add_array("a/b", x, 3) == PETSC_ERR_ARG_WRONG);
  CHECK(w.add_array("", x, 3) == PETSC_ERR_ARG_WRONG);
  REQUIRE(w.add_attribute("t", 1.0) == 0);
  CHECK(w.add_attribute("t", 2.0) == PETSC_ERR_ARG_WRONG);
  // the ranks disagree on an attribute value: nobody writes
  REQUIRE(w.add_attribute("seed", static_cast<std::int64_t>(rank == 0 ? 1 : 2)) == 0);
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size > 1) {
    err.clear();
    CHECK(w.write(PETSC_COMM_WORLD, p) == PETSC_ERR_ARG_INCOMP);
    CHECK(err.message().find("the ranks disagree") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(p));
  }
  w.clear();
  REQUIRE(w.add_array("x", x, 3) == 0);
  REQUIRE(w.write(PETSC_COMM_WORLD, p) == 0);
  CheckpointReader r;
  err.clear();
  CHECK(r.open(PETSC_COMM_WORLD, dir.file("absent.h5")) == PETSC_ERR_FILE_OPEN);
  // a particle snapshot is an HDF5 file but not a checkpoint
  ParticleSnapshotWriter s;
  REQUIRE(s.open(PETSC_COMM_WORLD, dir.path()) == 0);
  REQUIRE(s.write(0.0, 0, ParticleTable()) == 0);
  err.clear();
  CHECK(r.open(PETSC_COMM_WORLD, s.snapshot_path(0)) == PETSC_ERR_FILE_UNEXPECTED);
  CHECK(err.message().find("is not a tumbler checkpoint") != std::string::npos);
}

namespace {

// The file's bytes with the first occurrence of @p from replaced by @p to (same length); false
// if @p from does not occur exactly once.
bool replace_once(const std::string &path, const std::string &from, const std::string &to)
{
  std::string       s  = tumbler::io::testing::read_text(path);
  const std::size_t at = s.find(from);
  if (at == std::string::npos || s.find(from, at + 1) != std::string::npos || from.size() != to.size()) return false;
  s.replace(at, from.size(), to);
  tumbler::io::testing::write_text(path, s);
  return true;
}

std::string bytes_of(const double *v, std::size_t n)
{
  return std::string(reinterpret_cast<const char *>(v), n * sizeof(double)); // the file is little-endian, as this machine
}

// Rank 0 moves the checkpoint's scalar 1/3 by one ulp (collective); true on every rank if it was found once.
bool nudge_scalar(const std::string &path, int rank)
{
  int ok = 1;
  if (rank == 0) {
    const double t = 1.0 / 3.0, u = std::nextafter(t, 1.0);
    ok = replace_once(path, bytes_of(&t, 1), bytes_of(&u, 1));
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, PETSC_COMM_WORLD);
  return ok != 0;
}

} // namespace

TEST_CASE("a damaged checkpoint is refused, naming what fails its checksum", "[unit][mpi][io]")
{
  int rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  TempDir           dir;
  const std::string p = dir.file("restart.h5");
  ErrorCapture      err;
  // unsealed (format 2): the damage must get past the whole-file hash to reach the inner checksums
  auto write_fresh = [&] {
    CheckpointWriter w;
    w.set_sealed(false);
    REQUIRE(fill(&w, rank) == 0);
    REQUIRE(w.write(PETSC_COMM_WORLD, p) == 0);
  };
  // every row of "position" is 3 distinct doubles; rows 1 and 2 are rank 0's on any rank count
  const std::vector<double> rowA = positions(1, 1), rowB = positions(2, 1);

  SECTION("an intact file is verified on any rank count")
  {
    write_fresh();
    CheckpointReader r;
    REQUIRE(r.open(PETSC_COMM_SELF, p) == 0);
    CHECK(r.verified());
    std::vector<double> x;
    CHECK(r.read_array("position", &x) == 0);
  }
  SECTION("one flipped bit in an array")
  {
    write_fresh();
    int ok = 1;
    if (rank == 0) {
      std::vector<double> bad = rowA;
      std::uint64_t       b;
      std::memcpy(&b, &bad[1], sizeof b);
      b ^= 1ULL << 17;
      std::memcpy(&bad[1], &b, sizeof b);
      ok = replace_once(p, bytes_of(rowA.data(), 3), bytes_of(bad.data(), 3));
    }
    MPI_Bcast(&ok, 1, MPI_INT, 0, PETSC_COMM_WORLD);
    REQUIRE(ok);
    CheckpointReader r;
    REQUIRE(r.open(PETSC_COMM_WORLD, p) == 0); // the scalars are intact
    std::vector<double> x;
    err.clear();
    CHECK(r.read_array("position", &x) == PETSC_ERR_FILE_UNEXPECTED);
    CHECK(err.message().find("array 'position'") != std::string::npos);
    CHECK(err.message().find("fails its checksum") != std::string::npos);
    std::vector<std::int64_t> id;
    CHECK(r.read_array("id", &id) == 0); // the others are still read
    // and on one rank, whichever rows it reads
    CheckpointReader one;
    REQUIRE(one.open(PETSC_COMM_SELF, p) == 0);
    CHECK(one.read_array("position", &x) == PETSC_ERR_FILE_UNEXPECTED);
  }
  SECTION("two rows swapped")
  {
    write_fresh();
    int ok = 1;
    if (rank == 0) {
      std::vector<double> both = rowA, swapped = rowB;
      both.insert(both.end(), rowB.begin(), rowB.end());
      swapped.insert(swapped.end(), rowA.begin(), rowA.end());
      ok = replace_once(p, bytes_of(both.data(), 6), bytes_of(swapped.data(), 6));
    }
    MPI_Bcast(&ok, 1, MPI_INT, 0, PETSC_COMM_WORLD);
    REQUIRE(ok);
    CheckpointReader r;
    REQUIRE(r.open(PETSC_COMM_WORLD, p) == 0);
    std::vector<double> x;
    err.clear();
    CHECK(r.read_array("position", &x) == PETSC_ERR_FILE_UNEXPECTED);
    CHECK(err.message().find("array 'position'") != std::string::npos);
  }
  SECTION("a sealed file: any damage is refused before HDF5 reads it")
  {
    CheckpointWriter w;
    REQUIRE(fill(&w, rank) == 0);
    REQUIRE(w.write(PETSC_COMM_WORLD, p) == 0);
    {
      CheckpointReader r;
      REQUIRE(r.open(PETSC_COMM_WORLD, p) == 0);
      CHECK(r.verified());
    }
    MPI_Barrier(PETSC_COMM_WORLD);
    REQUIRE(nudge_scalar(p, rank));
    CheckpointReader r;
    err.clear();
    CHECK(r.open(PETSC_COMM_WORLD, p) == PETSC_ERR_FILE_UNEXPECTED);
    if (rank == 0) CHECK(err.message().find("its bytes fail the whole-file hash") != std::string::npos);
    // cut short
    if (rank == 0) {
      const std::string s = testing::read_text(p);
      testing::write_text(p, s.substr(0, s.size() - 100));
    }
    MPI_Barrier(PETSC_COMM_WORLD);
    err.clear();
    CHECK(r.open(PETSC_COMM_WORLD, p) == PETSC_ERR_FILE_UNEXPECTED);
    if (rank == 0) CHECK(err.message().find("cut short or grown") != std::string::npos);
  }
  SECTION("a changed scalar")
  {
    write_fresh();
    REQUIRE(nudge_scalar(p, rank));
    CheckpointReader r;
    err.clear();
    CHECK(r.open(PETSC_COMM_WORLD, p) == PETSC_ERR_FILE_UNEXPECTED);
    CHECK(err.message().find("scalar attributes") != std::string::npos);
    CHECK(err.message().find("restart from an earlier checkpoint") != std::string::npos);
  }
}
