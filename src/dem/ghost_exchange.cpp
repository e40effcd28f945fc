#include "tumbler/dem/ghost_exchange.hpp"

#include <cstring>

namespace tumbler::dem {

PetscErrorCode GhostExchange::exchange(MPI_Comm comm, const Decomposition &dec, double cut, PetscInt n_local, const std::int64_t *id, const PetscInt *species,
                                       const double *radius, const double *mass, const double *x, const double *v, const double *w,
                                       std::vector<GhostRecord> *recv)
{
  int rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  nbr_            = dec.neighbours(rank, cut);
  const size_t nn = nbr_.size();
  const double c2 = cut * cut;
  send_.assign(nn, {});
  recv_n_.assign(nn, 0);
  double lo[3], hi[3];
  dec.box(rank, lo, hi);
  for (PetscInt i = 0; i < n_local; ++i) {
    // a grain deeper than the cut inside this box is nobody's ghost (most grains, at a glance)
    const double *p = x + 3 * i;
    if (p[0] - lo[0] >= cut && hi[0] - p[0] >= cut && p[1] - lo[1] >= cut && hi[1] - p[1] >= cut && p[2] - lo[2] >= cut && hi[2] - p[2] >= cut) continue;
    for (size_t k = 0; k < nn; ++k)
      if (dec.distance2(nbr_[k], p) < c2) send_[k].push_back(i);
  }
  std::vector<std::vector<GhostRecord>> out(nn);
  for (size_t k = 0; k < nn; ++k)
    for (PetscInt i : send_[k]) {
      GhostRecord g;
      g.id      = id[i];
      g.species = species[i];
      g.radius  = radius[i];
      g.mass    = mass[i];
      std::memcpy(g.x, x + 3 * i, sizeof g.x);
      std::memcpy(g.v, v + 3 * i, sizeof g.v);
      std::memcpy(g.w, w + 3 * i, sizeof g.w);
      out[k].push_back(g);
    }
  std::vector<PetscInt>    sn(nn);
  std::vector<MPI_Request> req(2 * nn);
  for (size_t k = 0; k < nn; ++k) {
    sn[k] = (PetscInt)out[k].size();
    PetscCallMPI(MPI_Irecv(&recv_n_[k], 1, MPIU_INT, nbr_[k], 10, comm, &req[k]));
    PetscCallMPI(MPI_Isend(&sn[k], 1, MPIU_INT, nbr_[k], 10, comm, &req[nn + k]));
  }
  PetscCallMPI(MPI_Waitall((int)req.size(), req.data(), MPI_STATUSES_IGNORE));
  PetscInt total = 0;
  for (size_t k = 0; k < nn; ++k) total += recv_n_[k];
  recv->assign(total, GhostRecord{});
  const int rec = (int)sizeof(GhostRecord);
  PetscInt  at  = 0;
  for (size_t k = 0; k < nn; ++k) {
    PetscCallMPI(MPI_Irecv(recv->data() + at, recv_n_[k] * rec, MPI_BYTE, nbr_[k], 12, comm, &req[k]));
    PetscCallMPI(MPI_Isend(out[k].data(), sn[k] * rec, MPI_BYTE, nbr_[k], 12, comm, &req[nn + k]));
    at += recv_n_[k];
  }
  PetscCallMPI(MPI_Waitall((int)req.size(), req.data(), MPI_STATUSES_IGNORE));
  sbuf_.resize(nn);
  rbuf_.resize(nn);
  for (size_t k = 0; k < nn; ++k) {
    sbuf_[k].resize(9 * send_[k].size());
    rbuf_[k].resize(9 * recv_n_[k]);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode GhostExchange::update(MPI_Comm comm, PetscInt n_local, double *x, double *v, double *w)
{
  PetscFunctionBeginUser;
  const size_t nn = nbr_.size();
  if (nn == 0) PetscFunctionReturn(0);
  for (size_t k = 0; k < nn; ++k) {
    double *b = sbuf_[k].data();
    for (PetscInt i : send_[k]) {
      std::memcpy(b, x + 3 * i, 3 * sizeof(double));
      std::memcpy(b + 3, v + 3 * i, 3 * sizeof(double));
      std::memcpy(b + 6, w + 3 * i, 3 * sizeof(double));
      b += 9;
    }
  }
  std::vector<MPI_Request> req(2 * nn);
  for (size_t k = 0; k < nn; ++k) {
    PetscCallMPI(MPI_Irecv(rbuf_[k].data(), (int)rbuf_[k].size(), MPI_DOUBLE, nbr_[k], 14, comm, &req[k]));
    PetscCallMPI(MPI_Isend(sbuf_[k].data(), (int)sbuf_[k].size(), MPI_DOUBLE, nbr_[k], 14, comm, &req[nn + k]));
  }
  PetscCallMPI(MPI_Waitall((int)req.size(), req.data(), MPI_STATUSES_IGNORE));
  PetscInt g = n_local;
  for (size_t k = 0; k < nn; ++k)
    for (PetscInt j = 0; j < recv_n_[k]; ++j, ++g) {
      const double *b = rbuf_[k].data() + 9 * j;
      std::memcpy(x + 3 * g, b, 3 * sizeof(double));
      std::memcpy(v + 3 * g, b + 3, 3 * sizeof(double));
      std::memcpy(w + 3 * g, b + 6, 3 * sizeof(double));
    }
  PetscFunctionReturn(0);
}

PetscInt GhostExchange::ghost_count() const
{
  PetscInt n = 0;
  for (PetscInt c : recv_n_) n += c;
  return n;
}

} // namespace tumbler::dem
