/// @file
/// @brief Importer for LAMMPS / LIGGGHTS text dumps (dump custom / dump atom style).
///
/// A frame is `ITEM: TIMESTEP`, `ITEM: NUMBER OF ATOMS`, `ITEM: BOX BOUNDS ...` (orthogonal
/// or triclinic), then `ITEM: ATOMS <columns>` and one line per atom; `ITEM: TIME` and
/// `ITEM: UNITS` are accepted. Columns come in any order; required: id, type, a position
/// triple (x y z, unwrapped xu yu zu, or scaled xs ys zs / xsu ysu zsu in an orthogonal box),
/// vx vy vz, and radius or diameter; optional omegax omegay omegaz (all three). Other
/// columns are ignored. Values are taken as SI (LIGGGHTS "units si"): m, m/s, rad/s.
/// Species: type t maps to type_to_species[t-1]; with an empty map, species = t - 1.
/// Every problem is a PETSC_ERR_USER_INPUT error "path:line: problem"; a missing file is
/// PETSC_ERR_FILE_OPEN. Serial: call on one rank (or on each rank that needs the data).
#pragma once
#include "tumbler/io/particle_table.hpp"

#include <cstdint>
#include <petscsys.h>
#include <string>
#include <vector>

namespace tumbler::io {

/// @brief The simulation box of a frame, as written by LAMMPS [m].
struct DumpBox {
  double      lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}; ///< bounds (xlo_bound .. for triclinic boxes)
  double      tilt[3]   = {0, 0, 0};                ///< xy, xz, yz (triclinic only)
  bool        triclinic = false;
  std::string boundary; ///< the flags after BOX BOUNDS, e.g. "pp pp ff"
};

/// @brief One dump frame: timestep, box and grains (in file order).
struct DumpFrame {
  std::int64_t  timestep = 0;
  double        time     = 0.0; ///< from ITEM: TIME when present [s]
  bool          has_time = false;
  DumpBox       box;
  ParticleTable particles;
};

/// @brief Number of frames in the dump at @p path (counts ITEM: TIMESTEP lines).
PetscErrorCode count_lammps_dump_frames(const std::string &path, PetscInt *n);

/// @brief Reads frame @p index of the dump: 0 is the first, -1 the last, -2 the one before.
/// Only the chosen frame is parsed; the others are skipped by their ITEM: TIMESTEP lines.
PetscErrorCode read_lammps_dump_frame(const std::string &path, PetscInt index, const std::vector<int> &type_to_species, DumpFrame *out);

/// @brief Reads every frame of the dump, in file order.
PetscErrorCode read_lammps_dump(const std::string &path, const std::vector<int> &type_to_species, std::vector<DumpFrame> *frames);

} // namespace tumbler::io
