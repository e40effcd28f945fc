#include "tumbler/io/particle_snapshot.hpp"
#include "hdf5_util.hpp"
#include "table_check.hpp"
#include "tumbler/io/atomic_file.hpp"
#include "tumbler/io/number_format.hpp"

#include <cinttypes>
#include <cstdio>
#include <sys/stat.h>

namespace tumbler::io {

using detail::H5Id;

namespace {

std::string xml_escape(const std::string &s)
{
  std::string e;
  for (char c : s) {
    switch (c) {
    case '&': e += "&amp;"; break;
    case '<': e += "&lt;"; break;
    case '>': e += "&gt;"; break;
    case '"': e += "&quot;"; break;
    default: e += c;
    }
  }
  return e;
}

bool file_exists(const std::string &p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

// One DataItem pointing into a snapshot file.
void data_item(std::string *x, const std::string &file, const char *dataset, std::int64_t n, int comps, const char *type, int precision)
{
  char buf[160];
  if (comps == 1) std::snprintf(buf, sizeof buf, "%" PRId64, n);
  else std::snprintf(buf, sizeof buf, "%" PRId64 " %d", n, comps);
  *x += "          <DataItem Dimensions=\"" + std::string(buf) + "\" NumberType=\"" + type + "\" Precision=\"" + std::to_string(precision) +
        "\" Format=\"HDF\">" + xml_escape(file) + ":/" + dataset + "</DataItem>\n";
}

} // namespace

std::string ParticleSnapshotWriter::snapshot_name(std::size_t index) const
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%06zu.h5", index);
  return base_ + buf;
}

std::string ParticleSnapshotWriter::snapshot_path(std::size_t index) const { return dir_ + "/" + snapshot_name(index); }
std::string ParticleSnapshotWriter::xdmf_path() const { return dir_ + "/" + base_ + ".xdmf"; }

std::string ParticleSnapshotWriter::grid_xml(std::size_t k) const
{
  const Entry &e = entries_[k];
  std::string  x;
  // Readers stumble on empty HDF5 datasets: a snapshot without grains stays out of the index.
  if (e.n == 0) return x;
  const std::string file = snapshot_name(e.index);
  const std::string n    = std::to_string(e.n);
  x += "      <Grid Name=\"" + xml_escape(file.substr(0, file.size() - 3)) + "\" GridType=\"Uniform\">\n";
  x += "        <Time Value=\"" + format_double(e.time) + "\"/>\n";
  x += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\" NodesPerElement=\"1\"/>\n";
  x += "        <Geometry GeometryType=\"XYZ\">\n";
  data_item(&x, file, "position", e.n, 3, "Float", 8);
  x += "        </Geometry>\n";
  struct {
    const char *name, *kind, *type;
    int         comps, precision;
  } const attrs[] = {{"species", "Scalar", "Int", 1, 4},
                     {"radius", "Scalar", "Float", 1, 8},
                     {"id", "Scalar", "Int", 1, 8},
                     {"velocity", "Vector", "Float", 3, 8},
                     {"omega", "Vector", "Float", 3, 8}};
  for (const auto &a : attrs) {
    x += "        <Attribute Name=\"" + std::string(a.name) + "\" AttributeType=\"" + a.kind + "\" Center=\"Node\">\n";
    data_item(&x, file, a.name, e.n, a.comps, a.type, a.precision);
    x += "        </Attribute>\n";
  }
  x += "      </Grid>\n";
  return x;
}

PetscErrorCode ParticleSnapshotWriter::write_xdmf() const
{
  PetscFunctionBeginUser;
  std::string x = "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  x += "    <Grid Name=\"" + xml_escape(base_) + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < entries_.size(); ++k) x += grid_xml(k);
  x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  PetscCall(write_text_atomically(xdmf_path(), x));
  PetscFunctionReturn(0);
}

namespace {

std::string numbered(const std::string &dir, const std::string &base, std::size_t index)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%06zu.h5", index);
  return (dir.empty() ? std::string(".") : dir) + "/" + base + buf;
}

PetscErrorCode snapshot_info(const std::string &p, SnapshotInfo *info)
{
  PetscFunctionBeginUser;
  H5Id file;
  PetscCall(detail::open_file(p, PETSC_COMM_SELF, false, &file));
  for (const char *a : {"time", "step"})
    PetscCheck(detail::has_attr(file, a), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "'%s' is not a particle snapshot: no attribute '%s'", p.c_str(), a);
  PetscCheck(detail::has_link(file, "id"), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "'%s' is not a particle snapshot: no dataset /id", p.c_str());
  std::int64_t step = 0;
  hsize_t      rows, comps;
  info->path = p;
  PetscCall(detail::read_attr(file, "time", &info->time));
  PetscCall(detail::read_attr(file, "step", &step));
  PetscCall(detail::dataset_shape(file, "id", &rows, &comps, nullptr, nullptr, nullptr));
  info->step   = static_cast<PetscInt>(step);
  info->grains = static_cast<std::int64_t>(rows);
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode list_particle_snapshots(const std::string &dir, const std::string &basename, std::vector<SnapshotInfo> *out)
{
  PetscFunctionBeginUser;
  out->clear();
  for (std::size_t k = 0;; ++k) {
    const std::string p = numbered(dir, basename, k);
    if (!file_exists(p)) break;
    SnapshotInfo info;
    PetscCall(snapshot_info(p, &info));
    out->push_back(info);
  }
  PetscFunctionReturn(0);
}

// Rank 0: the leading run of existing snapshots with time <= resume_time.
PetscErrorCode ParticleSnapshotWriter::scan_existing(double resume_time)
{
  PetscFunctionBeginUser;
  entries_.clear();
  std::vector<SnapshotInfo> found;
  PetscCall(list_particle_snapshots(dir_, base_, &found));
  for (std::size_t k = 0; k < found.size(); ++k) {
    if (!(found[k].time <= resume_time)) break; // written after the checkpoint: will be overwritten
    entries_.push_back({k, found[k].time, static_cast<std::int64_t>(found[k].step), found[k].grains});
  }
  PetscFunctionReturn(0);
}

PetscErrorCode ParticleSnapshotWriter::open(MPI_Comm comm, const std::string &dir, const std::string &basename, bool resume, double resume_time)
{
  PetscFunctionBeginUser;
  PetscCheck(!basename.empty() && basename.find('/') == std::string::npos, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "invalid snapshot basename '%s'",
             basename.c_str());
  comm_ = comm;
  dir_  = dir.empty() ? "." : dir;
  base_ = basename;
  entries_.clear();
  PetscCallMPI(MPI_Comm_rank(comm, &rank_));
  PetscCallMPI(MPI_Comm_size(comm, &size_));
  PetscErrorCode status = 0;
  if (rank_ == 0) {
    status = ensure_directory(dir_);
    if (!status && resume) status = scan_existing(resume_time);
    // Rewritten now, so that an index left by an earlier run never lists stale snapshots.
    if (!status) status = write_xdmf();
  }
  PetscCallMPI(MPI_Bcast(&status, 1, MPI_INT, 0, comm));
  PetscCheck(status == 0, comm, status, "opening the snapshot series '%s/%s' failed on rank 0", dir_.c_str(), base_.c_str());
  // Every rank keeps the index, so that any of them could take over rank 0's part.
  unsigned long n = entries_.size();
  PetscCallMPI(MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, 0, comm));
  entries_.resize(n);
  if (n) PetscCallMPI(MPI_Bcast(entries_.data(), static_cast<int>(n * sizeof(Entry)), MPI_BYTE, 0, comm));
  next_ = n;
  PetscFunctionReturn(0);
}

PetscErrorCode ParticleSnapshotWriter::write(double time, PetscInt step, const ParticleTable &local)
{
  PetscFunctionBeginUser;
  PetscCheck(comm_ != MPI_COMM_NULL, PETSC_COMM_SELF, PETSC_ERR_ORDER, "ParticleSnapshotWriter::write() before open()");
  const std::string path = snapshot_path(next_), tmp = temporary_name(path);
  PetscCall(detail::check_table(comm_, local, path));
  detail::RowBlock b;
  PetscCall(detail::row_block(comm_, local.size(), &b));
  std::vector<double> zeros;
  const double       *w = local.w.data();
  if (!local.has_omega) {
    zeros.assign(3 * local.size(), 0.0);
    w = zeros.data();
  }
  // id, species, radius, position, velocity, omega
  PetscCall(check_room(comm_, path, (std::uint64_t)local.size() * (8 + 4 + 8 + 3 * 8 * 3)));
  int has_omega = local.has_omega;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &has_omega, 1, MPI_INT, MPI_LOR, comm_));
  {
    H5Id fapl;
    PetscCall(detail::file_access(comm_, true, &fapl));
    H5Id file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl));
    TUMBLER_H5CALL(file.get(), "cannot create the snapshot '%s'", tmp.c_str());
    PetscCall(detail::write_rows(file, "id", H5T_STD_I64LE, H5T_NATIVE_INT64, local.id.data(), b, 1, true));
    PetscCall(detail::write_rows(file, "species", H5T_STD_I32LE, H5T_NATIVE_INT, local.species.data(), b, 1, true));
    PetscCall(detail::write_rows(file, "radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, local.radius.data(), b, 1, true));
    PetscCall(detail::write_rows(file, "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, local.x.data(), b, 3, true));
    PetscCall(detail::write_rows(file, "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, local.v.data(), b, 3, true));
    PetscCall(detail::write_rows(file, "omega", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, w, b, 3, true));
    PetscCall(detail::write_attr(file, "time", time));
    PetscCall(detail::write_attr(file, "step", static_cast<std::int64_t>(step)));
    PetscCall(detail::write_attr(file, "has_omega", static_cast<std::int64_t>(has_omega)));
    PetscCall(detail::write_attr(file, "writer_ranks", static_cast<std::int64_t>(size_)));
    TUMBLER_H5CALL(file.reset(), "cannot close the snapshot '%s'", tmp.c_str());
  }
  // Renamed only once every rank's part is in the file.
  PetscCallMPI(MPI_Barrier(comm_));
  entries_.push_back({next_, time, static_cast<std::int64_t>(step), static_cast<std::int64_t>(b.total)});
  ++next_;
  PetscErrorCode status = 0;
  if (rank_ == 0) {
    status = finish_temporary(tmp, path);
    if (!status) status = write_xdmf();
  }
  PetscCallMPI(MPI_Bcast(&status, 1, MPI_INT, 0, comm_));
  PetscCheck(status == 0, comm_, status, "finishing the snapshot '%s' failed on rank 0", path.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode read_particle_snapshot(const std::string &path, ParticleTable *out, double *time, PetscInt *step)
{
  PetscFunctionBeginUser;
  H5Id file;
  PetscCall(detail::open_file(path, PETSC_COMM_SELF, false, &file));
  const char *names[6] = {"id", "species", "radius", "position", "velocity", "omega"};
  const int   comps[6] = {1, 1, 1, 3, 3, 3};
  hsize_t     n        = 0;
  for (int k = 0; k < 6; ++k) {
    PetscCheck(detail::has_link(file, names[k]), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "'%s' is not a particle snapshot: no dataset /%s", path.c_str(),
               names[k]);
    hsize_t rows, c;
    PetscCall(detail::dataset_shape(file, names[k], &rows, &c, nullptr, nullptr, nullptr));
    if (k == 0) n = rows;
    PetscCheck(rows == n && c == static_cast<hsize_t>(comps[k]), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
               "'%s': dataset /%s is %llu x %llu, expected %llu x %d", path.c_str(), names[k], (unsigned long long)rows, (unsigned long long)c,
               (unsigned long long)n, comps[k]);
  }
  *out = ParticleTable();
  out->resize(n);
  const detail::RowBlock b{n, 0, n};
  PetscCall(detail::read_rows(file, "id", H5T_NATIVE_INT64, out->id.data(), b, 1, false));
  PetscCall(detail::read_rows(file, "species", H5T_NATIVE_INT, out->species.data(), b, 1, false));
  PetscCall(detail::read_rows(file, "radius", H5T_NATIVE_DOUBLE, out->radius.data(), b, 1, false));
  PetscCall(detail::read_rows(file, "position", H5T_NATIVE_DOUBLE, out->x.data(), b, 3, false));
  PetscCall(detail::read_rows(file, "velocity", H5T_NATIVE_DOUBLE, out->v.data(), b, 3, false));
  PetscCall(detail::read_rows(file, "omega", H5T_NATIVE_DOUBLE, out->w.data(), b, 3, false));
  std::int64_t has_omega = 1, s = 0;
  if (detail::has_attr(file, "has_omega")) PetscCall(detail::read_attr(file, "has_omega", &has_omega));
  out->has_omega = has_omega != 0;
  double t       = 0;
  for (const char *a : {"time", "step"})
    PetscCheck(detail::has_attr(file, a), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "'%s' is not a particle snapshot: no attribute '%s'", path.c_str(), a);
  PetscCall(detail::read_attr(file, "time", &t));
  PetscCall(detail::read_attr(file, "step", &s));
  if (time) *time = t;
  if (step) *step = static_cast<PetscInt>(s);
  PetscFunctionReturn(0);
}

} // namespace tumbler::io
