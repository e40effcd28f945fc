// Damaged copies of a valid input file, for the mutation harnesses of the readers
// (tests/io/test_mutation.cpp, tests/analysis/test_mutation.cpp): from one seed, each call
// applies one to three of the damages a file meets in practice (a flipped byte, a truncation,
// binary junk, a lost or repeated line, two lines swapped, a number replaced by NaN, Inf, a
// huge or an empty one, a changed separator) and says which, so that a failing case can be
// replayed from its seed and index alone. run_mutations drives a harness: so many damaged copies,
// each handed to a check, the outcomes tallied and the failures described.
#pragma once
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace tumbler::test_support {

class Mutator {
public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  /// A damaged copy of @p text; @p what lists the damages applied.
  std::string mutate(const std::string &text, std::string *what)
  {
    std::string s     = text;
    const int   count = 1 + static_cast<int>(below(3));
    what->clear();
    for (int k = 0; k < count; ++k) s = one(s, what);
    return s;
  }

private:
  std::uint64_t below(std::uint64_t n) { return n ? std::uniform_int_distribution<std::uint64_t>(0, n - 1)(rng_) : 0; }

  static std::vector<std::size_t> line_starts(const std::string &s)
  {
    std::vector<std::size_t> at{0};
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s[i] == '\n' && i + 1 < s.size()) at.push_back(i + 1);
    return at;
  }
  static std::string line_at(const std::string &s, std::size_t start)
  {
    const std::size_t e = s.find('\n', start);
    return s.substr(start, e == std::string::npos ? std::string::npos : e - start + 1);
  }

  // [first, last) of a random number in @p s (a run of digits with its sign, dot, exponent)
  bool number(const std::string &s, std::size_t *first, std::size_t *last)
  {
    std::vector<std::size_t> starts;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const bool digit = s[i] >= '0' && s[i] <= '9';
      if (digit && (i == 0 || !(std::isalnum(static_cast<unsigned char>(s[i - 1])) || s[i - 1] == '.' || s[i - 1] == '-' || s[i - 1] == '+')))
        starts.push_back(i);
    }
    if (starts.empty()) return false;
    std::size_t b = starts[below(starts.size())], e = b;
    if (b > 0 && (s[b - 1] == '-' || s[b - 1] == '+')) --b;
    while (e < s.size() && (std::isdigit(static_cast<unsigned char>(s[e])) || s[e] == '.' || s[e] == 'e' || s[e] == 'E' ||
                            ((s[e] == '-' || s[e] == '+') && (s[e - 1] == 'e' || s[e - 1] == 'E'))))
      ++e;
    *first = b;
    *last  = e;
    return true;
  }

  std::string one(std::string s, std::string *what)
  {
    static const char *numbers[] = {
        "nan", "inf", "-inf", "NaN", "1e999", "-1e999", "1e308", "-1e308", "0", "-0", "", "0x1p3", "1e-320", "99999999999999999999999999",
        "1,2", "1 2", "--1",  "1e",  "4e+",   ".",      "+-0",   "1.5e3x"};
    if (s.empty()) s = " ";
    const std::size_t              n  = s.size();
    const std::vector<std::size_t> ls = line_starts(s);
    switch (below(10)) {
    case 0: { // a byte replaced by any byte
      const std::size_t at = below(n);
      s[at]                = static_cast<char>(below(256));
      *what += "byte@" + std::to_string(at) + " ";
      break;
    }
    case 1: { // truncated
      const std::size_t at = below(n);
      s.resize(at);
      *what += "truncate@" + std::to_string(at) + " ";
      break;
    }
    case 2: { // a span deleted
      const std::size_t at = below(n), len = 1 + below(20);
      s.erase(at, len);
      *what += "erase@" + std::to_string(at) + " ";
      break;
    }
    case 3: { // binary junk inserted
      std::string junk(1 + below(16), '\0');
      for (char &c : junk) c = static_cast<char>(below(256));
      const std::size_t at = below(n + 1);
      s.insert(at, junk);
      *what += "junk@" + std::to_string(at) + " ";
      break;
    }
    case 4: { // a line repeated
      const std::size_t k = below(ls.size());
      s.insert(ls[k], line_at(s, ls[k]));
      *what += "dup-line" + std::to_string(k) + " ";
      break;
    }
    case 5: { // a line lost
      const std::size_t k = below(ls.size());
      s.erase(ls[k], line_at(s, ls[k]).size());
      *what += "drop-line" + std::to_string(k) + " ";
      break;
    }
    case 6: { // two lines swapped
      const std::size_t a = below(ls.size()), b = below(ls.size());
      if (a != b) {
        std::vector<std::string> lines;
        for (std::size_t k = 0; k < ls.size(); ++k) lines.push_back(line_at(s, ls[k]));
        if (lines.back().empty() || lines.back().back() != '\n') lines.back() += '\n';
        std::swap(lines[a], lines[b]);
        s.clear();
        for (const auto &l : lines) s += l;
      }
      *what += "swap-lines" + std::to_string(a) + "," + std::to_string(b) + " ";
      break;
    }
    case 7:
    case 8: { // a number replaced
      std::size_t b, e;
      if (number(s, &b, &e)) {
        const char *r = numbers[below(sizeof numbers / sizeof *numbers)];
        s.replace(b, e - b, r);
        *what += std::string("number@") + std::to_string(b) + "=" + r + " ";
      }
      break;
    }
    default: { // a separator changed
      const std::size_t at = below(n);
      const std::size_t p  = s.find_first_of(", \t", at);
      if (p != std::string::npos) {
        static const char *seps[] = {";", "", ",,", " ", "\t", ",", "\n"};
        const char        *r      = seps[below(sizeof seps / sizeof *seps)];
        s.replace(p, 1, r);
        *what += "sep@" + std::to_string(p) + " ";
      }
      break;
    }
    }
    return s;
  }

  std::mt19937_64 rng_;
};

/// The harnesses' seed: TUMBLER_MUTATION_SEED, else a fixed one.
inline std::uint64_t mutation_seed()
{
  const char *s = std::getenv("TUMBLER_MUTATION_SEED");
  return s && *s ? std::strtoull(s, nullptr, 10) : 20261218;
}
/// Damaged copies per harness: TUMBLER_MUTATION_CASES, else @p fallback.
inline int mutation_cases(int fallback)
{
  const char *s = std::getenv("TUMBLER_MUTATION_CASES");
  return s && *s ? std::atoi(s) : fallback;
}

/// Data rows of a CSV with one header row: lines that are neither blank nor comments ('#').
inline std::size_t data_rows(const std::string &text)
{
  std::istringstream in(text);
  std::string        line;
  std::size_t        n = 0;
  while (std::getline(in, line)) {
    const std::size_t b = line.find_first_not_of(" \t\r");
    if (b != std::string::npos && line[b] != '#') ++n;
  }
  return n ? n - 1 : 0;
}

/// What a check says of one damaged copy: the reader's error code (0: read), whether the
/// outcome is right, and if not why.
struct MutationOutcome {
  int         rc = 0;
  bool        ok = true;
  std::string why;
};
/// The tally of a harness; each failure names the seed, the case and its damages.
struct MutationTally {
  int                      refused = 0, read = 0;
  std::vector<std::string> failures;
};

/// Hands @p n damaged copies of @p good, made from @p seed, to @p check (a callable taking the
/// damaged text and returning a MutationOutcome) and tallies them.
template <class Check> MutationTally run_mutations(std::uint64_t seed, const std::string &good, int n, Check &&check)
{
  Mutator       m(seed);
  MutationTally t;
  for (int k = 0; k < n; ++k) {
    std::string           what;
    const std::string     text = m.mutate(good, &what);
    const MutationOutcome o    = check(text);
    if (!o.ok) t.failures.push_back("seed " + std::to_string(seed) + ", case " + std::to_string(k) + " (" + what + "): " + o.why);
    (o.rc ? t.refused : t.read)++;
  }
  return t;
}

/// The first @p max failures of @p t, one per paragraph (for a test's failure report).
inline std::string failures_of(const MutationTally &t, std::size_t max = 20)
{
  std::string s = std::to_string(t.failures.size()) + " wrong outcomes";
  for (std::size_t i = 0; i < t.failures.size() && i < max; ++i) s += "\n\n" + t.failures[i];
  return s;
}

} // namespace tumbler::test_support
