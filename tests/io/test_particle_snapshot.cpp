#include "io_test_util.hpp"
#include "tumbler/io/number_format.hpp"
#include "tumbler/io/particle_snapshot.hpp"
#include <catch2/catch.hpp>

#include <hdf5.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <unistd.h>

using namespace tumbler::io;
using tumbler::io::testing::ErrorCapture;
using tumbler::io::testing::TempDir;

namespace {

// Grain number k of a snapshot labelled s: awkward but reproducible values.
void grain(ParticleTable *t, std::size_t i, std::int64_t k, int s)
{
  t->id[i]      = 3 * k + 1;
  t->species[i] = static_cast<int>((k + s) % 2);
  t->radius[i]  = 1e-3 * (1 + 0.03 * std::sin(k));
  for (int d = 0; d < 3; ++d) {
    t->x[3 * i + d] = std::cos(k + 0.1 * d + s) / 3.0;
    t->v[3 * i + d] = (k == 2 && d == 1) ? -0.0 : 1e-310 * (k + d) + s;
    t->w[3 * i + d] = std::sqrt(k + d + 2.0) - s;
  }
}

// Grains [first, first + n) of snapshot s.
ParticleTable block(std::int64_t first, std::int64_t n, int s, bool omega)
{
  ParticleTable t;
  t.resize(n);
  for (std::int64_t i = 0; i < n; ++i) grain(&t, i, first + i, s);
  t.has_omega = omega;
  if (!omega) std::fill(t.w.begin(), t.w.end(), 0.0);
  return t;
}

bool same_bits(const std::vector<double> &a, const std::vector<double> &b)
{
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

bool rank0_python_check(const TempDir &dir, const std::string &code, const std::vector<std::string> &args)
{
  int rank, ok = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) ok = testing::python_check(dir.path(), code, args);
  // The other ranks wait without spinning, so that they leave python the cores.
  MPI_Request req;
  MPI_Ibcast(&ok, 1, MPI_INT, 0, PETSC_COMM_WORLD, &req);
  for (int done = 0; !done;) {
    MPI_Test(&req, &done, MPI_STATUS_IGNORE);
    if (!done) usleep(2000);
  }
  return ok;
}

// Structure ParaView relies on: a temporal collection of Polyvertex grids whose DataItems
// name existing files and the right datasets, with matching dimensions.
const char *xdmf_check = R"(import sys, os, xml.etree.ElementTree as ET
path = sys.argv[1]
want = [tuple(w.split(":")) for w in sys.argv[2].split(",") if w]  # (time, n) per grid
root = ET.parse(path).getroot()
assert root.tag == "Xdmf" and root.get("Version") == "3.0"
coll = root.find("Domain/Grid")
assert coll.get("GridType") == "Collection" and coll.get("CollectionType") == "Temporal"
grids = coll.findall("Grid")
assert len(grids) == len(want), (len(grids), want)
for g, (t, n) in zip(grids, want):
    assert float(g.find("Time").get("Value")) == float(t)
    top = g.find("Topology")
    assert top.get("TopologyType") == "Polyvertex" and top.get("NumberOfElements") == n
    geo = g.find("Geometry")
    assert geo.get("GeometryType") == "XYZ"
    items = [("position", geo.find("DataItem"))]
    attrs = {a.get("Name"): a for a in g.findall("Attribute")}
    assert set(attrs) == {"species", "radius", "id", "velocity", "omega"}, attrs.keys()
    for name in ("velocity", "omega"):
        assert attrs[name].get("AttributeType") == "Vector"
    for name, a in attrs.items():
        assert a.get("Center") == "Node"
        items.append((name, a.find("DataItem")))
    for name, d in items:
        f, ds = d.text.strip().split(":")
        assert ds == "/" + name, (ds, name)
        assert os.path.exists(os.path.join(os.path.dirname(path), f)), f
        dims = d.get("Dimensions").split()
        assert dims[0] == n and (dims[1:] == ["3"]) == (name in ("position", "velocity", "omega")), (name, dims)
        assert d.get("Format") == "HDF"
)";

} // namespace

TEST_CASE("particle snapshots read back exactly, on any rank count, with an XDMF index", "[unit][mpi][io]")
{
  int rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  TempDir                dir;
  const std::string      out = dir.file("snap");
  ParticleSnapshotWriter w;
  REQUIRE(w.open(PETSC_COMM_WORLD, out) == 0);
  // snapshot s: rank r holds 4 + 3 r (+ s) grains; in snapshot 1 the last rank holds none
  std::string want;
  for (int s = 0; s < 3; ++s) {
    std::vector<std::int64_t> counts(size);
    for (int r = 0; r < size; ++r) counts[r] = (s == 1 && r == size - 1 && size > 1) ? 0 : 4 + 3 * r + s;
    std::int64_t first = 0, total = 0;
    for (int r = 0; r < size; ++r) {
      if (r < rank) first += counts[r];
      total += counts[r];
    }
    const double time = 0.25 * s + 1.0 / 3.0;
    REQUIRE(w.write(time, 100 * s, block(first, counts[rank], s, s != 2)) == 0);
    want += (want.empty() ? "" : ",") + format_double(time) + ":" + std::to_string(total);
    ParticleTable back;
    double        t    = -1;
    PetscInt      step = -1;
    REQUIRE(read_particle_snapshot(w.snapshot_path(s), &back, &t, &step) == 0);
    const ParticleTable expect = block(0, total, s, s != 2);
    CHECK(t == time);
    CHECK(step == 100 * s);
    CHECK(back.has_omega == (s != 2));
    CHECK(back.id == expect.id);
    CHECK(back.species == expect.species);
    CHECK(same_bits(back.radius, expect.radius));
    CHECK(same_bits(back.x, expect.x));
    CHECK(same_bits(back.v, expect.v));
    CHECK(same_bits(back.w, expect.w));
  }
  CHECK(w.count() == 3);
  MPI_Barrier(PETSC_COMM_WORLD);
  std::vector<SnapshotInfo> list;
  REQUIRE(list_particle_snapshots(out, "particles", &list) == 0);
  REQUIRE(list.size() == 3);
  CHECK(list[1].path == w.snapshot_path(1));
  CHECK(list[2].time == 0.5 + 1.0 / 3.0);
  CHECK(list[2].step == 200);
  CHECK(list[0].grains == 4 * size + 3 * size * (size - 1) / 2);
  for (const auto &e : std::filesystem::directory_iterator(out)) CHECK(e.path().filename().string()[0] != '.'); // no temporaries left
  CHECK(rank0_python_check(dir, xdmf_check, {w.xdmf_path(), want}));

  SECTION("a restart keeps the snapshots up to its time and continues the numbering")
  {
    ParticleSnapshotWriter r;
    REQUIRE(r.open(PETSC_COMM_WORLD, out, "particles", true, 0.6) == 0);
    CHECK(r.count() == 2);
    CHECK(rank0_python_check(dir, xdmf_check, {r.xdmf_path(), want.substr(0, want.rfind(','))}));
    REQUIRE(r.write(0.7, 250, block(rank * 2, 2, 7, true)) == 0);
    CHECK(r.count() == 3);
    ParticleTable back;
    double        t;
    REQUIRE(read_particle_snapshot(r.snapshot_path(2), &back, &t) == 0);
    CHECK(t == 0.7);
    CHECK(back.size() == static_cast<std::size_t>(2 * size));
    const std::string want2 = want.substr(0, want.rfind(',')) + ",0.7:" + std::to_string(2 * size);
    CHECK(rank0_python_check(dir, xdmf_check, {r.xdmf_path(), want2}));
  }
}

TEST_CASE("30k-grain snapshots take milliseconds", "[unit][mpi][io]")
{
  int rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  TempDir                dir;
  const std::int64_t     n = 30000 / size;
  const ParticleTable    t = block(rank * n, n, 0, true);
  ParticleSnapshotWriter w;
  REQUIRE(w.open(PETSC_COMM_WORLD, dir.path()) == 0);
  REQUIRE(w.write(0.0, 0, t) == 0); // warm-up (first MPI-IO use)
  const auto start = std::chrono::steady_clock::now();
  const int  reps  = 3;
  for (int k = 0; k < reps; ++k) REQUIRE(w.write(0.1 * k, k, t) == 0);
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / reps;
  MPI_Allreduce(MPI_IN_PLACE, &ms, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  if (rank == 0) WARN("snapshot of " << n * size << " grains on " << size << " rank(s): " << ms << " ms per write");
  CHECK(ms < 1000); // catches a pathological writer only: busy shared machines stretch a ~6 ms write 50-fold
  ParticleTable back;
  REQUIRE(read_particle_snapshot(w.snapshot_path(reps), &back, nullptr) == 0);
  CHECK(back.size() == static_cast<std::size_t>(n * size));
}

TEST_CASE("a snapshot without grains reads back empty and stays out of the XDMF index", "[unit][io]")
{
  TempDir                dir(PETSC_COMM_SELF);
  ParticleSnapshotWriter w;
  REQUIRE(w.open(PETSC_COMM_SELF, dir.path(), "empty") == 0);
  REQUIRE(w.write(1.5, 3, ParticleTable()) == 0);
  ParticleTable back = block(0, 2, 0, true);
  double        t    = 0;
  PetscInt      step = 0;
  REQUIRE(read_particle_snapshot(w.snapshot_path(0), &back, &t, &step) == 0);
  CHECK(back.size() == 0);
  CHECK(t == 1.5);
  CHECK(step == 3);
  CHECK(testing::read_text(w.xdmf_path()).find("<Grid Name=\"empty_000000\"") == std::string::npos);
  ErrorCapture  err;
  ParticleTable bad = block(0, 2, 0, true);
  bad.radius.pop_back();
  CHECK(w.write(2.0, 4, bad) == PETSC_ERR_ARG_SIZ);
  CHECK(err.message().find("inconsistent ParticleTable") != std::string::npos);
}

TEST_CASE("reading something that is not a snapshot says what is wrong", "[unit][io]")
{
  TempDir       dir(PETSC_COMM_SELF);
  ErrorCapture  err;
  ParticleTable t;
  double        time;
  CHECK(read_particle_snapshot(dir.file("absent.h5"), &t, &time) == PETSC_ERR_FILE_OPEN);
  CHECK(err.message().find("absent.h5") != std::string::npos);
  testing::write_text(dir.file("text.h5"), "not hdf5");
  err.clear();
  CHECK(read_particle_snapshot(dir.file("text.h5"), &t, &time) == PETSC_ERR_FILE_UNEXPECTED);
  CHECK(err.message().find("not an HDF5 file") != std::string::npos);
  // an HDF5 file with only /id
  hid_t              f      = H5Fcreate(dir.file("partial.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t      n      = 2;
  hid_t              sp     = H5Screate_simple(1, &n, nullptr);
  hid_t              d      = H5Dcreate2(f, "id", H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const std::int64_t ids[2] = {1, 2};
  H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, ids);
  H5Dclose(d);
  H5Sclose(sp);
  H5Fclose(f);
  err.clear();
  CHECK(read_particle_snapshot(dir.file("partial.h5"), &t, &time) == PETSC_ERR_FILE_UNEXPECTED);
  CHECK(err.message().find("partial.h5' is not a particle snapshot: no dataset /species") != std::string::npos);
}
