// tumbler-analyze: mixing, contact and vortex measures of particle snapshots (tumbler HDF5,
// particle CSV, LAMMPS/LIGGGHTS dumps), Gamma vortices of a gridded velocity field, and
// fits of the mixing law over a table of runs. A thin driver over tumbler::analysis.
#include "tumbler/analysis/analyze.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/io/atomic_file.hpp"

#include <cstdlib>
#include <cstring>
#include <petscsys.h>
#include <set>
#include <string>
#include <vector>

static const char help[] = "tumbler-analyze [options] FILE...\n"
                           "  FILEs are particle snapshots: tumbler HDF5, particle CSV (id,species,radius,x,y,z,vx,vy,vz[,wx,wy,wz])\n"
                           "  or LAMMPS/LIGGGHTS text dumps (each frame is one snapshot); the kind is told by content.\n"
                           "tumbler-analyze -velocity_field FIELD.csv   (x,y,u,v on a regular grid)\n"
                           "tumbler-analyze -analyze_fit RUNS.csv       (D, M and Re_g, omega [rad/s] or rpm)\n"
                           "Reports JSON on stdout or to -o FILE. A flag option (no value) placed right before a\n"
                           "FILE would take it as its value unless it is one of -help, -options_left, -log_view.\n";

static bool looks_numeric(const char *s)
{
  char *end = nullptr;
  std::strtod(s, &end);
  return end && end != s && *end == '\0';
}

// What a flag may take as its value: a number, a boolean word, or a viewer spec (":file", "ascii:f").
static bool flag_value(const char *s)
{
  static const std::set<std::string> words = {"true", "false", "yes", "no", "on", "off", "TRUE", "FALSE"};
  return looks_numeric(s) || words.count(s) || std::strchr(s, ':') != nullptr;
}

// The analysis of @p files (or of the velocity field / run table the options name), reported as JSON.
static PetscErrorCode analyze(const std::vector<std::string> &files)
{
  using namespace tumbler;
  using namespace tumbler::analysis;
  PetscFunctionBeginUser;
  PetscLogStage stage;
  PetscCall(PetscLogStageRegister("Analysis", &stage));
  AnalysisReport r;
  PetscCall(analysis_set_from_options(&r.params));
  PetscBool has_help = PETSC_FALSE;
  PetscCall(PetscOptionsHasHelp(nullptr, &has_help));
  if (has_help) PetscFunctionReturn(0);
  const bool min_area_given = r.params.vortex.min_area > 0;
  {
    const double shear = gamma2_pure_shear((int)r.params.vortex.halfwidth, r.params.vortex.shape);
    if (shear > 2 / PETSC_PI)
      PetscCall(PetscFPrintf(PETSC_COMM_WORLD, PETSC_STDERR,
                             "warning: on this Gamma neighbourhood a pure shear gives |Gamma2| = %.4f > 2/pi: shear layers will count as cores (use "
                             "-vortex_neighbourhood disc or a smaller -vortex_halfwidth)\n",
                             shear));
  }
  TUMBLER_CHECK_INPUT(!files.empty() || !r.params.velocity_field.empty() || !r.params.fit.table.empty(),
                      "nothing to analyse: give particle FILEs, -velocity_field FILE.csv or -analyze_fit RUNS.csv (see -help)");

  PetscCall(PetscLogStagePush(stage));
  PetscCall(analyze_particle_files(PETSC_COMM_WORLD, files, &r));
  if (files.empty() && r.params.grain_diameter > 0) resolve_defaults(r.params.grain_diameter, &r.params), r.grain_diameter = r.params.grain_diameter;
  if (files.empty() && r.params.grain_diameter <= 0) r.grain_diameter = r.params.grain_diameter = std::nan("");

  if (!r.params.velocity_field.empty()) {
    VectorField2D f;
    PetscCall(read_velocity_field_csv(r.params.velocity_field, &f));
    AnalysisParams q = r.params;
    if (!min_area_given) q.vortex.min_area = 4 * f.grid.h * f.grid.h * (1 - 1e-12);
    r.fields.push_back(analyse_field(f, -2, q));
  }
  if (!r.params.fit.table.empty()) {
    const double d = r.params.grain_diameter;
    PetscCall(read_run_table(r.params.fit.table, r.params, d, &r.runs));
    for (const RunPoint &q : r.runs)
      TUMBLER_CHECK_INPUT(std::isfinite(q.Re_g), "%s gives omega: Re_g needs the grain diameter, give -analysis_grain_diameter [m]",
                          r.params.fit.table.c_str());
    r.fit     = fit_sweep(r.runs);
    r.has_fit = true;
  }
  PetscCall(PetscLogStagePop());

  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  if (rank == 0) {
    std::string json;
    PetscCall(report_json(r, &json));
    if (r.params.output.empty()) PetscCall(PetscPrintf(PETSC_COMM_SELF, "%s\n", json.c_str()));
    else PetscCall(io::write_text_atomically(r.params.output, json + "\n"));
    if (!r.params.zones_csv.empty()) PetscCall(write_zone_table(r, r.params.zones_csv));
    if (!r.params.png_dir.empty()) {
      Snapshot last;
      if (!r.snapshots.empty()) PetscCall(read_snapshot(r.snapshots.back(), r.params.type_to_species, &last));
      PetscCall(write_plot_data(r, r.snapshots.empty() ? nullptr : &last.particles, r.params.png_dir));
      PetscCall(PetscFPrintf(PETSC_COMM_SELF, PETSC_STDERR, "plot data in %s: run  python3 tools/analysis_plots.py %s\n", r.params.png_dir.c_str(),
                             r.params.png_dir.c_str()));
    }
  }
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  using namespace tumbler;
  using namespace tumbler::analysis;
  // Separate FILE arguments from options the way PETSc pairs options with values, so that
  // PETSc never sees the files (flags known to take no value do not swallow a file).
  static const std::set<std::string> flags = {"-help",         "-h",           "-options_left", "-log_view", "-version", "-options_view",
                                              "-malloc_debug", "-malloc_dump", "-info"};
  std::vector<std::string>           files;
  std::vector<char *>                pargv{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-' && argv[i][1] != '\0' && !looks_numeric(argv[i])) {
      pargv.push_back(argv[i]);
      if (i + 1 < argc && (argv[i + 1][0] != '-' || looks_numeric(argv[i + 1])) && !(flags.count(argv[i]) && !flag_value(argv[i + 1])))
        pargv.push_back(argv[++i]);
    } else files.push_back(argv[i]);
  }
  int pargc = (int)pargv.size();
  pargv.push_back(nullptr);
  char         **pa   = pargv.data();
  PetscErrorCode ierr = PetscInitialize(&pargc, &pa, nullptr, help);
  if (ierr) return (int)ierr;
  ierr = tumbler::install_error_handler("tumbler-analyze");
  if (!ierr) ierr = analyze(files);
  return tumbler::finish(ierr);
}
