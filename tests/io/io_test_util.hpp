// Helpers shared by the io tests: a fresh temporary folder per test (same name on every
// rank) and an error handler that keeps the message of the first (initial) PETSc error.
#pragma once
#include <petscsys.h>

#include "test_util.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace tumbler::io::testing {

/// Shared helpers (tests/support/test_util.hpp), with the io prefix for temporary folders.
class TempDir : public tumbler::test_support::TempDir {
public:
  explicit TempDir(MPI_Comm comm = PETSC_COMM_WORLD) : tumbler::test_support::TempDir(comm, "io") {}
};
using tumbler::test_support::ErrorCapture;

using tumbler::test_support::read_text;
using tumbler::test_support::write_text;

/// Runs the python3 program @p code (saved in @p dir) with arguments @p args; true if it
/// exits 0 ($TUMBLER_PYTHON, else python3 on PATH). A missing interpreter counts as a
/// failure, so that a check never passes silently.
/// Its output lands in dir/check.log.
inline bool python_check(const std::string &dir, const std::string &code, const std::vector<std::string> &args)
{
  const std::string script = dir + "/check.py";
  write_text(script, code);
  const char *py  = std::getenv("TUMBLER_PYTHON");
  std::string cmd = std::string(py && *py ? py : "python3") + " '" + script + "'";
  for (const auto &a : args) cmd += " '" + a + "'";
  cmd += " > '" + dir + "/check.log' 2>&1";
  return std::system(cmd.c_str()) == 0;
}

} // namespace tumbler::io::testing
