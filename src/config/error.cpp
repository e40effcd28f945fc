// The programs' error handler: short input errors, PETSc's full report for the rest (error.hpp).
#include "tumbler/config/error.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>

namespace tumbler {

namespace {

PetscErrorCode handler(MPI_Comm comm, int line, const char *fun, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  const bool write = is_write_error(n);
  if (!is_input_error(n) && !write) return PetscTraceBackErrorHandler(comm, line, fun, file, n, p, mess, nullptr);
  if (p != PETSC_ERROR_INITIAL) return n; // the same error passing up the call stack: said once
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) {
    const char *program = static_cast<const char *>(ctx);
    if (write) std::fprintf(stderr, "%s: output error: %s\n", program, mess ? mess : "(no message)");
    else std::fprintf(stderr, "%s: input error: %s\n%s: run with -help for every option, its unit, default and range\n", program, mess ? mess : "(no message)", program);
    std::fflush(stderr);
  }
  return n;
}

} // namespace

bool is_input_error(PetscErrorCode ierr)
{
  return ierr == PETSC_ERR_USER_INPUT || ierr == PETSC_ERR_FILE_OPEN || ierr == PETSC_ERR_FILE_READ || ierr == PETSC_ERR_FILE_UNEXPECTED;
}

bool is_write_error(PetscErrorCode ierr) { return ierr == PETSC_ERR_FILE_WRITE; }

int finish(PetscErrorCode ierr)
{
  if (!ierr) return PetscFinalize() ? 1 : 0;
  int size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (is_input_error(ierr) && size == 1) {
    PetscFinalize();
    return 2;
  }
  if (is_write_error(ierr)) {
    // HDF5 1.10 leaves a file whose close failed (a full disk, a file-size limit) half-closed,
    // and closing it again at MPI_Finalize or exit crashes: everything already written is
    // closed and flushed, so leave at once (under mpiexec the other ranks are then stopped)
    std::fflush(stdout);
    std::fflush(stderr);
    std::_Exit(3);
  }
  return (int)ierr;
}

PetscErrorCode install_error_handler(const char *program)
{
  PetscFunctionBeginUser;
  PetscCall(PetscPushErrorHandler(handler, const_cast<char *>(program)));
  // a file-size limit (ulimit -f) makes a write fail with EFBIG, reported like a full disk,
  // instead of killing the program with SIGXFSZ halfway through a file
  std::signal(SIGXFSZ, SIG_IGN);
  PetscFunctionReturn(0);
}

} // namespace tumbler
