// Fluid benchmarks (outside ctest). Driven by run_fluid_bench.py, which runs one configuration
// per process and collects the "RESULT key=value ..." lines this program prints.
//   -bench_mode solver   : pressure iterations and time per solve on the paper drum (water, 5 rpm)
//   -bench_mode spinup   : spin-up error against solid-body rotation after -bench_t_end, and run time
//   -bench_mode annulus  : Taylor-Couette error (as tests/fluid/test_annulus.cpp) at -bench_n, -bench_cfl
//   -bench_mode cost     : time of one CFD step at the paper grid, against 20 DEM sub-steps of 14 ms
//   -bench_mode case     : run_fluid_only on a case file (-drum_*, -t_end, -drum_spinup_time, -output_dir)
#include "tumbler/app/run_fluid_only.hpp"
#include "tumbler/fluid/fluid_solver.hpp"

#include <cmath>
#include <string>

using namespace tumbler;
using namespace tumbler::fluid;

static PetscErrorCode get_real(const char *name, double *v)
{
  PetscFunctionBeginUser;
  PetscReal r = *v;
  PetscCall(PetscOptionsGetReal(nullptr, nullptr, name, &r, nullptr));
  *v = r;
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscCall(PetscInitialize(&argc, &argv, nullptr, nullptr));
  char mode[64] = "cost", label[128] = "default";
  PetscCall(PetscOptionsGetString(nullptr, nullptr, "-bench_mode", mode, sizeof mode, nullptr));
  PetscCall(PetscOptionsGetString(nullptr, nullptr, "-bench_label", label, sizeof label, nullptr));
  const std::string m(mode);
  const double      g[3] = {0, -9.81, 0};
  DrumGeometry      drum;
  PetscCall(drum_set_from_options(&drum)); // -drum_radius, -drum_length, -drum_rpm, -drum_center
  if (m == "solver" || m == "cost" || m == "spinup") {
    FluidParams p;
    if (m == "spinup") p.viscosity = 1.0;
    PetscCall(fluid_params_from_options(&p, 0.002));
    FluidSolver s;
    double      w0 = MPI_Wtime();
    PetscCall(s.setup(PETSC_COMM_WORLD, drum, p, g));
    const double t_setup = MPI_Wtime() - w0;
    PetscInt     n[3];
    s.grid_size(n);
    if (m == "spinup") {
      double t_end = 1.0;
      PetscCall(get_real("-bench_t_end", &t_end));
      const int nst = (int)std::round(t_end / p.dt);
      for (int k = 0; k < nst; ++k) PetscCall(s.step(k * p.dt, drum.omega()));
      const double wall  = MPI_Wtime() - w0;
      auto         solid = [&](double, double w, const double x[3], double u[3]) {
        drum.wall_velocity(w, x[0], x[1], u);
        u[2] = 0;
      };
      double l2, li;
      PetscCall(s.velocity_error(solid, 0, drum.omega(), &l2, &li, nullptr));
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "RESULT mode=spinup cell=%g dt=%g nx=%d nz=%d steps=%d err=%.6e wall=%.4f\n", p.cell, p.dt, (int)n[0], (int)n[2],
                            nst, l2 / (drum.omega() * drum.radius), wall));
    } else {
      // from rest, impulsive 5 rpm: the first steps carry the largest pressure increments
      const int warm = m == "cost" ? 5 : 1, timed = m == "cost" ? 40 : 3;
      double    tp = 0, tm = 0, its = 0;
      for (int k = 0; k < warm + timed; ++k) {
        PetscCall(s.step(k * p.dt, drum.omega()));
        if (k >= warm) {
          tp += s.stats().t_pressure;
          tm += s.stats().t_momentum;
          its += s.stats().pressure_its;
        }
      }
      tp /= timed;
      tm /= timed;
      its /= timed;
      // the DEM sub-steps this CFD step accompanies: their time is measured by the caller
      // (run_fluid_bench.py times tumbler on the paper bed) and passed in
      double dem_step = 0;
      PetscCall(get_real("-bench_dem_step_seconds", &dem_step));
      PetscCheck(m != "cost" || dem_step > 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
                 "-bench_mode cost needs -bench_dem_step_seconds (the measured DEM step time) > 0");
      const double dem = 20 * (dem_step > 0 ? dem_step : 1.0); // 20 DEM sub-steps per CFD step (dt 5e-5 s vs 1e-3 s)
      PetscCall(
          PetscPrintf(PETSC_COMM_WORLD,
                      "RESULT mode=%s label=%s nx=%d ny=%d nz=%d cells=%d setup=%.4f its=%.1f t_pressure=%.5f t_momentum=%.5f t_step=%.5f dem_fraction=%.4f\n",
                      mode, label, (int)n[0], (int)n[1], (int)n[2], (int)(n[0] * n[1] * n[2]), t_setup, its, tp, tm, tp + tm, (tp + tm) / dem));
    }
    PetscCall(s.destroy());
  } else if (m == "annulus") {
    PetscInt N   = 48;
    double   cfl = 0.4;
    PetscCall(PetscOptionsGetInt(nullptr, nullptr, "-bench_n", &N, nullptr));
    PetscCall(get_real("-bench_cfl", &cfl));
    const double Ro = 1.0, Ri = 0.5, om = 1.0;
    DrumGeometry d;
    d.radius = Ro;
    d.length = 2.0 * (2.0 * Ro / N);
    d.rpm    = om * 60.0 / (2.0 * PETSC_PI);
    FluidParams p;
    p.density     = 1.0;
    p.viscosity   = 1.0;
    p.cell        = 2.0 * Ro / N;
    p.dt          = cfl * p.cell / (om * Ro);
    p.core_radius = Ri;
    p.end_caps    = EndCaps::slip;
    PetscCall(get_real("-fluid_ib_stiffness", &p.ib_stiffness));
    const double g0[3] = {0, 0, 0};
    FluidSolver  s;
    double       w0 = MPI_Wtime();
    PetscCall(s.setup(PETSC_COMM_WORLD, d, p, g0));
    double t_end = 1.0;
    PetscCall(get_real("-bench_t_end", &t_end));
    const int nst = (int)std::ceil(t_end / p.dt);
    for (int k = 0; k < nst; ++k) PetscCall(s.step(k * p.dt, om));
    const double wall  = MPI_Wtime() - w0;
    auto         exact = [&](double, double, const double x[3], double u[3]) {
      const double A = om * Ro * Ro / (Ro * Ro - Ri * Ri), B = -A * Ri * Ri, r = std::sqrt(x[0] * x[0] + x[1] * x[1]);
      const double ut = r >= Ro ? om * r : (r <= Ri ? 0.0 : A * r + B / r);
      u[0]            = -ut * x[1] / r;
      u[1]            = ut * x[0] / r;
      u[2]            = 0;
    };
    double l2, li;
    PetscCall(s.velocity_error(exact, 0, om, &l2, &li, nullptr));
    PetscCall(
        PetscPrintf(PETSC_COMM_WORLD, "RESULT mode=annulus n=%d cfl=%g dt=%g steps=%d err=%.6e wall=%.4f\n", (int)N, cfl, p.dt, nst, l2 / (om * Ro), wall));
    PetscCall(s.destroy());
  } else if (m == "case") {
    FluidParams p;
    PetscCall(fluid_params_from_options(&p, 0.002));
    double t_end = 10, spin = 0;
    char   out[PETSC_MAX_PATH_LEN] = "";
    PetscCall(get_real("-t_end", &t_end));
    PetscCall(get_real("-drum_spinup_time", &spin));
    PetscCall(PetscOptionsGetString(nullptr, nullptr, "-output_dir", out, sizeof out, nullptr));
    PetscCall(tumbler::app::run_fluid_only(PETSC_COMM_WORLD, drum, p, g, t_end, spin, out, 10));
  } else SETERRQ(PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-bench_mode %s: valid choices solver, spinup, annulus, cost, case", mode);
  PetscCall(PetscFinalize());
  return 0;
}
