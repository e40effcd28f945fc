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
using tumbler::test_support::data_rows;
using tumbler::test_support::ErrorCapture;
using tumbler::test_support::failures_of;
using tumbler::test_support::mutation_seed;
using tumbler::test_support::MutationOutcome;
using tumbler::test_support::run_mutations;
using tumbler::test_support::write_text;

TEST_CASE("damaged velocity-field CSVs are refused naming the file, or read as they stand", "[unit][analysis]")
{
  tumbler::test_support::TempDir dir(PETSC_COMM_SELF, "analysis");
  const std::string              p    = dir.file("field.csv");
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
  ErrorCapture err;
  const int    n = 3000;
  const auto   t = run_mutations(mutation_seed() + 3, good, n, [&](const std::string &text) {
    write_text(p, text);
    VectorField2D   f;
    MutationOutcome o;
    err.clear();
    o.rc = read_velocity_field_csv(p, &f);
    if (o.rc) o.ok = (o.rc == PETSC_ERR_USER_INPUT || o.rc == PETSC_ERR_FILE_OPEN) && err.message().find(p) != std::string::npos;
    else {
      std::size_t valid = 0;
      for (std::size_t c = 0; c < f.valid.size(); ++c)
        if (f.valid[c]) {
          ++valid;
          o.ok = o.ok && std::isfinite(f.u[c]) && std::isfinite(f.v[c]);
        }
      o.ok = o.ok && valid == data_rows(text) && f.valid.size() <= 64 * std::max<std::size_t>(valid, 1);
    }
    if (!o.ok) o.why = "rc " + std::to_string(o.rc) + ", message: " + err.message() + ", cells " + std::to_string(f.valid.size()) + "\nfile:\n" + text;
    return o;
  });
  INFO(failures_of(t));
  CHECK(t.failures.empty());
  CHECK(t.refused > n / 4);
  CHECK(t.read > n / 50);
}

TEST_CASE("damaged numeric tables are refused naming the file, or read as they stand", "[unit][analysis]")
{
  std::string good = "# D, M, Re_g of a sweep\nD,M,Re_g\n";
  for (int i = 0; i < 10; ++i) {
    char row[128];
    std::snprintf(row, sizeof row, "%.6g,%.6g,%.6g\n", 1.0 + 2.0 * i, 0.2 + 0.8 * std::exp(-0.3 * i), 78.5);
    good += row;
  }
  ErrorCapture err;
  const int    n     = 3000;
  const auto   tally = run_mutations(mutation_seed() + 4, good, n, [&](const std::string &text) {
    NumericTable    t;
    MutationOutcome o;
    err.clear();
    o.rc = parse_numeric_csv("runs.csv", text, &t);
    if (o.rc) o.ok = o.rc == PETSC_ERR_USER_INPUT && err.message().find("runs.csv") != std::string::npos;
    else {
      o.ok = t.rows.size() == data_rows(text) && t.lines.size() == t.rows.size();
      for (const auto &r : t.rows) {
        o.ok = o.ok && r.size() == t.names.size();
        for (double v : r) o.ok = o.ok && std::isfinite(v);
      }
    }
    if (!o.ok) o.why = "rc " + std::to_string(o.rc) + ", message: " + err.message() + "\nfile:\n" + text;
    return o;
  });
  INFO(failures_of(tally));
  CHECK(tally.failures.empty());
  CHECK(tally.refused > n / 4);
  CHECK(tally.read > n / 50);
}
