/// @file
/// @brief Checks that a particle table is fit for analysis, with errors naming file and line.
#pragma once
#include "tumbler/config/drum.hpp"
#include "tumbler/io/particle_table.hpp"

#include <petscsys.h>
#include <string>
#include <vector>

namespace tumbler::analysis {

/// @brief How to name grain p in messages: "path:line" when @p lines is given (the file
/// line of each row), else "path: grain id N (row p)".
struct RowLabels {
  std::string       path;
  std::string       note; ///< appended to the location, e.g. " (frame 3)"
  std::vector<long> lines;
  std::string       operator()(const io::ParticleTable &t, std::size_t p) const;
  std::string       where() const { return path + note; }
};

/// @brief Errors (PETSC_ERR_USER_INPUT, PETSC_COMM_SELF) on: no grains, a non-finite value,
/// radius <= 0, a centre outside the drum (radial distance > R or z outside [0, W], with a
/// relative slack of 1e-9), a negative species, a species in [0, max] without grains, fewer
/// than two species.
PetscErrorCode check_particles(const io::ParticleTable &t, const DrumGeometry &drum, const RowLabels &label);

/// File lines of the data rows of a CSV (lines that are not blank, not '#', not the header),
/// in the order the io CSV reader returns its rows.
PetscErrorCode csv_data_lines(const std::string &path, std::vector<long> *lines);

/// File lines of the @p n atom rows of frame @p frame (0-based) of a LAMMPS dump: the rows
/// follow its ITEM: ATOMS line in file order. Empty when the frame is not found.
PetscErrorCode dump_data_lines(const std::string &path, PetscInt frame, std::size_t n, std::vector<long> *lines);

} // namespace tumbler::analysis
