/// @file
/// @brief A small numeric CSV table (header row of names, then rows of reals): the run
/// table of a sweep (D, M, Re_g or omega) and gridded velocity fields (x, y, u, v).
///
/// Not a particle format (particles are read by tumbler::io). Comma separated; blank lines
/// and lines starting with '#' are skipped; names are matched case-insensitively. Every
/// problem is a PETSC_ERR_USER_INPUT error "path:line: problem".
#pragma once
#include <petscsys.h>
#include <string>
#include <vector>

namespace tumbler::analysis {

struct NumericTable {
  std::string                      path;
  std::vector<std::string>         names; ///< lower-case, trimmed
  std::vector<std::vector<double>> rows;
  std::vector<long>                lines; ///< file line of each row (1-based)
  /// Column index of the first of @p candidates present, or -1.
  int column(std::initializer_list<const char *> candidates) const;
};

/// Reads @p path; errors name the file and line (wrong field count, not a number, NaN/inf).
PetscErrorCode read_numeric_csv(const std::string &path, NumericTable *t);

/// Parses CSV text as read_numeric_csv would (for tests); @p path only labels errors.
PetscErrorCode parse_numeric_csv(const std::string &path, const std::string &text, NumericTable *t);

} // namespace tumbler::analysis
