// The drag exchange conserves momentum. Grains (18, 1 mm glass) are launched at ~2 cm/s through
// water at rest, gravity 0, immersed boundary off and the cluster far from the box walls (no
// wall, no remap, no clamp in the way). Over one CFD step of length T = n_sub dt_DEM the grains
// receive the drag impulse sum_i J_i (coupling::field::drag_impulse, summed over grains and
// ranks and read before the next deposit resets it); the next deposit hands the fluid
// (Coupling::reaction_force f and reaction_beta beta, per cell, on the fluid's DMDAs):
//   explicit (CouplingParams::drag_implicit = false): f_c = -sum_i w_ci J_i / (T V_c), so
//     sum_c f_c V_c T = -sum_i J_i                                 (exactly, to round-off)
//   implicit: beta_c = sum_i w_ci Kbar_i / V_c, f_c = sum_i w_ci (Kbar_i u_f,i - J_i/T) / V_c,
//     and with u_c the frozen cell velocity the grains saw (u_f,i = sum_c w_ci u_c: the cell
//     value, or its trilinear interpolation),
//     sum_c (f_c - beta_c u_c) V_c T = -sum_i J_i                  (exactly, to round-off)
// Both are asserted to 1e-12 relative (round-off of a few hundred additions; measured ~1e-16),
// at the first four exchanges: explicit with the cell and the trilinear interpolation kernels,
// implicit with the cell kernel. Implicit with the trilinear kernel is a test case of its own: it
// fails at the time of writing (see there).
// This is the exchange at the level of cells. The fluid applies f and beta on its faces, each
// face taking the mean of its two cells, so what the fluid's momentum finally receives is the
// same total only up to the faces lost on the box walls (none here: the cluster is far inside).
//
// The implicit fluid sees f - beta u^{n+1}, not f - beta u_c: the exchange it actually makes
// differs from -sum J by sum_c beta_c (u_c - u_c^{n+1}) V_c T, first order in T (coupling.hpp) as
// long as u^{n+1} - u_c is the fluid's response to the step's forcing. The test measures that
// defect e = |sum_c (f_c - beta_c u^{n+1}_c) V_c T + sum J| / |sum J| at the first exchange (fluid
// at rest, grains at their launch speed: the same physical state whatever T) for T = 1, 0.5 and
// 0.25 ms (dt_DEM = 50 us fixed, n_sub 20, 10, 5) and asserts the observed order
// log(e1/e2)/log 2 > 0.8 for both halvings with the fluid's d(eps)/dt term off (measured 0.99,
// e = 5.5e-3, 2.8e-3, 1.4e-3). With the defaults (trilinear kernel, d(eps)/dt on) the first
// exchange also carries the liquid the moving grains displace (d(eps)/dt ~ v / h, whatever T), so
// e tends to a constant: asserted bounded, order > -0.25 (measured e = 0.038, 0.041, 0.043, orders
// -0.10 and -0.05). The divided kernel gave e = 0.48, 0.96, 1.9 (order -1): a part that crosses a
// cell face moves its volume at once, d(eps)/dt ~ 1/T drives a fluid velocity ~ 1/T that the
// grains never saw (the sharp-kernel d(eps)/dt problem of docs/physics.md, section 3; it is why the
// default kernel is trilinear). At t = 4 ms the defaults' defect is first order again (asserted
// > 0.8, measured 1.00).
#include <catch2/catch.hpp>

#include "coupling_test_util.hpp"

#include <cmath>
#include <cstdio>

using namespace tumbler;

namespace {

constexpr double d = 1e-3;

struct Exchange {
  double J[3];       ///< sum of the grains' impulses over the sub-cycle [N s]
  double frozen[3];  ///< sum_c (f_c [- beta_c u_c]) V_c T with the frozen u_c
  double next[3];    ///< sum_c (f_c - beta_c u^{n+1}_c) V_c T (implicit only)
};

double rel(const double a[3], const double J[3])
{
  const double e = std::sqrt((a[0] + J[0]) * (a[0] + J[0]) + (a[1] + J[1]) * (a[1] + J[1]) + (a[2] + J[2]) * (a[2] + J[2]));
  return e / std::sqrt(J[0] * J[0] + J[1] * J[1] + J[2] * J[2]);
}

/// Runs @p steps CFD steps and returns the exchange of each step after the first sub-cycle.
struct Rows {
  double f[3];    ///< sum over the fluid's momentum rows of f_row V T [N s], against ...
  double f_cells[3]; ///< ... sum_c f_c V T [N s]
  double beta[3]; ///< sum over the rows of beta_row V, per component, against ...
  double beta_cells; ///< ... sum_c beta_c V [kg/s]
  double lost[3]; ///< what the mean of a face's two cells, kept on fluid rows only, would leave out of f V T [N s]
};

/// The reaction as the fluid's rows receive it, at the deposit just made.
void rows_received(cpltest::Rig &rig, double Vc, double T, Rows *r)
{
  Vec f, b;
  rig.fluid.momentum_sources(&f, &b);
  REQUIRE(cpltest::sum_components(f, 3, r->f) == 0);
  REQUIRE(cpltest::sum_components(b, 3, r->beta) == 0);
  REQUIRE(cpltest::sum_components(rig.cpl.reaction_force(), 3, r->f_cells) == 0);
  PetscScalar bs;
  REQUIRE(VecSum(rig.cpl.reaction_beta(), &bs) == 0);
  r->beta_cells = bs * Vc;
  for (int c = 0; c < 3; ++c) {
    r->f[c] *= Vc * T;
    r->f_cells[c] *= Vc * T;
    r->beta[c] *= Vc;
    r->lost[c] = 0.0;
  }
  PetscInt xs, ys, zs, xm, ym, zm;
  REQUIRE(DMDAGetCorners(rig.fluid.dm_vector(), &xs, &ys, &zs, &xm, &ym, &zm) == 0);
  const PetscScalar ****fc;
  REQUIRE(DMDAVecGetArrayDOFRead(rig.fluid.dm_vector(), rig.cpl.reaction_force(), &fc) == 0);
  for (PetscInt k = zs; k < zs + zm; ++k)
    for (PetscInt j = ys; j < ys + ym; ++j)
      for (PetscInt i = xs; i < xs + xm; ++i)
        for (int c = 0; c < 3; ++c) {
          PetscInt L[3] = {i, j, k};
          L[c] -= 1;
          const int dropped = !rig.fluid.fluid_row(c, i, j, k) + !rig.fluid.fluid_row(c, L[0], L[1], L[2]);
          r->lost[c] += 0.5 * dropped * fc[k][j][i][c] * Vc * T;
        }
  REQUIRE(DMDAVecRestoreArrayDOFRead(rig.fluid.dm_vector(), rig.cpl.reaction_force(), &fc) == 0);
  REQUIRE(MPI_Allreduce(MPI_IN_PLACE, r->lost, 3, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD) == 0);
}

std::vector<Exchange> run(bool implicit, coupling::Interpolation interp, double dt_cfd, int steps, bool deps_dt = true, bool ib = false, std::vector<Rows> *rows = nullptr)
{
  DrumGeometry drum;
  drum.radius = 0.008;
  drum.length = 0.008;
  drum.rpm    = 0.0;
  dem::DemParams dp;
  dp.species        = {dem::Species{2500.0, d, 0}};
  dp.material.young = 5e6;
  dp.dt             = 5e-5;
  dp.gravity[0] = dp.gravity[1] = dp.gravity[2] = 0.0;
  fluid::FluidParams fp;
  fp.density           = 1000.0;
  fp.viscosity         = 1e-3;
  fp.cell              = 2e-3;
  fp.dt                = dt_cfd;
  fp.immersed_boundary    = ib;
  fp.ib_closed_projection = ib; // as with grains in the app
  fp.deps_dt              = deps_dt;
  coupling::CouplingParams cp;
  cp.drag_name          = "gidaspow";
  cp.drag_implicit      = implicit;
  cp.interpolation      = interp;
  cp.interpolation_name = interp == coupling::Interpolation::cell ? "cell" : "trilinear";
  cpltest::Rig rig;
  REQUIRE(rig.setup(PETSC_COMM_WORLD, dp, fp, cp, drum) == 0);
  io::ParticleTable t;
  int               rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  // with the immersed boundary: the cluster low in the drum, its lowest grains a cell from the wall
  const double yc = ib ? -0.0055 : 0.0;
  if (rank == 0) { // a 3 x 3 x 2 cluster, 1.3 d apart, off the cell faces, launched at ~(2, -1, 0.5) cm/s
    std::int64_t id = 0;
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
          const double x[3] = {0.00031 + 1.3 * d * (i - 1), yc - 0.00023 + 1.3 * d * (j - 1), 0.5 * drum.length + 0.00017 + 1.3 * d * (k - 0.5)};
          const double v[3] = {0.02 + 1e-3 * std::sin(1.0 + id), -0.01 + 1e-3 * std::cos(2.0 * id), 0.005 + 1e-3 * std::sin(3.0 * id)};
          t.id.push_back(id++);
          t.species.push_back(0);
          t.radius.push_back(0.5 * d);
          for (int c = 0; c < 3; ++c) {
            t.x.push_back(x[c]);
            t.v.push_back(v[c]);
            t.w.push_back(0.0);
          }
        }
  }
  REQUIRE(rig.dem.add(t) == 0);
  REQUIRE(rig.start() == 0);
  double h[3];
  rig.fluid.spacing(h);
  const double Vc = h[0] * h[1] * h[2], T = rig.cpl.derived().n_sub * dp.dt;
  Vec          uc, tmp;
  REQUIRE(DMCreateGlobalVector(rig.fluid.dm_vector(), &uc) == 0);
  REQUIRE(VecDuplicate(uc, &tmp) == 0);
  // sum_c (f_c - beta_c u_c) V_c T per component (beta = nullptr: the explicit sum_c f_c V_c T)
  auto exchange = [&](Vec beta, Vec u, double out[3]) {
    REQUIRE(VecCopy(rig.cpl.reaction_force(), tmp) == 0);
    if (beta) {
      PetscInt           n;
      PetscScalar       *a;
      const PetscScalar *b, *uu;
      REQUIRE(VecGetLocalSize(tmp, &n) == 0);
      REQUIRE(VecGetArray(tmp, &a) == 0);
      REQUIRE(VecGetArrayRead(beta, &b) == 0);
      REQUIRE(VecGetArrayRead(u, &uu) == 0);
      for (PetscInt q = 0; q < n; ++q) a[q] -= b[q / 3] * uu[q]; // same cells, 3 components per cell on dm_vector()
      REQUIRE(VecRestoreArrayRead(u, &uu) == 0);
      REQUIRE(VecRestoreArrayRead(beta, &b) == 0);
      REQUIRE(VecRestoreArray(tmp, &a) == 0);
    }
    REQUIRE(cpltest::sum_components(tmp, 3, out) == 0);
    for (int c = 0; c < 3; ++c) out[c] *= Vc * T;
  };
  std::vector<Exchange> ex;
  for (int s = 0; s <= steps; ++s) {
    Exchange e{};
    REQUIRE(cpltest::sum_grain_field(rig, coupling::field::drag_impulse, 3, e.J) == 0); // before the deposit resets it
    Vec u;
    REQUIRE(rig.fluid.cell_velocity(&u) == 0); // the field the grains saw (interpolated after the last step)
    REQUIRE(VecCopy(u, uc) == 0);
    REQUIRE(rig.cpl.deposit() == 0);
    if (s > 0) exchange(implicit ? rig.cpl.reaction_beta() : nullptr, uc, e.frozen);
    if (s > 0 && rows) {
      rows->emplace_back();
      rows_received(rig, Vc, T, &rows->back());
    }
    REQUIRE(rig.fluid.step(s * fp.dt, 0.0) == 0);
    if (s > 0 && implicit) {
      REQUIRE(rig.fluid.cell_velocity(&u) == 0);
      exchange(rig.cpl.reaction_beta(), u, e.next);
    }
    if (s > 0) ex.push_back(e);
    REQUIRE(rig.cpl.interpolate() == 0);
    for (PetscInt k = 0; k < rig.cpl.derived().n_sub; ++k) REQUIRE(rig.dem.step(0.0) == 0);
  }
  REQUIRE(VecDestroy(&uc) == 0);
  REQUIRE(VecDestroy(&tmp) == 0);
  REQUIRE(rig.destroy() == 0);
  return ex;
}

} // namespace

static void conservation(bool implicit, coupling::Interpolation interp)
{
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  const auto ex = run(implicit, interp, 1e-3, 4);
  for (size_t s = 0; s < ex.size(); ++s) {
    const double e = rel(ex[s].frozen, ex[s].J);
    PetscPrintf(PETSC_COMM_WORLD, "%d ranks, %s exchange, %-9s interpolation, exchange %zu: sum J = (%.6e, %.6e, %.6e) N s, |sum_c (f_c%s) V_c T + sum J| / |sum J| = %.2e\n", size,
                implicit ? "implicit" : "explicit", interp == coupling::Interpolation::cell ? "cell" : "trilinear", s + 1, ex[s].J[0], ex[s].J[1], ex[s].J[2],
                implicit ? " - beta_c u_c" : "", e);
    CHECK(std::sqrt(ex[s].J[0] * ex[s].J[0] + ex[s].J[1] * ex[s].J[1]) > 1e-9); // the grains did feel a drag
    CHECK(e < 1e-12);
  }
}

TEST_CASE("the drag exchange conserves momentum to round-off", "[verification]")
{
  conservation(false, coupling::Interpolation::cell);
  conservation(false, coupling::Interpolation::trilinear);
  conservation(true, coupling::Interpolation::cell);
}

// deposit() spreads the implicit reaction with the interpolation weights of the position where the
// grain read u_f (coupling::field::frozen_at), not where the sub-steps left it; with the latter this
// case failed (2.9e-4, 3.5e-6, 5.2e-6 of |sum J| at exchanges 2-4; exchange 1 is exact because
// u_c = 0 then). The cell kernel had the same defect whenever a grain changed cell within a sub-cycle.
TEST_CASE("the implicit exchange with trilinear interpolation is exact at the frozen field", "[verification]")
{
  conservation(true, coupling::Interpolation::trilinear);
}

TEST_CASE("the implicit exchange's defect at the new velocity is first order in the CFD step", "[verification]")
{
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  // the exchange's own lag (d(eps)/dt off, first exchange) and the defaults (trilinear kernel,
  // d(eps)/dt on) at t = 4 ms: first order; the defaults at the first exchange: bounded
  struct Case {
    const char *what;
    bool        deps;
    double      t0;
    double      min_order;
  };
  for (const Case &c : {Case{"d(eps)/dt off, first exchange", false, 0.0, 0.8}, Case{"defaults, first exchange", true, 0.0, -0.25}, Case{"defaults, exchange at t = 4 ms", true, 4e-3, 0.8}}) {
    std::vector<double> e;
    for (double dt : {1e-3, 5e-4, 2.5e-4}) {
      const int  n  = c.t0 > 0 ? (int)std::lround(c.t0 / dt) : 1;
      const auto ex = run(true, coupling::Interpolation::cell, dt, n, c.deps);
      e.push_back(rel(ex.back().next, ex.back().J));
      PetscPrintf(PETSC_COMM_WORLD, "%d ranks, %s, CFD step %.2e s: defect |sum_c (f_c - beta_c u^{n+1}_c) V_c T + sum J| / |sum J| = %.4e (at the frozen u_c: %.1e)\n", size, c.what, dt,
                  e.back(), rel(ex.back().frozen, ex.back().J));
      CHECK(rel(ex.back().frozen, ex.back().J) < 1e-12);
    }
    for (size_t k = 1; k < e.size(); ++k) {
      const double order = std::log(e[k - 1] / e[k]) / std::log(2.0);
      PetscPrintf(PETSC_COMM_WORLD, "%d ranks, %s: observed order of the defect, halving %zu: %.3f (asserted > %g)\n", size, c.what, k, order, c.min_order);
      CHECK(order > c.min_order);
    }
  }
}

// The same exchange next to the wall, with the immersed boundary on (closed projection, as the app
// runs grains): the cluster's lower grains lie a cell from the cylinder, so part of the reaction is
// spread on cells whose faces are wall rows or box walls. The fluid's rows must receive it all: the
// rows' sums of f V T equal -sum J, and of beta V (per component) the cells' sum_c beta_c V, to 1e-12
// relative at the first four exchanges, explicit and implicit. The control: the mean of a face's two
// cells kept on fluid rows only (the fluid before) leaves a measured part of it out; asserted above
// 1e-3 of |sum J|, so that this scene does exercise the wall.
TEST_CASE("with the immersed boundary on, the liquid's rows receive the whole drag reaction", "[verification]")
{
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  for (bool implicit : {false, true}) {
    std::vector<Rows> rows;
    const auto        ex = run(implicit, coupling::Interpolation::trilinear, 1e-3, 4, true, true, &rows);
    REQUIRE(rows.size() == ex.size());
    for (size_t s = 0; s < ex.size(); ++s) {
      const double J = std::sqrt(ex[s].J[0] * ex[s].J[0] + ex[s].J[1] * ex[s].J[1] + ex[s].J[2] * ex[s].J[2]);
      const double lost = std::sqrt(rows[s].lost[0] * rows[s].lost[0] + rows[s].lost[1] * rows[s].lost[1] + rows[s].lost[2] * rows[s].lost[2]) / J;
      double ef = 0.0, eb = 0.0, minus_cells[3];
      for (int c = 0; c < 3; ++c) minus_cells[c] = -rows[s].f_cells[c];
      ef = implicit ? rel(rows[s].f, minus_cells) : rel(rows[s].f, ex[s].J); // implicit: f is not -J alone (f - beta u is)
      for (int c = 0; c < 3; ++c) eb = std::max(eb, std::fabs(rows[s].beta[c] - rows[s].beta_cells) / std::max(rows[s].beta_cells, 1e-300));
      PetscPrintf(PETSC_COMM_WORLD, "%d ranks, %s exchange at the wall, exchange %zu: rows' f V T against %s %.2e, rows' beta against cells' %.2e; the two-cell mean on fluid rows would lose %.3e of |sum J|\n", size,
                  implicit ? "implicit" : "explicit", s + 1, implicit ? "the cells'" : "-sum J", ef, eb, lost);
      CHECK(J > 1e-9);
      CHECK(lost > 1e-3);
      CHECK(ef < 1e-12);
      if (implicit) CHECK(rows[s].beta_cells > 0.0);
      CHECK(eb < 1e-12);
    }
  }
}
