/// @file
/// @brief Helpers for one PetscOptionsBegin block per component.
///
/// Each component reads its options in exactly one function (its SetFromOptions), into a
/// plain parameter struct. These helpers add what PETSc's own calls leave out: a unit in
/// the help text, lists of reals given as "a,b", and range checks whose error names the
/// option, the value and the allowed range.
#pragma once
#include <petscsys.h>
#include <string>
#include <vector>

namespace tumbler::options {

/// Allowed interval for a real option; open ends exclude the bound.
struct Range {
  double       lo = -1e300, hi = 1e300;
  bool         lo_open = false, hi_open = false;
  static Range positive() { return {0.0, 1e300, true, false}; }
  static Range non_negative() { return {0.0, 1e300, false, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range open_closed(double a, double b) { return {a, b, true, false}; }
  bool         contains(double v) const;
  std::string  str() const;
};

/// Errors (PETSC_ERR_USER_INPUT) unless @p value lies in @p range.
PetscErrorCode check_range(const char *option, double value, const Range &range, const char *unit);

/// Errors unless @p value lies in [lo, hi].
PetscErrorCode check_int_range(const char *option, PetscInt value, PetscInt lo, PetscInt hi);

/// Parses "a,b,c" into reals; errors on an empty or malformed entry, naming the option.
PetscErrorCode parse_real_list(const char *option, const std::string &text, std::vector<double> *out);

/// Parses "a,b,c" into integers.
PetscErrorCode parse_int_list(const char *option, const std::string &text, std::vector<PetscInt> *out);

/// Formats reals as "a,b,c" (shortest round-trip form), for defaults in help texts.
std::string format_list(const std::vector<double> &v);
std::string format_list(const std::vector<PetscInt> &v);

/// Help text with its unit appended: "text [unit]".
std::string help(const char *text, const char *unit);

/// Errors (PETSC_ERR_USER_INPUT) if the options database holds options nothing has read, naming
/// them: a spelling mistake (-drum_rmp) or an option of a part the run does not build (a -fluid_*
/// option with -fluid none) must not pass silently. Call once everything is set up; PETSc's own
/// options read only at the end of a run (-options_left, -log_view, -malloc_*, ...) are not counted.
PetscErrorCode refuse_unused_options();

} // namespace tumbler::options
