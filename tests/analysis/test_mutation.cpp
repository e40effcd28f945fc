// The velocity-field and run-table readers of tumbler-analyze against damaged files (as the io
// readers in tests/io/test_mutation.cpp): mutated copies of a valid x, y, u, v grid and of a
// D, M, Re_g table, from a seed, are refused with an input error naming the file, or read as
// they stand: every point on the grid once, finite values, as many points as data rows.
#include "analysis_test_util.hpp"
#include "mutate.hpp"
#include "tumbler/analysis/analyze.hpp"
#include "tumbler/analysis/numeric_table.hpp"
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace tumbler::analysis;
using tumbler::test_support::ErrorCapture;
using tumbler::test_support::Mutator;

namespace {

std::uint64_t seed()
{
  const char *s = std::getenv("TUMBLER_MUTATION_SEED");
  return s && *s ? std::strtoull(s, nullptr, 10) : 20261218;
}

void write_text(const std::string &path, const std::string &text)
{
  std::ofstream f(path, std::ios::binary);
  f << text;
}

std::size_t data_rows(const std::string &text)
{
  std::istringstream in(text);
  std::string        line;
  std::size_t        n = 0;
  while (std::getline(in, line)) {
    const std::size_t b = line.find_first_not_of(" \t\r");
    if (b != std::string::npos && line[b] != '#')
      ++n;
  }
  return n ? n - 1 : 0;
}

} // namespace

TEST_CASE("damaged velocity-field CSVs are refused naming the file, or read as they stand", "[unit][analysis]")
{
  tumbler::test_support::TempDir dir(PETSC_COMM_SELF, "analysis");
  const std::string              p = dir.file("field.csv");
  std::string                    good = "x,y,u,v\n";
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) {
      char row[128];
      std::snprintf(row, sizeof row, "%.6g,%.6g,%.6g,%.6g\n", -0.025 + 0.01 * i, -0.025 + 0.01 * j, 0.1 * (j - 2.5), -0.1 * (i - 2.5));
      good += row;
    }
  {
    VectorField2D f;
    write_text(p, good);
    REQUIRE(read_velocity_field_csv(p, &f) == 0);
  }
  Mutator      m(seed() + 3);
  ErrorCapture err;
  int          refused = 0, read = 0;
  const int    n       = 3000;
  for (int k = 0; k < n; ++k) {
    std::string what;
    const std::string text = m.mutate(good, &what);
    write_text(p, text);
    VectorField2D f;
    err.clear();
    const PetscErrorCode rc = read_velocity_field_csv(p, &f);
    std::string          why;
    bool                 ok = true;
    if (rc)
      ok = (rc == PETSC_ERR_USER_INPUT || rc == PETSC_ERR_FILE_OPEN) && err.message().find(p) != std::string::npos;
    else {
      std::size_t valid = 0;
      for (std::size_t c = 0; c < f.valid.size(); ++c)
        if (f.valid[c]) {
          ++valid;
          ok = ok && std::isfinite(f.u[c]) && std::isfinite(f.v[c]);
        }
      ok = ok && valid == data_rows(text) && f.valid.size() <= 64 * std::max<std::size_t>(valid, 1);
    }
    if (!ok) {
      INFO("seed " << seed() + 3 << ", case " << k << " (" << what << "), rc " << rc << ", message: " << err.message() << ", cells " << f.valid.size() << "\nfile:\n" << text);
      CHECK(ok);
    }
    (rc ? refused : read)++;
  }
  CHECK(refused > n / 4);
  CHECK(read > n / 50);
}

TEST_CASE("damaged numeric tables are refused naming the file, or read as they stand", "[unit][analysis]")
{
  std::string good = "# D, M, Re_g of a sweep\nD,M,Re_g\n";
  for (int i = 0; i < 10; ++i) {
    char row[128];
    std::snprintf(row, sizeof row, "%.6g,%.6g,%.6g\n", 1.0 + 2.0 * i, 0.2 + 0.8 * std::exp(-0.3 * i), 78.5);
    good += row;
  }
  Mutator      m(seed() + 4);
  ErrorCapture err;
  int          refused = 0, read = 0;
  const int    n       = 3000;
  for (int k = 0; k < n; ++k) {
    std::string what;
    const std::string text = m.mutate(good, &what);
    NumericTable      t;
    err.clear();
    const PetscErrorCode rc = parse_numeric_csv("runs.csv", text, &t);
    bool                 ok = true;
    if (rc)
      ok = rc == PETSC_ERR_USER_INPUT && err.message().find("runs.csv") != std::string::npos;
    else {
      ok = t.rows.size() == data_rows(text) && t.lines.size() == t.rows.size();
      for (const auto &r : t.rows) {
        ok = ok && r.size() == t.names.size();
        for (double v : r)
          ok = ok && std::isfinite(v);
      }
    }
    if (!ok) {
      INFO("seed " << seed() + 4 << ", case " << k << " (" << what << "), rc " << rc << ", message: " << err.message() << "\nfile:\n" << text);
      CHECK(ok);
    }
    (rc ? refused : read)++;
  }
  CHECK(refused > n / 4);
  CHECK(read > n / 50);
}
