// The programs' error handler: short input errors, PETSc's full report for the rest (error.hpp).
#include "tumbler/config/error.hpp"

#include <cstdio>

namespace tumbler {

namespace {

PetscErrorCode handler(MPI_Comm comm, int line, const char *fun, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  if (!is_input_error(n)) return PetscTraceBackErrorHandler(comm, line, fun, file, n, p, mess, nullptr);
  if (p != PETSC_ERROR_INITIAL) return n; // the same error passing up the call stack: said once
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) {
    const char *program = static_cast<const char *>(ctx);
    std::fprintf(stderr, "%s: input error: %s\n%s: run with -help for every option, its unit, default and range\n", program, mess ? mess : "(no message)", program);
    std::fflush(stderr);
  }
  return n;
}

} // namespace

bool is_input_error(PetscErrorCode ierr)
{
  return ierr == PETSC_ERR_USER_INPUT || ierr == PETSC_ERR_FILE_OPEN || ierr == PETSC_ERR_FILE_READ || ierr == PETSC_ERR_FILE_UNEXPECTED;
}

int finish(PetscErrorCode ierr)
{
  if (!ierr) return PetscFinalize() ? 1 : 0;
  int size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (is_input_error(ierr) && size == 1) {
    PetscFinalize();
    return 2;
  }
  return (int)ierr;
}

PetscErrorCode install_error_handler(const char *program)
{
  PetscFunctionBeginUser;
  PetscCall(PetscPushErrorHandler(handler, const_cast<char *>(program)));
  PetscFunctionReturn(0);
}

} // namespace tumbler
