/// @file
/// @brief Text forms of reals that read back to the same double.
#pragma once
#include <string>

namespace tumbler::io {

/// @brief Shortest "%.{15,16,17}g" form of @p v that strtod reads back bit for bit
/// (-0 keeps its sign; non-finite values give "nan", "inf", "-inf"). Unit-free.
std::string format_double(double v);

/// @brief Appends format_double(v) to @p out without a temporary string.
void append_double(std::string *out, double v);

} // namespace tumbler::io
