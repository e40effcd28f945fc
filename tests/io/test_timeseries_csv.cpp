#include "io_test_util.hpp"
#include "tumbler/io/timeseries_csv.hpp"
#include <catch2/catch.hpp>

#include <cmath>

using namespace tumbler::io;
using tumbler::io::testing::ErrorCapture;
using tumbler::io::testing::TempDir;

TEST_CASE("time series rows are on disk as soon as append returns", "[unit][mpi][io]")
{
  TempDir           dir;
  const std::string p = dir.file("monitor.csv");
  TimeSeriesCsv     ts;
  REQUIRE(ts.open(PETSC_COMM_WORLD, p, {"t", "M", "ke"}) == 0);
  REQUIRE(ts.append({0.0, 0.5, 1.0 / 3.0}) == 0);
  REQUIRE(ts.append({0.1, std::nan(""), 1e-300}) == 0);
  MPI_Barrier(PETSC_COMM_WORLD);
  // read while the file is still open: the rows must already be there
  CHECK(testing::read_text(p) == "t,M,ke\n0,0.5,0.3333333333333333\n0.1,nan,1e-300\n");
  ErrorCapture err;
  CHECK(ts.append({1.0, 2.0}) == PETSC_ERR_ARG_SIZ);
  CHECK(err.message().find("2 values for 3 columns") != std::string::npos);
  REQUIRE(ts.close() == 0);
  CHECK_FALSE(ts.is_open());
}

TEST_CASE("resuming keeps rows up to the restart time and drops a torn row", "[unit][mpi][io]")
{
  TempDir           dir;
  const std::string p = dir.file("monitor.csv");
  int               rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) testing::write_text(p, "t,M\n0,1\n0.5,0.9\n1,0.8\n1.5,0.7\n2,0.");
  MPI_Barrier(PETSC_COMM_WORLD);
  {
    TimeSeriesCsv ts;
    REQUIRE(ts.open(PETSC_COMM_WORLD, p, {"t", "M"}, true, 1.0) == 0);
    CHECK(ts.kept_rows() == 3);
    REQUIRE(ts.append({1.25, 0.75}) == 0);
    MPI_Barrier(PETSC_COMM_WORLD);
    CHECK(testing::read_text(p) == "t,M\n0,1\n0.5,0.9\n1,0.8\n1.25,0.75\n");
  }
  {
    // resuming before the first row keeps the header only
    TimeSeriesCsv ts;
    REQUIRE(ts.open(PETSC_COMM_WORLD, p, {"t", "M"}, true, -1.0) == 0);
    CHECK(ts.kept_rows() == 0);
    MPI_Barrier(PETSC_COMM_WORLD);
    CHECK(testing::read_text(p) == "t,M\n");
  }
  {
    // resuming without a file starts one
    TimeSeriesCsv ts;
    REQUIRE(ts.open(PETSC_COMM_WORLD, dir.file("new.csv"), {"t", "M"}, true, 5.0) == 0);
    MPI_Barrier(PETSC_COMM_WORLD);
    CHECK(testing::read_text(dir.file("new.csv")) == "t,M\n");
  }
  {
    // a fresh open replaces the old series
    TimeSeriesCsv ts;
    REQUIRE(ts.open(PETSC_COMM_WORLD, p, {"t", "M", "z_h"}) == 0);
    MPI_Barrier(PETSC_COMM_WORLD);
    CHECK(testing::read_text(p) == "t,M,z_h\n");
  }
}

TEST_CASE("time series reject bad columns and a header that changed on resume", "[unit][mpi][io]")
{
  TempDir           dir;
  const std::string p = dir.file("monitor.csv");
  ErrorCapture      err;
  TimeSeriesCsv     ts;
  CHECK(ts.open(PETSC_COMM_WORLD, p, {}) == PETSC_ERR_USER_INPUT);
  CHECK(ts.open(PETSC_COMM_WORLD, p, {"t", "a,b"}) == PETSC_ERR_USER_INPUT);
  err.clear();
  CHECK(ts.open(PETSC_COMM_WORLD, p, {"t", "M", "M"}) == PETSC_ERR_USER_INPUT);
  CHECK(err.message().find("'M' given twice") != std::string::npos);
  REQUIRE(ts.open(PETSC_COMM_WORLD, p, {"t", "M"}) == 0);
  REQUIRE(ts.close() == 0);
  err.clear();
  CHECK(ts.open(PETSC_COMM_WORLD, p, {"t", "M", "ke"}, true, 1.0) != 0);
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) CHECK(err.message().find("header 't,M' differs from this run's columns 't,M,ke'") != std::string::npos);
  CHECK(ts.open(PETSC_COMM_WORLD, dir.file("no/such/dir/m.csv"), {"t"}) != 0);
}
