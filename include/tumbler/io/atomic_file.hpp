/// @file
/// @brief Files that appear whole or not at all: write under a temporary name, then rename.
///
/// A run killed while writing leaves the previous complete file (or none) and at worst a
/// hidden temporary beside it, never a truncated file under the real name. The temporary
/// lives in the same folder as the target so that rename(2) stays on one file system and
/// is atomic. Its name is deterministic, so that every MPI rank writing one file
/// collectively computes the same temporary.
#pragma once
#include <cstdint>
#include <cstdio>
#include <petscsys.h>
#include <string>

namespace tumbler::io {

/// @brief Temporary name used while @p path is written: "<dir>/.<name>.tmp" (same folder).
std::string temporary_name(const std::string &path);

/// @brief Makes @p tmp visible as @p path (rename, replacing any old @p path).
/// Errors (PETSC_ERR_FILE_WRITE) name both files and the system's reason. Not collective.
PetscErrorCode finish_temporary(const std::string &tmp, const std::string &path);

/// @brief Writes @p content to @p path atomically (temporary + flush + rename).
/// With @p durable the data are also fsync'ed before the rename (survives a power cut,
/// not only a killed process; costs milliseconds). Not collective.
PetscErrorCode write_text_atomically(const std::string &path, const std::string &content, bool durable = false);

/// @brief Refuses, collectively and before any byte is written, a file of about @p local_bytes
/// summed over @p comm (plus a margin for the format's own structure) that the folder of @p path
/// has no room for, or that the file-size limit (ulimit -f) forbids: PETSC_ERR_FILE_WRITE naming
/// the file, what it needs and what is left. A collective HDF5 write that fails on one rank half
/// way cannot be unwound (the others wait in it), so disk full and size limits are caught here.
PetscErrorCode check_room(MPI_Comm comm, const std::string &path, std::uint64_t local_bytes);

/// @brief Creates @p dir and its parents if missing; errors if it exists as a non-folder.
PetscErrorCode ensure_directory(const std::string &dir);

/// @brief A FILE* opened on the temporary name of a target, renamed on commit().
///
/// If the object dies (or abandon() is called) before commit(), the temporary is removed
/// and the target is untouched. Not collective.
class AtomicFile {
public:
  AtomicFile()                              = default;
  AtomicFile(const AtomicFile &)            = delete;
  AtomicFile &operator=(const AtomicFile &) = delete;
  ~AtomicFile();

  /// Opens the temporary of @p path for writing (mode "w" or "wb").
  PetscErrorCode open(const std::string &path, const char *mode = "w");
  /// Flushes (and with @p durable fsyncs) and closes the temporary, then renames it.
  PetscErrorCode commit(bool durable = false);
  /// Closes and removes the temporary; the target is left as it was.
  void abandon();

  FILE              *file() const { return fp_; }
  const std::string &path() const { return path_; }

private:
  FILE       *fp_ = nullptr;
  std::string path_, tmp_;
};

} // namespace tumbler::io
