#include "tumbler/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <system_error>
#include <unistd.h>

namespace fs = std::filesystem;

namespace tumbler::io {

std::string temporary_name(const std::string &path)
{
  const fs::path p(path);
  // Hidden, so that globs such as particles_*.h5 never pick up a half-written file.
  return (p.parent_path() / ("." + p.filename().string() + ".tmp")).string();
}

PetscErrorCode finish_temporary(const std::string &tmp, const std::string &path)
{
  PetscFunctionBeginUser;
  const int rc = std::rename(tmp.c_str(), path.c_str());
  PetscCheck(rc == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot rename '%s' to '%s': %s", tmp.c_str(), path.c_str(), std::strerror(errno));
  PetscFunctionReturn(0);
}

PetscErrorCode check_room(MPI_Comm comm, const std::string &path, std::uint64_t local_bytes)
{
  PetscFunctionBeginUser;
  std::uint64_t total = 0;
  PetscCallMPI(MPI_Allreduce(&local_bytes, &total, 1, MPI_UINT64_T, MPI_SUM, comm));
  const std::uint64_t need = total + total / 8 + (1u << 16); // the format's own structure: headers, chunk indices
  int                 rank = 0;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  // what is left, as rank 0 sees it (the file is one file on a shared folder)
  double info[2] = {-1.0, -1.0}; // free bytes of the folder, file-size limit (-1: none known)
  if (rank == 0) {
    const std::filesystem::path p(path);
    const std::string           dir = p.has_parent_path() ? p.parent_path().string() : ".";
    struct statvfs              fs;
    if (statvfs(dir.c_str(), &fs) == 0) info[0] = (double)fs.f_bavail * (double)fs.f_frsize;
    struct rlimit lim;
    if (getrlimit(RLIMIT_FSIZE, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) info[1] = (double)lim.rlim_cur;
  }
  PetscCallMPI(MPI_Bcast(info, 2, MPI_DOUBLE, 0, comm));
  const double mb = 1.0 / (1024.0 * 1024.0);
  PetscCheck(info[0] < 0 || (double)need <= info[0], comm, PETSC_ERR_FILE_WRITE,
             "no room for '%s': it needs about %.1f MB and its folder has %.1f MB free; nothing of it was written", path.c_str(), need * mb, info[0] * mb);
  PetscCheck(info[1] < 0 || (double)need <= info[1], comm, PETSC_ERR_FILE_WRITE,
             "'%s' would need about %.1f MB, more than the file-size limit of %.1f MB (ulimit -f); nothing of it was written", path.c_str(), need * mb,
             info[1] * mb);
  PetscFunctionReturn(0);
}

PetscErrorCode ensure_directory(const std::string &dir)
{
  PetscFunctionBeginUser;
  std::error_code ec;
  if (!dir.empty() && !fs::is_directory(dir, ec)) {
    fs::create_directories(dir, ec);
    PetscCheck(!ec && fs::is_directory(dir), PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot create the folder '%s': %s", dir.c_str(),
               ec ? ec.message().c_str() : "a file of that name exists");
  }
  PetscFunctionReturn(0);
}

AtomicFile::~AtomicFile() { abandon(); }

void AtomicFile::abandon()
{
  if (fp_) {
    std::fclose(fp_);
    fp_ = nullptr;
    std::remove(tmp_.c_str());
  }
}

PetscErrorCode AtomicFile::open(const std::string &path, const char *mode)
{
  PetscFunctionBeginUser;
  abandon();
  path_ = path;
  tmp_  = temporary_name(path);
  fp_   = std::fopen(tmp_.c_str(), mode);
  PetscCheck(fp_, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot open '%s' for writing (temporary of '%s'): %s", tmp_.c_str(), path.c_str(),
             std::strerror(errno));
  PetscFunctionReturn(0);
}

PetscErrorCode AtomicFile::commit(bool durable)
{
  PetscFunctionBeginUser;
  PetscCheck(fp_, PETSC_COMM_SELF, PETSC_ERR_ORDER, "AtomicFile::commit() without a successful open()");
  // A write error (disk full) may surface only at flush or close: check both.
  bool ok = std::ferror(fp_) == 0 && std::fflush(fp_) == 0;
  if (durable) ok = ok && fsync(fileno(fp_)) == 0;
  const int err = errno;
  ok            = (std::fclose(fp_) == 0) && ok;
  fp_           = nullptr;
  if (!ok) std::remove(tmp_.c_str());
  PetscCheck(ok, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot write '%s': %s", path_.c_str(), std::strerror(err ? err : errno));
  PetscCall(finish_temporary(tmp_, path_));
  PetscFunctionReturn(0);
}

PetscErrorCode write_text_atomically(const std::string &path, const std::string &content, bool durable)
{
  PetscFunctionBeginUser;
  AtomicFile f;
  PetscCall(f.open(path, "wb"));
  const size_t n = std::fwrite(content.data(), 1, content.size(), f.file());
  PetscCheck(n == content.size(), PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot write '%s': %s", path.c_str(), std::strerror(errno));
  PetscCall(f.commit(durable));
  PetscFunctionReturn(0);
}

} // namespace tumbler::io
