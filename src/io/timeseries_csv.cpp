#include "tumbler/io/timeseries_csv.hpp"
#include "text_fields.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/io/atomic_file.hpp"
#include "tumbler/io/number_format.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace tumbler::io {

namespace {

std::string join(const std::vector<std::string> &columns)
{
  std::string s;
  for (const auto &c : columns) s += (s.empty() ? "" : ",") + c;
  return s;
}

// Rank 0: the text of the file to start from (header plus the kept rows).
PetscErrorCode resumed_text(const std::string &path, const std::string &header, std::size_t ncols, double resume_time, std::string *text, std::size_t *kept)
{
  PetscFunctionBeginUser;
  *text = header + "\n";
  *kept = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) PetscFunctionReturn(0); // nothing to resume from: start fresh
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string        old         = ss.str();
  std::size_t              pos         = 0;
  int                      lineno      = 0;
  bool                     seen_header = false;
  std::vector<std::string> fields;
  while (pos < old.size()) {
    const std::size_t nl = old.find('\n', pos);
    if (nl == std::string::npos) break; // a row torn by a kill: drop it
    const std::string line = detail::trim(old.substr(pos, nl - pos));
    pos                    = nl + 1;
    ++lineno;
    if (line.empty()) continue;
    if (!seen_header) {
      TUMBLER_CHECK_INPUT(line == header, "%s:%d: cannot resume: the header '%s' differs from this run's columns '%s'", path.c_str(), lineno, line.c_str(),
                          header.c_str());
      seen_header = true;
      continue;
    }
    detail::split(line, ',', &fields);
    double t;
    if (fields.size() != ncols || !detail::parse_double(fields[0], &t)) continue; // damaged row
    if (!(t <= resume_time)) continue;
    *text += line + "\n";
    ++*kept;
  }
  PetscFunctionReturn(0);
}

// Rank 0: replaces the file by @p text atomically, then opens it for appending.
PetscErrorCode start_file(const std::string &path, const std::string &text, FILE **fp)
{
  PetscFunctionBeginUser;
  PetscCall(write_text_atomically(path, text));
  *fp = std::fopen(path.c_str(), "ab");
  PetscCheck(*fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot open the time series '%s' for appending: %s", path.c_str(), std::strerror(errno));
  PetscFunctionReturn(0);
}

} // namespace

TimeSeriesCsv::~TimeSeriesCsv()
{
  if (fp_) std::fclose(fp_);
}

PetscErrorCode TimeSeriesCsv::open(MPI_Comm comm, const std::string &path, const std::vector<std::string> &columns, bool resume, double resume_time)
{
  PetscFunctionBeginUser;
  PetscCall(close());
  TUMBLER_CHECK_INPUT(!columns.empty(), "%s: a time series needs at least one column (the time)", path.c_str());
  std::set<std::string> names;
  for (const auto &c : columns) {
    TUMBLER_CHECK_INPUT(!c.empty() && c.find_first_of(",\"\n\r") == std::string::npos, "%s: invalid column name '%s' (empty, or holds ',', '\"' or a newline)",
                        path.c_str(), c.c_str());
    TUMBLER_CHECK_INPUT(names.insert(c).second, "%s: column '%s' given twice", path.c_str(), c.c_str());
  }
  comm_    = comm;
  path_    = path;
  columns_ = columns;
  kept_    = 0;
  PetscCallMPI(MPI_Comm_rank(comm, &rank_));
  PetscErrorCode status = 0;
  unsigned long  kept   = 0;
  if (rank_ == 0) {
    const std::string header = join(columns);
    std::string       text   = header + "\n";
    std::size_t       k      = 0;
    if (resume) status = resumed_text(path, header, columns.size(), resume_time, &text, &k);
    if (!status) status = start_file(path, text, &fp_);
    kept = k;
  }
  PetscCallMPI(MPI_Bcast(&status, 1, MPI_INT, 0, comm));
  PetscCallMPI(MPI_Bcast(&kept, 1, MPI_UNSIGNED_LONG, 0, comm));
  PetscCheck(status == 0, comm, status, "opening the time series '%s' failed on rank 0", path.c_str());
  kept_ = kept;
  open_ = true;
  PetscFunctionReturn(0);
}

PetscErrorCode TimeSeriesCsv::append(const std::vector<double> &row)
{
  PetscFunctionBeginUser;
  PetscCheck(open_, PETSC_COMM_SELF, PETSC_ERR_ORDER, "TimeSeriesCsv::append() before open()");
  PetscCheck(row.size() == columns_.size(), PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "%s: a row of %zu values for %zu columns", path_.c_str(), row.size(),
             columns_.size());
  int ok = 1;
  if (rank_ == 0) {
    line_.clear();
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (k) line_ += ',';
      append_double(&line_, row[k]);
    }
    line_ += '\n';
    ok = std::fwrite(line_.data(), 1, line_.size(), fp_) == line_.size() && std::fflush(fp_) == 0;
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm_));
  PetscCheck(ok, comm_, PETSC_ERR_FILE_WRITE, "cannot append a row to '%s'%s%s", path_.c_str(), rank_ == 0 ? ": " : "", rank_ == 0 ? std::strerror(errno) : "");
  PetscFunctionReturn(0);
}

PetscErrorCode TimeSeriesCsv::close()
{
  PetscFunctionBeginUser;
  int ok = 1;
  if (fp_) {
    ok  = std::fclose(fp_) == 0;
    fp_ = nullptr;
  }
  if (open_) {
    PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm_));
    open_ = false;
    PetscCheck(ok, comm_, PETSC_ERR_FILE_WRITE, "cannot close '%s'", path_.c_str());
  }
  PetscFunctionReturn(0);
}

} // namespace tumbler::io
