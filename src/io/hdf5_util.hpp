// Private to src/io: checked HDF5 C API calls, handles that close themselves, and the
// row-block layout (each rank writes its rows at its offset) shared by snapshots and
// checkpoints. Datasets are [rows] for one component and [rows, components] otherwise.
#pragma once
#include <hdf5.h>
#include <petscsys.h>

#include <cstdint>
#include <string>
#include <vector>

namespace tumbler::io::detail {

/// Errors (PETSC_ERR_LIB) naming @p what when an HDF5 call returns a negative value.
#define TUMBLER_H5CALL(expr, ...)                                         \
  do {                                                                    \
    if ((expr) < 0) SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, __VA_ARGS__); \
  } while (0)

/// An HDF5 identifier closed (by its kind) when the handle dies.
class H5Id {
public:
  H5Id() = default;
  explicit H5Id(hid_t id) : id_(id) {}
  H5Id(const H5Id &)            = delete;
  H5Id &operator=(const H5Id &) = delete;
  H5Id(H5Id &&o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  ~H5Id() { reset(); }
  H5Id &operator=(hid_t id)
  {
    reset();
    id_ = id;
    return *this;
  }
        operator hid_t() const { return id_; }
  hid_t get() const { return id_; }
  /// Gives the id up without closing it.
  hid_t release()
  {
    const hid_t id = id_;
    id_            = H5I_INVALID_HID;
    return id;
  }
  bool valid() const { return id_ >= 0; }
  /// Closes now; returns the HDF5 status (negative on failure, e.g. a failed flush).
  herr_t reset();

private:
  hid_t id_ = H5I_INVALID_HID;
};

/// File access list: MPI-IO on @p comm (collective metadata writes) or the default serial driver.
PetscErrorCode file_access(MPI_Comm comm, bool parallel, H5Id *fapl);
/// Opens @p path read-only (quietly: a missing file is PETSC_ERR_FILE_OPEN, not an HDF5 trace).
PetscErrorCode open_file(const std::string &path, MPI_Comm comm, bool parallel, H5Id *file);

/// This rank's block of a distributed array: @p offset and @p count rows of @p total.
struct RowBlock {
  hsize_t total = 0, offset = 0, count = 0;
};
/// The block of a rank holding @p local rows, offsets by MPI_Exscan over @p comm.
PetscErrorCode row_block(MPI_Comm comm, hsize_t local, RowBlock *b);

/// Creates dataset @p name ([total] or [total, comps]) of @p filetype in @p loc and writes
/// this rank's block from @p data (collective I/O when @p collective).
PetscErrorCode write_rows(hid_t loc, const char *name, hid_t filetype, hid_t memtype, const void *data, const RowBlock &b, hsize_t comps, bool collective);
/// Reads this rank's block of dataset @p name into @p data (count * comps values).
PetscErrorCode read_rows(hid_t loc, const char *name, hid_t memtype, void *data, const RowBlock &b, hsize_t comps, bool collective);
/// Rows, components (1 for a 1-D dataset), type class and size of dataset @p name.
PetscErrorCode dataset_shape(hid_t loc, const char *name, hsize_t *rows, hsize_t *comps, H5T_class_t *cls, size_t *size, bool *is_signed);

/// Scalar attributes on an object (written identically by every rank of a parallel file).
PetscErrorCode write_attr(hid_t obj, const char *name, double v);
PetscErrorCode write_attr(hid_t obj, const char *name, std::int64_t v);
PetscErrorCode write_attr(hid_t obj, const char *name, const std::string &v);
PetscErrorCode read_attr(hid_t obj, const char *name, double *v);
PetscErrorCode read_attr(hid_t obj, const char *name, std::int64_t *v);
PetscErrorCode read_attr(hid_t obj, const char *name, std::string *v);
/// Whether @p obj carries attribute @p name.
bool has_attr(hid_t obj, const char *name);
/// Whether link @p name exists in @p loc (one path component).
bool has_link(hid_t loc, const char *name);

} // namespace tumbler::io::detail
