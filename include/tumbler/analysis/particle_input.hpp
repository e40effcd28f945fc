/// @file
/// @brief Particle files for tumbler-analyze, kind told by content, read through tumbler::io.
///
/// HDF5 (file signature) -> a tumbler particle snapshot; text starting with "ITEM:" -> a
/// LAMMPS/LIGGGHTS dump (every frame is one snapshot); other text -> the particle CSV.
#pragma once
#include "tumbler/io/particle_table.hpp"

#include <petscsys.h>
#include <string>
#include <vector>

namespace tumbler::analysis {

enum class FileKind { hdf5, lammps_dump, csv };
const char *kind_name(FileKind k);

/// Looks at the first bytes of @p path. Errors if it cannot be opened or is empty.
PetscErrorCode detect_kind(const std::string &path, FileKind *kind);

/// @brief One snapshot: a file, and the frame within it (dumps hold several).
struct SnapshotRef {
  std::string path;
  FileKind    kind  = FileKind::csv;
  PetscInt    frame = 0;
};

/// Expands files into snapshots in the order given (dump frames in file order). Serial.
PetscErrorCode list_snapshots(const std::vector<std::string> &files, std::vector<SnapshotRef> *out);

/// @brief A snapshot's grains, its time [s] (NaN when the format has none; a dump gives
/// ITEM: TIME or else its timestep in `step`) and the file line of each row when known.
struct Snapshot {
  io::ParticleTable particles;
  double            time = 0.0;
  long long         step = -1;
  std::vector<long> lines;
};

/// Reads @p ref; dump types map to species by @p type_to_species (empty: type - 1). Serial.
PetscErrorCode read_snapshot(const SnapshotRef &ref, const std::vector<int> &type_to_species, Snapshot *out);

} // namespace tumbler::analysis
