#include "tumbler/dem/slab_ghosts.hpp"

#include <cstring>

namespace tumbler::dem {

PetscErrorCode SlabGhosts::exchange(MPI_Comm comm, double x_lo, double x_hi, double cut, PetscInt n_local, const std::int64_t *id, const PetscInt *species,
                                    const double *radius, const double *mass, const double *x, const double *v, const double *w, std::vector<GhostRecord> *recv)
{
  int rank, size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  const int nbr[2] = {rank > 0 ? rank - 1 : MPI_PROC_NULL, rank < size - 1 ? rank + 1 : MPI_PROC_NULL};
  send_[0].clear();
  send_[1].clear();
  for (PetscInt i = 0; i < n_local; ++i) {
    if (nbr[0] != MPI_PROC_NULL && x[3 * i] < x_lo + cut) send_[0].push_back(i);
    if (nbr[1] != MPI_PROC_NULL && x[3 * i] >= x_hi - cut) send_[1].push_back(i);
  }
  std::vector<GhostRecord> out[2];
  for (int s = 0; s < 2; ++s)
    for (PetscInt i : send_[s]) {
      GhostRecord g;
      g.id      = id[i];
      g.species = species[i];
      g.radius  = radius[i];
      g.mass    = mass[i];
      std::memcpy(g.x, x + 3 * i, sizeof g.x);
      std::memcpy(g.v, v + 3 * i, sizeof g.v);
      std::memcpy(g.w, w + 3 * i, sizeof g.w);
      out[s].push_back(g);
    }
  PetscInt sn[2] = {(PetscInt)out[0].size(), (PetscInt)out[1].size()};
  recv_n_[0] = recv_n_[1] = 0;
  MPI_Request req[4];
  PetscCallMPI(MPI_Irecv(&recv_n_[0], 1, MPIU_INT, nbr[0], 11, comm, &req[0]));
  PetscCallMPI(MPI_Irecv(&recv_n_[1], 1, MPIU_INT, nbr[1], 10, comm, &req[1]));
  PetscCallMPI(MPI_Isend(&sn[0], 1, MPIU_INT, nbr[0], 10, comm, &req[2]));
  PetscCallMPI(MPI_Isend(&sn[1], 1, MPIU_INT, nbr[1], 11, comm, &req[3]));
  PetscCallMPI(MPI_Waitall(4, req, MPI_STATUSES_IGNORE));
  recv->assign(recv_n_[0] + recv_n_[1], GhostRecord{});
  const int rec = (int)sizeof(GhostRecord);
  PetscCallMPI(MPI_Irecv(recv->data(), recv_n_[0] * rec, MPI_BYTE, nbr[0], 13, comm, &req[0]));
  PetscCallMPI(MPI_Irecv(recv->data() + recv_n_[0], recv_n_[1] * rec, MPI_BYTE, nbr[1], 12, comm, &req[1]));
  PetscCallMPI(MPI_Isend(out[0].data(), sn[0] * rec, MPI_BYTE, nbr[0], 12, comm, &req[2]));
  PetscCallMPI(MPI_Isend(out[1].data(), sn[1] * rec, MPI_BYTE, nbr[1], 13, comm, &req[3]));
  PetscCallMPI(MPI_Waitall(4, req, MPI_STATUSES_IGNORE));
  for (int s = 0; s < 2; ++s) {
    sbuf_[s].resize(9 * send_[s].size());
    rbuf_[s].resize(9 * recv_n_[s]);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SlabGhosts::update(MPI_Comm comm, PetscInt n_local, double *x, double *v, double *w)
{
  int rank, size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  if (size == 1) PetscFunctionReturn(0);
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  const int nbr[2] = {rank > 0 ? rank - 1 : MPI_PROC_NULL, rank < size - 1 ? rank + 1 : MPI_PROC_NULL};
  for (int s = 0; s < 2; ++s) {
    double *b = sbuf_[s].data();
    for (PetscInt i : send_[s]) {
      std::memcpy(b, x + 3 * i, 3 * sizeof(double));
      std::memcpy(b + 3, v + 3 * i, 3 * sizeof(double));
      std::memcpy(b + 6, w + 3 * i, 3 * sizeof(double));
      b += 9;
    }
  }
  MPI_Request req[4];
  PetscCallMPI(MPI_Irecv(rbuf_[0].data(), 9 * recv_n_[0], MPI_DOUBLE, nbr[0], 15, comm, &req[0]));
  PetscCallMPI(MPI_Irecv(rbuf_[1].data(), 9 * recv_n_[1], MPI_DOUBLE, nbr[1], 14, comm, &req[1]));
  PetscCallMPI(MPI_Isend(sbuf_[0].data(), (int)sbuf_[0].size(), MPI_DOUBLE, nbr[0], 14, comm, &req[2]));
  PetscCallMPI(MPI_Isend(sbuf_[1].data(), (int)sbuf_[1].size(), MPI_DOUBLE, nbr[1], 15, comm, &req[3]));
  PetscCallMPI(MPI_Waitall(4, req, MPI_STATUSES_IGNORE));
  PetscInt g = n_local;
  for (int s = 0; s < 2; ++s)
    for (PetscInt k = 0; k < recv_n_[s]; ++k, ++g) {
      const double *b = rbuf_[s].data() + 9 * k;
      std::memcpy(x + 3 * g, b, 3 * sizeof(double));
      std::memcpy(v + 3 * g, b + 3, 3 * sizeof(double));
      std::memcpy(w + 3 * g, b + 6, 3 * sizeof(double));
    }
  PetscFunctionReturn(0);
}

} // namespace tumbler::dem
