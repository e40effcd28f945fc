#include "tumbler/io/checkpoint.hpp"
#include "checksum.hpp"
#include "hdf5_util.hpp"
#include "tumbler/io/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>

namespace tumbler::io {

using detail::H5Id;
static_assert(sizeof(hid_t) == sizeof(std::int64_t), "hid_t is kept in an int64");

namespace {

constexpr std::int64_t format_version = 3; ///< 2: with checksums; 3: and a whole-file hash in the user block
constexpr std::int64_t oldest_format  = 1; ///< still read, unverified

// The first 512 bytes of a checkpoint (an HDF5 user block, which HDF5 skips) hold the length and
// the hash of the rest of the file: checked before HDF5 reads a byte of it, so that a damaged file
// never reaches the library (HDF5 1.10 reads past its buffers on some damaged object headers).
constexpr std::size_t user_block   = 512;
constexpr char        file_magic[] = "TUMBLER-CHECKPOINT\n";

// Hash of the bytes of @p f from offset user_block to the end; their count in *n.
bool hash_tail(std::FILE *f, std::uint64_t *h, std::uint64_t *n)
{
  if (std::fseek(f, (long)user_block, SEEK_SET) != 0) return false;
  std::vector<char> buf(1 << 20);
  std::uint64_t     acc = detail::mix64(0x636b7074), total = 0;
  std::size_t       got;
  while ((got = std::fread(buf.data(), 1, buf.size(), f)) > 0) {
    acc = detail::mix64(acc ^ detail::text_checksum(std::string(buf.data(), got)));
    total += got;
  }
  *h = acc;
  *n = total;
  return !std::ferror(f);
}

// Rank 0 writes the header of the user block of the closed file @p tmp; 0 or an error code.
PetscErrorCode seal(const std::string &tmp)
{
  std::FILE *f = std::fopen(tmp.c_str(), "r+b");
  if (!f) return PETSC_ERR_FILE_WRITE;
  std::uint64_t h = 0, n = 0;
  bool          ok               = hash_tail(f, &h, &n);
  char          head[user_block] = {0};
  std::snprintf(head, sizeof head, "%sbytes %" PRIu64 "\nhash %016" PRIx64 "\n", file_magic, n, h);
  ok = ok && std::fseek(f, 0, SEEK_SET) == 0 && std::fwrite(head, 1, sizeof head, f) == sizeof head;
  ok = (std::fclose(f) == 0) && ok;
  return ok ? 0 : PETSC_ERR_FILE_WRITE;
}

// Rank 0: true if @p path is a sealed checkpoint whose hash matches, or an older one (HDF5 at byte
// 0, format 1 or 2: checked by its arrays' checksums only); otherwise a message in *why.
bool unsealed_or_intact(const std::string &path, std::string *why)
{
  std::FILE *f = std::fopen(path.c_str(), "rb");
  if (!f) return true; // open_file reports it
  char       head[user_block] = {0};
  const auto got              = std::fread(head, 1, sizeof head, f);
  bool       ok               = true;
  if (got >= 8 && std::memcmp(head, "\x89HDF\r\n\x1a\n", 8) == 0) ok = true; // written before the user block
  else if (got == sizeof head && std::memcmp(head, file_magic, sizeof file_magic - 1) == 0) {
    std::uint64_t n = 0, h = 0, n2 = 0, h2 = 0;
    if (std::sscanf(head + sizeof file_magic - 1, "bytes %" SCNu64 "\nhash %" SCNx64, &n, &h) != 2) {
      *why = "its header is unreadable";
      ok   = false;
    } else if (!hash_tail(f, &h2, &n2) || n2 != n) {
      *why = "it holds " + std::to_string(n2) + " bytes after its header, which announces " + std::to_string(n) + " (cut short or grown)";
      ok   = false;
    } else if (h2 != h) {
      *why = "its bytes fail the whole-file hash";
      ok   = false;
    }
  } else {
    *why = "it starts neither with a checkpoint header nor with HDF5's signature";
    ok   = false;
  }
  std::fclose(f);
  return ok;
}

// One scalar's line in the canonical text its checksum covers: name, kind and value, a real by
// its bits, a string without the padding HDF5 gives back. Writer and reader build it here alone.
std::string scalar_line(const std::string &name, double d)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "f:%016" PRIx64, detail::word_of(d));
  return name + ":" + buf + "\n";
}
std::string scalar_line(const std::string &name, std::int64_t i)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "i:%" PRId64, i);
  return name + ":" + buf + "\n";
}
std::string scalar_line(const std::string &name, std::string v)
{
  while (!v.empty() && v.back() == '\0') v.pop_back();
  return name + ":s:" + v + "\n";
}

const char *kind_name(int k) { return k == 0 ? "float64" : k == 1 ? "int64" : "int32"; }

} // namespace

// ---------------------------------------------------------------- writer

PetscErrorCode CheckpointWriter::check_name(const std::string &name, bool array) const
{
  PetscFunctionBeginUser;
  PetscCheck(!name.empty() && name.find('/') == std::string::npos && name != "." && name.find('\n') == std::string::npos, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "invalid checkpoint %s name '%s' (empty, or holds '/' or a newline)", array ? "array" : "attribute", name.c_str());
  if (array)
    for (const auto &a : arrays_) PetscCheck(a.name != name, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "checkpoint array '%s' added twice", name.c_str());
  else
    for (const auto &a : attributes_) PetscCheck(a.name != name, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "checkpoint attribute '%s' added twice", name.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointWriter::add(const std::string &name, Kind kind, const void *data, std::size_t elem, PetscInt rows, PetscInt components)
{
  PetscFunctionBeginUser;
  PetscCall(check_name(name, true));
  PetscCheck(rows >= 0 && components > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "checkpoint array '%s': %" PetscInt_FMT " rows of %" PetscInt_FMT " components", name.c_str(), rows, components);
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(components) * elem;
  PetscCheck(n == 0 || data, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "checkpoint array '%s': null data for %" PetscInt_FMT " rows", name.c_str(), rows);
  Array a{name, kind, rows, components, std::vector<std::uint8_t>(n)};
  if (n) std::memcpy(a.bytes.data(), data, n);
  arrays_.push_back(std::move(a));
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointWriter::add_array(const std::string &name, const double *data, PetscInt rows, PetscInt components)
{
  return add(name, Kind::f64, data, sizeof(double), rows, components);
}
PetscErrorCode CheckpointWriter::add_array(const std::string &name, const std::int64_t *data, PetscInt rows, PetscInt components)
{
  return add(name, Kind::i64, data, sizeof(std::int64_t), rows, components);
}
PetscErrorCode CheckpointWriter::add_array(const std::string &name, const std::int32_t *data, PetscInt rows, PetscInt components)
{
  return add(name, Kind::i32, data, sizeof(std::int32_t), rows, components);
}

PetscErrorCode CheckpointWriter::add_attribute(const std::string &name, double v)
{
  PetscFunctionBeginUser;
  PetscCall(check_name(name, false));
  Attribute a;
  a.name = name;
  a.kind = Kind::f64;
  a.d    = v;
  attributes_.push_back(a);
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointWriter::add_attribute(const std::string &name, std::int64_t v)
{
  PetscFunctionBeginUser;
  PetscCall(check_name(name, false));
  Attribute a;
  a.name = name;
  a.kind = Kind::i64;
  a.i    = v;
  attributes_.push_back(a);
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointWriter::add_attribute(const std::string &name, const std::string &v)
{
  PetscFunctionBeginUser;
  PetscCall(check_name(name, false));
  Attribute a;
  a.name = name;
  a.kind = Kind::str;
  a.s    = v;
  attributes_.push_back(a);
  PetscFunctionReturn(0);
}

void CheckpointWriter::clear()
{
  arrays_.clear();
  attributes_.clear();
}

// Everything the ranks must agree on, as text: array names, types and components, and the
// attributes with their exact values (reals by their bits).
std::string CheckpointWriter::describe() const
{
  std::string d;
  char        buf[64];
  for (const auto &a : arrays_) {
    std::snprintf(buf, sizeof buf, ":%d:%" PetscInt_FMT "\n", static_cast<int>(a.kind), a.components);
    d += "array " + a.name + buf;
  }
  for (const auto &a : attributes_) {
    std::uint64_t bits;
    std::memcpy(&bits, &a.d, sizeof bits);
    if (a.kind == Kind::f64) std::snprintf(buf, sizeof buf, "f:%016" PRIx64, bits);
    else if (a.kind == Kind::i64) std::snprintf(buf, sizeof buf, "i:%" PRId64, a.i);
    else std::snprintf(buf, sizeof buf, "s:%zu:", a.s.size());
    d += "attribute " + a.name + ":" + buf + (a.kind == Kind::str ? a.s : "") + "\n";
  }
  return d;
}

// The scalars in a canonical text, sorted by name, reals by their bits: what their checksum
// covers. The reader rebuilds the same text from the file (attribute_text_in below).
std::string CheckpointWriter::attribute_text() const
{
  std::vector<const Attribute *> sorted;
  for (const auto &a : attributes_) sorted.push_back(&a);
  std::sort(sorted.begin(), sorted.end(), [](const Attribute *a, const Attribute *b) { return a->name < b->name; });
  std::string t;
  for (const Attribute *a : sorted)
    t += a->kind == Kind::f64 ? scalar_line(a->name, a->d) : a->kind == Kind::i64 ? scalar_line(a->name, a->i) : scalar_line(a->name, a->s);
  return t;
}

namespace {

// Checksums are stored as int64 attributes holding the uint64's bits.
std::int64_t as_stored(std::uint64_t c)
{
  std::int64_t v;
  std::memcpy(&v, &c, sizeof v);
  return v;
}

// Collective: the checksum of @p rows rows of @p comps values of type @p kind (0 float64,
// 1 int64, 2 int32), this rank's first at global row @p first, summed over the ranks.
PetscErrorCode global_checksum(MPI_Comm comm, int kind, const void *data, std::uint64_t rows, std::uint64_t comps, std::uint64_t first, std::uint64_t *sum)
{
  PetscFunctionBeginUser;
  std::uint64_t mine = kind == 0   ? detail::row_checksum(static_cast<const double *>(data), rows, comps, first)
                       : kind == 1 ? detail::row_checksum(static_cast<const std::int64_t *>(data), rows, comps, first)
                                   : detail::row_checksum(static_cast<const std::int32_t *>(data), rows, comps, first);
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &mine, 1, MPI_UINT64_T, MPI_SUM, comm));
  *sum = mine;
  PetscFunctionReturn(0);
}

// Collective: true on every rank iff every rank's @p text equals rank 0's.
PetscErrorCode agree(MPI_Comm comm, const std::string &text, bool *same)
{
  PetscFunctionBeginUser;
  unsigned long n = text.size();
  PetscCallMPI(MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, 0, comm));
  std::string root(n, '\0');
  int         rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) root = text;
  if (n) PetscCallMPI(MPI_Bcast(&root[0], static_cast<int>(n), MPI_CHAR, 0, comm));
  int ok = root == text;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_LAND, comm));
  *same = ok;
  PetscFunctionReturn(0);
}

PetscErrorCode make_group(hid_t file, const char *name, H5Id *g)
{
  PetscFunctionBeginUser;
  *g = H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  TUMBLER_H5CALL(g->get(), "cannot create the group '%s'", name);
  PetscFunctionReturn(0);
}

} // namespace

namespace {
// The first error raised inside a guarded step (a write, or one step of reading).
struct Held {
  PetscErrorCode code = 0;
  std::string    message;
};
PetscErrorCode hold(MPI_Comm, int, const char *, const char *, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  auto *h = static_cast<Held *>(ctx);
  if (p == PETSC_ERROR_INITIAL && h->code == 0) {
    h->code    = n;
    h->message = mess ? mess : "";
  }
  return n;
}

} // namespace

PetscErrorCode CheckpointWriter::write(MPI_Comm comm, const std::string &path) const
{
  PetscFunctionBeginUser;
  int rank, size;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  bool same = false;
  PetscCall(agree(comm, describe(), &same));
  PetscCheck(same, comm, PETSC_ERR_ARG_INCOMP,
             "checkpoint '%s': the ranks disagree on the arrays (names, types, components, order) or on the attributes (names, values)", path.c_str());
  const std::string tmp   = temporary_name(path);
  std::uint64_t     bytes = 0;
  for (const auto &a : arrays_) bytes += a.bytes.size() + 16; // the data and each rank's row count
  PetscCall(check_room(comm, path, bytes));
  // The file is written under a temporary name with PETSc's and HDF5's reports held back: a
  // write that fails (a full disk, a file-size limit) becomes one short output error, the
  // temporary file is removed, and the previous checkpoint stays as it was.
  Held h;
  PetscCall(PetscPushErrorHandler(hold, &h));
  errno                   = 0;
  PetscErrorCode body_err = 0;
  H5E_BEGIN_TRY { body_err = write_file(comm, tmp, rank, size); }
  H5E_END_TRY;
  const int saved_errno = errno;
  PetscCall(PetscPopErrorHandler());
  int failed = body_err != 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_LOR, comm));
  if (failed) {
    if (rank == 0) std::remove(tmp.c_str());
    SETERRQ(comm, PETSC_ERR_FILE_WRITE, "cannot write the checkpoint '%s' (%s%s%s); the previous checkpoint, if any, is left as it was", path.c_str(),
            h.message.empty() ? "write failed on another rank" : h.message.c_str(), saved_errno ? ": " : "", saved_errno ? std::strerror(saved_errno) : "");
  }
  PetscCallMPI(MPI_Barrier(comm));
  PetscErrorCode status = 0;
  if (rank == 0) {
    status = sealed_ ? seal(tmp) : 0;
    if (status == 0) status = finish_temporary(tmp, path);
  }
  PetscCallMPI(MPI_Bcast(&status, 1, MPI_INT, 0, comm));
  PetscCheck(status == 0, comm, status, "finishing the checkpoint '%s' failed on rank 0", path.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointWriter::write_file(MPI_Comm comm, const std::string &tmp, int rank, int size) const
{
  PetscFunctionBeginUser;
  {
    H5Id fapl;
    PetscCall(detail::file_access(comm, true, &fapl));
    H5Id fcpl(H5Pcreate(H5P_FILE_CREATE));
    TUMBLER_H5CALL(fcpl.get(), "H5Pcreate(H5P_FILE_CREATE) failed");
    if (sealed_) TUMBLER_H5CALL(H5Pset_userblock(fcpl, user_block), "H5Pset_userblock failed");
    H5Id file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl, fapl));
    TUMBLER_H5CALL(file.get(), "cannot create the checkpoint '%s'", tmp.c_str());
    PetscCall(detail::write_attr(file, "tumbler_checkpoint", sealed_ ? format_version : std::int64_t(2)));
    PetscCall(detail::write_attr(file, "writer_ranks", static_cast<std::int64_t>(size)));
    PetscCall(detail::write_attr(file, "attributes_checksum", as_stored(detail::text_checksum(attribute_text()))));
    H5Id arrays, rows, attrs;
    PetscCall(make_group(file, "arrays", &arrays));
    PetscCall(make_group(file, "rank_rows", &rows));
    PetscCall(make_group(file, "attributes", &attrs));
    for (const auto &a : arrays_) {
      const hid_t      ftype = a.kind == Kind::f64 ? H5T_IEEE_F64LE : a.kind == Kind::i64 ? H5T_STD_I64LE : H5T_STD_I32LE;
      const hid_t      mtype = a.kind == Kind::f64 ? H5T_NATIVE_DOUBLE : a.kind == Kind::i64 ? H5T_NATIVE_INT64 : H5T_NATIVE_INT32;
      detail::RowBlock b;
      PetscCall(detail::row_block(comm, static_cast<hsize_t>(a.rows), &b));
      PetscCall(detail::write_rows(arrays, a.name.c_str(), ftype, mtype, a.bytes.data(), b, static_cast<hsize_t>(a.components), true));
      const std::int64_t     mine = a.rows;
      const detail::RowBlock one{static_cast<hsize_t>(size), static_cast<hsize_t>(rank), 1};
      PetscCall(detail::write_rows(rows, a.name.c_str(), H5T_STD_I64LE, H5T_NATIVE_INT64, &mine, one, 1, true));
      std::uint64_t sum;
      PetscCall(global_checksum(comm, static_cast<int>(a.kind), a.bytes.data(), b.count, static_cast<std::uint64_t>(a.components), b.offset, &sum));
      std::vector<std::int64_t> counts(static_cast<std::size_t>(size));
      PetscCallMPI(MPI_Allgather(&mine, 1, MPI_INT64_T, counts.data(), 1, MPI_INT64_T, comm));
      H5Id dset(H5Dopen2(arrays, a.name.c_str(), H5P_DEFAULT));
      TUMBLER_H5CALL(dset.get(), "cannot reopen the dataset '%s'", a.name.c_str());
      PetscCall(detail::write_attr(dset, "components", static_cast<std::int64_t>(a.components)));
      PetscCall(detail::write_attr(dset, "checksum", as_stored(sum)));
      H5Id rdset(H5Dopen2(rows, a.name.c_str(), H5P_DEFAULT));
      TUMBLER_H5CALL(rdset.get(), "cannot reopen the dataset 'rank_rows/%s'", a.name.c_str());
      PetscCall(detail::write_attr(rdset, "checksum", as_stored(detail::row_checksum(counts.data(), counts.size(), 1, 0))));
    }
    for (const auto &a : attributes_) {
      if (a.kind == Kind::f64) PetscCall(detail::write_attr(attrs, a.name.c_str(), a.d));
      else if (a.kind == Kind::i64) PetscCall(detail::write_attr(attrs, a.name.c_str(), a.i));
      else PetscCall(detail::write_attr(attrs, a.name.c_str(), a.s));
    }
    arrays.reset();
    rows.reset();
    attrs.reset();
    TUMBLER_H5CALL(file.reset(), "cannot close the checkpoint '%s'", tmp.c_str());
  }
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------- reader

namespace {

// Runs @p body, one step of reading @p path, with PETSc's and HDF5's reports held back. An
// error of the HDF5 helpers (PETSC_ERR_LIB: the library could not read what the file's own
// structure announces) is a damaged file: it becomes one input error naming the file; any
// other error is raised again with its code and message (prefixed with the file's name when
// it does not say it). A person reads one message.
template <class F> PetscErrorCode guarded(const std::string &path, F &&body)
{
  Held           h;
  PetscErrorCode rc = 0;
  PetscFunctionBeginUser;
  PetscCall(PetscPushErrorHandler(hold, &h));
  H5E_BEGIN_TRY { rc = body(); }
  H5E_END_TRY;
  PetscCall(PetscPopErrorHandler());
  if (rc == 0) PetscFunctionReturn(0);
  if (h.code == PETSC_ERR_LIB || (h.code == 0 && rc == PETSC_ERR_LIB))
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "checkpoint '%s' is damaged (%s); restart from an earlier checkpoint", path.c_str(), h.message.c_str());
  if (h.message.find(path) == std::string::npos) h.message = "checkpoint '" + path + "': " + h.message;
  SETERRQ(PETSC_COMM_SELF, h.code ? h.code : rc, "%s", h.message.c_str());
}

} // namespace

CheckpointReader::~CheckpointReader()
{
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
}

namespace {

herr_t collect_name(hid_t, const char *name, const H5A_info_t *, void *names)
{
  static_cast<std::vector<std::string> *>(names)->push_back(name);
  return 0;
}

// The canonical text of the scalars of @p file (see CheckpointWriter::attribute_text).
PetscErrorCode attribute_text_in(hid_t file, const std::string &path, std::string *text)
{
  PetscFunctionBeginUser;
  H5Id g(H5Gopen2(file, "attributes", H5P_DEFAULT));
  TUMBLER_H5CALL(g.get(), "checkpoint '%s': no /attributes group", path.c_str());
  std::vector<std::string> names;
  hsize_t                  at = 0;
  TUMBLER_H5CALL(H5Aiterate2(g, H5_INDEX_NAME, H5_ITER_INC, &at, collect_name, &names), "checkpoint '%s': cannot list its attributes", path.c_str());
  std::sort(names.begin(), names.end());
  text->clear();
  for (const auto &n : names) {
    H5Id attr(H5Aopen(g, n.c_str(), H5P_DEFAULT));
    TUMBLER_H5CALL(attr.get(), "checkpoint '%s': cannot open the attribute '%s'", path.c_str(), n.c_str());
    H5Id type(H5Aget_type(attr));
    TUMBLER_H5CALL(type.get(), "checkpoint '%s': attribute '%s' has no type", path.c_str(), n.c_str());
    const H5T_class_t cls = H5Tget_class(type);
    if (cls == H5T_FLOAT) {
      double d;
      PetscCall(detail::read_attr(g, n.c_str(), &d));
      *text += scalar_line(n, d);
    } else if (cls == H5T_INTEGER) {
      std::int64_t i;
      PetscCall(detail::read_attr(g, n.c_str(), &i));
      *text += scalar_line(n, i);
    } else if (cls == H5T_STRING) {
      std::string v;
      PetscCall(detail::read_attr(g, n.c_str(), &v));
      *text += scalar_line(n, v);
    } else
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "checkpoint '%s' is damaged: attribute '%s' is neither a real, an integer nor a string", path.c_str(),
              n.c_str());
  }
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode CheckpointReader::open(MPI_Comm comm, const std::string &path)
{
  return guarded(path, [&] { return open_unguarded(comm, path); });
}

PetscErrorCode CheckpointReader::open_unguarded(MPI_Comm comm, const std::string &path)
{
  PetscFunctionBeginUser;
  PetscCall(close());
  comm_ = comm;
  path_ = path;
  PetscCallMPI(MPI_Comm_rank(comm, &rank_));
  PetscCallMPI(MPI_Comm_size(comm, &size_));
  {
    // the whole file's hash, before HDF5 reads any of it (rank 0 reads, every rank hears)
    std::string why;
    int         ok = 1;
    if (rank_ == 0) ok = unsealed_or_intact(path, &why);
    PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
    PetscCheck(ok, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "checkpoint '%s' is damaged: %s; restart from an earlier checkpoint", path.c_str(),
               rank_ == 0 ? why.c_str() : "see rank 0");
  }
  H5Id file;
  PetscCall(detail::open_file(path, comm, true, &file));
  PetscCheck(detail::has_attr(file, "tumbler_checkpoint") && detail::has_link(file, "arrays") && detail::has_link(file, "rank_rows") &&
                 detail::has_link(file, "attributes"),
             PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "'%s' is not a tumbler checkpoint", path.c_str());
  std::int64_t version = 0, writers = 0;
  PetscCall(detail::read_attr(file, "tumbler_checkpoint", &version));
  PetscCheck(version >= oldest_format && version <= format_version, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
             "'%s': checkpoint format %" PRId64 ", this build reads formats %" PRId64 " to %" PRId64, path.c_str(), version, oldest_format, format_version);
  verified_ = version >= 2;
  if (verified_) {
    PetscCheck(detail::has_attr(file, "attributes_checksum"), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
               "checkpoint '%s' is damaged: format %" PRId64 " without its attributes_checksum", path.c_str(), version);
    std::int64_t stored = 0;
    std::string  text;
    PetscCall(detail::read_attr(file, "attributes_checksum", &stored));
    PetscCall(attribute_text_in(file, path, &text));
    const std::uint64_t got = detail::text_checksum(text);
    PetscCheck(as_stored(got) == stored, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
               "checkpoint '%s' is damaged: its scalar attributes (time, step, ...) fail their checksum (stored %016" PRIx64 ", read %016" PRIx64
               "); restart from an earlier checkpoint",
               path.c_str(), static_cast<std::uint64_t>(stored), got);
  } else PetscCall(PetscPrintf(comm, "tumbler: checkpoint '%s' is format %" PRId64 " (written before checksums): read unverified\n", path.c_str(), version));
  PetscCall(detail::read_attr(file, "writer_ranks", &writers));
  PetscCheck(writers > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "'%s': writer_ranks = %" PRId64, path.c_str(), writers);
  writer_ranks_ = static_cast<PetscInt>(writers);
  file_         = file.release();
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointReader::close()
{
  PetscFunctionBeginUser;
  if (file_ >= 0) {
    const herr_t rc = H5Fclose(static_cast<hid_t>(file_));
    file_           = -1;
    TUMBLER_H5CALL(rc, "cannot close the checkpoint '%s'", path_.c_str());
  }
  PetscFunctionReturn(0);
}

std::vector<std::string> CheckpointReader::array_names() const
{
  std::vector<std::string> names;
  if (file_ < 0) return names;
  H5E_BEGIN_TRY
  {
    H5Id       g(H5Gopen2(static_cast<hid_t>(file_), "arrays", H5P_DEFAULT));
    H5G_info_t info;
    if (g.valid() && H5Gget_info(g, &info) >= 0)
      for (hsize_t k = 0; k < info.nlinks; ++k) {
        const ssize_t n = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
        if (n < 0) continue;
        std::string s(static_cast<std::size_t>(n) + 1, '\0');
        H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, &s[0], s.size(), H5P_DEFAULT);
        s.resize(static_cast<std::size_t>(n));
        names.push_back(s);
      }
  }
  H5E_END_TRY;
  return names;
}

bool CheckpointReader::has_array(const std::string &name) const
{
  if (file_ < 0 || name.empty() || name.find('/') != std::string::npos) return false;
  bool yes = false;
  H5E_BEGIN_TRY { yes = detail::has_link(static_cast<hid_t>(file_), ("arrays/" + name).c_str()); }
  H5E_END_TRY;
  return yes;
}

bool CheckpointReader::has_attribute(const std::string &name) const
{
  if (file_ < 0) return false;
  bool yes = false;
  H5E_BEGIN_TRY
  {
    H5Id g(H5Gopen2(static_cast<hid_t>(file_), "attributes", H5P_DEFAULT));
    yes = g.valid() && detail::has_attr(g, name.c_str());
  }
  H5E_END_TRY;
  return yes;
}

PetscErrorCode CheckpointReader::array_shape(const std::string &name, PetscInt *global_rows, PetscInt *components) const
{
  return guarded(path_, [&] { return array_shape_unguarded(name, global_rows, components); });
}

PetscErrorCode CheckpointReader::array_shape_unguarded(const std::string &name, PetscInt *global_rows, PetscInt *components) const
{
  PetscFunctionBeginUser;
  PetscCheck(file_ >= 0, PETSC_COMM_SELF, PETSC_ERR_ORDER, "CheckpointReader used before open()");
  PetscCheck(has_array(name), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "checkpoint '%s' has no array '%s'", path_.c_str(), name.c_str());
  H5Id    g(H5Gopen2(static_cast<hid_t>(file_), "arrays", H5P_DEFAULT));
  hsize_t rows, comps;
  PetscCall(detail::dataset_shape(g, name.c_str(), &rows, &comps, nullptr, nullptr, nullptr));
  H5Id         dset(H5Dopen2(g, name.c_str(), H5P_DEFAULT));
  std::int64_t c = static_cast<std::int64_t>(comps);
  if (detail::has_attr(dset, "components")) PetscCall(detail::read_attr(dset, "components", &c));
  if (global_rows) *global_rows = static_cast<PetscInt>(rows);
  if (components) *components = static_cast<PetscInt>(c);
  PetscFunctionReturn(0);
}

namespace {

template <class T> struct Stored;
template <> struct Stored<double> {
  static constexpr H5T_class_t cls = H5T_FLOAT;
  static hid_t                 mem() { return H5T_NATIVE_DOUBLE; }
  static constexpr int         kind = 0;
};
template <> struct Stored<std::int64_t> {
  static constexpr H5T_class_t cls = H5T_INTEGER;
  static hid_t                 mem() { return H5T_NATIVE_INT64; }
  static constexpr int         kind = 1;
};
// The checksum attribute of dataset @p group/@p name.
PetscErrorCode stored_checksum(hid_t loc, const std::string &path, const char *group, const std::string &name, std::int64_t *v)
{
  PetscFunctionBeginUser;
  H5Id dset(H5Dopen2(loc, name.c_str(), H5P_DEFAULT));
  TUMBLER_H5CALL(dset.get(), "cannot open the dataset '%s/%s'", group, name.c_str());
  PetscCheck(detail::has_attr(dset, "checksum"), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
             "checkpoint '%s' is damaged: the dataset '%s/%s' has lost its checksum; restart from an earlier checkpoint", path.c_str(), group, name.c_str());
  PetscCall(detail::read_attr(dset, "checksum", v));
  PetscFunctionReturn(0);
}

template <> struct Stored<std::int32_t> {
  static constexpr H5T_class_t cls = H5T_INTEGER;
  static hid_t                 mem() { return H5T_NATIVE_INT32; }
  static constexpr int         kind = 2;
};

} // namespace

template <class T> PetscErrorCode CheckpointReader::read_typed(const std::string &name, std::vector<T> *local, PetscInt *components, std::int64_t rows) const
{
  PetscFunctionBeginUser;
  PetscCheck(file_ >= 0, PETSC_COMM_SELF, PETSC_ERR_ORDER, "CheckpointReader used before open()");
  PetscCheck(has_array(name), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "checkpoint '%s' has no array '%s'", path_.c_str(), name.c_str());
  H5Id        arrays(H5Gopen2(static_cast<hid_t>(file_), "arrays", H5P_DEFAULT));
  H5Id        rank_rows(H5Gopen2(static_cast<hid_t>(file_), "rank_rows", H5P_DEFAULT));
  hsize_t     total, comps, nw, one;
  H5T_class_t cls;
  size_t      size;
  bool        is_signed;
  PetscCall(detail::dataset_shape(arrays, name.c_str(), &total, &comps, &cls, &size, &is_signed));
  PetscCheck(cls == Stored<T>::cls && size == sizeof(T) && (cls == H5T_FLOAT || is_signed), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
             "checkpoint '%s': array '%s' is not stored as %s", path_.c_str(), name.c_str(), kind_name(Stored<T>::kind));
  PetscInt c;
  PetscCall(array_shape_unguarded(name, nullptr, &c));
  detail::RowBlock b;
  b.total = total;
  if (rows >= 0) {
    // consecutive blocks in rank order: each starts where the ranks before end
    std::int64_t first = 0, all = 0;
    PetscCallMPI(MPI_Exscan(&rows, &first, 1, MPI_INT64_T, MPI_SUM, comm_));
    if (rank_ == 0) first = 0;
    PetscCallMPI(MPI_Allreduce(&rows, &all, 1, MPI_INT64_T, MPI_SUM, comm_));
    PetscCheck(all == static_cast<std::int64_t>(total), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
               "checkpoint '%s': array '%s' has %llu rows where the arrays it follows ask for %" PRId64 "; the file is damaged", path_.c_str(), name.c_str(),
               (unsigned long long)total, all);
    b.offset = static_cast<hsize_t>(first);
    b.count  = static_cast<hsize_t>(rows);
  } else if (same_layout()) {
    PetscCall(detail::dataset_shape(rank_rows, name.c_str(), &nw, &one, nullptr, nullptr, nullptr));
    PetscCheck(nw == static_cast<hsize_t>(writer_ranks_), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
               "checkpoint '%s': rank_rows/%s has %llu entries for %" PetscInt_FMT " ranks", path_.c_str(), name.c_str(), (unsigned long long)nw,
               writer_ranks_);
    std::vector<std::int64_t> rows(nw);
    PetscCall(detail::read_rows(rank_rows, name.c_str(), H5T_NATIVE_INT64, rows.data(), detail::RowBlock{nw, 0, nw}, 1, false));
    if (verified_) {
      std::int64_t stored = 0;
      PetscCall(stored_checksum(rank_rows, path_, "rank_rows", name, &stored));
      const std::uint64_t got = detail::row_checksum(rows.data(), rows.size(), 1, 0);
      PetscCheck(as_stored(got) == stored, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
                 "checkpoint '%s' is damaged: rank_rows/%s (the rows of each writer rank) fails its checksum; restart from an earlier checkpoint",
                 path_.c_str(), name.c_str());
    }
    std::int64_t sum = 0;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (static_cast<int>(r) == rank_) b.offset = static_cast<hsize_t>(sum);
      sum += rows[r];
    }
    PetscCheck(sum == static_cast<std::int64_t>(total), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
               "checkpoint '%s': rank_rows/%s sums to %" PRId64 ", not %llu rows", path_.c_str(), name.c_str(), sum, (unsigned long long)total);
    b.count = static_cast<hsize_t>(rows[rank_]);
  } else {
    const hsize_t base = total / size_, extra = total % size_, r = static_cast<hsize_t>(rank_);
    b.count  = base + (r < extra ? 1 : 0);
    b.offset = r * base + std::min(r, extra);
  }
  local->resize(b.count * comps);
  PetscCall(detail::read_rows(arrays, name.c_str(), Stored<T>::mem(), local->data(), b, comps, true));
  if (verified_) {
    std::int64_t  stored = 0;
    std::uint64_t got    = 0;
    PetscCall(stored_checksum(arrays, path_, "arrays", name, &stored));
    PetscCall(global_checksum(comm_, Stored<T>::kind, local->data(), b.count, comps, b.offset, &got));
    PetscCheck(as_stored(got) == stored, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
               "checkpoint '%s' is damaged: array '%s' (%llu rows) fails its checksum (stored %016" PRIx64 ", read %016" PRIx64
               "); restart from an earlier checkpoint",
               path_.c_str(), name.c_str(), (unsigned long long)total, static_cast<std::uint64_t>(stored), got);
  }
  if (components) *components = c;
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointReader::read_array(const std::string &name, std::vector<double> *local, PetscInt *components) const
{
  return guarded(path_, [&] { return read_typed(name, local, components); });
}
PetscErrorCode CheckpointReader::read_array(const std::string &name, std::vector<std::int64_t> *local, PetscInt *components) const
{
  return guarded(path_, [&] { return read_typed(name, local, components); });
}
PetscErrorCode CheckpointReader::read_array(const std::string &name, std::vector<std::int32_t> *local, PetscInt *components) const
{
  return guarded(path_, [&] { return read_typed(name, local, components); });
}
PetscErrorCode CheckpointReader::read_array_rows(const std::string &name, std::int64_t rows, std::vector<double> *local) const
{
  return guarded(path_, [&] { return read_typed(name, local, nullptr, rows); });
}
PetscErrorCode CheckpointReader::read_array_rows(const std::string &name, std::int64_t rows, std::vector<std::int64_t> *local) const
{
  return guarded(path_, [&] { return read_typed(name, local, nullptr, rows); });
}

namespace {

template <class T> PetscErrorCode read_attribute_in(std::int64_t file, const std::string &path, const std::string &name, T *v)
{
  PetscFunctionBeginUser;
  PetscCheck(file >= 0, PETSC_COMM_SELF, PETSC_ERR_ORDER, "CheckpointReader used before open()");
  H5Id g(H5Gopen2(static_cast<hid_t>(file), "attributes", H5P_DEFAULT));
  TUMBLER_H5CALL(g.get(), "checkpoint '%s': no /attributes group", path.c_str());
  PetscCheck(detail::has_attr(g, name.c_str()), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "checkpoint '%s' has no attribute '%s'", path.c_str(), name.c_str());
  PetscCall(detail::read_attr(g, name.c_str(), v));
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode CheckpointReader::read_attribute(const std::string &name, double *v) const
{
  return guarded(path_, [&] { return read_attribute_in(file_, path_, name, v); });
}
PetscErrorCode CheckpointReader::read_attribute(const std::string &name, std::int64_t *v) const
{
  return guarded(path_, [&] { return read_attribute_in(file_, path_, name, v); });
}
PetscErrorCode CheckpointReader::read_attribute(const std::string &name, std::string *v) const
{
  return guarded(path_, [&] { return read_attribute_in(file_, path_, name, v); });
}

} // namespace tumbler::io
