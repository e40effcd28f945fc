// Every pressure recipe in options/ solves the projection to its tolerance, and a pressure KSP
// that fails is a hard error (PETSC_ERR_NOT_CONVERGED, the message names the prefix, the KSP/PC
// types and the reason).
#include <catch2/catch.hpp>
#include "fluid_test_util.hpp"

#include <cstdlib>
#include <dirent.h>
#include <string>
#include <vector>

using namespace tumbler;
using namespace tumbler::fluid;

namespace {
PetscErrorCode run_with(const std::vector<std::string> &files, const std::vector<std::pair<std::string, std::string>> &extra, double *ratio, PetscErrorCode *step_err)
{
  PetscFunctionBeginUser;
  PetscOptions o;
  PetscCall(PetscOptionsCreate(&o));
  for (const auto &f : files) PetscCall(PetscOptionsInsertFile(PETSC_COMM_WORLD, o, f.c_str(), PETSC_TRUE));
  for (const auto &kv : extra) PetscCall(PetscOptionsSetValue(o, kv.first.c_str(), kv.second.c_str()));
  PetscCall(PetscOptionsPush(o));
  DrumGeometry drum;
  FluidParams  p;
  p.cell            = 0.01;
  const double g[3] = {0, -9.81, 0};
  FluidSolver  s;
  PetscCall(s.setup(PETSC_COMM_WORLD, drum, p, g));
  *ratio = 0;
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  *step_err = 0;
  for (int n = 0; n < 2 && !*step_err; ++n) {
    *step_err = s.step(n * p.dt, drum.omega());
    if (!*step_err) *ratio = std::max(*ratio, s.stats().div_max / s.stats().div_star_max);
  }
  PetscPopErrorHandler();
  PetscCall(s.destroy());
  PetscCall(PetscOptionsPop());
  PetscCall(PetscOptionsDestroy(&o));
  PetscFunctionReturn(0);
}
} // namespace

TEST_CASE("each pressure recipe in options/ projects to its tolerance", "[verification][fluid]")
{
  const char *src = std::getenv("TUMBLER_SOURCE_DIR");
  REQUIRE(src != nullptr);
  const std::string dir = std::string(src) + "/options";
  std::vector<std::string> files;
  if (DIR *d = opendir(dir.c_str())) {
    while (dirent *e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.rfind("pressure_", 0) == 0 && n.size() > 5 && n.substr(n.size() - 5) == ".opts") files.push_back(dir + "/" + n);
    }
    closedir(d);
  }
  REQUIRE(files.size() >= 4);
  for (const auto &f : files) {
    double         ratio;
    PetscErrorCode err;
    REQUIRE(run_with({f}, {}, &ratio, &err) == 0);
    PetscPrintf(PETSC_COMM_WORLD, "%s: divergence after/before projection %.2e\n", f.substr(dir.size() + 1).c_str(), ratio);
    INFO(f);
    CHECK(err == 0);
    CHECK(ratio < 1e-7); // the built-in rtol 1e-10 (a recipe sets solver and preconditioner, not the tolerance)
  }
}

TEST_CASE("a pressure solve that does not converge is an error", "[unit][fluid]")
{
  double         ratio;
  PetscErrorCode err;
  REQUIRE(run_with({}, {{"-pressure_ksp_max_it", "1"}, {"-pressure_pc_type", "jacobi"}}, &ratio, &err) == 0);
  // reported as an unstable run: the brief error class (one line, status 2; error.hpp)
  CHECK(err == PETSC_ERR_USER_INPUT);
}
