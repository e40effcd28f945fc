#include "hdf5_util.hpp"

#include <cerrno>
#include <cstring>

namespace tumbler::io::detail {

herr_t H5Id::reset()
{
  herr_t rc = 0;
  if (id_ >= 0) {
    switch (H5Iget_type(id_)) {
    case H5I_FILE: rc = H5Fclose(id_); break;
    case H5I_GROUP: rc = H5Gclose(id_); break;
    case H5I_DATASET: rc = H5Dclose(id_); break;
    case H5I_DATASPACE: rc = H5Sclose(id_); break;
    case H5I_DATATYPE: rc = H5Tclose(id_); break;
    case H5I_ATTR: rc = H5Aclose(id_); break;
    case H5I_GENPROP_LST: rc = H5Pclose(id_); break;
    default: rc = H5Idec_ref(id_); break;
    }
  }
  id_ = H5I_INVALID_HID;
  return rc;
}

PetscErrorCode file_access(MPI_Comm comm, bool parallel, H5Id *fapl)
{
  PetscFunctionBeginUser;
  *fapl = H5Pcreate(H5P_FILE_ACCESS);
  TUMBLER_H5CALL(fapl->get(), "H5Pcreate(H5P_FILE_ACCESS) failed");
  if (parallel) {
    TUMBLER_H5CALL(H5Pset_fapl_mpio(*fapl, comm, MPI_INFO_NULL), "H5Pset_fapl_mpio failed");
    // Metadata written once collectively instead of by every rank.
    TUMBLER_H5CALL(H5Pset_coll_metadata_write(*fapl, true), "H5Pset_coll_metadata_write failed");
  }
  PetscFunctionReturn(0);
}

PetscErrorCode open_file(const std::string &path, MPI_Comm comm, bool parallel, H5Id *file)
{
  PetscFunctionBeginUser;
  FILE *probe = std::fopen(path.c_str(), "rb");
  PetscCheck(probe, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot open '%s': %s", path.c_str(), std::strerror(errno));
  std::fclose(probe);
  H5Id fapl;
  PetscCall(file_access(comm, parallel, &fapl));
  hid_t f = H5I_INVALID_HID;
  H5E_BEGIN_TRY { f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl); }
  H5E_END_TRY;
  *file = f;
  PetscCheck(file->valid(), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "'%s' is not an HDF5 file (or is damaged)", path.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode row_block(MPI_Comm comm, hsize_t local, RowBlock *b)
{
  PetscFunctionBeginUser;
  unsigned long long n = local, off = 0, total = 0;
  int                rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Exscan(&n, &off, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm));
  if (rank == 0) off = 0; // MPI_Exscan leaves rank 0's result undefined
  PetscCallMPI(MPI_Allreduce(&n, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm));
  b->total  = total;
  b->offset = off;
  b->count  = n;
  PetscFunctionReturn(0);
}

namespace {

// File and memory spaces selecting this rank's block (or nothing).
PetscErrorCode block_spaces(hid_t filespace, const RowBlock &b, hsize_t comps, H5Id *memspace)
{
  PetscFunctionBeginUser;
  const int     rank     = comps == 1 ? 1 : 2;
  const hsize_t start[2] = {b.offset, 0}, count[2] = {b.count, comps};
  const hsize_t mdims[2] = {b.count > 0 ? b.count : 1, comps};
  *memspace              = H5Screate_simple(rank, mdims, nullptr);
  TUMBLER_H5CALL(memspace->get(), "H5Screate_simple failed");
  if (b.count > 0) {
    TUMBLER_H5CALL(H5Sselect_hyperslab(filespace, H5S_SELECT_SET, start, nullptr, count, nullptr), "H5Sselect_hyperslab failed");
  } else {
    TUMBLER_H5CALL(H5Sselect_none(filespace), "H5Sselect_none failed");
    TUMBLER_H5CALL(H5Sselect_none(*memspace), "H5Sselect_none failed");
  }
  PetscFunctionReturn(0);
}

PetscErrorCode transfer(bool collective, H5Id *dxpl)
{
  PetscFunctionBeginUser;
  *dxpl = H5Pcreate(H5P_DATASET_XFER);
  TUMBLER_H5CALL(dxpl->get(), "H5Pcreate(H5P_DATASET_XFER) failed");
  if (collective) TUMBLER_H5CALL(H5Pset_dxpl_mpio(*dxpl, H5FD_MPIO_COLLECTIVE), "H5Pset_dxpl_mpio failed");
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode write_rows(hid_t loc, const char *name, hid_t filetype, hid_t memtype, const void *data, const RowBlock &b, hsize_t comps, bool collective)
{
  PetscFunctionBeginUser;
  const hsize_t dims[2] = {b.total, comps};
  H5Id          filespace(H5Screate_simple(comps == 1 ? 1 : 2, dims, nullptr));
  TUMBLER_H5CALL(filespace.get(), "H5Screate_simple for '%s' failed", name);
  H5Id dcpl(H5Pcreate(H5P_DATASET_CREATE));
  TUMBLER_H5CALL(dcpl.get(), "H5Pcreate(H5P_DATASET_CREATE) failed");
  // Every element is written right away: skip the fill pass.
  TUMBLER_H5CALL(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER), "H5Pset_fill_time failed");
  H5Id dset(H5Dcreate2(loc, name, filetype, filespace, H5P_DEFAULT, dcpl, H5P_DEFAULT));
  TUMBLER_H5CALL(dset.get(), "cannot create the dataset '%s'", name);
  if (b.total == 0) PetscFunctionReturn(0);
  H5Id memspace, dxpl;
  PetscCall(block_spaces(filespace, b, comps, &memspace));
  PetscCall(transfer(collective, &dxpl));
  const double dummy = 0;
  TUMBLER_H5CALL(H5Dwrite(dset, memtype, memspace, filespace, dxpl, b.count ? data : &dummy), "cannot write the dataset '%s'", name);
  PetscFunctionReturn(0);
}

PetscErrorCode read_rows(hid_t loc, const char *name, hid_t memtype, void *data, const RowBlock &b, hsize_t comps, bool collective)
{
  PetscFunctionBeginUser;
  H5Id dset(H5Dopen2(loc, name, H5P_DEFAULT));
  TUMBLER_H5CALL(dset.get(), "cannot open the dataset '%s'", name);
  if (b.total == 0) PetscFunctionReturn(0);
  H5Id filespace(H5Dget_space(dset));
  TUMBLER_H5CALL(filespace.get(), "H5Dget_space for '%s' failed", name);
  H5Id memspace, dxpl;
  PetscCall(block_spaces(filespace, b, comps, &memspace));
  PetscCall(transfer(collective, &dxpl));
  double dummy = 0;
  TUMBLER_H5CALL(H5Dread(dset, memtype, memspace, filespace, dxpl, b.count ? data : &dummy), "cannot read the dataset '%s'", name);
  PetscFunctionReturn(0);
}

PetscErrorCode dataset_shape(hid_t loc, const char *name, hsize_t *rows, hsize_t *comps, H5T_class_t *cls, size_t *size, bool *is_signed)
{
  PetscFunctionBeginUser;
  PetscCheck(has_link(loc, name), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "no dataset '%s'", name);
  H5Id dset(H5Dopen2(loc, name, H5P_DEFAULT));
  TUMBLER_H5CALL(dset.get(), "cannot open the dataset '%s'", name);
  H5Id space(H5Dget_space(dset));
  TUMBLER_H5CALL(space.get(), "H5Dget_space for '%s' failed", name);
  const int nd = H5Sget_simple_extent_ndims(space);
  PetscCheck(nd == 1 || nd == 2, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "dataset '%s' has %d dimensions, expected 1 or 2", name, nd);
  hsize_t dims[2] = {0, 1};
  TUMBLER_H5CALL(H5Sget_simple_extent_dims(space, dims, nullptr), "H5Sget_simple_extent_dims for '%s' failed", name);
  *rows  = dims[0];
  *comps = nd == 2 ? dims[1] : 1;
  H5Id type(H5Dget_type(dset));
  TUMBLER_H5CALL(type.get(), "H5Dget_type for '%s' failed", name);
  if (cls) *cls = H5Tget_class(type);
  if (size) *size = H5Tget_size(type);
  if (is_signed) *is_signed = H5Tget_class(type) == H5T_INTEGER && H5Tget_sign(type) == H5T_SGN_2;
  PetscFunctionReturn(0);
}

namespace {

PetscErrorCode write_scalar_attr(hid_t obj, const char *name, hid_t type, const void *v)
{
  PetscFunctionBeginUser;
  H5Id space(H5Screate(H5S_SCALAR));
  TUMBLER_H5CALL(space.get(), "H5Screate failed");
  if (has_attr(obj, name)) TUMBLER_H5CALL(H5Adelete(obj, name), "cannot replace the attribute '%s'", name);
  H5Id attr(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT));
  TUMBLER_H5CALL(attr.get(), "cannot create the attribute '%s'", name);
  TUMBLER_H5CALL(H5Awrite(attr, type, v), "cannot write the attribute '%s'", name);
  PetscFunctionReturn(0);
}

PetscErrorCode open_attr(hid_t obj, const char *name, H5Id *attr)
{
  PetscFunctionBeginUser;
  PetscCheck(has_attr(obj, name), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "no attribute '%s'", name);
  *attr = H5Aopen(obj, name, H5P_DEFAULT);
  TUMBLER_H5CALL(attr->get(), "cannot open the attribute '%s'", name);
  PetscFunctionReturn(0);
}

PetscErrorCode read_scalar_attr(hid_t obj, const char *name, hid_t memtype, H5T_class_t want, void *v)
{
  PetscFunctionBeginUser;
  H5Id attr;
  PetscCall(open_attr(obj, name, &attr));
  H5Id type(H5Aget_type(attr));
  TUMBLER_H5CALL(type.get(), "H5Aget_type failed");
  PetscCheck(H5Tget_class(type) == want, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "attribute '%s' has another type (%s expected)", name,
             want == H5T_FLOAT ? "a real" : "an integer");
  H5Id space(H5Aget_space(attr));
  PetscCheck(H5Sget_simple_extent_npoints(space) == 1, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "attribute '%s' is not a scalar", name);
  TUMBLER_H5CALL(H5Aread(attr, memtype, v), "cannot read the attribute '%s'", name);
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode write_attr(hid_t obj, const char *name, double v) { return write_scalar_attr(obj, name, H5T_NATIVE_DOUBLE, &v); }
PetscErrorCode write_attr(hid_t obj, const char *name, std::int64_t v) { return write_scalar_attr(obj, name, H5T_NATIVE_INT64, &v); }

PetscErrorCode write_attr(hid_t obj, const char *name, const std::string &v)
{
  PetscFunctionBeginUser;
  H5Id type(H5Tcopy(H5T_C_S1));
  TUMBLER_H5CALL(type.get(), "H5Tcopy failed");
  TUMBLER_H5CALL(H5Tset_size(type, v.empty() ? 1 : v.size()), "H5Tset_size failed");
  TUMBLER_H5CALL(H5Tset_strpad(type, H5T_STR_NULLPAD), "H5Tset_strpad failed");
  const char zero = 0;
  PetscCall(write_scalar_attr(obj, name, type, v.empty() ? &zero : v.data()));
  PetscFunctionReturn(0);
}

PetscErrorCode read_attr(hid_t obj, const char *name, double *v) { return read_scalar_attr(obj, name, H5T_NATIVE_DOUBLE, H5T_FLOAT, v); }
PetscErrorCode read_attr(hid_t obj, const char *name, std::int64_t *v) { return read_scalar_attr(obj, name, H5T_NATIVE_INT64, H5T_INTEGER, v); }

PetscErrorCode read_attr(hid_t obj, const char *name, std::string *v)
{
  PetscFunctionBeginUser;
  H5Id attr;
  PetscCall(open_attr(obj, name, &attr));
  H5Id type(H5Aget_type(attr));
  TUMBLER_H5CALL(type.get(), "H5Aget_type failed");
  PetscCheck(H5Tget_class(type) == H5T_STRING && !H5Tis_variable_str(type), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
             "attribute '%s' is not a fixed-length string", name);
  const size_t      n = H5Tget_size(type);
  std::vector<char> buf(n + 1, '\0');
  TUMBLER_H5CALL(H5Aread(attr, type, buf.data()), "cannot read the attribute '%s'", name);
  std::string s(buf.data(), n);
  while (!s.empty() && s.back() == '\0') s.pop_back(); // the padding
  *v = s;
  PetscFunctionReturn(0);
}

bool has_attr(hid_t obj, const char *name) { return H5Aexists(obj, name) > 0; }

bool has_link(hid_t loc, const char *name)
{
  htri_t r = 0;
  H5E_BEGIN_TRY { r = H5Lexists(loc, name, H5P_DEFAULT); }
  H5E_END_TRY;
  return r > 0;
}

} // namespace tumbler::io::detail
