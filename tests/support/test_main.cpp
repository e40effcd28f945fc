// Catch2 main for every tumbler test executable: PETSc (and MPI) are initialised once,
// so that the same test binary runs on 1 or N ranks under mpiexec. A test fails on
// every rank where one of its assertions fails; the exit code is the failure count,
// reduced over ranks so that mpiexec reports a failure from any rank.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <petscsys.h>

int main(int argc, char **argv)
{
  // PETSc options are passed after "--" so that Catch2 never sees them.
  int split = argc;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--") {
      split = i;
      break;
    }
  int                 petsc_argc = 1 + (split < argc ? argc - split - 1 : 0);
  std::vector<char *> petsc_argv{argv[0]};
  for (int i = split + 1; i < argc; ++i) petsc_argv.push_back(argv[i]);
  petsc_argv.push_back(nullptr);
  char **pargv = petsc_argv.data();
  PetscCall(PetscInitialize(&petsc_argc, &pargv, nullptr, nullptr));
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  Catch::Session session;
  int            rc = session.applyCommandLine(split, argv);
  if (rc == 0) {
    if (rank != 0) session.configData().reporterName = "compact";
    rc = session.run();
  }
  int global = 0;
  MPI_Allreduce(&rc, &global, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  PetscCall(PetscFinalize());
  return global;
}
