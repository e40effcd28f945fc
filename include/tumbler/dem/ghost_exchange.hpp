/// @file
/// @brief Ghost grains: copies of the grains of other ranks within the ghost cut of a box.
///
/// DMSwarm has no ghost exchange of its own. At each neighbour rebuild every local grain
/// closer than `cut` = 2 r_max + skin to the box of another rank (Decomposition) is copied
/// there (whole record); between rebuilds only positions, velocities and spins of those same
/// grains are refreshed, one message each way per neighbour and step. A pair within the cut
/// always finds its other grain: a grain j of rank q within cut of grain i of rank p is within
/// cut of p's box, which holds i. The neighbours are the ranks whose boxes come within the cut
/// of this one (two for slabs wider than the cut; up to about 26 for bisection boxes), ghosts are
/// appended in ascending rank order. Pairs split over two ranks are computed on both (no
/// reverse communication of forces).
#pragma once
#include "tumbler/dem/decomposition.hpp"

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

class GhostExchange {
public:
  /// Selects the local grains within @p cut of each neighbouring box, sends their records
  /// there and returns what the neighbours sent (ascending source rank).
  PetscErrorCode exchange(MPI_Comm comm, const Decomposition &dec, double cut, PetscInt n_local, const std::int64_t *id, const PetscInt *species,
                          const double *radius, const double *mass, const double *x, const double *v, const double *w, std::vector<GhostRecord> *recv);
  /// Refreshes x, v, w of the ghosts (stored from index n_local on, in the order returned by exchange).
  PetscErrorCode update(MPI_Comm comm, PetscInt n_local, double *x, double *v, double *w);
  PetscInt       ghost_count() const;
  /// Ranks exchanged with since the last exchange().
  const std::vector<int> &neighbours() const { return nbr_; }

private:
  std::vector<int>                   nbr_;
  std::vector<std::vector<PetscInt>> send_; ///< per neighbour: local indices sent
  std::vector<PetscInt>              recv_n_;
  std::vector<std::vector<double>>   sbuf_, rbuf_;
};

} // namespace tumbler::dem
