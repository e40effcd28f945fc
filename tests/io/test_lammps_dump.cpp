#include "io_test_util.hpp"
#include "tumbler/io/lammps_dump.hpp"
#include <catch2/catch.hpp>

using namespace tumbler::io;
using tumbler::io::testing::ErrorCapture;
using tumbler::io::testing::TempDir;

namespace {

// Three frames as LIGGGHTS and LAMMPS write them: plain, scaled + diameter + omega, triclinic.
const char *fixture = "ITEM: TIMESTEP\n"
                      "0\n"
                      "ITEM: NUMBER OF ATOMS\n"
                      "2\n"
                      "ITEM: BOX BOUNDS ff ff pp\n"
                      "-0.08 0.08\n"
                      "-0.08 0.08\n"
                      "0 0.03\n"
                      "ITEM: ATOMS id type x y z vx vy vz radius\n"
                      "5 1 0.01 0.02 0.003 0 0 -0.5 0.001\n"
                      "2 2 -0.01 -0.02 0.004 1e-3 2e-3 3e-3 0.00103\n"
                      "ITEM: TIMESTEP\n"
                      "1000\n"
                      "ITEM: TIME\n"
                      "0.05\n"
                      "ITEM: NUMBER OF ATOMS\n"
                      "2\n"
                      "ITEM: BOX BOUNDS pp pp pp\r\n"
                      "0 2\n"
                      "-1 1\n"
                      "0 0.5\n"
                      "ITEM: ATOMS type id omegaz omegay omegax diameter fx vz vy vx zs ys xs\r\n"
                      "2 5 3 2 1 0.002 9 0.3 0.2 0.1 0.5 0.25 0.75\r\n"
                      "1 2 -3 -2 -1 0.004 9 -0.3 -0.2 -0.1 0 1 0\r\n"
                      "ITEM: TIMESTEP\n"
                      "2000\n"
                      "ITEM: NUMBER OF ATOMS\n"
                      "1\n"
                      "ITEM: BOX BOUNDS xy xz yz pp pp ff\n"
                      "0 1 0.1\n"
                      "0 1 0\n"
                      "0 1 0\n"
                      "ITEM: ATOMS id type xu yu zu vx vy vz radius\n"
                      "9 1 1.5 0.5 0.25 0 0 0 0.002\n";

} // namespace

TEST_CASE("LAMMPS dumps: frames by index, columns in any order, scaled coordinates", "[unit][io]")
{
  TempDir           dir(PETSC_COMM_SELF);
  const std::string p = dir.file("drum.dump");
  testing::write_text(p, fixture);
  PetscInt n = 0;
  REQUIRE(count_lammps_dump_frames(p, &n) == 0);
  CHECK(n == 3);

  DumpFrame f;
  REQUIRE(read_lammps_dump_frame(p, 0, {}, &f) == 0);
  CHECK(f.timestep == 0);
  CHECK_FALSE(f.has_time);
  CHECK(f.box.boundary == "ff ff pp");
  CHECK(f.box.hi[2] == 0.03);
  REQUIRE(f.particles.size() == 2);
  CHECK(f.particles.id == std::vector<std::int64_t>{5, 2});
  CHECK(f.particles.species == std::vector<int>{0, 1}); // default: type - 1
  CHECK(f.particles.radius == std::vector<double>{0.001, 0.00103});
  CHECK(f.particles.x == std::vector<double>{0.01, 0.02, 0.003, -0.01, -0.02, 0.004});
  CHECK(f.particles.v == std::vector<double>{0, 0, -0.5, 1e-3, 2e-3, 3e-3});
  CHECK_FALSE(f.particles.has_omega);

  // frame 1 through a type map, counted from the end
  REQUIRE(read_lammps_dump_frame(p, -2, {7, 3}, &f) == 0);
  CHECK(f.timestep == 1000);
  CHECK(f.has_time);
  CHECK(f.time == 0.05);
  CHECK(f.particles.id == std::vector<std::int64_t>{5, 2});
  CHECK(f.particles.species == std::vector<int>{3, 7});
  CHECK(f.particles.radius == std::vector<double>{0.001, 0.002});
  CHECK(f.particles.x == std::vector<double>{1.5, -0.5, 0.25, 0, 1, 0});
  CHECK(f.particles.v == std::vector<double>{0.1, 0.2, 0.3, -0.1, -0.2, -0.3});
  CHECK(f.particles.has_omega);
  CHECK(f.particles.w == std::vector<double>{1, 2, 3, -1, -2, -3});

  REQUIRE(read_lammps_dump_frame(p, -1, {}, &f) == 0);
  CHECK(f.timestep == 2000);
  CHECK(f.box.triclinic);
  CHECK(f.box.tilt[0] == 0.1);
  CHECK(f.box.boundary == "pp pp ff");
  CHECK(f.particles.x == std::vector<double>{1.5, 0.5, 0.25});

  std::vector<DumpFrame> all;
  REQUIRE(read_lammps_dump(p, {}, &all) == 0);
  REQUIRE(all.size() == 3);
  CHECK(all[1].particles.x == std::vector<double>{1.5, -0.5, 0.25, 0, 1, 0});
  CHECK(all[2].timestep == 2000);
}

TEST_CASE("bad LAMMPS dumps are rejected with file, line and problem", "[unit][io]")
{
  TempDir           dir(PETSC_COMM_SELF);
  const std::string head = "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n";
  const std::string cols = "ITEM: ATOMS id type x y z vx vy vz radius\n";
  const std::string a1 = "1 1 0 0 0 0 0 0 0.001\n", a2 = "2 2 0 0 0 0 0 0 0.001\n";
  struct Case {
    const char      *what;
    std::string      text;
    PetscInt         index;
    std::vector<int> map;
    const char      *message;
  };
  const Case cases[] = {
      {"no frames", "hello\n", -1, {}, "no ITEM: TIMESTEP found"},
      {"index out of range", head + cols + a1 + a2, 1, {}, "frame 1 requested, but the file holds 1 frames"},
      {"negative index out of range", head + cols + a1 + a2, -2, {}, "frame -2 requested"},
      {"missing radius", head + "ITEM: ATOMS id type x y z vx vy vz\n" + a1, 0, {}, "dump:9: ITEM: ATOMS has neither 'radius' nor 'diameter'"},
      {"missing velocity", head + "ITEM: ATOMS id type x y z vx vz radius\n", 0, {}, "dump:9: ITEM: ATOMS has no 'vy' column"},
      {"partial positions", head + "ITEM: ATOMS id type x y vx vy vz radius\n", 0, {}, "has only some of the columns x y z"},
      {"partial omega", head + "ITEM: ATOMS id type x y z vx vy vz radius omegax\n", 0, {}, "all of omegax omegay omegaz"},
      {"bad number", head + cols + a1 + "2 2 0 0 zero 0 0 0 0.001\n", 0, {}, "dump:11: z: cannot read 'zero' as a number"},
      {"nan", head + cols + a1 + "2 2 0 0 0 nan 0 0 0.001\n", 0, {}, "dump:11: vx: 'nan' is not a finite number"},
      {"bad timestep", "ITEM: TIMESTEP\nten\n", 0, {}, "dump:2: timestep: cannot read 'ten' as an integer"},
      {"truncated frame", head + cols + a1, 0, {}, "dump:10: the file ends after 1 of the 2 atoms of timestep 10"},
      {"next frame too early", head + cols + a1 + head, 0, {}, "found 'ITEM: TIMESTEP' after 1 of the 2 atoms"},
      {"field count", head + cols + a1 + "2 2 0 0 0 0 0 0\n", 0, {}, "dump:11: 8 fields, but ITEM: ATOMS names 9 columns"},
      {"type beyond map", head + cols + a1 + a2, 0, {0}, "dump:11: type 2 has no species (the type map has 1 entries)"},
      {"negative species in map", head + cols + a1 + a2, 0, {0, -1}, "the type map gives type 2 the species -1"},
      {"type 0", head + cols + a1 + "2 0 0 0 0 0 0 0 0.001\n", 0, {}, "dump:11: type 0 must be >= 1"},
      {"duplicate id", head + cols + a1 + a1, 0, {}, "dump:11: duplicate id 1 in timestep 10 (first on line 10)"},
      {"zero radius", head + cols + a1 + "2 2 0 0 0 0 0 0 0\n", 0, {}, "dump:11: radius = 0 must be > 0"},
      {"no atom count", "ITEM: TIMESTEP\n1\nITEM: ATOMS id type x y z vx vy vz radius\n", 0, {}, "dump:3: ITEM: ATOMS before ITEM: NUMBER OF ATOMS"},
      {"short box", "ITEM: TIMESTEP\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0\n", 0, {}, "dump:5: a BOX BOUNDS line needs 2 numbers, found 1"},
      {"scaled triclinic",
       "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS xy xz yz pp pp pp\n0 1 0\n0 1 0\n0 1 0\nITEM: ATOMS id type xs ys zs vx vy vz radius\n",
       0,
       {},
       "dump:9: scaled coordinates in a triclinic box are not supported"},
      {"unknown item", "ITEM: TIMESTEP\n1\nITEM: BONDS\n", 0, {}, "dump:3: unknown item 'ITEM: BONDS'"},
  };
  ErrorCapture err;
  for (const Case &c : cases) {
    INFO(c.what);
    const std::string p = dir.file("bad.dump");
    testing::write_text(p, c.text);
    DumpFrame f;
    err.clear();
    const PetscErrorCode rc = read_lammps_dump_frame(p, c.index, c.map, &f);
    INFO("message: " << err.message());
    CHECK(rc == PETSC_ERR_USER_INPUT);
    CHECK(err.message().find(c.message) != std::string::npos);
    CHECK(err.message().find(p) != std::string::npos);
  }
  // reading every frame validates the frames that a single-frame read skips
  testing::write_text(dir.file("two.dump"), head + cols + a1 + "2 2 0 0 0 0 0 0 -1\n" + head + cols + a1 + a2);
  std::vector<DumpFrame> all;
  DumpFrame              f;
  CHECK(read_lammps_dump_frame(dir.file("two.dump"), -1, {}, &f) == 0);
  err.clear();
  CHECK(read_lammps_dump(dir.file("two.dump"), {}, &all) == PETSC_ERR_USER_INPUT);
  CHECK(err.message().find("two.dump:11: radius = -1 must be > 0") != std::string::npos);
  err.clear();
  CHECK(read_lammps_dump_frame(dir.file("absent.dump"), -1, {}, &f) == PETSC_ERR_FILE_OPEN);
  CHECK(err.message().find("absent.dump") != std::string::npos);
}
