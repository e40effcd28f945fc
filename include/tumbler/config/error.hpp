/// @file
/// @brief Error conventions shared by every module.
///
/// Bad input is a PETSC_ERR_USER_INPUT error whose message names the option, the value
/// and the allowed range; broken invariants use PetscCheck with PETSC_ERR_PLIB.
#pragma once
#include <petscsys.h>

/// Fails with a user-input error (collective message on PETSC_COMM_WORLD) unless cond holds.
#define TUMBLER_CHECK_INPUT(cond, ...) PetscCheck((cond), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, __VA_ARGS__)
