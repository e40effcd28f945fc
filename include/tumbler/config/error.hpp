/// @file
/// @brief Error conventions shared by every module.
///
/// Bad input is a PETSC_ERR_USER_INPUT error whose message names the option, the value
/// and the allowed range; broken invariants use PetscCheck with PETSC_ERR_PLIB.
#pragma once
#include <petscsys.h>

/// Fails with a user-input error (collective message on PETSC_COMM_WORLD) unless cond holds.
#define TUMBLER_CHECK_INPUT(cond, ...) PetscCheck((cond), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, __VA_ARGS__)

namespace tumbler {

/// Installs the programs' error handler (after PetscInitialize): an input error
/// (PETSC_ERR_USER_INPUT, or a file that cannot be opened or read: PETSC_ERR_FILE_OPEN,
/// _READ, _UNEXPECTED) prints its message once, on rank 0 of PETSC_COMM_WORLD, as
///   <program>: input error: <message>
///   <program>: run with -help for every option, its unit, default and range
/// without PETSc's banner, configure line and traceback, and the program exits non-zero;
/// A failed write (PETSC_ERR_FILE_WRITE: disk full, file-size limit) prints
///   <program>: output error: <message>
/// likewise (exit status 3, at once: see finish()). Every other error keeps PETSc's full report
/// (PetscTraceBackErrorHandler). SIGXFSZ is ignored, so that a file-size limit fails the write.
PetscErrorCode install_error_handler(const char *program);

/// True for a failed write, reported briefly as an output error.
bool is_write_error(PetscErrorCode ierr);

/// True for the errors install_error_handler() reports briefly.
bool is_input_error(PetscErrorCode ierr);

/// The end of a program's main: finalizes PETSc and returns the exit status for @p ierr (the
/// code its work returned): 0; 2 for an input error; 3 for a failed write (at once); else @p ierr
/// (PETSc's exit then aborts the other ranks). On several ranks an input error waits up to 5 s
/// for every rank to fail the same check (then all finalize and return 2: one message, from
/// rank 0); a rank that failed a check of its own alone says it after the wait, with its rank,
/// and aborts the run (MPI_Abort, status 2), so no rank hangs in a collective call.
int finish(PetscErrorCode ierr);

} // namespace tumbler
