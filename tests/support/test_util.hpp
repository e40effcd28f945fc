// Helpers shared by every test: a fresh temporary folder per test (same name on every
// rank) and an error handler that keeps the message of the first (initial) PETSc error.
#pragma once
#include <petscsys.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace tumbler::test_support {

/// A fresh folder under $TUMBLER_BINARY_DIR/test-tmp (or the system temp folder), created
/// by rank 0 of @p comm and shared with the others; removed with its contents at scope exit.
class TempDir {
public:
  explicit TempDir(MPI_Comm comm = PETSC_COMM_WORLD, const std::string &prefix = "test") : comm_(comm)
  {
    int rank = 0;
    MPI_Comm_rank(comm_, &rank);
    char buf[4096] = {0};
    if (rank == 0) {
      const char           *bin  = std::getenv("TUMBLER_BINARY_DIR");
      std::filesystem::path base = bin ? std::filesystem::path(bin) / "test-tmp" : std::filesystem::temp_directory_path();
      std::filesystem::create_directories(base);
      std::string       tmpl = (base / (prefix + "-XXXXXX")).string();
      std::vector<char> t(tmpl.begin(), tmpl.end());
      t.push_back('\0');
      if (mkdtemp(t.data())) std::snprintf(buf, sizeof buf, "%s", t.data());
    }
    MPI_Bcast(buf, sizeof buf, MPI_CHAR, 0, comm_);
    path_ = buf;
  }
  ~TempDir()
  {
    int rank = 0;
    MPI_Barrier(comm_);
    MPI_Comm_rank(comm_, &rank);
    std::error_code ec;
    if (rank == 0 && !path_.empty() && !std::getenv("TUMBLER_KEEP_TEST_FILES")) std::filesystem::remove_all(path_, ec);
  }
  const std::string &path() const { return path_; }
  std::string        file(const std::string &name) const { return path_ + "/" + name; }

private:
  MPI_Comm    comm_;
  std::string path_;
};

/// While alive, PETSc errors return their code instead of aborting, and the message of the
/// first error raised since construction or clear() (not the errors it causes up the
/// stack) is kept in message().
class ErrorCapture {
public:
  ErrorCapture() { PetscPushErrorHandler(&ErrorCapture::handler, this); }
  ~ErrorCapture() { PetscPopErrorHandler(); }
  const std::string &message() const { return message_; }
  void               clear() { message_.clear(); }

private:
  static PetscErrorCode handler(MPI_Comm, int, const char *, const char *, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
  {
    auto *self = static_cast<ErrorCapture *>(ctx);
    if (p == PETSC_ERROR_INITIAL && self->message_.empty()) self->message_ = mess ? mess : "";
    return n;
  }
  std::string message_;
};

/// Writes @p text to @p path, bytes as given.
inline void write_text(const std::string &path, const std::string &text)
{
  std::ofstream f(path, std::ios::binary);
  f << text;
}

/// The bytes of the file at @p path.
inline std::string read_text(const std::string &path)
{
  std::ifstream      f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

} // namespace tumbler::test_support
