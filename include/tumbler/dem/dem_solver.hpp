/// @file
/// @brief The DEM: grains in a DMSwarm, Hertz-Mindlin contacts, drum walls, velocity Verlet.
///
/// One call to step() advances every grain by dt (velocity Verlet: half kick, drift,
/// forces at the new positions with the half-step velocities, half kick; second order,
/// tested). The neighbour list is rebuilt only when some grain has moved more than half
/// the skin; each rebuild rebalances the ranks' boxes when their work drifts apart
/// (Decomposition), migrates grains to the owners of their boxes (DMSwarmMigrate, basic type
/// on the rank field), every few rebuilds sorts them by cell and id (memory
/// locality), refreshes the ghosts and carries the
/// contact history over. The fluid coupling adds its force through a GrainForce after the contacts.
#pragma once
#include "tumbler/config/drum.hpp"
#include "tumbler/config/log_phase.hpp"
#include "tumbler/dem/contact_block.hpp"
#include "tumbler/dem/contact_history.hpp"
#include "tumbler/dem/contact_kernel.hpp"
#include "tumbler/dem/contact_table.hpp"
#include "tumbler/dem/decomposition.hpp"
#include "tumbler/dem/dem_inspection.hpp"
#include "tumbler/dem/dem_params.hpp"
#include "tumbler/dem/ghost_exchange.hpp"
#include "tumbler/dem/grain_force.hpp"
#include "tumbler/dem/neighbor_list.hpp"
#include "tumbler/dem/swarm_fields.hpp"
#include "tumbler/io/checkpoint.hpp"
#include "tumbler/io/particle_table.hpp"

#include <petscdmda.h>
#include <petscdmswarm.h>

#include <string>
#include <utility>
#include <vector>

namespace tumbler::dem {

/// One -log_view stage and event per DEM phase.
struct DemLog {
  LogPhase neighbor, contacts, migrate, ghosts, integrate;
};

class DemSolver {
public:
  /// Creates the swarm (empty) and its cell DMDA, checks the physics of the parameters.
  PetscErrorCode setup(MPI_Comm comm, const DemParams &p, const DrumGeometry &drum);
  PetscErrorCode destroy();

  /// Adds grains (rows of @p t on the calling rank; they reach their owner at the next rebuild).
  /// Masses are derived from the species density and each grain's radius.
  PetscErrorCode add(const io::ParticleTable &t);
  /// Random, non-overlapping placement of every species' count inside the drum (rank 0, seeded).
  PetscErrorCode insert_random(unsigned long long seed);

  /// Forces at the current state (call once before the first step, after add/restore).
  PetscErrorCode initialize();
  /// One DEM step of dt with the drum turning at @p omega [rad/s].
  PetscErrorCode step(double omega);
  /// Marks the neighbour list stale so that the next step rebuilds it (checkpoints do this
  /// so that a restarted run follows the same path bit for bit).
  void request_rebuild() { force_rebuild_ = true; }
  /// A force added to every local grain after the contacts of each step (nullptr: none).
  /// The solver does not own it.
  void set_grain_force(GrainForce *f) { grain_force_ = f; }
  /// Moves the pair contact history into the store that carries it across a rebuild (before a checkpoint).
  PetscErrorCode pack_history();

  /// Local grains as a table (ghosts excluded).
  PetscErrorCode local_table(io::ParticleTable *t) const;
  /// Global sums over the grains: translational + rotational kinetic energy [J].
  PetscErrorCode kinetic_energy(double *ke) const;
  /// Largest overlap over the contacts divided by the smaller diameter, and the grain where.
  PetscErrorCode max_overlap(double *ratio, std::int64_t *where) const;
  /// The start-up step check for a given start state (after initialize()): the step check
  /// assumes no contact is deeper than an impact at its impact speed makes it; a bed settled
  /// with softer contacts (a file from another code or another modulus) can hold deeper ones,
  /// and releases them at once (bench/stability). For each pair type the deepest initial
  /// overlap gives the impact speed that reaches it; where that exceeds the check's impact
  /// speed, the Hertz collision time at it must still hold -dem_min_steps_per_collision steps,
  /// or the run is refused naming @p source, the pair, the overlap and the step it needs.
  PetscErrorCode check_start_overlaps(const std::string &source) const;
  /// Checks that every local grain is finite and inside the drum (its caps moved out by one
  /// radius), or with @p reach > 1 inside the drum scaled by reach about its axis and mid-plane
  /// (the rebuild's check that binning is safe); on failure names the grain, its position and the step.
  PetscErrorCode check_state(PetscInt64 step, double reach = 1.0) const;

  DM                swarm() const { return sw_; }
  PetscInt          local_count() const { return n_local_; }
  PetscInt64        global_count() const;
  const PairList   &pairs() const { return pairs_; }
  const DemDerived &derived() const { return derived_; }
  const DemParams  &params() const { return p_; }
  PetscInt64        rebuilds() const { return rebuilds_; }
  /// The ranks' boxes (restored from a checkpoint to continue exactly).
  const Decomposition &decomposition() const { return decomp_; }
  /// Ghosts held by this rank since the last rebuild, and the ranks they came from.
  PetscInt                ghost_count() const { return ghosts_.ghost_count(); }
  const std::vector<int> &ghost_neighbours() const { return ghosts_.neighbours(); }
  /// Adds the whole state (every swarm field of the local grains, history packed, the
  /// decomposition) to a checkpoint and marks the list stale, so that the run that continues and
  /// the run restarted from the file take the same path.
  PetscErrorCode write_state(io::CheckpointWriter *w);
  /// Restores what write_state wrote (on the same rank count: exactly). Call instead of
  /// add() + initialize(): forces and history come from the file.
  PetscErrorCode read_state(const io::CheckpointReader &r);
  DemLog         log{};

private:
  /// Mono: the contact constants per species pair from the table (see check_mono_sized).
  template <class Rolling, bool Mono> void forces(SwarmView &s, double omega);
  /// The per-species-pair contact constants (PairConst) of grain pairs and of each wall.
  void make_pair_consts();
  /// Collective: every grain (local and ghost, every rank) has its species' radius and mass.
  PetscErrorCode check_mono_sized();
  void           compute_forces(SwarmView &s, double omega);
  PetscErrorCode rebuild();
  /// Collective: new boxes when the largest rank's work exceeds -dem_rebalance_tolerance
  /// times the mean (or none were cut yet); work per grain 1 + its contacts (the packed history)
  PetscErrorCode rebalance();
  PetscErrorCode sort_local();
  /// The checkpoint's contact history of this rank's grains (count: entries per grain, read already).
  PetscErrorCode read_history(const io::CheckpointReader &r, std::vector<std::int32_t> &count, std::vector<std::int64_t> *partner,
                              std::vector<double> *stretch) const;
  std::string    scene_text() const; ///< drum and species, stored in checkpoints and compared on restart

  MPI_Comm               comm_ = MPI_COMM_NULL;
  int                    rank_ = 0, size_ = 1;
  DemParams              p_;
  DrumGeometry           drum_;
  DemDerived             derived_;
  ContactTable           table_;
  std::vector<PairConst> pair_consts_;        ///< species a, b: [a n + b]
  std::vector<PairConst> wall_consts_;        ///< wall k, species a: [k n + a]
  ContactBlock           block_;              ///< the grain contacts being evaluated together (forces())
  bool                   mono_sized_ = false; ///< the last rebuild found every grain of its species' size
  DM                     sw_ = nullptr, da_ = nullptr;
  Decomposition          decomp_;
  double                 cut_     = 0;
  PetscInt               n_local_ = 0;
  PairList               pairs_;
  CellGrid               grid_;
  GhostExchange          ghosts_;
  bool                   force_rebuild_ = true;
  ContactHistory         history_;                ///< the contact history across rebuilds
  bool                   history_packed_ = false; ///< history_ is the record (packed, or read from a checkpoint), not pairs_
  PetscInt64             rebuilds_       = 0;
  PetscInt64             steps_          = 0; ///< steps taken by this solver (since set-up), for messages
  double                 omega_now_      = 0;
  GrainForce            *grain_force_    = nullptr;
};

} // namespace tumbler::dem
