// A fluid snapshot: HDF5 datasets /eps, /p, /u read back equal to the solver's fields, and an
// XDMF file beside them that points at them, with no temporary file left behind.
#include <catch2/catch.hpp>
#include "fluid_test_util.hpp"

#include <petscviewerhdf5.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace tumbler;
using namespace tumbler::fluid;

namespace {
PetscErrorCode run(MPI_Comm comm, double *diff, bool *xmf_ok, bool *no_tmp)
{
  PetscFunctionBeginUser;
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  char dir[256] = "";
  if (rank == 0) {
    const char *tmp = std::getenv("TMPDIR");
    std::snprintf(dir, sizeof dir, "%s/tumbler_fluid_io_XXXXXX", tmp ? tmp : "/tmp");
    PetscCheck(mkdtemp(dir), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "mkdtemp failed");
  }
  PetscCallMPI(MPI_Bcast(dir, sizeof dir, MPI_CHAR, 0, comm));
  DrumGeometry drum;
  FluidParams  p;
  p.cell            = 0.01; // 15x15x3
  const double g[3] = {0, -9.81, 0};
  FluidSolver  s;
  PetscCall(s.setup(comm, drum, p, g));
  for (int n = 0; n < 3; ++n) PetscCall(s.step(n * p.dt, drum.omega()));
  PetscCall(s.write_hdf5(dir, 7, 3 * p.dt));
  const std::string h5 = std::string(dir) + "/fluid_00007.h5";
  PetscViewer       v;
  PetscCall(PetscViewerHDF5Open(comm, h5.c_str(), FILE_MODE_READ, &v));
  *diff = 0;
  Vec cu;
  PetscCall(s.cell_velocity(&cu));
  for (Vec ref : {s.fluid_fraction(), s.pressure(), cu}) {
    Vec         w;
    const char *name;
    PetscCall(VecDuplicate(ref, &w));
    PetscCall(PetscObjectGetName((PetscObject)ref, &name));
    PetscCall(PetscObjectSetName((PetscObject)w, name));
    PetscCall(VecLoad(w, v));
    PetscCall(VecAXPY(w, -1.0, ref));
    PetscReal d, nr;
    PetscCall(VecNorm(w, NORM_INFINITY, &d));
    PetscCall(VecNorm(ref, NORM_INFINITY, &nr));
    *diff = std::max(*diff, (double)(d / std::max(nr, 1e-300)));
    PetscCall(VecDestroy(&w));
  }
  PetscCall(PetscViewerDestroy(&v));
  std::ifstream     x(std::string(dir) + "/fluid_00007.xmf");
  std::stringstream ss;
  ss << x.rdbuf();
  const std::string t = ss.str();
  *xmf_ok = t.find("fluid_00007.h5:/u") != std::string::npos && t.find("Dimensions=\"3 38 38 3\"") == std::string::npos && t.find("3DCoRectMesh") != std::string::npos &&
            t.find("Dimensions=\"3 15 15 3\"") != std::string::npos;
  *no_tmp = access((h5 + ".tmp").c_str(), F_OK) != 0;
  PetscCall(s.destroy());
  PetscCallMPI(MPI_Barrier(comm));
  if (rank == 0) {
    std::remove(h5.c_str());
    std::remove((std::string(dir) + "/fluid_00007.xmf").c_str());
    rmdir(dir);
  }
  PetscFunctionReturn(0);
}
} // namespace

TEST_CASE("fluid snapshots round-trip through HDF5 with an XDMF description", "[unit][fluid]")
{
  double diff   = 1;
  bool   xmf_ok = false, no_tmp = false;
  REQUIRE(run(PETSC_COMM_WORLD, &diff, &xmf_ok, &no_tmp) == 0);
  CHECK(diff == 0.0); // exact copies
  CHECK(xmf_ok);
  CHECK(no_tmp);
}
