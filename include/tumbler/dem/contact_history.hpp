/// @file
/// @brief The tangential contact history of the local grains across neighbour rebuilds.
///
/// Between rebuilds the history lives in the pair arrays of the neighbour list
/// (PairList::stretch). A rebuild drops the pairs, migrates and sorts the grains and lists the
/// pairs anew; this store carries the history over. Local grain i (in the swarm's order) has
/// count(i) entries, each the partner's id and the stretch (3 doubles, in the frame of the
/// smaller id) of each of its contacts with a non-zero stretch. A pair within one
/// rank is stored with both its grains, a pair split over two ranks with its local grain on
/// each, so each grain carries what it needs wherever it goes.
///
/// The store holds the contacts there are (32 B per contact end and 8 B per grain), not a bound
/// on how many there could be: per-grain slots cost 32 B times the most grains that can touch
/// one (16 for one size, 37 for a 2:1 mixture) and had to be sized for the worst grain. A grain
/// with many contacts costs only what it has; nothing can overflow. Each grain points at its
/// run of entries (start, count), so reordering the grains or taking in migrated ones moves
/// two integers per grain, not the entries: no second copy of the store at a rebuild.
#pragma once
#include "tumbler/dem/neighbor_list.hpp"

#include <cstdint>
#include <mpi.h>
#include <petscsys.h>
#include <vector>

namespace tumbler::dem {

class ContactHistory {
public:
  /// n more grains, without history, after the present ones.
  void append(PetscInt n);
  /// Grains in the store.
  PetscInt grains() const { return (PetscInt)count_.size(); }
  /// Entries (contact ends) of the grains in the store.
  std::size_t entries() const;
  PetscInt    count(PetscInt i) const { return count_[i]; }

  /// Takes the history of the pairs with a non-zero stretch (ends with index < n_local are local).
  void pack(const PairList &pairs, const std::int64_t *id, PetscInt n_local);
  /// Gives every pair (a local end and its partner, by id) its stored stretch; pairs not stored keep zero.
  void unpack(const std::int64_t *id, PetscInt n_local, PairList *pairs) const;
  /// The grains were reordered: new grain i is old grain perm[i].
  void permute(const std::vector<PetscInt> &perm);

  /// Collective, before DMSwarmMigrate: sends the entries of each grain i leaving for rank
  /// dest[i] there and keeps what the others send; sets ticket[i], a per-grain swarm field that
  /// finds the grain's entries again after the migration.
  PetscErrorCode send_migrating(MPI_Comm comm, const PetscInt *dest, PetscInt n, std::int64_t *ticket);
  /// After DMSwarmMigrate: the store in the new local order, from the n grains' tickets.
  PetscErrorCode receive_migrated(const std::int64_t *ticket, PetscInt n);

  /// Checkpoint form: entries per grain, then partner ids and stretches (3 per entry) in grain order.
  std::vector<std::int32_t> counts() const;
  std::vector<std::int64_t> partners() const;
  std::vector<double>       stretches() const;
  /// From the checkpoint form; false if the counts do not add up to the entries.
  bool assign(const std::vector<std::int32_t> &counts, std::vector<std::int64_t> partners, std::vector<double> stretches);

private:
  std::vector<PetscInt>     start_, count_; ///< grain i: entries [start_[i], start_[i] + count_[i])
  std::vector<std::int64_t> partner_;
  std::vector<double>       stretch_;
  /// entries received by send_migrating, per source rank: grain index there and its run in
  /// this rank's arrays (appended after the entries of the grains it had)
  struct Incoming {
    std::vector<std::int32_t> index;
    std::vector<PetscInt>     start, count;
  };
  std::vector<Incoming> incoming_;
  int                   rank_ = 0;
};

} // namespace tumbler::dem
