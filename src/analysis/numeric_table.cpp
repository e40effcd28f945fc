#include "tumbler/analysis/numeric_table.hpp"
#include "tumbler/config/error.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace tumbler::analysis {

static std::string trimmed(const std::string &s)
{
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace((unsigned char)s[a])) ++a;
  while (b > a && std::isspace((unsigned char)s[b - 1])) --b;
  return s.substr(a, b - a);
}

static std::vector<std::string> fields(const std::string &line)
{
  std::vector<std::string> out;
  std::stringstream        ss(line);
  std::string              f;
  while (std::getline(ss, f, ',')) out.push_back(trimmed(f));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

int NumericTable::column(std::initializer_list<const char *> candidates) const
{
  for (const char *c : candidates)
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == c) return (int)i;
  return -1;
}

PetscErrorCode parse_numeric_csv(const std::string &path, const std::string &text, NumericTable *t)
{
  PetscFunctionBeginUser;
  t->path = path;
  t->names.clear();
  t->rows.clear();
  t->lines.clear();
  std::stringstream in(text);
  std::string       line;
  long              no = 0;
  while (std::getline(in, line)) {
    ++no;
    const std::string s = trimmed(line);
    if (s.empty() || s[0] == '#') continue;
    std::vector<std::string> f = fields(s);
    if (t->names.empty()) {
      for (std::string &n : f) {
        for (char &ch : n) ch = (char)std::tolower((unsigned char)ch);
        TUMBLER_CHECK_INPUT(!n.empty(), "%s:%ld: empty column name in the header", path.c_str(), no);
      }
      t->names = f;
      continue;
    }
    TUMBLER_CHECK_INPUT(f.size() == t->names.size(), "%s:%ld: %zu fields, the header has %zu", path.c_str(), no, f.size(), t->names.size());
    std::vector<double> row(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      char *end = nullptr;
      errno     = 0;
      row[i]    = std::strtod(f[i].c_str(), &end);
      TUMBLER_CHECK_INPUT(!f[i].empty() && end && *end == '\0' && errno == 0, "%s:%ld: column '%s': '%s' is not a number", path.c_str(), no,
                          t->names[i].c_str(), f[i].c_str());
      TUMBLER_CHECK_INPUT(std::isfinite(row[i]), "%s:%ld: column '%s': %s is not finite", path.c_str(), no, t->names[i].c_str(), f[i].c_str());
    }
    t->rows.push_back(row);
    t->lines.push_back(no);
  }
  TUMBLER_CHECK_INPUT(!t->names.empty(), "%s: no header row (an empty file?)", path.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode read_numeric_csv(const std::string &path, NumericTable *t)
{
  PetscFunctionBeginUser;
  std::ifstream f(path);
  PetscCheck(f.good(), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot open", path.c_str());
  std::stringstream ss;
  ss << f.rdbuf();
  PetscCall(parse_numeric_csv(path, ss.str(), t));
  PetscFunctionReturn(0);
}

} // namespace tumbler::analysis
