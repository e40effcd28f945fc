/// @file
/// @brief Restart files: named distributed arrays and scalar attributes in one HDF5 file.
///
/// The writer collects arrays of float64, int64 or int32, each with a component count per
/// row (3 for positions) and any number of rows per rank, plus named scalars (real, integer,
/// string), and writes them collectively into one file under a hidden temporary name that
/// rank 0 renames once every rank has closed it: a run killed while checkpointing keeps its
/// previous checkpoint. The row count of every rank is recorded per array.
///
/// The reader gives each rank back exactly the rows it wrote, bit for bit (NaN payloads,
/// subnormals and -0.0 included), when it runs on as many ranks as the writer did. On another
/// rank count the rows of each array are split evenly in file (= writer rank) order, the
/// first ranks taking one more when they do not divide; the caller then migrates them.
///
/// Damage is found at two levels. The file's first 512 bytes (an HDF5 user block) hold the hash of
/// the rest, checked by rank 0 before HDF5 reads any of it (HDF5 1.10 reads past its buffers on
/// some damaged headers). Inside, every array carries a checksum of its values and of its per-rank
/// row counts, and the scalars one of their names and values (src/io/checksum.hpp), checked as
/// they are read on any rank count. A damaged file is refused, naming what fails, instead of being
/// restarted from. Files of formats 1 (no checksums) and 2 (no whole-file hash) are still read.
///
/// File layout: /arrays/<name> ([rows] or [rows, components]; attributes components and
/// checksum), /rank_rows/<name> (int64 per writer rank; attribute checksum), /attributes (one
/// HDF5 attribute per scalar), root attributes tumbler_checkpoint (format version),
/// writer_ranks and attributes_checksum.
#pragma once
#include <cstdint>
#include <petscsys.h>
#include <string>
#include <vector>

namespace tumbler::io {

class CheckpointWriter {
public:
  /// @brief Adds array @p name: @p rows local rows of @p components values each (copied).
  /// Names are non-empty, without '/', distinct among arrays. Every rank must add the same
  /// arrays (name, type, components) in the same order; row counts may differ.
  PetscErrorCode add_array(const std::string &name, const double *data, PetscInt rows, PetscInt components);
  PetscErrorCode add_array(const std::string &name, const std::int64_t *data, PetscInt rows, PetscInt components);
  PetscErrorCode add_array(const std::string &name, const std::int32_t *data, PetscInt rows, PetscInt components);
  /// Same, rows = data.size() / components (which must divide it).
  template <class T> PetscErrorCode add_array(const std::string &name, const std::vector<T> &data, PetscInt components = 1)
  {
    PetscFunctionBeginUser;
    PetscCheck(components > 0 && data.size() % static_cast<std::size_t>(components) == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
               "checkpoint array '%s': %zu values are not rows of %" PetscInt_FMT " components", name.c_str(), data.size(), components);
    PetscCall(add_array(name, data.data(), static_cast<PetscInt>(data.size() / components), components));
    PetscFunctionReturn(0);
  }

  /// @brief Adds a scalar attribute; every rank must add the same ones with the same values.
  PetscErrorCode add_attribute(const std::string &name, double v);
  PetscErrorCode add_attribute(const std::string &name, std::int64_t v);
  PetscErrorCode add_attribute(const std::string &name, const std::string &v);
  PetscErrorCode add_attribute(const std::string &name, const char *v) { return add_attribute(name, std::string(v ? v : "")); }
  PetscErrorCode add_attribute(const std::string &name, int v) { return add_attribute(name, static_cast<std::int64_t>(v)); }

  /// @brief Collective on @p comm: writes everything added to @p path atomically.
  /// Errors on every rank if the ranks disagree on the arrays or the attributes.
  PetscErrorCode write(MPI_Comm comm, const std::string &path) const;

  /// Forgets everything added.
  void clear();

  /// Whether the file gets its whole-file hash (format 3, the default). Off writes format 2 (the
  /// arrays' and scalars' checksums only), as older builds did: for the tests of those checksums
  /// and of reading older files.
  void set_sealed(bool on) { sealed_ = on; }

private:
  enum class Kind { f64, i64, i32, str };
  struct Array {
    std::string               name;
    Kind                      kind;
    PetscInt                  rows, components;
    std::vector<std::uint8_t> bytes;
  };
  struct Attribute {
    std::string  name;
    Kind         kind; ///< f64, i64 or str
    double       d = 0;
    std::int64_t i = 0;
    std::string  s;
  };
  PetscErrorCode add(const std::string &name, Kind kind, const void *data, std::size_t elem, PetscInt rows, PetscInt components);
  PetscErrorCode check_name(const std::string &name, bool array) const;
  PetscErrorCode write_file(MPI_Comm comm, const std::string &tmp, int rank, int size) const; ///< the HDF5 file under its temporary name
  std::string    describe() const;
  std::string    attribute_text() const;

  std::vector<Array>     arrays_;
  std::vector<Attribute> attributes_;
  bool                   sealed_ = true;
};

class CheckpointReader {
public:
  CheckpointReader()                                    = default;
  CheckpointReader(const CheckpointReader &)            = delete;
  CheckpointReader &operator=(const CheckpointReader &) = delete;
  ~CheckpointReader();

  /// @brief Collective on @p comm: opens the checkpoint at @p path.
  /// Errors: PETSC_ERR_FILE_OPEN if missing, PETSC_ERR_FILE_UNEXPECTED if not a checkpoint
  /// or if its scalars fail their checksum.
  PetscErrorCode open(MPI_Comm comm, const std::string &path);
  /// @brief Collective: closes the file (the destructor also does, without error reporting).
  PetscErrorCode close();

  /// Ranks of the run that wrote the file.
  PetscInt writer_ranks() const { return writer_ranks_; }
  /// True when the file carries checksums (format 2 on): every array read is verified.
  bool verified() const { return verified_; }
  /// True when this run has as many ranks as the writer: each rank gets its own rows back.
  bool same_layout() const { return writer_ranks_ == size_; }
  /// Names of the arrays in the file (sorted).
  std::vector<std::string> array_names() const;
  bool                     has_array(const std::string &name) const;
  bool                     has_attribute(const std::string &name) const;
  /// Global rows and components of array @p name.
  PetscErrorCode array_shape(const std::string &name, PetscInt *global_rows, PetscInt *components) const;

  /// @brief Collective: this rank's rows of array @p name (rows x components values).
  /// The stored type must match (float64, int64, int32), else PETSC_ERR_FILE_UNEXPECTED;
  /// so is a checksum that does not match (a damaged file).
  PetscErrorCode read_array(const std::string &name, std::vector<double> *local, PetscInt *components = nullptr) const;
  PetscErrorCode read_array(const std::string &name, std::vector<std::int64_t> *local, PetscInt *components = nullptr) const;
  PetscErrorCode read_array(const std::string &name, std::vector<std::int32_t> *local, PetscInt *components = nullptr) const;
  /// @brief Collective: @p rows rows of array @p name on this rank, on any rank count, the
  /// ranks taking consecutive blocks in rank order (the rows of an array whose rows follow
  /// another's, as the contact-history entries of each grain do). The rows of all ranks must
  /// add up to the array's; else PETSC_ERR_FILE_UNEXPECTED.
  PetscErrorCode read_array_rows(const std::string &name, std::int64_t rows, std::vector<double> *local) const;
  PetscErrorCode read_array_rows(const std::string &name, std::int64_t rows, std::vector<std::int64_t> *local) const;

  /// @brief Reads a scalar attribute (not collective); a missing one or another type is an error.
  PetscErrorCode read_attribute(const std::string &name, double *v) const;
  PetscErrorCode read_attribute(const std::string &name, std::int64_t *v) const;
  PetscErrorCode read_attribute(const std::string &name, std::string *v) const;

private:
  PetscErrorCode open_unguarded(MPI_Comm comm, const std::string &path);
  PetscErrorCode array_shape_unguarded(const std::string &name, PetscInt *global_rows, PetscInt *components) const;
  /// rows < 0: the rows this rank wrote (same layout) or its even share; else that many, after those of the ranks before
  template <class T> PetscErrorCode read_typed(const std::string &name, std::vector<T> *local, PetscInt *components, std::int64_t rows = -1) const;

  MPI_Comm     comm_ = MPI_COMM_NULL;
  int          rank_ = 0, size_ = 1;
  PetscInt     writer_ranks_ = 0;
  bool         verified_     = false;
  std::int64_t file_         = -1; ///< HDF5 file id (hid_t)
  std::string  path_;
};

} // namespace tumbler::io
