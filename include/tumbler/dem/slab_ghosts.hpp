/// @file
/// @brief Ghost grains across the slab boundaries of an x-slab decomposition.
///
/// DMSwarm has no ghost exchange of its own. Ranks own slabs [x_lo, x_hi) along the drum's
/// x axis (balanced by grain count). At each neighbour rebuild every grain within
/// `cut` = 2 r_max + skin of a neighbouring slab is copied there (whole record); between
/// rebuilds only positions, velocities and spins of those same grains are refreshed, one
/// message each way per step. Pairs split over two ranks are computed on both (no reverse
/// communication of forces).
#pragma once
#include <cstdint>
#include <mpi.h>
#include <petscsys.h>
#include <vector>

namespace tumbler::dem {

struct GhostRecord {
  std::int64_t id;
  PetscInt     species;
  double       radius, mass, x[3], v[3], w[3];
};

class SlabGhosts {
public:
  /// Selects the local grains near the slab faces (x_lo + cut, x_hi - cut), sends their
  /// records to the neighbouring ranks and returns what the neighbours sent (left first).
  PetscErrorCode exchange(MPI_Comm comm, double x_lo, double x_hi, double cut, PetscInt n_local, const std::int64_t *id, const PetscInt *species,
                          const double *radius, const double *mass, const double *x, const double *v, const double *w, std::vector<GhostRecord> *recv);
  /// Refreshes x, v, w of the ghosts (stored from index n_local on, in the order returned by exchange).
  PetscErrorCode update(MPI_Comm comm, PetscInt n_local, double *x, double *v, double *w);
  PetscInt       ghost_count() const { return recv_n_[0] + recv_n_[1]; }

private:
  std::vector<PetscInt> send_[2]; ///< local indices sent left (0) and right (1)
  PetscInt              recv_n_[2] = {0, 0};
  std::vector<double>   sbuf_[2], rbuf_[2];
};

} // namespace tumbler::dem
