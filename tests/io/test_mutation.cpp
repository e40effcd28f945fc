// The readers against damaged files: thousands of mutated copies of valid particle CSVs,
// LAMMPS dumps and checkpoints (tests/support/mutate.hpp), from a seed. Each copy is either
// refused with an input error whose message names the file (and a line of it, where the
// message gives one), or read into something that is what the file says: every value finite,
// radii positive, ids distinct, as many grains as the file has rows (CSV) or announces
// (dumps), and for a checkpoint exactly the values written. Never a crash, a hang or a
// silent misread. A failure prints the seed, the case and its damages, so it can be
// replayed; TUMBLER_MUTATION_SEED and TUMBLER_MUTATION_CASES change the defaults. (HDF5 1.10.8
// may print "infinite loop closing library" at exit after some damaged files, with no object of
// ours left open, as the harness checks: its free lists, not a leak of the reader.)
#include "io_test_util.hpp"
#include "mutate.hpp"
#include "tumbler/io/checkpoint.hpp"
#include "tumbler/io/lammps_dump.hpp"
#include "tumbler/io/particle_csv.hpp"
#include <catch2/catch.hpp>
#include <hdf5.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>

using namespace tumbler::io;
using tumbler::io::testing::ErrorCapture;
using tumbler::io::testing::TempDir;
using tumbler::test_support::data_rows;
using tumbler::test_support::failures_of;
using tumbler::test_support::mutation_cases;
using tumbler::test_support::mutation_seed;
using tumbler::test_support::MutationOutcome;
using tumbler::test_support::run_mutations;

namespace {

// The refusal of a damaged file: an input-class error naming the file; a line it names
// exists in the file.
bool refused_well(PetscErrorCode rc, const std::string &msg, const std::string &path, const std::string &text, std::string *why)
{
  if (rc != PETSC_ERR_USER_INPUT && rc != PETSC_ERR_FILE_UNEXPECTED && rc != PETSC_ERR_FILE_READ) {
    *why = "error code " + std::to_string(rc) + " is not an input error";
    return false;
  }
  const std::size_t at = msg.find(path);
  if (at == std::string::npos) {
    *why = "the message does not name the file";
    return false;
  }
  if (msg.size() > at + path.size() + 1 && msg[at + path.size()] == ':' && std::isdigit(static_cast<unsigned char>(msg[at + path.size() + 1]))) {
    const long line  = std::strtol(msg.c_str() + at + path.size() + 1, nullptr, 10);
    long       lines = 1;
    for (char c : text) lines += c == '\n';
    if (line < 1 || line > lines) {
      *why = "the message names line " + std::to_string(line) + " of a file of " + std::to_string(lines) + " lines";
      return false;
    }
  }
  return true;
}

bool finite_table(const ParticleTable &t, std::string *why)
{
  if (!t.consistent()) {
    *why = "inconsistent table";
    return false;
  }
  std::set<std::int64_t> ids;
  for (std::size_t i = 0; i < t.size(); ++i) {
    bool ok = std::isfinite(t.radius[i]) && t.radius[i] > 0 && t.species[i] >= 0 && ids.insert(t.id[i]).second;
    for (int d = 0; d < 3; ++d) ok = ok && std::isfinite(t.x[3 * i + d]) && std::isfinite(t.v[3 * i + d]) && (!t.has_omega || std::isfinite(t.w[3 * i + d]));
    if (!ok) {
      *why = "grain " + std::to_string(i) + " (id " + std::to_string(t.id[i]) + ") has a non-finite value, radius <= 0, species < 0 or a repeated id";
      return false;
    }
  }
  return true;
}

std::string valid_csv()
{
  std::string s = "# a packing\nid,species,radius,x,y,z,vx,vy,vz,wx,wy,wz\n";
  for (int i = 0; i < 12; ++i) {
    char row[256];
    std::snprintf(row, sizeof row, "%d,%d,%.17g,%.17g,%.17g,%.17g,%.6g,%.6g,%.6g,0,0,%.6g\n", 100 + i, i % 2, 0.001 + 1e-5 * i, 0.01 * std::cos(i),
                  0.01 * std::sin(i), 0.001 * i, 0.1 * i, -0.2, 1e-3 * i, 0.5 * i);
    s += row;
  }
  return s;
}

std::string valid_dump()
{
  std::string s;
  for (int f = 0; f < 3; ++f) {
    s += "ITEM: TIMESTEP\n" + std::to_string(1000 * f) + "\nITEM: NUMBER OF ATOMS\n5\nITEM: BOX BOUNDS ff ff pp\n-0.08 0.08\n-0.08 0.08\n0 0.03\n";
    s += f == 1 ? "ITEM: ATOMS type id xs ys zs vx vy vz diameter omegax omegay omegaz\n" : "ITEM: ATOMS id type x y z vx vy vz radius\n";
    for (int i = 0; i < 5; ++i) {
      char row[256];
      if (f == 1) std::snprintf(row, sizeof row, "%d %d %.9g %.9g %.9g %.4g 0 0 0.002 0 0 %.4g\n", 1 + i % 2, i + 1, 0.1 * i, 0.5, 0.2, 0.01 * i, 3.0 * i);
      else std::snprintf(row, sizeof row, "%d %d %.9g %.9g %.9g %.4g 0 -0.5 0.001\n", i + 1, 1 + i % 2, 0.01 * i, -0.02, 0.003, 0.1 * i);
      s += row;
    }
  }
  return s;
}

} // namespace

TEST_CASE("damaged particle CSVs are refused naming the file, or read as they stand", "[unit][io]")
{
  TempDir           dir(PETSC_COMM_SELF);
  const std::string p = dir.file("grains.csv"), good = valid_csv();
  {
    ParticleTable t;
    REQUIRE(read_particle_csv((testing::write_text(p, good), p), &t) == 0);
    REQUIRE(t.size() == 12);
  }
  ErrorCapture err;
  const int    n = mutation_cases(3000);
  const auto   t = run_mutations(mutation_seed(), good, n, [&](const std::string &text) {
    testing::write_text(p, text);
    ParticleTable   grains;
    MutationOutcome o;
    err.clear();
    o.rc = read_particle_csv(p, &grains);
    if (o.rc) o.ok = refused_well(o.rc, err.message(), p, text, &o.why);
    else {
      o.ok = finite_table(grains, &o.why);
      if (o.ok && grains.size() != data_rows(text))
        o.ok = false, o.why = "read " + std::to_string(grains.size()) + " grains from " + std::to_string(data_rows(text)) + " rows";
    }
    if (!o.ok) o.why += "\nmessage: " + err.message() + "\nfile:\n" + text;
    return o;
  });
  INFO(failures_of(t));
  CHECK(t.failures.empty());
  // the damages are varied enough to make both outcomes common
  CHECK(t.refused > n / 4);
  CHECK(t.read > n / 20);
}

TEST_CASE("damaged LAMMPS dumps are refused naming the file, or read as they stand", "[unit][io]")
{
  TempDir           dir(PETSC_COMM_SELF);
  const std::string p = dir.file("run.dump"), good = valid_dump();
  {
    std::vector<DumpFrame> frames;
    REQUIRE(read_lammps_dump((testing::write_text(p, good), p), {}, &frames) == 0);
    REQUIRE(frames.size() == 3);
  }
  ErrorCapture err;
  const int    n = mutation_cases(3000);
  const auto   t = run_mutations(mutation_seed() + 1, good, n, [&](const std::string &text) {
    testing::write_text(p, text);
    std::vector<DumpFrame> frames;
    PetscInt               counted = -1;
    MutationOutcome        o;
    err.clear();
    o.rc = count_lammps_dump_frames(p, &counted);
    if (!o.rc) o.rc = read_lammps_dump(p, {}, &frames);
    if (o.rc) o.ok = refused_well(o.rc, err.message(), p, text, &o.why);
    else {
      if (static_cast<PetscInt>(frames.size()) != counted)
        o.ok = false, o.why = "read " + std::to_string(frames.size()) + " frames, counted " + std::to_string(counted);
      for (const auto &f : frames) {
        o.ok = o.ok && finite_table(f.particles, &o.why);
        for (int d = 0; d < 3; ++d) o.ok = o.ok && std::isfinite(f.box.lo[d]) && std::isfinite(f.box.hi[d]) && std::isfinite(f.box.tilt[d]);
      }
    }
    if (!o.ok) o.why += "\nmessage: " + err.message() + "\nfile:\n" + text;
    return o;
  });
  INFO(failures_of(t));
  CHECK(t.failures.empty());
  CHECK(t.refused > n / 4);
  CHECK(t.read > n / 50); // the dump reader refuses most damage: the header items leave little slack
}

TEST_CASE("damaged checkpoints are refused naming the file, or read back exactly", "[unit][io]")
{
  TempDir                   dir(PETSC_COMM_SELF);
  const std::string         p = dir.file("restart.h5");
  std::vector<double>       x;
  std::vector<std::int64_t> id;
  for (int i = 0; i < 64; ++i) {
    id.push_back(7 * i);
    for (int d = 0; d < 3; ++d) x.push_back(1.0 / (3 + 3 * i + d));
  }
  {
    CheckpointWriter w;
    REQUIRE(w.add_array("position", x, 3) == 0);
    REQUIRE(w.add_array("id", id) == 0);
    REQUIRE(w.add_attribute("time", 0.25) == 0);
    REQUIRE(w.add_attribute("step", static_cast<std::int64_t>(5000)) == 0);
    REQUIRE(w.write(PETSC_COMM_SELF, p) == 0);
  }
  const std::string good = testing::read_text(p);
  ErrorCapture      err;
  const int         n     = mutation_cases(3000) / 6; // each case opens an HDF5 file
  const auto        tally = run_mutations(mutation_seed() + 2, good, n, [&](const std::string &bytes) {
    testing::write_text(p, bytes);
    err.clear();
    CheckpointReader          r;
    std::vector<double>       gx;
    std::vector<std::int64_t> gid;
    double                    t    = 0;
    std::int64_t              step = 0;
    MutationOutcome           o;
    o.rc = r.open(PETSC_COMM_SELF, p);
    if (!o.rc) o.rc = r.read_array("position", &gx);
    if (!o.rc) o.rc = r.read_array("id", &gid);
    if (!o.rc) o.rc = r.read_attribute("time", &t);
    if (!o.rc) o.rc = r.read_attribute("step", &step);
    r.close();
    if (o.rc) o.ok = refused_well(o.rc, err.message(), p, "", &o.why);
    else if (!(gx.size() == x.size() && std::memcmp(gx.data(), x.data(), x.size() * sizeof(double)) == 0 && gid == id && t == 0.25 && step == 5000))
      o.ok = false, o.why = "read back other values than were written";
    // a refused file is closed like any other: no HDF5 object stays open
    const ssize_t open_ids = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
    if (open_ids != 0) o.ok = false, o.why += (o.why.empty() ? "" : "; ") + std::to_string(open_ids) + " HDF5 objects left open";
    if (!o.ok) o.why += "\nmessage: " + err.message();
    return o;
  });
  INFO(failures_of(tally));
  CHECK(tally.failures.empty());
  CHECK(tally.refused > n / 10);
}
