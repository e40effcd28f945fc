// Shared helpers of the fluid tests.
#pragma once
#include "tumbler/fluid/fluid_solver.hpp"
#include <cmath>
#include <petscsys.h>

namespace fluid_test {

/// Observed order from errors e1 (coarse) and e2 (fine) at refinement ratio r.
inline double order(double e1, double e2, double r) { return std::log(e1 / e2) / std::log(r); }

inline int comm_size(MPI_Comm c)
{
  int s = 1;
  MPI_Comm_size(c, &s);
  return s;
}

/// Relative difference of two measured numbers, for 1-rank against N-rank answers.
inline double rel_diff(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(a), 1e-300); }

} // namespace fluid_test
