// Fluid projection: the pressure operator, div(eps u), the pressure solve and velocity correction, and step().
// The schemes and their orders are stated in include/tumbler/fluid/fluid_solver.hpp.
#include "fluid_stencil.hpp"
#include "tumbler/config/error.hpp"

#include <algorithm>
#include <cmath>

namespace tumbler::fluid {

using namespace detail;

PetscErrorCode FluidSolver::assemble_pressure()
{
  PetscFunctionBeginUser;
  const PetscScalar ***eps, ****bface, ***mob = nullptr;
  PetscCall(DMDAVecGetArrayRead(da_s_, epsloc_, &eps));
  if (mobloc_) PetscCall(DMDAVecGetArrayRead(da_s_, mobloc_, &mob));
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, bcorrloc_, &bface));
  PetscCall(pslots_.begin(Ap_)); // after the first assembly: in place (MatrixSlots)
  const double V = h_[0] * h_[1] * h_[2];
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
        MatStencil  row = {k, j, i, 0}, cols[7];
        PetscScalar vals[7];
        PetscInt    nc   = 1;
        double      diag = 0.0;
        for_each_coupled_face(i, j, k, [&](int d, const PetscInt *J, const PetscInt *F) {
          const double ef = 0.5 * (eps[k][j][i] + eps[J[2]][J[1]][J[0]]), bf = bface[F[2]][F[1]][F[0]][d];
          const double qf = mob ? 0.5 * (mob[k][j][i] + mob[J[2]][J[1]][J[0]]) : 0.0; // the grains' share (set_solid_mobility)
          const double c  = (ef * drag_factor(ef, bf) + p_.density * qf) * V / (h_[d] * h_[d]);
          diag += c;
          cols[nc] = {J[2], J[1], J[0], 0};
          vals[nc] = -c;
          ++nc;
        });
        cols[0] = row;
        vals[0] = nc == 1 ? 1.0 : diag; // a cell the wall rows cut off: phi = 0 there
        PetscCall(pslots_.set(Ap_, row, nc, cols, vals, INSERT_VALUES));
      }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, epsloc_, &eps));
  if (mobloc_) PetscCall(DMDAVecRestoreArrayRead(da_s_, mobloc_, &mob));
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, bcorrloc_, &bface));
  PetscCall(pslots_.end(Ap_));
  PetscCall(KSPSetOperators(kspp_, Ap_, Ap_));
  pressure_dirty_ = false;
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::divergence(Vec U, Vec div, double t, double omega)
{
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocal(da_v_, U, INSERT_VALUES, Uloc_));
  PetscCall(fill_ghosts(Uloc_, t, omega));
  const PetscScalar ***eps, ****u;
  PetscScalar ***dv;
  PetscCall(DMDAVecGetArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecGetArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(DMDAVecGetArray(da_s_, div, &dv));
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
        double s = 0.0;
        for (int c = 0; c < 3; ++c) {
          PetscInt P[3] = {i, j, k}, M[3] = {i, j, k};
          P[c] += 1;
          M[c] -= 1;
          const double e0 = eps[k][j][i], ep = eps[P[2]][P[1]][P[0]], em = eps[M[2]][M[1]][M[0]];
          // The box's side walls lie in the rotating solid (the drum touches them at four points):
          // its rigid velocity crosses them in on one cell and out on the next, which cancels only
          // with one fluid fraction along the wall, so the wall faces take eps = 1.
          const bool   side = p_.immersed_boundary && c < 2;
          const double fp = side && P[c] >= n_[c] ? 1.0 : 0.5 * (e0 + ep), fm = side && M[c] < 0 ? 1.0 : 0.5 * (e0 + em);
          s += (fp * u[k][j][i][c] - fm * u[M[2]][M[1]][M[0]][c]) / h_[c];
        }
        dv[k][j][i] = s;
      }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, epsloc_, &eps));
  PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, Uloc_, &u));
  PetscCall(DMDAVecRestoreArray(da_s_, div, &dv));
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::check_ksp(KSP ksp, const char *name)
{
  PetscFunctionBeginUser;
  KSPConvergedReason reason;
  PetscCall(KSPGetConvergedReason(ksp, &reason));
  if (reason < 0) {
    KSPType  kt;
    PCType   pt;
    PC       pc;
    PetscInt its;
    PetscCall(KSPGetType(ksp, &kt));
    PetscCall(KSPGetPC(ksp, &pc));
    PetscCall(PCGetType(pc, &pt));
    PetscCall(KSPGetIterationNumber(ksp, &its));
    // a brief report, as the other unstable stops (the reason is the same on every rank)
    TUMBLER_CHECK_INPUT(false, "unstable run: the fluid %s solve of the step ending at t = %g s (KSP prefix %s_, %s + %s) diverged: %s after %" PetscInt_FMT
                        " iterations; lower -fluid_dt, or see -%s_ksp_* and -%s_pc_* (-help)",
                        name, t_last_, name, kt, pt, KSPConvergedReasons[reason], its, name, name);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode FluidSolver::update_pressure_total()
{
  PetscFunctionBeginUser;
  const PetscScalar ***pd;
  PetscScalar ***pt;
  PetscCall(DMDAVecGetArrayRead(da_s_, Pdyn_, &pd));
  PetscCall(DMDAVecGetArray(da_s_, P_, &pt));
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
        double x[3];
        cell_centre(i, j, k, x);
        double hyd = 0.0;
        for (int d = 0; d < 3; ++d) hyd += p_.density * g_[d] * (x[d] - xc_[d]);
        pt[k][j][i] = pd[k][j][i] + hyd;
      }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, Pdyn_, &pd));
  PetscCall(DMDAVecRestoreArray(da_s_, P_, &pt));
  PetscFunctionReturn(0);
}

// The solid volume flux the grains' answer to phi carries, dt div(q grad phi) with q = sum_i w V_i^2 / m_i / V
// on each face the pressure operator couples (the same faces and face mean as assemble_pressure),
// taken from *div: with the solids correction the projection makes div(eps u) + d(eps)/dt equal to it.
// Sloc_ holds phi with its ghosts (project).
PetscErrorCode FluidSolver::subtract_solids_flux(Vec div)
{
  PetscFunctionBeginUser;
  const PetscScalar ***ph, ***mob;
  PetscScalar ***dv;
  PetscCall(DMDAVecGetArrayRead(da_s_, Sloc_, &ph));
  PetscCall(DMDAVecGetArrayRead(da_s_, mobloc_, &mob));
  PetscCall(DMDAVecGetArray(da_s_, div, &dv));
  for (PetscInt k = zs_; k < zs_ + zm_; ++k)
    for (PetscInt j = ys_; j < ys_ + ym_; ++j)
      for (PetscInt i = xs_; i < xs_ + xm_; ++i) {
        double s = 0.0;
        for_each_coupled_face(i, j, k, [&](int d, const PetscInt *J, const PetscInt *) {
          s += 0.5 * (mob[k][j][i] + mob[J[2]][J[1]][J[0]]) * (ph[J[2]][J[1]][J[0]] - ph[k][j][i]) / (h_[d] * h_[d]);
        });
        dv[k][j][i] -= p_.dt * s;
      }
  PetscCall(DMDAVecRestoreArrayRead(da_s_, Sloc_, &ph));
  PetscCall(DMDAVecRestoreArrayRead(da_s_, mobloc_, &mob));
  PetscCall(DMDAVecRestoreArray(da_s_, div, &dv));
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------------------------------------
// the step

// Pressure solve and velocity correction: u = u* - a dt/rho grad phi, p_dyn += phi; fills the step's
// continuity stats and the CFL.
PetscErrorCode FluidSolver::project(double t, double omega)
{
  PetscFunctionBeginUser;
  const double rho = p_.density, dt = p_.dt, V = h_[0] * h_[1] * h_[2];
  PetscCall(PetscLogStagePush(stage_pressure));
  PetscCall(PetscLogEventBegin(event_pressure, 0, 0, 0, 0));
  if (pressure_dirty_) PetscCall(assemble_pressure());
  PetscCall(divergence(Ustar_, div_, t + dt, omega));
  // rhs of -div(eps grad phi) V = -(rho/dt) V (div(eps u*) + d(eps)/dt)
  PetscCall(VecCopy(div_, bp_));
  if (p_.deps_dt) {
    PetscCall(VecAXPY(bp_, 1.0 / dt, eps_));
    PetscCall(VecAXPY(bp_, -1.0 / dt, eps_old_));
  }
  if (Dtransfer_) { // closed: the band's defect to the liquid next to it, zero on the band (phi = 0 there)
    PetscCall(MatMult(Dtransfer_, bp_, defect_));
    PetscCall(VecCopy(defect_, bp_));
  }
  PetscCall(VecNorm(bp_, NORM_INFINITY, &stats_.div_star_max));
  PetscCall(VecScale(bp_, -rho * V / dt));
  PetscCall(MatNullSpaceRemove(nullsp_, bp_));
  PetscCall(VecSet(phi_, 0.0));
  if (p_.pressure_pc_lag > 1) PetscCall(KSPSetReusePreconditioner(kspp_, pressure_solves_++ % p_.pressure_pc_lag ? PETSC_TRUE : PETSC_FALSE)); // 1: as PETSc options say
  PetscCall(KSPSolve(kspp_, bp_, phi_));
  PetscCall(check_ksp(kspp_, "pressure"));
  PetscCall(KSPGetIterationNumber(kspp_, &stats_.pressure_its));
  PetscCall(MatNullSpaceRemove(nullsp_, phi_));
  PetscCall(PetscLogEventEnd(event_pressure, 0, 0, 0, 0));

  PetscCall(PetscLogEventBegin(event_project, 0, 0, 0, 0));
  PetscCall(scalar_to_local(da_s_, phi_, Sloc_));
  {
    const PetscScalar ***ph, ****us, ***ep, ****be;
    PetscScalar ****u;
    PetscCall(DMDAVecGetArrayRead(da_s_, epsloc_, &ep));
    PetscCall(DMDAVecGetArrayDOFRead(da_v_, bcorrloc_, &be));
    PetscCall(DMDAVecGetArrayRead(da_s_, Sloc_, &ph));
    PetscCall(DMDAVecGetArrayDOFRead(da_v_, Ustar_, &us));
    PetscCall(DMDAVecGetArrayDOF(da_v_, U_, &u));
    double   cfl = 0.0;
    PetscInt at[4] = {0, 0, 0, 0}; // the face with the largest CFL: i, j, k, component
    double   vat   = 0.0;          // and the velocity there
    for (PetscInt k = zs_; k < zs_ + zm_; ++k)
      for (PetscInt j = ys_; j < ys_ + ym_; ++j)
        for (PetscInt i = xs_; i < xs_ + xm_; ++i)
          for (int c = 0; c < 3; ++c) {
            PetscInt I2[3] = {i, j, k};
            I2[c] += 1;
            double v = us[k][j][i][c];
            const unsigned char ty = type_[lidx(c, i, j, k)];
            if (ty != WALL && !(p_.ib_closed_projection && (ty == SOLID || ty == FORCING))) {
              const double ef = 0.5 * (ep[k][j][i] + ep[I2[2]][I2[1]][I2[0]]), bf = be[k][j][i][c];
              v -= dt / rho * drag_factor(ef, bf) * (ph[I2[2]][I2[1]][I2[0]] - ph[k][j][i]) / h_[c];
            }
            u[k][j][i][c] = v;
            if (std::fabs(v) * dt / h_[c] > cfl || !std::isfinite(v)) {
              cfl = std::isfinite(v) ? std::fabs(v) * dt / h_[c] : INFINITY;
              at[0] = i, at[1] = j, at[2] = k, at[3] = c;
              vat = v;
            }
          }
    PetscCall(DMDAVecRestoreArrayRead(da_s_, epsloc_, &ep));
    PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, bcorrloc_, &be));
    PetscCall(DMDAVecRestoreArrayRead(da_s_, Sloc_, &ph));
    PetscCall(DMDAVecRestoreArrayDOFRead(da_v_, Ustar_, &us));
    PetscCall(DMDAVecRestoreArrayDOF(da_v_, U_, &u));
    // the largest CFL and the rank that holds it; where, from that rank (the step fails on it)
    struct {
      double v;
      int    rank;
    } mine{cfl, 0}, top{0, 0};
    PetscCallMPI(MPI_Comm_rank(comm_, &mine.rank));
    PetscCallMPI(MPI_Allreduce(&mine, &top, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm_));
    stats_.cfl = top.v;
    if (!(top.v <= 1.0)) {
      double w[5] = {0, 0, 0, 0, (double)at[3]};
      if (mine.rank == top.rank) {
        cell_centre(at[0], at[1], at[2], w);
        w[at[3]] += 0.5 * h_[at[3]]; // the face on the + side of the cell
        w[3] = vat;
      }
      PetscCallMPI(MPI_Bcast(w, 5, MPI_DOUBLE, top.rank, comm_));
      for (int d = 0; d < 3; ++d) stats_.cfl_at[d] = w[d];
      stats_.cfl_speed     = w[3];
      stats_.cfl_component = (int)w[4];
    }
  }
  PetscCall(VecAXPY(Pdyn_, 1.0, phi_));
  PetscCall(update_pressure_total());
  if (residual_wanted_) { // divergence after projection, with the d(eps)/dt term: zero up to the KSP tolerance
    PetscCall(divergence(U_, div_, t + dt, omega));
    if (p_.deps_dt) {
      PetscCall(VecAXPY(div_, 1.0 / dt, eps_));
      PetscCall(VecAXPY(div_, -1.0 / dt, eps_old_));
    }
    if (mobloc_) PetscCall(subtract_solids_flux(div_)); // the mixture's: the grains carry their share of phi's flux
    if (Dtransfer_) { // the residual of the equation solved: each liquid cell with the band's defect handed to it
      PetscCall(MatMult(Dtransfer_, div_, defect_));
      PetscCall(VecCopy(defect_, div_));
    }
    PetscReal nmax, n2;
    PetscCall(VecNorm(div_, NORM_INFINITY, &nmax));
    PetscCall(VecNorm(div_, NORM_2, &n2));
    stats_.div_max = nmax;
    stats_.div_l2  = n2 * std::sqrt(V / (2.0 * drum_.radius * 2.0 * drum_.radius * drum_.length));
  }
  PetscCall(VecCopy(eps_, eps_old_));
  stepped_ = true;
  PetscCall(PetscLogEventEnd(event_project, 0, 0, 0, 0));
  PetscCall(PetscLogStagePop());
  PetscFunctionReturn(0);
}

// One step: the predictor (fluid_momentum.cpp), then the projection; each in its log stage.
PetscErrorCode FluidSolver::step(double t, double omega)
{
  PetscFunctionBeginUser;
  const double dt = p_.dt;
  t_last_     = t + dt;
  omega_last_ = omega;
  double w0 = MPI_Wtime();
  PetscCall(predict(t, omega));
  double w1 = MPI_Wtime();
  PetscCall(project(t, omega));
  stats_.t_momentum = w1 - w0;
  stats_.t_pressure = MPI_Wtime() - w1;
  // a brief report, as the DEM's unstable stop: what, where and when, on every rank at once
  TUMBLER_CHECK_INPUT(stats_.cfl <= 1.0, "unstable run: the fluid step ending at t = %g s reached CFL |u| dt / h = %g > 1: u_%c = %g m/s on the face at (%g, %g, %g) m (-fluid_dt = %g s); lower -fluid_dt",
                      t + dt, stats_.cfl, "xyz"[stats_.cfl_component], stats_.cfl_speed, stats_.cfl_at[0], stats_.cfl_at[1], stats_.cfl_at[2], dt);
  PetscFunctionReturn(0);
}

} // namespace tumbler::fluid
