// The contact-history store that carries the tangential springs across neighbour rebuilds
// (contact_history.hpp): every stored spring comes back to its own pair, exactly, after the
// grains are reordered, written out and read back, or moved to another rank; a grain with
// more contacts than any per-grain slot bound had (a 4 mm grain among 2 mm ones) included.
#include "tumbler/dem/contact_history.hpp"

#include <catch2/catch.hpp>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <random>

using tumbler::dem::ContactHistory;
using tumbler::dem::PairList;

namespace {

// a distinct, exactly representable stretch for the pair of ids (a, b), a < b
// exact in binary (an integer times a power of two), so that no build's rounding or fused
// multiply-add (-march=native) makes the value compared below differ from the one stored
double spring(std::int64_t a, std::int64_t b, int d) { return std::ldexp((double)(4 * (1000 * a + b) + d), -30); }

// grains with ids id[0..n); pairs: grain 0 with every other (far more than 16), then a chain;
// every third pair has no stretch (listed, not in contact) and must not be stored
PairList make_pairs(const std::vector<std::int64_t> &id, std::mt19937 &rng, bool with_stretch)
{
  PairList                         p;
  const int                        n = (int)id.size();
  std::vector<std::pair<int, int>> list;
  for (int j = 1; j < n; ++j) list.push_back({0, j});
  for (int j = 1; j + 1 < n; ++j) list.push_back({j, j + 1});
  std::shuffle(list.begin(), list.end(), rng);
  for (auto [i, j] : list) {
    if (id[i] > id[j]) std::swap(i, j); // a has the smaller id
    p.a.push_back(i);
    p.b.push_back(j);
  }
  p.clear_history();
  if (with_stretch)
    for (size_t k = 0; k < p.size(); ++k)
      if (k % 3 != 0)
        for (int d = 0; d < 3; ++d) p.stretch[3 * k + d] = spring(id[p.a[k]], id[p.b[k]], d);
  return p;
}

// the same pairs of grains, listed anew for grains now at other indices (id2), in another order
// and without stretch, as build_pairs lists them after a rebuild; plus one pair new to the list
PairList relist(const PairList &p, const std::vector<std::int64_t> &id, const std::vector<std::int64_t> &id2, std::mt19937 &rng)
{
  std::map<std::int64_t, int> at;
  for (size_t i = 0; i < id2.size(); ++i) at[id2[i]] = (int)i;
  std::vector<std::pair<int, int>> list;
  for (size_t k = 0; k < p.size(); ++k) list.push_back({at[id[p.a[k]]], at[id[p.b[k]]]});
  list.push_back({at[id[1]], at[id[3]]}); // not a pair before
  std::shuffle(list.begin(), list.end(), rng);
  PairList q;
  for (auto [i, j] : list) {
    q.a.push_back(i);
    q.b.push_back(j);
  }
  q.clear_history();
  return q;
}

// the stretch each pair of ids had when packed (zero pairs left out)
std::map<std::pair<std::int64_t, std::int64_t>, std::array<double, 3>> springs_of(const PairList &p, const std::vector<std::int64_t> &id)
{
  std::map<std::pair<std::int64_t, std::int64_t>, std::array<double, 3>> m;
  for (size_t k = 0; k < p.size(); ++k) m[{id[p.a[k]], id[p.b[k]]}] = {p.stretch[3 * k], p.stretch[3 * k + 1], p.stretch[3 * k + 2]};
  return m;
}

} // namespace

TEST_CASE("contact history returns every spring to its pair after a reorder and a round trip through the checkpoint form", "[unit][dem]")
{
  std::mt19937              rng(7);
  const int                 n = 40; // grain 0 touches 39 grains: more than the 37 slots a 2:1 mixture had
  std::vector<std::int64_t> id(n);
  for (int i = 0; i < n; ++i) id[i] = 1000 - 7 * i; // ids not in index order
  const PairList before = make_pairs(id, rng, true);
  const auto     want   = springs_of(before, id);
  ContactHistory h;
  h.pack(before, id.data(), n);
  size_t nonzero = 0;
  for (size_t k = 0; k < before.size(); ++k) nonzero += before.stretch[3 * k] != 0.0;
  CHECK(h.grains() == n);
  CHECK(h.entries() == 2 * nonzero); // both ends of each stored pair, none of the zero ones
  CHECK(h.count(0) ==
        (PetscInt)std::count_if(want.begin(), want.end(), [&](auto &e) { return (e.first.first == id[0] || e.first.second == id[0]) && e.second[0] != 0.0; }));
  CHECK(h.count(0) > 16);

  // reorder the grains (as sort_local does) and list the pairs anew in another order
  std::vector<PetscInt> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  h.permute(perm);
  std::vector<std::int64_t> id2(n);
  for (int i = 0; i < n; ++i) id2[i] = id[perm[i]];

  // through the checkpoint form into a fresh store
  ContactHistory r;
  REQUIRE(r.assign(h.counts(), h.partners(), h.stretches()));
  for (ContactHistory *s : {&h, &r}) {
    PairList after = relist(before, id, id2, rng);
    s->unpack(id2.data(), n, &after);
    int exact = 0, zero_ok = 0;
    for (size_t k = 0; k < after.size(); ++k) {
      const auto    key = std::make_pair(id2[after.a[k]], id2[after.b[k]]);
      const auto    it  = want.find(key);
      const double *g   = after.stretch.data() + 3 * k;
      if (it == want.end() || it->second[0] == 0.0) {
        zero_ok += g[0] == 0.0 && g[1] == 0.0 && g[2] == 0.0; // a pair new to the list, or not in contact: no spring
        continue;
      }
      exact += g[0] == it->second[0] && g[1] == it->second[1] && g[2] == it->second[2];
    }
    CHECK(exact == (int)nonzero);
    CHECK(zero_ok == (int)(after.size() - nonzero));
  }
  // a checkpoint whose counts do not add up to its entries is refused
  auto bad = h.counts();
  bad[3] += 1;
  CHECK_FALSE(r.assign(bad, h.partners(), h.stretches()));
  bad[3] = -1;
  CHECK_FALSE(r.assign(bad, h.partners(), h.stretches()));
}

TEST_CASE("contact history moves with its grains between ranks", "[mpi][dem]")
{
  int rank, size;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // every rank holds n grains (ids rank*100 + i) with the pairs above; each grain goes to rank
  // (i mod size), by a stand-in for DMSwarmMigrate that leaves them in a shuffled order
  std::mt19937              rng(11 + rank);
  const int                 n = 30;
  std::vector<std::int64_t> id(n);
  for (int i = 0; i < n; ++i) id[i] = 100 * rank + i;
  const PairList pairs = make_pairs(id, rng, true);
  ContactHistory h;
  h.pack(pairs, id.data(), n);
  std::vector<PetscInt>     dest(n);
  std::vector<std::int64_t> ticket(n);
  for (int i = 0; i < n; ++i) dest[i] = i % size;
  REQUIRE(h.send_migrating(MPI_COMM_WORLD, dest.data(), n, ticket.data()) == 0);
  // the stand-in migration: (id, ticket) of each grain to its destination
  std::vector<std::int64_t> out, in;
  std::vector<int>          sc(size, 0), rc(size, 0), sd(size, 0), rd(size, 0);
  for (int r = 0; r < size; ++r) {
    sd[r] = (int)out.size();
    for (int i = n - 1; i >= 0; --i)
      if (dest[i] == r) out.insert(out.end(), {id[i], ticket[i]});
    sc[r] = (int)out.size() - sd[r];
  }
  MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 1; r < size; ++r) rd[r] = rd[r - 1] + rc[r - 1];
  in.resize((size_t)rd[size - 1] + rc[size - 1]);
  MPI_Alltoallv(out.data(), sc.data(), sd.data(), MPI_INT64_T, in.data(), rc.data(), rd.data(), MPI_INT64_T, MPI_COMM_WORLD);
  std::vector<std::pair<std::int64_t, std::int64_t>> now; // (id, ticket) of the grains here after the move
  for (size_t k = 0; k < in.size(); k += 2) now.push_back({in[k], in[k + 1]});
  std::shuffle(now.begin(), now.end(), rng); // any order: a swarm's removals and appends leave one of its own
  std::vector<std::int64_t> id_now, ticket_now;
  for (auto &g : now) id_now.push_back(g.first), ticket_now.push_back(g.second);
  REQUIRE(h.receive_migrated(ticket_now.data(), (PetscInt)now.size()) == 0);
  CHECK(h.grains() == (PetscInt)now.size());
  // every entry is with a grain of this rank now and carries the spring of its own pair (the
  // springs are a function of the two ids), and every stored end arrived once
  const auto counts   = h.counts();
  const auto partners = h.partners();
  const auto springs  = h.stretches();
  size_t     e        = 0;
  long       here = 0, wrong = 0;
  for (size_t i = 0; i < now.size(); ++i)
    for (int c = 0; c < counts[i]; ++c, ++e, ++here) {
      const std::int64_t me = id_now[i], other = partners[e];
      wrong += me / 100 != other / 100; // the pairs are within one rank's grains
      for (int d = 0; d < 3; ++d) wrong += springs[3 * e + d] != spring(std::min(me, other), std::max(me, other), d);
    }
  long stored = 0;
  for (size_t k = 0; k < pairs.size(); ++k) stored += pairs.stretch[3 * k] != 0.0 ? 2 : 0;
  long sums[3] = {here, wrong, stored};
  MPI_Allreduce(MPI_IN_PLACE, sums, 3, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  CHECK(sums[0] == sums[2]); // nothing lost, nothing duplicated
  CHECK(sums[1] == 0);
}
