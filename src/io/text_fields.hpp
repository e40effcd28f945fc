// Private to src/io: strict parsing of text fields shared by the CSV and dump readers.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace tumbler::io::detail {

/// Strips spaces, tabs and a trailing '\r'.
std::string trim(const std::string &s);
/// Lower-case copy (ASCII).
std::string lower(std::string s);
/// Splits on @p sep (every occurrence; fields are trimmed).
void split(const std::string &line, char sep, std::vector<std::string> *fields);
/// Splits on runs of blanks.
void split_blanks(const std::string &line, std::vector<std::string> *fields);
/// Whole-field real (strtod accepts nan/inf: the caller decides on finiteness).
bool parse_double(const std::string &s, double *v);
/// Whole-field integer in base 10 (a "3.0" is not an integer).
bool parse_int64(const std::string &s, std::int64_t *v);

} // namespace tumbler::io::detail
