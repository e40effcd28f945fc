// Fluid momentum: velocity ghosts on the box walls, the momentum operator and right-hand side, the predictor u*.
// The schemes and their orders are stated in include/tumbler/fluid/fluid_solver.hpp.
#include "fluid_stencil.hpp"

#include <algorithm>
#include <cmath>

namespace tumbler::fluid {

using namespace detail;

// ---------------------------------------------------------------------------------------------
// ghosts: wall values and reflections outside the box

PetscErrorCode FluidSolver::fill_ghosts(Vec Uloc, double t, double omega)
{
  PetscFunctionBeginUser;
  PetscScalar ****a;
  PetscInt        gs[3], gm[3];
  PetscCall(DMDAGetGhostCorners(da_v_, &gs[0], &gs[1], &gs[2], &gm[0], &gm[1], &gm[2]));
  PetscCall(DMDAVecGetArrayDOF(da_v_, Uloc, &a));
  // pass d fills the ghosts outside the box along d; earlier passes' ghosts serve as mirrors
  for (int d = 0; d < 3; ++d) {
    PetscInt lo[3], hi[3];
    for (int e = 0; e < 3; ++e) {
      lo[e] = gs[e];
      hi[e] = gs[e] + gm[e];
      if (e > d) { // not yet filled: stay inside the box
        lo[e] = std::max<PetscInt>(lo[e], 0);
        hi[e] = std::min<PetscInt>(hi[e], n_[e]);
      }
    }
    const PetscInt n = n_[d];
    for (PetscInt k = lo[2]; k < hi[2]; ++k)
      for (PetscInt j = lo[1]; j < hi[1]; ++j)
        for (PetscInt i = lo[0]; i < hi[0]; ++i) {
          PetscInt I[3] = {i, j, k};
          if (I[d] >= 0 && I[d] < n) continue;
          auto at = [&](PetscInt id, int c) -> PetscScalar & {
            PetscInt J[3] = {i, j, k};
            J[d]          = id;
            return a[J[2]][J[1]][J[0]][c];
          };
          for (int c = 0; c < 3; ++c) {
            double x[3], ub[3];
            position(c, i, j, k, x);
            if (c == d) {
              if (I[d] == -1) {
                boundary_value(t, omega, x, ub);
                at(-1, c) = ub[c];
              } else if (I[d] < -1) at(I[d], c) = 2.0 * at(-1, c) - at(-2 - I[d], c);
              else at(I[d], c) = 2.0 * at(n - 1, c) - at(2 * (n - 1) - I[d], c);
            } else {
              const PetscInt mirror = I[d] < 0 ? -1 - I[d] : 2 * n - 1 - I[d];
              if (d == 2 && p_.end_caps == EndCaps::slip) {
                at(I[d], c) = at(mirror, c);
              } else {
                x[d] = I[d] < 0 ? x0_[d] : x0_[d] + n * h_[d];
                boundary_value(t, omega, x, ub);
                // first ghost: quadratic through the wall value and two interior points, so that
                // the wall-adjacent Laplacian is consistent (a linear reflection would leave an
                // O(1) truncation error there and a first-order pressure); further ghosts: reflection
                if (mirror == 0 || mirror == n - 1) at(I[d], c) = (8.0 * ub[c] - 6.0 * at(mirror, c) + at(mirror == 0 ? 1 : n - 2, c)) / 3.0;
                else at(I[d], c) = 2.0 * ub[c] - at(mirror, c);
              }
            }
          }
        }
  }
  PetscCall(DMDAVecRestoreArrayDOF(da_v_, Uloc, &a));
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------------------------------------
// the momentum operator (implicit: mass, drag, IB penalty, viscosity) and its right-hand side

PetscErrorCode FluidSolver::assemble_momentum()
{
  PetscFunctionBeginUser;
  const PetscScalar ***eps, ****bface;
  PetscCall(DMDAVecGetArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, bfaceloc_, &bface));
  // after the first assembly the values go straight to their places in the matrix (MatrixSlots)
  PetscCall(mslots_.begin(Am_));
  const double         rho = p_.density, dt = p_.dt, bib = p_.ib_stiffness * rho / dt;
  GhostedStrides       ss;
  PetscCall(ghosted_strides(da_s_, &ss));
  const PetscScalar   *ea  = &eps[ss.gs[2]][ss.gs[1]][ss.gs[0]];
  const PetscInt       est[3] = {ss.sx, ss.sy, ss.sz};
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          const size_t l  = lidx(c, i, j, k);
          MatStencil   row = {k, j, i, c}, cols[13];
          PetscScalar  vals[13];
          PetscInt     nc = 0;
          PetscInt     I2[3] = {i, j, k};
          I2[c] += 1;
          const double ef = 0.5 * (eps[k][j][i] + eps[I2[2]][I2[1]][I2[0]]);
          const double bf = bface[k][j][i][c];
          const double m  = rho * ef / dt;
          cols[0] = row;
          if (type_[l] == WALL) {
            vals[0] = 1.0;
            nc      = 1;
          } else if (type_[l] == SOLID) {
            vals[0] = m + bib;
            nc      = 1;
          } else if (type_[l] == FORCING) {
            const Forcing &fo = forcing_[forcing_of_[l]];
            vals[0]           = m + bib;
            nc                = 1;
            if (fo.w > 0.0 && !p_.ib_closed_projection) { // closed: the partner enters explicitly (momentum_rhs)
              cols[1] = {k + fo.di[2], j + fo.di[1], i + fo.di[0], c};
              vals[1] = -bib * fo.w;
              nc      = 2;
            }
          } else {
            ViscousNeighbour nbs[6];
            viscous_neighbours(c, i, j, k, ea + ss.at(i, j, k), est, nbs);
            double diag = m + bf;
            nc          = 1;
            if (!p_.viscous_implicit) {
              vals[0] = diag; // explicit viscosity: only the mass and the drag are implicit
              PetscCall(mslots_.set(Am_, row, nc, cols, vals, ADD_VALUES));
              continue;
            }
            for (auto &nb : nbs) {
              if (nb.kind == NB_UNKNOWN) {
                diag += nb.a;
                cols[nc] = {nb.J[2], nb.J[1], nb.J[0], c};
                vals[nc] = -nb.a;
                ++nc;
              } else if (nb.kind == NB_KNOWN) diag += nb.a;
              else if (nb.kind == NB_REFLECT) {
                // quadratic ghost u_g = (8 u_b - 6 u_P + u_opp)/3, u_opp the neighbour away from the wall
                diag += 3.0 * nb.a;
                PetscInt O[3] = {i, j, k};
                for (int e = 0; e < 3; ++e) O[e] += (O[e] - nb.J[e]);
                cols[nc] = {O[2], O[1], O[0], c};
                vals[nc] = -nb.a / 3.0;
                ++nc;
              }
            }
            vals[0] = diag;
          }
          PetscCall(mslots_.set(Am_, row, nc, cols, vals, ADD_VALUES)); // ADD: a column may appear twice
        }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, bfaceloc_, &bface));
  PetscCall(mslots_.end(Am_));
  PetscCall(KSPSetOperators(kspm_, Am_, Am_));
  momentum_dirty_ = false;
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::momentum_rhs(double t, double omega, Vec b)
{
  PetscFunctionBeginUser;
  // Uloc_ holds u^n with its ghosts filled; epsloc_ and the face sources are current
  PetscCall(scalar_to_local(da_s_, Pdyn_, Sloc_));
  const PetscScalar ***eps, ***pd, ****u, ****f;
  PetscScalar ****rhs;
  PetscCall(DMDAVecGetArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecGetArrayRead(da_s_, Sloc_, &pd));
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, fface_, &f));
  PetscCall(DMDAVecGetArrayDOF(da_v_, b, &rhs));
  const double rho = p_.density, dt = p_.dt, bib = p_.ib_stiffness * rho / dt, mu = p_.viscosity;
  // The fluid rows read some forty neighbours each: through flat arrays with fixed strides rather
  // than the DMDA's nested pointers (three dependent loads per value), the same values.
  GhostedStrides sv, ss;
  PetscCall(ghosted_strides(da_v_, &sv));
  PetscCall(ghosted_strides(da_s_, &ss));
  const PetscScalar   *ua = &u[sv.gs[2]][sv.gs[1]][sv.gs[0]][0], *ea = &eps[ss.gs[2]][ss.gs[1]][ss.gs[0]];
  const PetscInt       est[3] = {ss.sx, ss.sy, ss.sz};
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i)
        for (int c = 0; c < 3; ++c) {
          const size_t   l    = lidx(c, i, j, k);
          const PetscInt I[3] = {i, j, k};
          PetscInt       I2[3] = {i, j, k};
          I2[c] += 1;
          const double ef = 0.5 * (eps[k][j][i] + eps[I2[2]][I2[1]][I2[0]]);
          const double m  = rho * ef / dt;
          const double un = u[k][j][i][c];
          double       x[3]; // the point's position: only the wall and solid rows need it
          if (type_[l] == WALL || type_[l] == SOLID) position(c, i, j, k, x);
          if (type_[l] == WALL) {
            double ub[3];
            boundary_value(t + dt, omega, x, ub);
            rhs[k][j][i][c] = ub[c];
            continue;
          }
          if (type_[l] == SOLID) {
            double us[3];
            solid_velocity(omega, x, us);
            rhs[k][j][i][c] = m * un + bib * us[c];
            continue;
          }
          if (type_[l] == FORCING) {
            const Forcing &fo = forcing_[forcing_of_[l]];
            double         uw[3] = {0, 0, 0};
            if (fo.outer) drum_.wall_velocity(omega, fo.xw[0], fo.xw[1], uw);
            // Closed projection: the wall row is a given velocity for the projection, built from its
            // partner's projected velocity of the last step. Built from the partner's predicted velocity
            // (implicit, as in the whole projection), the wall flux carried the predictor's -grad p^n,
            // the projection answered that flux with a pressure increment, and the next predictor carried
            // it back: a loop between wall rows and pressure that some grids amplify (a lone settling
            // grain drove the liquid of the 25 x 25 sections unstable; tests/coupling/lone_grain_grids.sh).
            // Lagging the partner by one step is first order in time, like the scheme.
            const double uf = p_.ib_closed_projection ? fo.w * u[k + fo.di[2]][j + fo.di[1]][i + fo.di[0]][c] : 0.0;
            rhs[k][j][i][c] = m * un + bib * ((1.0 - fo.w) * uw[c] + uf);
            continue;
          }
          // fluid point
          const PetscScalar *uc = ua + sv.at(i, j, k), *epc = ea + ss.at(i, j, k);
          auto U = [&](int cc, PetscInt di, PetscInt dj, PetscInt dk) { return (double)uc[sv.off(di, dj, dk) + cc]; };
          auto E = [&](PetscInt di, PetscInt dj, PetscInt dk) { return (double)epc[ss.off(di, dj, dk)]; };
          PetscInt ec[3] = {0, 0, 0};
          ec[c]          = 1;
          double r       = m * un - ef * (pd[I2[2]][I2[1]][I2[0]] - pd[k][j][i]) / h_[c];
          r += f[k][j][i][c];
          double A = 0.0, T = 0.0;
          for (int d = 0; d < 3; ++d) {
            PetscInt ed[3] = {0, 0, 0};
            ed[d]          = 1;
            double Vp, Vm;
            if (d == c) {
              Vp = 0.5 * (un + U(c, ec[0], ec[1], ec[2]));
              Vm = 0.5 * (U(c, -ec[0], -ec[1], -ec[2]) + un);
            } else {
              Vp = 0.5 * (U(d, 0, 0, 0) + U(d, ec[0], ec[1], ec[2]));
              Vm = 0.5 * (U(d, -ed[0], -ed[1], -ed[2]) + U(d, ec[0] - ed[0], ec[1] - ed[1], ec[2] - ed[2]));
            }
            if (p_.advection != Advection::none) {
              const double um2 = U(c, -2 * ed[0], -2 * ed[1], -2 * ed[2]), um1 = U(c, -ed[0], -ed[1], -ed[2]);
              const double up1 = U(c, ed[0], ed[1], ed[2]), up2 = U(c, 2 * ed[0], 2 * ed[1], 2 * ed[2]);
              const double qp = face_value(p_.advection, um1, un, up1, up2, Vp);
              const double qm = face_value(p_.advection, um2, um1, un, up1, Vm);
              A += (Vp * qp - Vm * qm - un * (Vp - Vm)) / h_[d];
            }
            // explicit transpose part of div(eps tau): d/dx_d (eps mu du_d/dx_c)
            if (d == c) {
              T += (E(ec[0], ec[1], ec[2]) * (U(c, ec[0], ec[1], ec[2]) - un) - E(0, 0, 0) * (un - U(c, -ec[0], -ec[1], -ec[2]))) * mu / (h_[c] * h_[c]);
            } else {
              const double ep = 0.25 * (E(0, 0, 0) + E(ec[0], ec[1], ec[2]) + E(ed[0], ed[1], ed[2]) + E(ec[0] + ed[0], ec[1] + ed[1], ec[2] + ed[2]));
              const double em = 0.25 * (E(0, 0, 0) + E(ec[0], ec[1], ec[2]) + E(-ed[0], -ed[1], -ed[2]) + E(ec[0] - ed[0], ec[1] - ed[1], ec[2] - ed[2]));
              T += (ep * (U(d, ec[0], ec[1], ec[2]) - U(d, 0, 0, 0)) - em * (U(d, ec[0] - ed[0], ec[1] - ed[1], ec[2] - ed[2]) - U(d, -ed[0], -ed[1], -ed[2]))) * mu / (h_[c] * h_[d]);
            }
          }
          // the deviatoric part of the stress, -(2/3) d/dx_c (eps mu div u): the interstitial velocity is
          // not solenoidal where eps varies (the header: viscous_stress_divergence, the same stress)
          auto div_cell = [&](PetscInt oi, PetscInt oj, PetscInt ok) {
            double dv = 0.0;
            for (int d = 0; d < 3; ++d) {
              PetscInt ed[3] = {0, 0, 0};
              ed[d]          = 1;
              dv += (U(d, oi, oj, ok) - U(d, oi - ed[0], oj - ed[1], ok - ed[2])) / h_[d];
            }
            return dv;
          };
          T -= 2.0 / 3.0 * mu * (E(ec[0], ec[1], ec[2]) * div_cell(ec[0], ec[1], ec[2]) - E(0, 0, 0) * div_cell(0, 0, 0)) / h_[c];
          r += -rho * ef * A + T;
          if (!p_.viscous_implicit) {
            // explicit viscosity on u^n; the ghosts already hold the wall values (same quadratic
            // ghost as the implicit rows, so the steady states of the two schemes coincide)
            ViscousNeighbour nbs[6];
            viscous_neighbours(c, I[0], I[1], I[2], epc, est, nbs);
            for (auto &nb : nbs) r += nb.a * (u[nb.J[2]][nb.J[1]][nb.J[0]][c] - un);
            rhs[k][j][i][c] = r;
            continue;
          }
          // known wall values enter only next to the box walls and the caps
          const bool near_wall = I[0] == 0 || I[1] == 0 || I[2] == 0 || I[0] >= n_[0] - 2 || I[1] >= n_[1] - 2 || I[2] >= n_[2] - 2;
          if (!near_wall) {
            rhs[k][j][i][c] = r;
            continue;
          }
          ViscousNeighbour nbs[6];
          viscous_neighbours(c, I[0], I[1], I[2], epc, est, nbs);
          for (auto &nb : nbs) {
            if (nb.kind == NB_KNOWN || nb.kind == NB_REFLECT) {
              double ub[3];
              boundary_value(t + dt, omega, nb.xb, ub);
              r += (nb.kind == NB_KNOWN ? 1.0 : 8.0 / 3.0) * nb.a * ub[c];
            }
          }
          rhs[k][j][i][c] = r;
        }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecRestoreArrayRead(da_s_, Sloc_, &pd));
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, fface_, &f));
  PetscCall(DMDAVecRestoreArrayDOF(da_v_, b, &rhs));
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------------------------------------
// the predictor

PetscErrorCode FluidSolver::predict(double t, double omega)
{
  PetscFunctionBeginUser;
  const double dt = p_.dt;
  PetscCall(PetscLogStagePush(stage_momentum));
  PetscCall(PetscLogEventBegin(event_momentum, 0, 0, 0, 0));
  if (momentum_dirty_) PetscCall(assemble_momentum());
  PetscCall(DMGlobalToLocal(da_v_, U_, INSERT_VALUES, Uloc_));
  PetscCall(fill_ghosts(Uloc_, t + dt, omega));
  PetscCall(momentum_rhs(t, omega, bm_));
  PetscCall(VecCopy(U_, Ustar_));
  PetscCall(KSPSolve(kspm_, bm_, Ustar_));
  PetscCall(check_ksp(kspm_, "momentum"));
  PetscCall(KSPGetIterationNumber(kspm_, &stats_.momentum_its));
  PetscCall(PetscLogEventEnd(event_momentum, 0, 0, 0, 0));
  PetscCall(PetscLogStagePop());
  PetscFunctionReturn(0);
}

} // namespace tumbler::fluid
