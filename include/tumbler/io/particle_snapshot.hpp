/// @file
/// @brief Parallel HDF5 particle snapshots with an XDMF index that ParaView opens as a series.
///
/// Each write() makes `dir/<basename>_%06d.h5` (numbered 0, 1, ... in write order) holding
/// /id (int64), /species (int32), /radius [m] (N), /position [m], /velocity [m/s] and
/// /omega [rad/s] (N x 3, float64), with attributes time [s], step, has_omega and
/// writer_ranks. Rows follow rank order (rank 0's grains first), each rank writing its block
/// collectively at its MPI_Exscan offset. The file is written under a hidden temporary name
/// and renamed by rank 0 once every rank has closed it, then `dir/<basename>.xdmf` (an XDMF 3
/// temporal collection with one Polyvertex grid per snapshot: Geometry XYZ from /position;
/// attributes species, radius, id, velocity and omega) is rewritten atomically. A killed run
/// therefore leaves complete snapshots and an index listing only complete snapshots.
#pragma once
#include "tumbler/io/particle_table.hpp"

#include <cstdint>
#include <petscsys.h>
#include <string>
#include <vector>

namespace tumbler::io {

class ParticleSnapshotWriter {
public:
  /// @brief Collective on @p comm: sets the folder (created if missing) and file stem.
  ///
  /// With @p resume (a restart at time @p resume_time [s]) the existing snapshots
  /// basename_000000.h5, ... whose time is <= resume_time stay in the index (the numbering
  /// continues after the last of them; later ones will be overwritten); otherwise the index
  /// starts empty and old files of the same names are overwritten as the run goes. The XDMF
  /// index is rewritten at once to list just the kept snapshots.
  PetscErrorCode open(MPI_Comm comm, const std::string &dir, const std::string &basename = "particles", bool resume = false, double resume_time = 0.0);

  /// @brief Collective: writes every rank's grains of @p local at @p time [s], step @p step.
  /// A table without has_omega writes zeros to /omega.
  PetscErrorCode write(double time, PetscInt step, const ParticleTable &local);

  /// Number of snapshots in the index (kept from a resumed run plus written).
  std::size_t count() const { return entries_.size(); }
  /// Path of the XDMF index.
  std::string xdmf_path() const;
  /// Path of snapshot number @p index.
  std::string snapshot_path(std::size_t index) const;
  /// File number and time of the k-th snapshot of the index (k < count()).
  std::size_t file_number(std::size_t k) const { return entries_[k].index; }
  double      time_of(std::size_t k) const { return entries_[k].time; }
  /// The XDMF Grid element of the k-th snapshot ("" for a snapshot without grains), for
  /// indices that list it beside other grids (a run's fluid).
  std::string grid_xml(std::size_t k) const;

private:
  struct Entry {
    std::size_t  index;
    double       time;
    std::int64_t step;
    std::int64_t n;
  };
  PetscErrorCode write_xdmf() const;
  PetscErrorCode scan_existing(double resume_time);
  std::string    snapshot_name(std::size_t index) const;

  MPI_Comm           comm_ = MPI_COMM_NULL;
  int                rank_ = 0, size_ = 1;
  std::string        dir_, base_;
  std::vector<Entry> entries_;
  std::size_t        next_ = 0;
};

/// @brief What the analysis tool needs to pick snapshots without reading them.
struct SnapshotInfo {
  std::string  path;
  double       time   = 0; ///< [s]
  PetscInt     step   = 0;
  std::int64_t grains = 0;
};

/// @brief Lists dir/<basename>_000000.h5, _000001.h5, ... up to the first missing number
/// (serial; reads only attributes and sizes). Errors if one of them is not a snapshot.
PetscErrorCode list_particle_snapshots(const std::string &dir, const std::string &basename, std::vector<SnapshotInfo> *out);

/// @brief Reads a snapshot written by ParticleSnapshotWriter on any number of ranks (serial).
/// @param time its time attribute [s] (may be null); @param step its step (may be null).
/// Errors: PETSC_ERR_FILE_OPEN for a missing file, PETSC_ERR_FILE_UNEXPECTED for a file that
/// is not such a snapshot (the message names the file and what is missing or inconsistent).
PetscErrorCode read_particle_snapshot(const std::string &path, ParticleTable *out, double *time, PetscInt *step = nullptr);

} // namespace tumbler::io
