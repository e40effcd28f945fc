/// @file
/// @brief Particle tables as CSV: an importer for initial packings and an exact exporter.
///
/// Format: one header row naming the columns, then one row per grain, comma separated.
/// Required columns (any order, case-insensitive): id, species, radius [m], x, y, z [m],
/// vx, vy, vz [m/s]; optional wx, wy, wz [rad/s] (all three or none). Other columns are
/// ignored. Blank lines and lines starting with '#' are skipped. Species are 0-based.
#pragma once
#include "tumbler/io/particle_table.hpp"

#include <petscsys.h>
#include <string>

namespace tumbler::io {

/// @brief Reads the particle CSV at @p path into @p out (serial, call on one rank or all).
///
/// Every problem is a PETSC_ERR_USER_INPUT error of the form "path:line: problem": a missing
/// or repeated column, a row with the wrong number of fields, a field that is not a number
/// (or not an integer for id and species), NaN or infinity, radius <= 0, species < 0 (or, with
/// @p n_species >= 0, >= n_species), an id
/// seen before (the message gives both lines). A missing file is PETSC_ERR_FILE_OPEN.
/// out->has_omega tells whether wx, wy, wz were present (otherwise w is zero).
/// With @p n_species >= 0, a grain of species n_species or above is refused naming the file and its line.
PetscErrorCode read_particle_csv(const std::string &path, ParticleTable *out, int n_species = -1);

/// @brief Writes every rank's rows of @p local to @p path, sorted by id (collective on @p comm).
///
/// Rows are gathered to rank 0, which writes them with %.17g (reals read back bit for bit)
/// under a temporary name and renames it. The wx, wy, wz columns are written if any rank's
/// table has_omega. Duplicate ids across ranks are an error (PETSC_ERR_ARG_WRONG).
PetscErrorCode write_particle_csv(MPI_Comm comm, const std::string &path, const ParticleTable &local);

} // namespace tumbler::io
