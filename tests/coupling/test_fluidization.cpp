// Hindered settling (Richardson-Zaki) through the fixed-bed fluidization balance: for a fixed
// lattice bed of uniform fluid fraction eps (0.85, 0.9, 0.95; Wen-Yu branch of -drag_type
// gidaspow), the superficial upflow U at which the fluid's force on each grain (drag + V(-grad p),
// as the coupling gives it) carries the grain's buoyant weight (rho_p - rho_f) V g is the
// superficial velocity of a suspension settling at that eps (in the frame of the grains the fluid
// streams up through them at U). Fitting U ~ eps^n gives the Richardson-Zaki exponent the drag
// law implies under the coupling's model A.
//
// The exponent, at low Re_p. Let u = U/eps be the interstitial (slip) velocity, n_g = (1-eps)/V
// the grains per volume, K_tot = 3 pi mu d (1 + 0.15 Re^0.687) eps^-3.65 the Wen-Yu K of
// drag_gidaspow.hpp (Re = rho eps d u / mu = rho d U / mu). Model A gives the grain the drag
// K_A u with K_A = eps K_tot (Coupling::coefficient) and the fluid -eps grad p with the reaction:
//   fluid, steady uniform bed:   0 = -eps dp/dy - n_g K_A u        ->  -dp/dy = n_g K_tot u
//   one grain:   F = K_A u + V (-dp/dy) = eps K_tot u + (1-eps) K_tot u = K_tot u
// so the eps of model A and the share of the load that -V grad p carries (1 - eps of it) add up
// to the total-force coefficient of the law again. Balance F = (rho_p - rho_f) V g with
// u = U / eps:
//   3 pi mu d eps^-3.65 U / eps = (rho_p - rho_f) V g   ->   U = v_Stokes eps^4.65
// (v_Stokes = (rho_p - rho_f) g d^2 / (18 mu)): n = 4.65 as Re_p -> 0, the exponent Wen and Yu
// built into their eps^-2.65 (Richardson-Zaki's 4.65 in the viscous regime). Here Re_p = 0.020 to
// 0.034 (mu = 0.05 Pa s, rho_p = 1200 kg/m3, d = 1 mm): the 0.15 Re^0.687 term grows from 1.0 % to
// 1.5 % of K over the three beds and lowers n by about 0.04 (the law's own balance gives 4.611).
// The test asserts the measured n within 10 % of 4.65 (the brief's band; a coupling that dropped
// the eps of model A would give 5.65, one that dropped -V grad p 3.65, both far outside), and,
// tighter, each measured U within 1e-4 of the law's own balance K_tot(eps, Re) U / eps = W solved
// with the law itself (bisection): what separates the two is the steady-state and secant
// tolerances (1e-9, 1e-8) and the KSP tolerances (1e-10); measured: a few 1e-6.
//
// Scene: as test_ergun (immersed boundary off, the box walls are the boundary, gravity 0 in the
// fluid and the DEM, grains held fixed, cpltest::fixed_bed_step), one grain per cell at the cell
// centres over the rows j in [3, 9) of a 12 x 12 x 4 grid, the cell size setting eps. The weight
// (rho_p - rho_f) V g is the target, not a body force: with gravity on, the fluid would only add
// the hydrostatic rho_f g to grad p, i.e. rho_f V g to F, on both sides. Unlike test_ergun the side
// walls move with the local interstitial plug, u_y = U / eps_face(y) (eps_face = the face mean the
// fluid uses), not with U: the steady flow is then the uniform plug from the first step and each
// secant evaluation settles in ~10 CFD steps. With the walls at U the answer is the same to 2e-6
// (at this Re the drag is linear in u and continuity fixes the plane-mean u; only the wall shear,
// small, differs) but the shear layers take 350-530 steps to settle instead of 41-51.
// The force is averaged over the grains of the rows [4, 8) only: the end rows of the bed see the
// face means of eps and beta across the bed's edge (a smaller cell velocity, a -V grad p short by
// about half a face), which a finite bed has and an infinite suspension has not. Averaged over
// every row the balancing U comes out 0.8 % (eps 0.95) to 2.7 % (0.85) high and n = 4.45.
#include <catch2/catch.hpp>

#include "coupling_test_util.hpp"

#include <cmath>
#include <cstdio>

using namespace tumbler;

namespace {

constexpr PetscInt nx = 12, ny = 12, nz = 4, bed_lo = 3, bed_hi = 9;
constexpr double   d = 1e-3, rho_f = 1000.0, rho_p = 1200.0, mu = 0.05, g = 9.81;

struct Result {
  double eps, U, U_law, re;
  int    steps, iters;
};

/// Mean fluid force per grain (J/T + fixed force, y component) over the grains in rows [j0, j1).
double mean_force(cpltest::Rig &rig, double y0, double h, PetscInt j0, PetscInt j1)
{
  const double T = rig.cpl.derived().n_sub * rig.dem.params().dt;
  double      *J, *Ff, *x;
  double       s[2] = {0.0, 0.0};
  DM           sw   = rig.dem.swarm();
  DMSwarmGetField(sw, coupling::field::drag_impulse, nullptr, nullptr, (void **)&J);
  DMSwarmGetField(sw, coupling::field::fixed_force, nullptr, nullptr, (void **)&Ff);
  DMSwarmGetField(sw, DMSwarmPICField_coor, nullptr, nullptr, (void **)&x);
  for (PetscInt i = 0; i < rig.dem.local_count(); ++i) {
    const PetscInt j = (PetscInt)std::floor((x[3 * i + 1] - y0) / h);
    if (j < j0 || j >= j1) continue;
    s[0] += J[3 * i + 1] / T + Ff[3 * i + 1];
    s[1] += 1.0;
  }
  DMSwarmRestoreField(sw, DMSwarmPICField_coor, nullptr, nullptr, (void **)&x);
  DMSwarmRestoreField(sw, coupling::field::fixed_force, nullptr, nullptr, (void **)&Ff);
  DMSwarmRestoreField(sw, coupling::field::drag_impulse, nullptr, nullptr, (void **)&J);
  MPI_Allreduce(MPI_IN_PLACE, s, 2, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  return s[0] / s[1];
}

Result fluidize(double eps_target)
{
  const double V = PETSC_PI * d * d * d / 6.0, W = (rho_p - rho_f) * V * g;
  const double h = std::cbrt(V / (1.0 - eps_target)); // one grain per cell
  DrumGeometry drum;
  drum.radius = 0.5 * nx * h;
  drum.length = nz * h;
  drum.rpm    = 0.0;
  dem::DemParams dp;
  dp.species        = {dem::Species{rho_p, d, 0}};
  dp.material.young = 5e6;
  dp.dt             = 1e-5; // m/K at eps = 0.4 is 1.1e-4 s here (the coupling's start-up check)
  dp.gravity[0] = dp.gravity[1] = dp.gravity[2] = 0.0;
  fluid::FluidParams fp;
  fp.density           = rho_f;
  fp.viscosity         = mu;
  fp.cell              = h;
  fp.dt                = 2e-4;
  fp.immersed_boundary = false;
  coupling::CouplingParams cp;
  cp.drag_name     = "gidaspow";
  cp.voidfrac      = coupling::VoidfracKernel::centre;
  cp.voidfrac_name = "centre";
  cp.interpolation = coupling::Interpolation::cell;
  // the grains are held fixed: the CFD step's bound against their relaxation time (2e-4 s is
  // 1.9 of it here) guards moving grains and does not apply
  cp.max_cfd_dt_over_relaxation = 1e9;
  cpltest::Rig rig;
  REQUIRE(rig.setup(PETSC_COMM_WORLD, dp, fp, cp, drum) == 0);
  PetscInt n[3];
  double   hh[3], c0[3], x0[3];
  rig.fluid.grid_size(n);
  rig.fluid.spacing(hh);
  rig.fluid.cell_centre(0, 0, 0, c0);
  REQUIRE((n[0] == nx && n[1] == ny && n[2] == nz));
  for (int q = 0; q < 3; ++q) x0[q] = c0[q] - 0.5 * hh[q];
  const PetscInt lo[3] = {0, bed_lo, 0}, hi[3] = {nx, bed_hi, nz};
  REQUIRE(rig.dem.add(cpltest::cell_lattice(x0, hh, lo, hi, 1, 0.5 * d)) == 0);
  const double eps_b = 1.0 - V / (hh[0] * hh[1] * hh[2]);
  double       U     = 0.0;
  // side walls with the interstitial plug U / eps_face at the height of each u_y point
  auto wall = [&, eps_b](double, double, const double *x, double u[3]) {
    const PetscInt jf  = (PetscInt)std::lround((x[1] - x0[1]) / hh[1]) - 1; // face between cells jf and jf + 1
    auto           eps = [&](PetscInt j) { return j >= bed_lo && j < bed_hi ? eps_b : 1.0; };
    u[0]               = 0.0;
    u[1]               = U / (0.5 * (eps(jf) + eps(jf + 1)));
    u[2]               = 0.0;
  };
  REQUIRE(rig.fluid.set_boundary_velocity(wall) == 0);
  REQUIRE(rig.start() == 0);

  const double vs = (rho_p - rho_f) * g * d * d / (18.0 * mu);
  double       t = 0.0;
  int          steps = 0;
  // the steady mean force per grain at superficial velocity Uq (continuing from the last state)
  auto force_at = [&](double Uq) {
    U            = Uq;
    double F     = 0.0, hist[6] = {0};
    for (int s = 0; s < 400; ++s, ++steps) {
      REQUIRE(cpltest::fixed_bed_step(rig, t) == 0);
      t += fp.dt;
      F           = mean_force(rig, x0[1], hh[1], bed_lo + 1, bed_hi - 1);
      hist[s % 6] = F;
      if (s >= 6 && std::fabs(F - hist[(s + 1) % 6]) < 1e-9 * std::fabs(F)) break;
    }
    return F;
  };
  // secant on G(U) = F(U)/W - 1 from two deliberately poor guesses (exponents 3 and 6)
  double Ua = vs * std::pow(eps_b, 3.0), Ub = vs * std::pow(eps_b, 6.0);
  double Ga = force_at(Ua) / W - 1.0, Gb = force_at(Ub) / W - 1.0;
  int    it = 2;
  while (std::fabs(Gb) > 1e-8 && it < 12) {
    const double Uc = Ub - Gb * (Ub - Ua) / (Gb - Ga);
    Ua = Ub;
    Ga = Gb;
    Ub = Uc;
    Gb = force_at(Ub) / W - 1.0;
    ++it;
  }
  CHECK(std::fabs(Gb) < 1e-8);
  // the law's own balance K_tot(eps, Re) U / eps = W, K_tot = K_A / eps (bisection)
  auto excess = [&](double Uq) {
    const double u = Uq / eps_b;
    return rig.cpl.coefficient(coupling::DragInput{eps_b, d, u, rho_f, mu}) / eps_b * u - W;
  };
  double lo_u = 0.0, hi_u = vs;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo_u + hi_u);
    (excess(mid) < 0.0 ? lo_u : hi_u) = mid;
  }
  REQUIRE(rig.destroy() == 0);
  return {eps_b, Ub, 0.5 * (lo_u + hi_u), rho_f * d * Ub / mu, steps, it};
}

double slope(const std::vector<double> &x, const std::vector<double> &y)
{
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    mx += x[i] / x.size();
    my += y[i] / y.size();
  }
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxy / sxx;
}

} // namespace

TEST_CASE("hindered settling follows the Richardson-Zaki exponent the drag law implies", "[verification]")
{
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  std::vector<double> le, lu, lul;
  for (double eps : {0.85, 0.90, 0.95}) {
    const Result r = fluidize(eps);
    PetscPrintf(PETSC_COMM_WORLD, "%d ranks, eps %.6f: balancing superficial upflow U = %.6e m/s (Re_p %.4f, %d secant evaluations, %d CFD steps); the law's own balance %.6e m/s (%+.2e)\n",
                size, r.eps, r.U, r.re, r.iters, r.steps, r.U_law, r.U / r.U_law - 1.0);
    CHECK(std::fabs(r.U / r.U_law - 1.0) < 1e-4);
    le.push_back(std::log(r.eps));
    lu.push_back(std::log(r.U));
    lul.push_back(std::log(r.U_law));
  }
  const double n_meas = slope(le, lu), n_law = slope(le, lul), n_theory = 4.65;
  PetscPrintf(PETSC_COMM_WORLD, "%d ranks: Richardson-Zaki exponent measured n = %.4f, the law's own balance %.4f, low-Re model-A theory %.2f (%+.2f %%)\n", size, n_meas, n_law,
              n_theory, 100 * (n_meas / n_theory - 1.0));
  CHECK(std::fabs(n_meas / n_theory - 1.0) < 0.10);
}
