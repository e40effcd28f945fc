/// @file
/// @brief The run's CSV time series: one row per monitor interval, safe across kills and restarts.
///
/// Rank 0 owns the file; the other ranks only take part in the error checks, so open(),
/// append() and close() are collective on the communicator given to open() and every rank
/// passes the same row. Each row is written with one fwrite and flushed, so a killed run
/// leaves every complete row readable. Reals are written in their shortest round-trip
/// form (NaN as "nan"). The first column is the time [s] used when resuming.
#pragma once
#include <cstdio>
#include <petscsys.h>
#include <string>
#include <vector>

namespace tumbler::io {

class TimeSeriesCsv {
public:
  TimeSeriesCsv()                                 = default;
  TimeSeriesCsv(const TimeSeriesCsv &)            = delete;
  TimeSeriesCsv &operator=(const TimeSeriesCsv &) = delete;
  ~TimeSeriesCsv();

  /// @brief Starts the series at @p path with the header @p columns (first one: time [s]).
  ///
  /// Without @p resume any old file is replaced by the header alone. With @p resume (a
  /// restart at time @p resume_time [s]) an existing file must carry the same header; its
  /// rows with t <= resume_time are kept (later ones and a torn last line are dropped), the
  /// file is rewritten atomically and rows are then appended. A missing file on resume
  /// starts fresh. Column names must be non-empty, distinct, without ',', '"' or newlines.
  PetscErrorCode open(MPI_Comm comm, const std::string &path, const std::vector<std::string> &columns, bool resume = false, double resume_time = 0.0);

  /// @brief Writes one row (as many values as columns) and flushes it to the file.
  PetscErrorCode append(const std::vector<double> &row);

  /// @brief Closes the file (also done by the destructor, without error reporting).
  PetscErrorCode close();

  bool                            is_open() const { return open_; }
  const std::vector<std::string> &columns() const { return columns_; }
  /// Rows kept from the previous run by a resuming open().
  std::size_t kept_rows() const { return kept_; }

private:
  MPI_Comm                 comm_ = MPI_COMM_NULL;
  int                      rank_ = 0;
  bool                     open_ = false;
  FILE                    *fp_   = nullptr;
  std::string              path_;
  std::vector<std::string> columns_;
  std::size_t              kept_ = 0;
  std::string              line_; // reused row buffer
};

} // namespace tumbler::io
