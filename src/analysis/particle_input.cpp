#include "tumbler/analysis/particle_input.hpp"
#include "tumbler/analysis/particle_checks.hpp"
#include "tumbler/io/lammps_dump.hpp"
#include "tumbler/io/particle_csv.hpp"
#include "tumbler/io/particle_snapshot.hpp"

#include <cctype>
#include <cstring>
#include <fstream>
#include <limits>

namespace tumbler::analysis {

const char *kind_name(FileKind k)
{
  switch (k) {
  case FileKind::hdf5: return "hdf5";
  case FileKind::lammps_dump: return "lammps_dump";
  default: return "csv";
  }
}

PetscErrorCode detect_kind(const std::string &path, FileKind *kind)
{
  PetscFunctionBeginUser;
  std::ifstream f(path, std::ios::binary);
  PetscCheck(f.good(), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot open", path.c_str());
  char buf[64] = {0};
  f.read(buf, sizeof buf);
  const std::streamsize n = f.gcount();
  PetscCheck(n > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: empty file", path.c_str());
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (n >= 8 && std::memcmp(buf, sig, 8) == 0) {
    *kind = FileKind::hdf5;
    PetscFunctionReturn(0);
  }
  std::streamsize a = 0;
  while (a < n && std::isspace((unsigned char)buf[a])) ++a;
  PetscCheck(!(n - a >= 1 && buf[a] == '<'), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "%s: an XML file (an XDMF index?); give the HDF5 snapshots it lists instead, e.g. DIR/particles_*.h5", path.c_str());
  *kind = (n - a >= 5 && std::strncmp(buf + a, "ITEM:", 5) == 0) ? FileKind::lammps_dump : FileKind::csv;
  PetscFunctionReturn(0);
}

PetscErrorCode list_snapshots(const std::vector<std::string> &files, std::vector<SnapshotRef> *out)
{
  PetscFunctionBeginUser;
  out->clear();
  for (const std::string &p : files) {
    SnapshotRef r;
    r.path = p;
    PetscCall(detect_kind(p, &r.kind));
    if (r.kind == FileKind::lammps_dump) {
      PetscInt nf = 0;
      PetscCall(io::count_lammps_dump_frames(p, &nf));
      PetscCheck(nf > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: a LAMMPS dump without ITEM: TIMESTEP frames", p.c_str());
      for (PetscInt k = 0; k < nf; ++k) {
        r.frame = k;
        out->push_back(r);
      }
    } else out->push_back(r);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode read_snapshot(const SnapshotRef &ref, const std::vector<int> &type_to_species, Snapshot *out)
{
  PetscFunctionBeginUser;
  out->lines.clear();
  out->time = std::numeric_limits<double>::quiet_NaN();
  out->step = -1;
  switch (ref.kind) {
  case FileKind::csv:
    PetscCall(io::read_particle_csv(ref.path, &out->particles));
    PetscCall(csv_data_lines(ref.path, &out->lines));
    if (out->lines.size() != out->particles.size()) out->lines.clear(); // do not mislabel
    break;
  case FileKind::lammps_dump: {
    io::DumpFrame fr;
    PetscCall(io::read_lammps_dump_frame(ref.path, ref.frame, type_to_species, &fr));
    out->particles = std::move(fr.particles);
    out->step      = fr.timestep;
    PetscCall(dump_data_lines(ref.path, ref.frame, out->particles.size(), &out->lines));
    if (fr.has_time) out->time = fr.time;
  } break;
  case FileKind::hdf5: {
    PetscInt step = -1;
    PetscCall(io::read_particle_snapshot(ref.path, &out->particles, &out->time, &step));
    out->step = step;
  } break;
  }
  PetscFunctionReturn(0);
}

} // namespace tumbler::analysis
