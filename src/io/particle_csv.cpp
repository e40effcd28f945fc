#include "tumbler/io/particle_csv.hpp"
#include "table_check.hpp"
#include "text_fields.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/io/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <unordered_map>

namespace tumbler::io {

namespace {

// Column slots in the order of the exported header.
enum Col { ID, SPECIES, RADIUS, X, Y, Z, VX, VY, VZ, WX, WY, WZ, NCOL };
const char *const col_names[NCOL] = {"id", "species", "radius", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"};

PetscErrorCode parse_header(const std::string &path, int lineno, const std::vector<std::string> &fields, int where[NCOL], bool *has_omega)
{
  PetscFunctionBeginUser;
  std::fill(where, where + NCOL, -1);
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const std::string name = detail::lower(fields[k]);
    for (int c = 0; c < NCOL; ++c)
      if (name == col_names[c]) {
        TUMBLER_CHECK_INPUT(where[c] < 0, "%s:%d: column '%s' appears twice in the header", path.c_str(), lineno, col_names[c]);
        where[c] = static_cast<int>(k);
      }
  }
  for (int c = ID; c <= VZ; ++c)
    TUMBLER_CHECK_INPUT(where[c] >= 0, "%s:%d: missing column '%s' in the header (required: id,species,radius,x,y,z,vx,vy,vz; optional: wx,wy,wz)",
                        path.c_str(), lineno, col_names[c]);
  const int n_omega = (where[WX] >= 0) + (where[WY] >= 0) + (where[WZ] >= 0);
  TUMBLER_CHECK_INPUT(n_omega == 0 || n_omega == 3, "%s:%d: angular velocity needs all of wx,wy,wz or none (found %d of them)", path.c_str(), lineno, n_omega);
  *has_omega = n_omega == 3;
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode read_particle_csv(const std::string &path, ParticleTable *out, int n_species)
{
  PetscFunctionBeginUser;
  std::ifstream in(path);
  PetscCheck(in, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot open the particle file '%s': %s", path.c_str(), std::strerror(errno));
  *out = ParticleTable();
  std::string                           line;
  std::vector<std::string>              fields;
  int                                   where[NCOL];
  bool                                  has_omega = false;
  std::size_t                           ncols     = 0; // 0 until the header is read
  int                                   lineno    = 0;
  std::unordered_map<std::int64_t, int> first_line;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t = detail::trim(line);
    if (t.empty() || t[0] == '#') continue;
    detail::split(t, ',', &fields);
    if (!ncols) {
      PetscCall(parse_header(path, lineno, fields, where, &has_omega));
      ncols = fields.size();
      continue;
    }
    TUMBLER_CHECK_INPUT(fields.size() == ncols, "%s:%d: %zu fields, but the header has %zu columns", path.c_str(), lineno, fields.size(), ncols);
    double val[NCOL] = {0};
    for (int c = RADIUS; c < NCOL; ++c) {
      if (where[c] < 0) continue;
      const std::string &f = fields[where[c]];
      TUMBLER_CHECK_INPUT(detail::parse_double(f, &val[c]), "%s:%d: column '%s': cannot read '%s' as a number", path.c_str(), lineno, col_names[c], f.c_str());
      TUMBLER_CHECK_INPUT(std::isfinite(val[c]), "%s:%d: column '%s': '%s' is not a finite number", path.c_str(), lineno, col_names[c], f.c_str());
    }
    std::int64_t id = 0, species = 0;
    TUMBLER_CHECK_INPUT(detail::parse_int64(fields[where[ID]], &id), "%s:%d: column 'id': cannot read '%s' as an integer", path.c_str(), lineno,
                        fields[where[ID]].c_str());
    TUMBLER_CHECK_INPUT(detail::parse_int64(fields[where[SPECIES]], &species), "%s:%d: column 'species': cannot read '%s' as an integer", path.c_str(), lineno,
                        fields[where[SPECIES]].c_str());
    TUMBLER_CHECK_INPUT(species >= 0 && species <= INT_MAX, "%s:%d: species = %" PRId64 " must be >= 0 (species are 0-based)", path.c_str(), lineno, species);
    TUMBLER_CHECK_INPUT(n_species < 0 || species < n_species,
                        "%s:%d: species = %" PRId64 " is out of range: this run defines %d species (0 to %d, -species_density)", path.c_str(), lineno, species,
                        n_species, n_species - 1);
    TUMBLER_CHECK_INPUT(val[RADIUS] > 0, "%s:%d: radius = %s m must be > 0", path.c_str(), lineno, fields[where[RADIUS]].c_str());
    const auto seen = first_line.emplace(id, lineno);
    TUMBLER_CHECK_INPUT(seen.second, "%s:%d: duplicate id %" PRId64 " (first on line %d)", path.c_str(), lineno, id, seen.first->second);
    out->id.push_back(id);
    out->species.push_back(static_cast<int>(species));
    out->radius.push_back(val[RADIUS]);
    out->x.insert(out->x.end(), {val[X], val[Y], val[Z]});
    out->v.insert(out->v.end(), {val[VX], val[VY], val[VZ]});
    out->w.insert(out->w.end(), {val[WX], val[WY], val[WZ]});
  }
  TUMBLER_CHECK_INPUT(ncols > 0, "%s: no header row (the file is empty or only comments; expected a line such as 'id,species,radius,x,y,z,vx,vy,vz')",
                      path.c_str());
  out->has_omega = has_omega;
  PetscFunctionReturn(0);
}

namespace {

// Rank 0's part of write_particle_csv: the gathered table, sorted and written.
PetscErrorCode write_sorted(const std::string &path, const ParticleTable &all, bool has_omega)
{
  PetscFunctionBeginUser;
  const std::size_t        n = all.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all.id[a] < all.id[b]; });
  for (std::size_t k = 1; k < n; ++k)
    PetscCheck(all.id[order[k]] != all.id[order[k - 1]], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "writing '%s': id %" PRId64 " is held twice (by two grains)",
               path.c_str(), all.id[order[k]]);
  AtomicFile f;
  PetscCall(f.open(path));
  std::string buf = has_omega ? "id,species,radius,x,y,z,vx,vy,vz,wx,wy,wz\n" : "id,species,radius,x,y,z,vx,vy,vz\n";
  char        num[32];
  auto        put = [&](double v) {
    std::snprintf(num, sizeof num, ",%.17g", v);
    buf += num;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    std::snprintf(num, sizeof num, "%" PRId64 ",%d", all.id[i], all.species[i]);
    buf += num;
    put(all.radius[i]);
    for (int d = 0; d < 3; ++d) put(all.x[3 * i + d]);
    for (int d = 0; d < 3; ++d) put(all.v[3 * i + d]);
    if (has_omega)
      for (int d = 0; d < 3; ++d) put(all.w[3 * i + d]);
    buf += '\n';
    if (buf.size() > (1u << 20) || k + 1 == n) {
      PetscCheck(std::fwrite(buf.data(), 1, buf.size(), f.file()) == buf.size(), PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot write '%s': %s", path.c_str(),
                 std::strerror(errno));
      buf.clear();
    }
  }
  if (!buf.empty())
    PetscCheck(std::fwrite(buf.data(), 1, buf.size(), f.file()) == buf.size(), PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot write '%s': %s", path.c_str(),
               std::strerror(errno));
  PetscCall(f.commit());
  PetscFunctionReturn(0);
}

template <class T> MPI_Datatype mpi_type();
template <> MPI_Datatype        mpi_type<double>() { return MPI_DOUBLE; }
template <> MPI_Datatype        mpi_type<int>() { return MPI_INT; }
template <> MPI_Datatype        mpi_type<std::int64_t>() { return MPI_INT64_T; }

// Gathers per_row entries per row of every rank onto rank 0 (rows[] known on rank 0).
template <class T> PetscErrorCode gather_rows(MPI_Comm comm, const T *local, int local_rows, int per_row, const std::vector<int> &rows, std::vector<T> *all)
{
  PetscFunctionBeginUser;
  int rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::vector<int> counts, displs;
  if (rank == 0) {
    int off = 0;
    for (int r : rows) {
      counts.push_back(r * per_row);
      displs.push_back(off);
      off += r * per_row;
    }
    all->resize(off);
  }
  PetscCallMPI(
      MPI_Gatherv(local, local_rows * per_row, mpi_type<T>(), rank == 0 ? all->data() : nullptr, counts.data(), displs.data(), mpi_type<T>(), 0, comm));
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode write_particle_csv(MPI_Comm comm, const std::string &path, const ParticleTable &local)
{
  PetscFunctionBeginUser;
  PetscCall(detail::check_table(comm, local, path));
  int rank, size;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  int has_omega = local.has_omega ? 1 : 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &has_omega, 1, MPI_INT, MPI_LOR, comm));
  // A rank without omega contributes zeros so that the columns line up.
  const int           n = static_cast<int>(local.size());
  std::vector<double> zeros;
  const double       *w = local.w.data();
  if (has_omega && !local.has_omega) {
    zeros.assign(3 * local.size(), 0.0);
    w = zeros.data();
  }
  std::vector<int> rows(rank == 0 ? size : 0);
  PetscCallMPI(MPI_Gather(&n, 1, MPI_INT, rows.data(), 1, MPI_INT, 0, comm));
  ParticleTable all;
  PetscCall(gather_rows(comm, local.id.data(), n, 1, rows, &all.id));
  PetscCall(gather_rows(comm, local.species.data(), n, 1, rows, &all.species));
  PetscCall(gather_rows(comm, local.radius.data(), n, 1, rows, &all.radius));
  PetscCall(gather_rows(comm, local.x.data(), n, 3, rows, &all.x));
  PetscCall(gather_rows(comm, local.v.data(), n, 3, rows, &all.v));
  if (has_omega) PetscCall(gather_rows(comm, w, n, 3, rows, &all.w));
  // Rank 0 alone writes; its verdict is shared so that every rank returns the same code.
  PetscErrorCode status = 0;
  if (rank == 0) status = write_sorted(path, all, has_omega != 0);
  PetscCallMPI(MPI_Bcast(&status, 1, MPI_INT, 0, comm));
  PetscCheck(status == 0, comm, status, "writing the particle file '%s' failed on rank 0", path.c_str());
  PetscFunctionReturn(0);
}

} // namespace tumbler::io
