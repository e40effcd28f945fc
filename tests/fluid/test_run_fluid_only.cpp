// The fluid-only scene writes its time series and snapshots, and the options block reads and
// checks -fluid_* (a dry run, -fluid none, builds nothing; a bad value is a named error; a too
// large step fails the start-up CFL check).
#include <catch2/catch.hpp>
#include "fluid_test_util.hpp"
#include "tumbler/app/run_fluid_only.hpp"

#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>

using namespace tumbler;
using namespace tumbler::fluid;

TEST_CASE("fluid-only scene writes a time series and snapshots", "[regression][fluid]")
{
  PetscMPIInt rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  char dir[256] = "";
  if (rank == 0) {
    const char *tmp = std::getenv("TMPDIR");
    std::snprintf(dir, sizeof dir, "%s/tumbler_fluid_run_XXXXXX", tmp ? tmp : "/tmp");
    REQUIRE(mkdtemp(dir) != nullptr);
  }
  MPI_Bcast(dir, sizeof dir, MPI_CHAR, 0, PETSC_COMM_WORLD);
  DrumGeometry drum;
  FluidParams  p;
  p.cell            = 0.01;
  p.viscosity       = 1.0;
  p.dt              = 1e-2;
  const double g[3] = {0, -9.81, 0};
  REQUIRE(tumbler::app::run_fluid_only(PETSC_COMM_WORLD, drum, p, g, 0.5, 0.1, dir, 2) == 0);
  std::ifstream in(std::string(dir) + "/fluid_timeseries.csv");
  std::string   line, last;
  int           rows = 0;
  std::getline(in, line);
  CHECK(line.rfind("t,omega,err_solid_body", 0) == 0);
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  CHECK(rows == 50);
  // the last row: t = 0.5 s, error well below the start (the drum spins up in ~0.1 s here)
  double t = 0, om = 0, err = 1;
  std::sscanf(last.c_str(), "%lf,%lf,%lf", &t, &om, &err);
  CHECK(t == Approx(0.5));
  CHECK(om == Approx(drum.omega()));
  CHECK(err < 1e-2);
  // 2 snapshots asked for over 50 steps: the initial state, step 25 and step 50
  for (int i = 0; i < 4; ++i) {
    char f[64];
    std::snprintf(f, sizeof f, "/fluid_%05d.h5", i);
    CHECK((access((std::string(dir) + f).c_str(), F_OK) == 0) == (i < 3));
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  if (rank == 0) {
    std::string cmd = std::string("rm -rf '") + dir + "'";
    CHECK(std::system(cmd.c_str()) == 0);
  }
}

TEST_CASE("-fluid_* options are read, checked and named in errors", "[unit][fluid]")
{
  FluidParams p;
  PetscOptionsSetValue(nullptr, "-fluid_viscosity", "0.002");
  PetscOptionsSetValue(nullptr, "-fluid_advection", "central");
  REQUIRE(fluid_params_from_options(&p, 0.002) == 0);
  CHECK(p.viscosity == Approx(0.002));
  CHECK(p.cell == Approx(0.004)); // 2 d_p
  CHECK(p.advection == Advection::central);
  CHECK(p.enabled); // the scene switch -fluid none belongs to the app (run_params), not to this block
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  PetscOptionsSetValue(nullptr, "-fluid_density", "-3");
  CHECK(fluid_params_from_options(&p, 0.002) == PETSC_ERR_USER_INPUT);
  PetscOptionsClearValue(nullptr, "-fluid_density");
  PetscOptionsSetValue(nullptr, "-fluid_advection", "quick");
  CHECK(fluid_params_from_options(&p, 0.002) == PETSC_ERR_USER_INPUT);
  PetscOptionsClearValue(nullptr, "-fluid_advection");
  PetscOptionsClearValue(nullptr, "-fluid_viscosity");
  // start-up CFL check: 5 rpm, R = 75 mm, h = 4 mm: dt = 0.1 s gives CFL 0.98 > 0.5
  FluidParams q;
  q.cell = 0.004;
  q.dt   = 0.1;
  DrumGeometry drum;
  FluidSolver  s;
  const double g[3] = {0, 0, 0};
  CHECK(s.setup(PETSC_COMM_WORLD, drum, q, g) == PETSC_ERR_USER_INPUT);
  PetscPopErrorHandler();
  REQUIRE(s.destroy() == 0);
}
