#include "tumbler/io/number_format.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace tumbler::io {

void append_double(std::string *out, double v)
{
  if (std::isnan(v)) {
    *out += "nan";
    return;
  }
  if (std::isinf(v)) {
    *out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buf[40];
  // 15 digits are exact for most decimal inputs (0.1 prints as 0.1); 17 always round-trip.
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (digits == 17 || std::strtod(buf, nullptr) == v) break;
  }
  *out += buf;
}

std::string format_double(double v)
{
  std::string s;
  append_double(&s, v);
  return s;
}

} // namespace tumbler::io
