// Fluid output: derived fields at cell centres (u, grad p, grad u, div tau), integrals and errors, HDF5/XDMF snapshots.
#include "fluid_stencil.hpp"

#include <petscviewerhdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace tumbler::fluid {

using namespace detail;

PetscErrorCode FluidSolver::cell_velocity(Vec *out)
{
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocal(da_v_, U_, INSERT_VALUES, Uloc_));
  PetscCall(fill_ghosts(Uloc_, t_last_, omega_last_));
  const PetscScalar ****u;
  PetscScalar ****cu;
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(DMDAVecGetArrayDOF(da_v_, cellu_, &cu));
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          PetscInt M[3] = {i, j, k};
          M[c] -= 1;
          cu[k][j][i][c] = 0.5 * (u[k][j][i][c] + u[M[2]][M[1]][M[0]][c]);
        }
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(DMDAVecRestoreArrayDOF(da_v_, cellu_, &cu));
  *out = cellu_;
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::pressure_gradient(Vec *out)
{
  PetscFunctionBeginUser;
  PetscCall(scalar_to_local(da_s_, Pdyn_, Sloc_));
  const PetscScalar ***pd;
  PetscScalar ****gp;
  PetscCall(DMDAVecGetArrayRead(da_s_, Sloc_, &pd));
  PetscCall(DMDAVecGetArrayDOF(da_v_, gradp_, &gp));
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          PetscInt P[3] = {i, j, k}, M[3] = {i, j, k};
          const PetscInt I[3] = {i, j, k};
          P[c] += 1;
          M[c] -= 1;
          if (p_.ib_closed_projection) { // the mean of the face gradients phi crosses (not the wall rows)
            const bool up = P[c] < n_[c] && !penalised(c, i, j, k), down = M[c] >= 0 && !penalised(c, M[0], M[1], M[2]);
            double     gsum = 0.0;
            int        nf   = 0;
            if (up) gsum += (pd[P[2]][P[1]][P[0]] - pd[k][j][i]) / h_[c], ++nf;
            if (down) gsum += (pd[k][j][i] - pd[M[2]][M[1]][M[0]]) / h_[c], ++nf;
            gp[k][j][i][c] = (nf ? gsum / nf : 0.0) + p_.density * g_[c];
            continue;
          }
          // central inside, one-sided on the box walls
          const double span = (I[c] == 0 || I[c] == n_[c] - 1) ? h_[c] : 2.0 * h_[c];
          gp[k][j][i][c]    = (pd[P[2]][P[1]][P[0]] - pd[M[2]][M[1]][M[0]]) / span + p_.density * g_[c];
        }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, Sloc_, &pd));
  PetscCall(DMDAVecRestoreArrayDOF(da_v_, gradp_, &gp));
  *out = gradp_;
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::velocity_gradient(Vec *grad)
{
  PetscFunctionBeginUser;
  DM da9;
  PetscCall(DMDACreateCompatibleDMDA(da_s_, 9, &da9));
  PetscCall(DMCreateGlobalVector(da9, grad));
  PetscCall(DMDestroy(&da9)); // the Vec keeps its DM
  PetscCall(DMGlobalToLocal(da_v_, U_, INSERT_VALUES, Uloc_));
  PetscCall(fill_ghosts(Uloc_, t_last_, omega_last_));
  const PetscScalar ****u;
  PetscScalar       *g;
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(VecGetArray(*grad, &g));
  size_t q = 0;
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int a = 0; a < 3; ++a) {
          auto ucell = [&](PetscInt ii, PetscInt jj, PetscInt kk) {
            PetscInt M[3] = {ii, jj, kk};
            M[a] -= 1;
            return 0.5 * (u[kk][jj][ii][a] + u[M[2]][M[1]][M[0]][a]);
          };
          for (int b = 0; b < 3; ++b, ++q) {
            PetscInt P[3] = {i, j, k}, M[3] = {i, j, k};
            if (a == b) {
              M[a] -= 1;
              g[q] = (u[k][j][i][a] - u[M[2]][M[1]][M[0]][a]) / h_[a];
            } else {
              P[b] += 1;
              M[b] -= 1;
              g[q] = (ucell(P[0], P[1], P[2]) - ucell(M[0], M[1], M[2])) / (2.0 * h_[b]);
            }
          }
        }
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(VecRestoreArray(*grad, &g));
  PetscFunctionReturn(0);
}

// div tau = mu (lap u + (1/3) grad div u), first on the faces, where the MAC stencils are compact and
// 2nd order (the operator of the momentum equation with eps = 1), then averaged to the cell centres.
// The wall treatment is stated in the header.
PetscErrorCode FluidSolver::viscous_stress_divergence(Vec *out)
{
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocal(da_v_, U_, INSERT_VALUES, Uloc_));
  PetscCall(fill_ghosts(Uloc_, t_last_, omega_last_));
  Vec Fg, Fl; // div tau on the faces (component c at face (i,j,k) + e_c/2), global and ghosted
  PetscCall(DMGetGlobalVector(da_v_, &Fg));
  PetscCall(DMGetLocalVector(da_v_, &Fl));
  const double mu = p_.viscosity;
  {
    const PetscScalar ****u;
    PetscScalar       ****F;
    PetscCall(DMDAVecGetArrayDOFRead(da_v_, Uloc_, &u));
    PetscCall(DMDAVecGetArrayDOF(da_v_, Fg, &F));
    for (PetscInt k = zs_; k < zs_ + zm_; ++k)
      for (PetscInt j = ys_; j < ys_ + ym_; ++j)
        for (PetscInt i = xs_; i < xs_ + xm_; ++i)
          for (int c = 0; c < 3; ++c) {
            const PetscInt I[3] = {i, j, k};
            if (I[c] == n_[c] - 1) { // the face on the upper box wall: extrapolated below
              F[k][j][i][c] = 0.0;
              continue;
            }
            auto           U       = [&](int cc, const PetscInt o[3]) { return (double)u[k + o[2]][j + o[1]][i + o[0]][cc]; };
            const PetscInt zero[3] = {0, 0, 0};
            const double   u0      = U(c, zero);
            // div u of the cell at offset o from (i, j, k)
            auto div_cell = [&](const PetscInt o[3]) {
              double s = 0.0;
              for (int d = 0; d < 3; ++d) {
                PetscInt m[3] = {o[0], o[1], o[2]};
                m[d] -= 1;
                s += (U(d, o) - U(d, m)) / h_[d];
              }
              return s;
            };
            double lap = 0.0;
            for (int d = 0; d < 3; ++d) {
              PetscInt p[3] = {0, 0, 0}, m[3] = {0, 0, 0};
              p[d] = 1;
              m[d] = -1;
              lap += (U(c, p) - 2.0 * u0 + U(c, m)) / (h_[d] * h_[d]);
            }
            PetscInt ec[3] = {0, 0, 0};
            ec[c]          = 1;
            F[k][j][i][c]  = mu * (lap + (div_cell(ec) - div_cell(zero)) / (3.0 * h_[c]));
          }
    PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, Uloc_, &u));
    PetscCall(DMDAVecRestoreArrayDOF(da_v_, Fg, &F));
  }
  PetscCall(DMGlobalToLocal(da_v_, Fg, INSERT_VALUES, Fl));
  {
    const PetscScalar ****F;
    PetscScalar       ****dtau;
    PetscCall(DMDAVecGetArrayDOFRead(da_v_, Fl, &F));
    PetscCall(DMDAVecGetArrayDOF(da_v_, divtau_, &dtau));
    for (PetscInt k = zs_; k < zs_ + zm_; ++k)
      for (PetscInt j = ys_; j < ys_ + ym_; ++j)
        for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
          double x[3];
          cell_centre(i, j, k, x);
          const bool fluid = in_fluid(x[0], x[1]);
          for (int c = 0; c < 3; ++c) {
            if (!fluid) { // rigid motion of the solid: no stress
              dtau[k][j][i][c] = 0.0;
              continue;
            }
            const PetscInt I[3] = {i, j, k}, n = n_[c];
            auto           face = [&](PetscInt o) { // face I[c] + o along c
              PetscInt J[3] = {i, j, k};
              J[c] += o;
              return (double)F[J[2]][J[1]][J[0]][c];
            };
            // the faces on the box walls carry no equation: linear extrapolation from the two inside
            // (constant when there is only one)
            const double lo  = I[c] == 0 ? (n > 2 ? 2.0 * face(0) - face(1) : face(0)) : face(-1);
            const double hi  = I[c] == n - 1 ? (n > 2 ? 2.0 * face(-1) - face(-2) : face(-1)) : face(0);
            dtau[k][j][i][c] = 0.5 * (lo + hi);
          }
        }
    PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, Fl, &F));
    PetscCall(DMDAVecRestoreArrayDOF(da_v_, divtau_, &dtau));
  }
  PetscCall(DMRestoreLocalVector(da_v_, &Fl));
  PetscCall(DMRestoreGlobalVector(da_v_, &Fg));
  *out = divtau_;
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::velocity_error(const VelocityFn &exact, double t, double omega, double *l2, double *linf, PetscInt *n)
{
  PetscFunctionBeginUser;
  const PetscScalar ****u;
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, U_, &u));
  double loc[3] = {0, 0, 0}; // sum of squares, count, max
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          const unsigned char ty = type_[lidx(c, i, j, k)];
          if (ty == SOLID || ty == WALL) continue;
          double x[3], ue[3];
          position(c, i, j, k, x);
          exact(t, omega, x, ue);
          const double e = u[k][j][i][c] - ue[c];
          loc[0] += e * e;
          loc[1] += 1.0;
          loc[2] = std::max(loc[2], std::fabs(e));
        }
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, U_, &u));
  double glob[2], gmax;
  PetscCall(MPIU_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_SUM, comm_));
  PetscCall(MPIU_Allreduce(&loc[2], &gmax, 1, MPI_DOUBLE, MPI_MAX, comm_));
  *l2   = std::sqrt(glob[0] / std::max(glob[1], 1.0));
  *linf = gmax;
  if (n) *n = (PetscInt)glob[1];
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::kinetic_energy(double *ke)
{
  PetscFunctionBeginUser;
  Vec cu;
  PetscCall(cell_velocity(&cu));
  const PetscScalar ****u, ***e;
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, cu, &u));
  PetscCall(DMDAVecGetArrayRead(da_s_, eps_, &e));
  double s = 0.0;
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
        double x[3];
        cell_centre(i, j, k, x);
        if (!in_fluid(x[0], x[1])) continue;
        s += 0.5 * p_.density * e[k][j][i] * (u[k][j][i][0] * u[k][j][i][0] + u[k][j][i][1] * u[k][j][i][1] + u[k][j][i][2] * u[k][j][i][2]);
      }
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, cu, &u));
  PetscCall(DMDAVecRestoreArrayRead(da_s_, eps_, &e));
  s *= h_[0] * h_[1] * h_[2];
  PetscCall(MPIU_Allreduce(&s, ke, 1, MPI_DOUBLE, MPI_SUM, comm_));
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::fluid_volume(double *vol)
{
  PetscFunctionBeginUser;
  const PetscScalar ***e;
  PetscCall(DMDAVecGetArrayRead(da_s_, eps_, &e));
  double s = 0.0;
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
        double x[3];
        cell_centre(i, j, k, x);
        if (in_fluid(x[0], x[1])) s += e[k][j][i];
      }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, eps_, &e));
  s *= h_[0] * h_[1] * h_[2];
  PetscCall(MPIU_Allreduce(&s, vol, 1, MPI_DOUBLE, MPI_SUM, comm_));
  PetscFunctionReturn(0);
}

std::string FluidSolver::xdmf_grid(PetscInt index, double time) const
{
  char base[64];
  std::snprintf(base, sizeof base, "fluid_%05d", (int)index);
  std::ostringstream o, dims, dims3;
  o.precision(17);
  dims << n_[2] << " " << n_[1] << " " << n_[0];
  dims3 << dims.str() << " 3";
  const std::string file = std::string(base) + ".h5";
  o << "  <Grid Name=\"fluid\" GridType=\"Uniform\">\n";
  o << "   <Time Value=\"" << time << "\"/>\n";
  o << "   <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << n_[2] + 1 << " " << n_[1] + 1 << " " << n_[0] + 1 << "\"/>\n";
  o << "   <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n";
  o << "    <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">" << x0_[2] << " " << x0_[1] << " " << x0_[0] << "</DataItem>\n";
  o << "    <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">" << h_[2] << " " << h_[1] << " " << h_[0] << "</DataItem>\n";
  o << "   </Geometry>\n";
  const char *names[3] = {"eps", "p", "u"};
  for (int a = 0; a < 3; ++a) {
    o << "   <Attribute Name=\"" << names[a] << "\" AttributeType=\"" << (a == 2 ? "Vector" : "Scalar") << "\" Center=\"Cell\">\n";
    o << "    <DataItem Dimensions=\"" << (a == 2 ? dims3.str() : dims.str()) << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file << ":/" << names[a] << "</DataItem>\n";
    o << "   </Attribute>\n";
  }
  o << "  </Grid>\n";
  return o.str();
}

PetscErrorCode FluidSolver::write_hdf5(const std::string &dir, PetscInt index, double time)
{
  PetscFunctionBeginUser;
  char base[64];
  std::snprintf(base, sizeof base, "fluid_%05d", (int)index);
  const std::string h5 = dir + "/" + base + ".h5", xmf = dir + "/" + base + ".xmf";
  const std::string h5tmp = h5 + ".tmp", xmftmp = xmf + ".tmp";
  Vec cu;
  PetscCall(cell_velocity(&cu));
  PetscViewer v;
  PetscCall(PetscViewerHDF5Open(comm_, h5tmp.c_str(), FILE_MODE_WRITE, &v));
  PetscCall(VecView(eps_, v)); // datasets /eps, /p (nz, ny, nx) and /u (nz, ny, nx, 3), natural ordering
  PetscCall(VecView(P_, v));
  PetscCall(VecView(cu, v));
  PetscCall(PetscViewerHDF5WriteAttribute(v, "/", "time", PETSC_DOUBLE, &time));
  PetscCall(PetscViewerDestroy(&v));
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  int ok = 1;
  if (rank == 0) {
    std::ofstream o(xmftmp);
    o << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n" << xdmf_grid(index, time) << " </Domain>\n</Xdmf>\n";
    o.close();
    ok = o.good() && std::rename(h5tmp.c_str(), h5.c_str()) == 0 && std::rename(xmftmp.c_str(), xmf.c_str()) == 0;
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm_));
  PetscCheck(ok, comm_, PETSC_ERR_FILE_WRITE, "fluid snapshot: cannot write or rename %s / %s", h5.c_str(), xmf.c_str());
  PetscFunctionReturn(0);
}

} // namespace tumbler::fluid
