#include "text_fields.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace tumbler::io::detail {

static bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string trim(const std::string &s)
{
  std::size_t a = 0, b = s.size();
  while (a < b && blank(s[a])) ++a;
  while (b > a && blank(s[b - 1])) --b;
  return s.substr(a, b - a);
}

std::string lower(std::string s)
{
  for (char &c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

void split(const std::string &line, char sep, std::vector<std::string> *fields)
{
  fields->clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = line.find(sep, start);
    fields->push_back(trim(line.substr(start, end == std::string::npos ? std::string::npos : end - start)));
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

void split_blanks(const std::string &line, std::vector<std::string> *fields)
{
  fields->clear();
  std::size_t       i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && blank(line[i])) ++i;
    std::size_t j = i;
    while (j < n && !blank(line[j])) ++j;
    if (j > i) fields->push_back(line.substr(i, j - i));
    i = j;
  }
}

bool parse_double(const std::string &s, double *v)
{
  if (s.empty()) return false;
  char *end = nullptr;
  errno     = 0;
  *v        = std::strtod(s.c_str(), &end);
  // ERANGE on underflow still gives the nearest subnormal or zero, which is what was meant.
  return end == s.c_str() + s.size() && !(errno == ERANGE && (*v == HUGE_VAL || *v == -HUGE_VAL));
}

bool parse_int64(const std::string &s, std::int64_t *v)
{
  if (s.empty()) return false;
  char *end         = nullptr;
  errno             = 0;
  const long long x = std::strtoll(s.c_str(), &end, 10);
  *v                = x;
  return end == s.c_str() + s.size() && errno == 0;
}

} // namespace tumbler::io::detail
