#include "analysis_test_util.hpp"
#include "tumbler/analysis/analyze.hpp"
#include "tumbler/analysis/numeric_table.hpp"
#include "tumbler/io/particle_csv.hpp"
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>

using namespace tumbler;
using namespace tumbler::analysis;
using testing::ErrorCapture;
using testing::TempDir;

static std::string data_file(const char *name)
{
  const char *src = std::getenv("TUMBLER_SOURCE_DIR");
  return std::string(src ? src : ".") + "/tests/analysis/data/" + name;
}

static AnalysisParams small_drum()
{
  AnalysisParams p;
  p.drum.radius = 0.03;
  p.drum.length = 0.01;
  p.drum.rpm    = 10;
  return p;
}

// Rankine-like swirl of core radius a about (x0, y0): rigid inside, 1/r outside.
static void swirl(const double *x, double x0, double y0, double a, double w, double *u)
{
  const double dx = x[0] - x0, dy = x[1] - y0, r = std::hypot(dx, dy);
  const double f = r < a ? w : w * a * a / (r * r);
  u[0] = -f * dy, u[1] = f * dx;
}

using tumbler::test_support::write_text;

TEST_CASE("pipeline: segregated bed with one vortex per species", "[unit][analysis][pipeline]")
{
  TempDir        tmp(PETSC_COMM_SELF);
  AnalysisParams p = small_drum();
  const double   d = 1e-3;
  // species 0 (left) turns counter-clockwise about (-12, -12) mm, species 1 (right) clockwise about (12, -12) mm
  io::ParticleTable t = testing::drum_bed(
      p.drum, d, 0.004, 1, [](const double *x, std::mt19937_64 &) { return x[0] < 0 ? 0 : 1; },
      [](const double *x, int s, double *u) { swirl(x, s == 0 ? -0.012 : 0.012, -0.012, 0.005, s == 0 ? 2.0 : -3.0, u); });
  REQUIRE(io::write_particle_csv(PETSC_COMM_SELF, tmp.file("seg.csv"), t) == 0);
  AnalysisReport r;
  r.params = p;
  REQUIRE(analyze_particle_files(PETSC_COMM_SELF, {tmp.file("seg.csv")}, &r) == 0);
  REQUIRE(r.series.size() == 1);
  INFO("grains " << t.size() << ", d = " << r.grain_diameter << ", M3 = " << r.lacey_3d << ", Mvis = " << r.lacey_visible << ", z_hl = " << r.z_hl);
  CHECK(r.grain_diameter == Approx(0.98e-3));
  CHECK(r.params.lacey.cell == Approx(2 * 0.98e-3));
  // the interface x = 0 cuts Lacey cells (side 1.96 mm from x = -30 mm): those mix a little
  CHECK(std::fabs(r.lacey_3d) < 0.1);
  CHECK(std::fabs(r.lacey_visible) < 0.1);
  CHECK(r.series[0].lacey_3d.valid);
  CHECK(r.z_hh + r.z_ll + r.z_hl == Approx(1.0));
  CHECK(r.z_hl < 0.05);
  // vortices: one per species field, right sense and place
  REQUIRE(r.n_vortices() == 2);
  const Vortex *v0 = nullptr, *v1 = nullptr;
  for (const FieldResult &f : r.fields)
    for (const Vortex &v : f.vortices) {
      if (v.field == 0) v0 = &v;
      if (v.field == 1) v1 = &v;
    }
  REQUIRE(v0);
  REQUIRE(v1);
  INFO("v0 at (" << v0->x << ", " << v0->y << ") area " << v0->area << "; v1 at (" << v1->x << ", " << v1->y << ") area " << v1->area);
  CHECK(v0->sense == 1);
  CHECK(v1->sense == -1);
  CHECK(v0->x == Approx(-0.012).margin(1.5e-3));
  CHECK(v0->y == Approx(-0.012).margin(1.5e-3));
  CHECK(v1->x == Approx(0.012).margin(1.5e-3));
  // core radius 5 mm (grid 0.98 mm): area within one cell in radius
  CHECK(std::fabs(std::sqrt(v0->area / M_PI) - 0.005) < 1e-3);
  CHECK(v0->area_over_grain == Approx(v0->area / (M_PI * 0.98e-3 * 0.98e-3 / 4)));

  std::string json;
  REQUIRE(report_json(r, &json) == 0);
  for (const char *key : {"\"lacey_3d\"", "\"lacey_visible\"", "\"z_hh\"", "\"z_ll\"", "\"z_hl\"", "\"n_vortices\": 2", "\"vortices\"", "\"area_over_grain\"",
                          "\"sense\"", "\"inputs\"", "\"lacey_cell\""}) {
    INFO(key);
    CHECK(json.find(key) != std::string::npos);
  }
  // drum frame: subtracting the wall velocity omega x r changes u by a solid-body field
  AnalysisReport rd;
  rd.params              = p;
  rd.params.vortex.frame = Frame::drum;
  REQUIRE(analyze_particle_files(PETSC_COMM_SELF, {tmp.file("seg.csv")}, &rd) == 0);
  const VectorField2D &lab = r.fields[0].velocity, &drm = rd.fields[0].velocity;
  long long            c = -1;
  for (long long k = 0; k < lab.grid.size() && c < 0; ++k)
    if (lab.valid[k]) c = k;
  REQUIRE(c >= 0);
  const double om = p.drum.omega(), y = lab.grid.yc((int)(c / lab.grid.nx));
  // the bin average of -omega (y - cy) equals -omega times the mean y of its grains, close to the centre
  CHECK(drm.u[c] - lab.u[c] == Approx(om * y).margin(om * 0.6e-3));
}

TEST_CASE("pipeline: a series of snapshots gives M(t) and averages", "[unit][analysis][pipeline]")
{
  TempDir           tmp(PETSC_COMM_SELF);
  AnalysisParams    p     = small_drum();
  auto              still = [](const double *, int, double *u) { u[0] = u[1] = 0; };
  io::ParticleTable seg   = testing::drum_bed(
        p.drum, 1e-3, 0.0, 3, [](const double *x, std::mt19937_64 &) { return x[0] < 0 ? 0 : 1; }, still);
  io::ParticleTable mix = testing::drum_bed(
      p.drum, 1e-3, 0.0, 4, [](const double *, std::mt19937_64 &g) { return (int)(g() & 1); }, still);
  REQUIRE(io::write_particle_csv(PETSC_COMM_SELF, tmp.file("a.csv"), seg) == 0);
  REQUIRE(io::write_particle_csv(PETSC_COMM_SELF, tmp.file("b.csv"), mix) == 0);
  AnalysisReport r;
  r.params            = p;
  r.params.lacey.cell = 2e-3; // cell faces on x = 0, the interface of the segregated bed
  REQUIRE(analyze_particle_files(PETSC_COMM_SELF, {tmp.file("a.csv"), tmp.file("b.csv")}, &r) == 0);
  REQUIRE(r.series.size() == 2);
  INFO("M(a) = " << r.series[0].lacey_3d.M << ", M(b) = " << r.series[1].lacey_3d.M << ", visible " << r.series[0].lacey_visible.M << " "
                 << r.series[1].lacey_visible.M);
  CHECK(std::fabs(r.series[0].lacey_3d.M) < 0.02);
  CHECK(std::fabs(r.series[0].lacey_visible.M) < 0.02);
  CHECK(std::fabs(r.series[1].lacey_3d.M - 1) < 0.08);
  CHECK(std::fabs(r.series[1].lacey_visible.M - 1) < 0.15);
  CHECK(r.lacey_3d == Approx(0.5 * (r.series[0].lacey_3d.M + r.series[1].lacey_3d.M)));
  CHECK(r.averaged == 2);
  // random species: hh : ll : hl close to 1 : 1 : 2
  CHECK(r.series[1].contacts.z_hl == Approx(0.5).margin(0.03));
}

TEST_CASE("pipeline: bad particle input names file, line and problem", "[unit][analysis][pipeline]")
{
  TempDir           tmp(PETSC_COMM_SELF);
  AnalysisParams    p    = small_drum();
  const std::string head = "id,species,radius,x,y,z,vx,vy,vz\n";
  struct Case {
    const char *name, *body, *expect;
  } cases[] = {
      {"outside.csv", "1,0,5e-4,0,0,0.005,0,0,0\n# comment\n2,1,5e-4,0.031,0,0.005,0,0,0\n", "outside.csv:4: grain centre"},
      {"zout.csv", "1,0,5e-4,0,0,0.005,0,0,0\n2,1,5e-4,0,0,0.0101,0,0,0\n", "zout.csv:3: grain centre z"},
      {"empty_species.csv", "1,0,5e-4,0,0,0.005,0,0,0\n2,2,5e-4,0.001,0,0.005,0,0,0\n", "species 1 has no grains"},
      {"one_species.csv", "1,0,5e-4,0,0,0.005,0,0,0\n2,0,5e-4,0.001,0,0.005,0,0,0\n", "two species"},
      {"nan.csv", "1,0,5e-4,nan,0,0.005,0,0,0\n2,1,5e-4,0.001,0,0.005,0,0,0\n", "nan.csv:2"},
  };
  for (const Case &c : cases) {
    write_text(tmp.file(c.name), head + c.body);
    AnalysisReport r;
    r.params = p;
    ErrorCapture   cap;
    PetscErrorCode ierr = analyze_particle_files(PETSC_COMM_SELF, {tmp.file(c.name)}, &r);
    INFO(c.name << ": " << cap.message());
    CHECK(ierr != 0);
    CHECK(cap.message().find(c.expect) != std::string::npos);
  }
  write_text(tmp.file("nocol.csv"), "id,species,radius,x,y,vx,vy,vz\n1,0,5e-4,0,0,0,0,0\n");
  AnalysisReport r;
  r.params = p;
  ErrorCapture cap;
  CHECK(analyze_particle_files(PETSC_COMM_SELF, {tmp.file("nocol.csv")}, &r) != 0);
  INFO(cap.message());
  CHECK(cap.message().find("missing column 'z'") != std::string::npos);
}

TEST_CASE("pipeline: LAMMPS dump fixture, frames and type map", "[unit][analysis][pipeline]")
{
  AnalysisParams p;
  p.drum.radius = 0.01;
  p.drum.length = 0.005;
  std::vector<SnapshotRef> snaps;
  REQUIRE(list_snapshots({data_file("two_frames.dump")}, &snaps) == 0);
  REQUIRE(snaps.size() == 2);
  CHECK(snaps[0].kind == FileKind::lammps_dump);
  Snapshot s;
  REQUIRE(read_snapshot(snaps[0], {}, &s) == 0);
  REQUIRE(s.particles.size() == 6);
  CHECK(s.step == 1000);
  CHECK(s.particles.radius[0] == Approx(1e-3)); // diameter column halved
  CHECK(s.particles.species[2] == 1);           // type 2 -> species 1
  CHECK(s.particles.x[3 * 1] == Approx(0.00205));
  CHECK(s.particles.v[3 * 1 + 1] == Approx(0.1));

  AnalysisReport r;
  r.params = p;
  REQUIRE(analyze_particle_files(PETSC_COMM_SELF, {data_file("two_frames.dump")}, &r) == 0);
  REQUIRE(r.series.size() == 2);
  // frame 1000: contacts (1,2) hh, (2,3) hl, (5,6) hl; frame 2000: (1,2) hl, (3,4) hl, (5,6) hh
  CHECK(r.series[0].step == 1000);
  CHECK(r.series[0].contacts.counts.hh == 1);
  CHECK(r.series[0].contacts.counts.hl == 2);
  CHECK(r.series[0].contacts.counts.ll == 0);
  CHECK(r.series[1].step == 2000);
  CHECK(r.series[1].contacts.counts.hh == 1);
  CHECK(r.series[1].contacts.counts.hl == 2);
  CHECK(r.z_hh == Approx(1.0 / 3.0));
  // type map 1,0: type 1 -> species 1, type 2 -> species 0; heavy species 0 now counts (1,2) as ll
  AnalysisReport m;
  m.params                 = p;
  m.params.type_to_species = {1, 0};
  REQUIRE(analyze_particle_files(PETSC_COMM_SELF, {data_file("two_frames.dump")}, &m) == 0);
  CHECK(m.series[0].contacts.counts.ll == 1);
  CHECK(m.series[0].contacts.counts.hl == 2);
  CHECK(m.series[0].contacts.counts.hh == 0);
  // the drum must hold the grains: a smaller drum is an error naming the dump frame
  AnalysisReport bad;
  bad.params             = p;
  bad.params.drum.radius = 0.007;
  ErrorCapture cap;
  CHECK(analyze_particle_files(PETSC_COMM_SELF, {data_file("two_frames.dump")}, &bad) != 0);
  INFO(cap.message());
  CHECK(cap.message().find("two_frames.dump:15 (frame 0): grain centre (-0.004, -0.006, 0.001) m lies outside the drum") != std::string::npos);
}

TEST_CASE("pipeline: gridded velocity field CSV and run table", "[unit][analysis][pipeline]")
{
  TempDir      tmp(PETSC_COMM_SELF);
  const double h = 0.5e-3, rc = 4e-3;
  std::string  s = "x,y,u,v\n";
  char         buf[200];
  // points in reverse order, one corner missing
  for (int j = 40; j >= 0; --j)
    for (int i = 40; i >= 0; --i) {
      if (i == 0 && j == 0) continue;
      const double x = -0.01 + i * h, y = -0.01 + j * h, r2 = x * x + y * y;
      const double f = r2 > 0 ? 0.01 / (2 * M_PI * r2) * (1 - std::exp(-r2 / (rc * rc))) : 0.0;
      std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g\n", x, y, -f * y, f * x);
      s += buf;
    }
  write_text(tmp.file("field.csv"), s);
  VectorField2D f;
  REQUIRE(read_velocity_field_csv(tmp.file("field.csv"), &f) == 0);
  CHECK(f.grid.nx == 41);
  CHECK(f.grid.h == Approx(h));
  CHECK_FALSE(f.valid[0]);
  AnalysisParams p;
  p.grain_diameter  = 2e-3;
  p.vortex.min_area = 4 * h * h;
  FieldResult fr    = analyse_field(f, -2, p);
  REQUIRE(fr.vortices.size() == 1);
  const double req = std::sqrt(fr.vortices[0].area / M_PI);
  INFO("Lamb-Oseen from CSV: radius " << req << " vs " << 1.1209064 * rc);
  CHECK(std::fabs(req - 1.1209064 * rc) < h);

  write_text(tmp.file("offgrid.csv"), "x,y,u,v\n0,0,1,0\n0.001,0,1,0\n0,0.001,1,0\n0.0015,0.001,1,0\n0.001,0.001,1,0\n");
  {
    ErrorCapture cap;
    CHECK(read_velocity_field_csv(tmp.file("offgrid.csv"), &f) != 0);
    INFO(cap.message());
    CHECK(cap.message().find("offgrid.csv") != std::string::npos);
  }
  write_text(tmp.file("nofield.csv"), "x,y,u\n0,0,1\n");
  {
    ErrorCapture cap;
    CHECK(read_velocity_field_csv(tmp.file("nofield.csv"), &f) != 0);
    CHECK(cap.message().find("needs the columns x, y, u, v") != std::string::npos);
  }
  write_text(tmp.file("runs.csv"), "# sweep\nD,M,rpm\n1.6,0.9,5\n17,0.2,5\n5,nan,5\n");
  std::vector<RunPoint> runs;
  {
    ErrorCapture cap;
    CHECK(read_run_table(tmp.file("runs.csv"), p, 2e-3, &runs) != 0);
    INFO(cap.message());
    CHECK(cap.message().find("runs.csv:5: column 'm'") != std::string::npos);
  }
  write_text(tmp.file("runs.csv"), "D,M,rpm\n1.6,0.9,5\n17,0.2,5\n");
  REQUIRE(read_run_table(tmp.file("runs.csv"), p, 2e-3, &runs) == 0);
  REQUIRE(runs.size() == 2);
  // Re_g = rho_f omega R d / mu_f = 1000 * (5 * 2 pi / 60) * 0.075 * 0.002 / 0.001
  CHECK(runs[0].Re_g == Approx(1000 * (5 * 2 * M_PI / 60) * 0.075 * 0.002 / 0.001));
}

TEST_CASE("pipeline: the default d is the mean diameter of the largest species", "[unit][analysis][pipeline]")
{
  io::ParticleTable t;
  t.resize(4);
  t.species = {0, 1, 1, 0};
  t.radius  = {1e-3, 1.4e-3, 1.6e-3, 1e-3};
  CHECK(reference_diameter(t) == Approx(3e-3));
  CHECK(mean_diameter(t) == Approx(2.5e-3));
  AnalysisParams p;
  resolve_defaults(3e-3, &p);
  CHECK(p.lacey.cell == Approx(6e-3));
  CHECK(p.lacey.layer == Approx(3e-3));
  CHECK(p.vortex.grid == Approx(3e-3));
  CHECK(p.vortex.layer == Approx(3e-3));
  CHECK(p.vortex.min_area == Approx(25 * 9e-6)); // the Gamma2 neighbourhood: (2 * 2 + 1)^2 grid cells
  CHECK(p.grain_diameter == Approx(3e-3));
}

TEST_CASE("pipeline: the segregated reference is the bed's own M when it is a core, and a floor otherwise", "[unit][analysis][pipeline]")
{
  // a half-filled section of the small drum on a 1 mm lattice, 4 layers deep: species 0 in a
  // disc about (0, -0.012), species 1 around it
  AnalysisParams p = small_drum();
  p.lacey.cell     = 0.002;
  p.lacey.layer    = 0.001;
  io::ParticleTable core, shuffled;
  std::mt19937_64   rng(7);
  for (int k = 0; k < 4; ++k)
    for (int j = -29; j <= 0; ++j)
      for (int i = -29; i <= 29; ++i) {
        const double x = 1e-3 * i + 0.0003, y = 1e-3 * j + 0.0004, z = 0.0005 + 0.001 * k;
        if (x * x + y * y > 0.028 * 0.028) continue;
        const bool inner = x * x + (y + 0.012) * (y + 0.012) < 0.008 * 0.008;
        for (io::ParticleTable *t : {&core, &shuffled}) {
          t->id.push_back((std::int64_t)t->id.size());
          t->radius.push_back(5e-4);
          t->x.insert(t->x.end(), {x, y, z});
          t->v.insert(t->v.end(), {0, 0, 0});
          t->w.insert(t->w.end(), {0, 0, 0});
        }
        core.species.push_back(inner ? 0 : 1);
      }
  shuffled.species = core.species;
  std::shuffle(shuffled.species.begin(), shuffled.species.end(), rng);
  SnapshotMeasures a, b;
  measure_snapshot(core, p, &a);
  measure_snapshot(shuffled, p, &b);
  INFO("core: M_vis " << a.lacey_visible.M << ", reference " << a.segregated_visible << "; shuffled: M_vis " << b.lacey_visible.M << ", reference "
                      << b.segregated_visible);
  // the core is already the most segregated arrangement: the reference is the bed's own M
  CHECK(a.segregated_visible == Approx(a.lacey_visible.M).margin(1e-12));
  CHECK(a.segregated_3d == Approx(a.lacey_3d.M).margin(1e-12));
  // above 0: the 2 mm cells along the disc's edge hold both species
  CHECK(a.segregated_visible > 0.02);
  // a random mixture of the same positions reads ~1 and keeps a floor near the core's
  CHECK(b.lacey_visible.M > 0.8);
  CHECK(b.segregated_visible < 0.5 * b.lacey_visible.M);
  CHECK(std::fabs(b.segregated_visible - a.segregated_visible) < 0.1);
}
