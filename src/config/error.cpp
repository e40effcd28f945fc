// The programs' error handler: short input errors, PETSc's full report for the rest (error.hpp).
#include "tumbler/config/error.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>

namespace tumbler {

namespace {

const char *program_name = "tumbler";
// the first input error's message, for a rank other than 0 that may have to say it itself
char first_message[1024] = "";
// a communicator of the error path alone: the wait in finish() can never be matched by, or
// mismatch, a collective call of the program's own on PETSC_COMM_WORLD
MPI_Comm error_comm = MPI_COMM_NULL;
// how long the ranks of a failed input check wait for one another in finish(): a check that
// every rank makes fails on all of them within this time, even oversubscribed
constexpr double gather_seconds = 5.0;

PetscErrorCode handler(MPI_Comm comm, int line, const char *fun, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *)
{
  const bool write = is_write_error(n);
  if (!is_input_error(n) && !write) return PetscTraceBackErrorHandler(comm, line, fun, file, n, p, mess, nullptr);
  if (p != PETSC_ERROR_INITIAL) return n; // the same error passing up the call stack: said once
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (!write && !first_message[0]) std::snprintf(first_message, sizeof first_message, "%s", mess ? mess : "(no message)");
  if (rank == 0) {
    const char *program = program_name;
    if (write) std::fprintf(stderr, "%s: output error: %s\n", program, mess ? mess : "(no message)");
    else
      std::fprintf(stderr, "%s: input error: %s\n%s: run with -help for every option, its unit, default and range\n", program, mess ? mess : "(no message)",
                   program);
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

namespace {

// PETSc's end, with the error path's communicator given back first
int finalize()
{
  if (error_comm != MPI_COMM_NULL) MPI_Comm_free(&error_comm);
  return PetscFinalize() ? 1 : 0;
}

// Whether every rank reaches this point within gather_seconds (collective on error_comm).
bool all_ranks_failed()
{
  MPI_Request req;
  int         met = 0;
  MPI_Ibarrier(error_comm, &req);
  const double t0 = MPI_Wtime();
  while (!met && MPI_Wtime() - t0 < gather_seconds) MPI_Test(&req, &met, MPI_STATUS_IGNORE);
  return met;
}

} // namespace

int finish(PetscErrorCode ierr)
{
  if (!ierr) return finalize();
  int size = 1, rank = 0;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (is_input_error(ierr) && (size == 1 || error_comm != MPI_COMM_NULL)) {
    // A check that every rank makes (an option, a file) fails on all of them: they meet here,
    // rank 0 has said it, and all finish cleanly with status 2. A check of one rank's own data
    // fails there alone: after the wait that rank says it (rank 0 may be working on) and stops
    // the run, so that no rank is left waiting for it in a collective call.
    if (size > 1 && !all_ranks_failed()) {
      if (rank != 0) std::fprintf(stderr, "%s: input error (found on rank %d alone): %s\n", program_name, rank, first_message);
      std::fflush(stdout);
      std::fflush(stderr);
      MPI_Abort(PETSC_COMM_WORLD, 2);
    }
    finalize();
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
  program_name = program;
  PetscCallMPI(MPI_Comm_dup(PETSC_COMM_WORLD, &error_comm));
  PetscCall(PetscPushErrorHandler(handler, nullptr));
  // a file-size limit (ulimit -f) makes a write fail with EFBIG, reported like a full disk,
  // instead of killing the program with SIGXFSZ halfway through a file
  std::signal(SIGXFSZ, SIG_IGN);
  PetscFunctionReturn(0);
}

} // namespace tumbler
