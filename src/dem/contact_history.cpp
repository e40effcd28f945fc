#include "tumbler/dem/contact_history.hpp"
#include "tumbler/dem/buffer_room.hpp"

#include <algorithm>
#include <cstring>

namespace tumbler::dem {

void ContactHistory::append(PetscInt n)
{
  start_.insert(start_.end(), (size_t)n, 0);
  count_.insert(count_.end(), (size_t)n, 0);
}

std::size_t ContactHistory::entries() const
{
  std::size_t e = 0;
  for (PetscInt c : count_) e += (size_t)c;
  return e;
}

void ContactHistory::pack(const PairList &pairs, const std::int64_t *id, PetscInt n_local)
{
  auto stored = [&](size_t k) {
    const double *h = pairs.stretch.data() + 3 * k;
    return h[0] != 0.0 || h[1] != 0.0 || h[2] != 0.0;
  };
  count_.assign((size_t)n_local, 0);
  start_.resize((size_t)n_local);
  for (size_t k = 0; k < pairs.size(); ++k)
    if (stored(k)) {
      if (pairs.a[k] < n_local) ++count_[pairs.a[k]];
      if (pairs.b[k] < n_local) ++count_[pairs.b[k]];
    }
  PetscInt total = 0;
  for (PetscInt i = 0; i < n_local; ++i) {
    start_[i] = total;
    total += count_[i];
  }
  make_room(partner_, (size_t)total); // the arrays keep their capacity from one rebuild to the next
  make_room(stretch_, 3 * (size_t)total);
  partner_.resize((size_t)total);
  stretch_.resize(3 * (size_t)total);
  std::vector<PetscInt> fill(start_);
  // pair order within a grain, as the pairs are listed: restarts and uninterrupted runs alike
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (!stored(k)) continue;
    const int ends[2] = {pairs.a[k], pairs.b[k]};
    for (int e = 0; e < 2; ++e) {
      const int i = ends[e];
      if (i >= n_local) continue;
      const PetscInt c = fill[i]++;
      partner_[c]      = id[ends[1 - e]];
      std::memcpy(stretch_.data() + 3 * c, pairs.stretch.data() + 3 * k, 3 * sizeof(double));
    }
  }
}

void ContactHistory::unpack(const std::int64_t *id, PetscInt n_local, PairList *pairs) const
{
  for (size_t k = 0; k < pairs->size(); ++k) {
    const int          a = pairs->a[k], b = pairs->b[k];
    const int          i = a < n_local ? a : b, j = i == a ? b : a;
    const std::int64_t want = id[j];
    for (PetscInt c = start_[i]; c < start_[i] + count_[i]; ++c)
      if (partner_[c] == want) {
        std::memcpy(pairs->stretch.data() + 3 * k, stretch_.data() + 3 * c, 3 * sizeof(double));
        pairs->held[k] = 1;
        break;
      }
  }
}

void ContactHistory::permute(const std::vector<PetscInt> &perm)
{
  std::vector<PetscInt> st(perm.size()), ct(perm.size());
  for (size_t i = 0; i < perm.size(); ++i) {
    st[i] = start_[perm[i]];
    ct[i] = count_[perm[i]];
  }
  start_.swap(st);
  count_.swap(ct);
}

namespace {

// one message of send_migrating: [grains, entries] (int64), then per grain (index, count) (int32),
// the partner ids (int64) and the stretches (3 doubles per entry)
template <class T> void put(std::vector<char> &b, const T *v, size_t n)
{
  const size_t at = b.size();
  b.resize(at + n * sizeof(T));
  if (n) std::memcpy(b.data() + at, v, n * sizeof(T));
}
template <class T> const char *get(const char *p, T *v, size_t n)
{
  if (n) std::memcpy(v, p, n * sizeof(T));
  return p + n * sizeof(T);
}

} // namespace

PetscErrorCode ContactHistory::send_migrating(MPI_Comm comm, const PetscInt *dest, PetscInt n, std::int64_t *ticket)
{
  int size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank_));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCheck(n == grains(), PETSC_COMM_SELF, PETSC_ERR_PLIB, "contact history of %" PetscInt_FMT " grains for %" PetscInt_FMT " local grains", grains(), n);
  std::vector<std::vector<PetscInt>> leaving(size);
  for (PetscInt i = 0; i < n; ++i) {
    ticket[i] = ((std::int64_t)rank_ << 32) | (std::int64_t)i;
    if (dest[i] != rank_) leaving[dest[i]].push_back(i);
  }
  std::vector<std::vector<char>> out(size);
  std::vector<int>               scount(size, 0), rcount(size, 0), sdisp(size, 0), rdisp(size, 0);
  for (int r = 0; r < size; ++r) {
    if (leaving[r].empty()) continue;
    std::vector<std::int32_t> head;
    std::int64_t              ne = 0;
    for (PetscInt i : leaving[r]) {
      head.push_back((std::int32_t)i);
      head.push_back((std::int32_t)count(i));
      ne += count(i);
    }
    const std::int64_t sizes[2] = {(std::int64_t)leaving[r].size(), ne};
    put(out[r], sizes, 2);
    put(out[r], head.data(), head.size());
    for (PetscInt i : leaving[r]) put(out[r], partner_.data() + start_[i], (size_t)count(i));
    for (PetscInt i : leaving[r]) put(out[r], stretch_.data() + 3 * (size_t)start_[i], 3 * (size_t)count(i));
    scount[r] = (int)out[r].size();
  }
  PetscCallMPI(MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, comm));
  std::vector<char> sbuf, rbuf;
  for (int r = 0; r < size; ++r) {
    sdisp[r] = (int)sbuf.size();
    sbuf.insert(sbuf.end(), out[r].begin(), out[r].end());
    rdisp[r] = r ? rdisp[r - 1] + rcount[r - 1] : 0;
  }
  rbuf.resize((size_t)rdisp[size - 1] + rcount[size - 1]);
  PetscCallMPI(MPI_Alltoallv(sbuf.data(), scount.data(), sdisp.data(), MPI_BYTE, rbuf.data(), rcount.data(), rdisp.data(), MPI_BYTE, comm));
  // what arrives is appended after the entries of the grains this rank had (those that left
  // stay as unused entries until the next pack rewrites the arrays)
  incoming_.assign(size, Incoming{});
  for (int r = 0; r < size; ++r) {
    if (rcount[r] == 0) continue;
    const char  *p = rbuf.data() + rdisp[r];
    std::int64_t sizes[2];
    p                            = get(p, sizes, 2);
    Incoming                 &in = incoming_[r];
    std::vector<std::int32_t> head(2 * sizes[0]);
    p               = get(p, head.data(), head.size());
    const size_t at = partner_.size();
    in.index.resize(sizes[0]);
    in.start.resize(sizes[0]);
    in.count.resize(sizes[0]);
    PetscInt next = (PetscInt)at;
    for (std::int64_t g = 0; g < sizes[0]; ++g) {
      in.index[g] = head[2 * g];
      in.start[g] = next;
      in.count[g] = head[2 * g + 1];
      next += head[2 * g + 1];
    }
    partner_.resize(at + sizes[1]);
    stretch_.resize(3 * (at + sizes[1]));
    p = get(p, partner_.data() + at, (size_t)sizes[1]);
    get(p, stretch_.data() + 3 * at, 3 * (size_t)sizes[1]);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode ContactHistory::receive_migrated(const std::int64_t *ticket, PetscInt n)
{
  PetscFunctionBeginUser;
  std::vector<PetscInt> st((size_t)n), ct((size_t)n);
  for (PetscInt i = 0; i < n; ++i) {
    const int          src = (int)(ticket[i] >> 32);
    const std::int32_t idx = (std::int32_t)(ticket[i] & 0xffffffff);
    if (src == rank_) {
      PetscCheck(idx >= 0 && idx < grains(), PETSC_COMM_SELF, PETSC_ERR_PLIB, "contact history: grain ticket %d out of range", (int)idx);
      st[i] = start_[idx];
      ct[i] = count_[idx];
    } else {
      PetscCheck(src >= 0 && src < (int)incoming_.size(), PETSC_COMM_SELF, PETSC_ERR_PLIB,
                 "contact history: a grain arrived from rank %d, which sent no history", src);
      const Incoming &in = incoming_[src];
      const auto      at = std::lower_bound(in.index.begin(), in.index.end(), idx);
      PetscCheck(at != in.index.end() && *at == idx, PETSC_COMM_SELF, PETSC_ERR_PLIB, "contact history: grain %d of rank %d arrived without its history",
                 (int)idx, src);
      const size_t g = (size_t)(at - in.index.begin());
      st[i]          = in.start[g];
      ct[i]          = in.count[g];
    }
  }
  start_.swap(st);
  count_.swap(ct);
  incoming_.clear();
  PetscFunctionReturn(0);
}

std::vector<std::int32_t> ContactHistory::counts() const { return std::vector<std::int32_t>(count_.begin(), count_.end()); }

std::vector<std::int64_t> ContactHistory::partners() const
{
  std::vector<std::int64_t> p;
  p.reserve(entries());
  for (PetscInt i = 0; i < grains(); ++i) p.insert(p.end(), partner_.begin() + start_[i], partner_.begin() + start_[i] + count_[i]);
  return p;
}

std::vector<double> ContactHistory::stretches() const
{
  std::vector<double> s;
  s.reserve(3 * entries());
  for (PetscInt i = 0; i < grains(); ++i) s.insert(s.end(), stretch_.begin() + 3 * start_[i], stretch_.begin() + 3 * (start_[i] + count_[i]));
  return s;
}

bool ContactHistory::assign(const std::vector<std::int32_t> &counts, std::vector<std::int64_t> partners, std::vector<double> stretches)
{
  std::vector<PetscInt> st(counts.size()), ct(counts.size());
  std::size_t           total = 0;
  for (size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] < 0) return false;
    st[i] = (PetscInt)total;
    ct[i] = counts[i];
    total += (size_t)counts[i];
  }
  if (total != partners.size() || stretches.size() != 3 * partners.size()) return false;
  start_.swap(st);
  count_.swap(ct);
  partner_ = std::move(partners);
  stretch_ = std::move(stretches);
  return true;
}

} // namespace tumbler::dem
