#include "tumbler/analysis/analyze.hpp"
#include "tumbler/io/atomic_file.hpp"
#include "tumbler/io/json_writer.hpp"
#include "tumbler/io/number_format.hpp"

#include <cmath>

namespace tumbler::analysis {

using io::JsonWriter;

static void lacey_json(JsonWriter &j, const char *key, const LaceyResult &l)
{
  j.key(key).begin_object();
  j.field("M", l.M).field("valid", l.valid).field("cells", (std::int64_t)l.cells).field("n_mean", l.n_mean).field("phi_m", l.phi_m);
  j.field("sigma2", l.sigma2).field("sigma0_2", l.sigma0_2).field("sigmar_2", l.sigmar_2);
  j.end_object();
}

static void field_name(JsonWriter &j, int field)
{
  if (field >= 0) j.value(field);
  else j.value(field == -1 ? "all" : "given");
}

static void vortex_json(JsonWriter &j, const Vortex &v, const std::string &name = "")
{
  j.begin_object().key("species");
  field_name(j, v.field);
  j.field("name", name);
  j.field("x", v.x).field("y", v.y).field("area", v.area).field("area_over_grain", v.area_over_grain).field("sense", v.sense);
  j.field("rotation", v.sense > 0 ? "ccw" : "cw").field("cells", (std::int64_t)v.cells).field("gamma1", v.gamma1_peak).end_object();
}

static void exp_fit_json(JsonWriter &j, const ExpFit &f)
{
  j.begin_object()
      .field("b", f.b)
      .field("c", f.c)
      .field("se_b", f.se_b)
      .field("se_c", f.se_c)
      .field("rms", f.rms)
      .field("n", f.n)
      .field("valid", f.valid)
      .end_object();
}

PetscErrorCode report_json(const AnalysisReport &r, std::string *text)
{
  PetscFunctionBeginUser;
  const AnalysisParams &p = r.params;
  JsonWriter            j(2);
  j.begin_object();
  j.field("tool", "tumbler-analyze");
  j.key("inputs").begin_object();
  j.key("files").begin_array();
  for (const SnapshotRef &s : r.snapshots)
    if (s.frame == 0) j.value(s.path);
  j.end_array();
  j.field("snapshots", (std::int64_t)r.snapshots.size()).field("snapshots_averaged", r.averaged).field("ranks", (int)r.ranks);
  j.key("drum")
      .begin_object()
      .field("radius", p.drum.radius)
      .field("length", p.drum.length)
      .field("rpm", p.drum.rpm)
      .key("center")
      .value(std::vector<double>{p.drum.cx, p.drum.cy})
      .end_object();
  j.field("grain_diameter", r.grain_diameter).field("species", r.nspecies).field("tracer_species", 0);
  j.field("lacey_cell", p.lacey.cell).field("lacey_min_count", (std::int64_t)p.lacey.min_count).field("lacey_layer", p.lacey.layer);
  j.field("heavy_species", (std::int64_t)p.heavy_species).field("contact_factor", p.contact_factor);
  j.field("vortex_grid", p.vortex.grid).field("vortex_halfwidth", (std::int64_t)p.vortex.halfwidth);
  j.field("vortex_neighbourhood", p.vortex.shape == Neighbourhood::square ? "square" : "disc");
  j.field("gamma2_pure_shear", gamma2_pure_shear((int)p.vortex.halfwidth, p.vortex.shape));
  j.field("vortex_frame", p.vortex.frame == Frame::lab ? "lab" : "drum").field("vortex_depth", p.vortex.depth == Depth::all ? "all" : "visible");
  j.field("vortex_layer", p.vortex.layer).field("vortex_min_area", p.vortex.min_area).field("vortex_min_samples", (std::int64_t)p.vortex.min_samples);
  j.field("average_from", p.average_from > -1e299 ? p.average_from : std::nan(""));
  if (!p.type_to_species.empty()) {
    std::vector<std::int64_t> m(p.type_to_species.begin(), p.type_to_species.end());
    j.key("type_map").value(m);
  }
  if (!p.velocity_field.empty()) j.field("velocity_field", p.velocity_field);
  if (!p.fit.table.empty())
    j.field("fit_table", p.fit.table).field("fit_fluid_density", p.fit.fluid_density).field("fit_fluid_viscosity", p.fit.fluid_viscosity);
  j.end_object();

  j.field("lacey_3d", r.lacey_3d).field("lacey_visible", r.lacey_visible);
  j.field("lacey_3d_segregated", r.segregated_3d).field("lacey_visible_segregated", r.segregated_visible);
  j.field("z_hh", r.z_hh).field("z_ll", r.z_ll).field("z_hl", r.z_hl);
  j.field("n_vortices", r.n_vortices());
  j.key("vortices").begin_array();
  for (int fi = 0; fi < (int)r.fields.size(); ++fi) {
    const FieldResult &f = r.fields[(size_t)fi];
    if (!r.counted(f.field)) continue;
    const int named = fi == r.heavy_field ? 0 : (fi == r.light_field ? 1 : -1);
    for (int i = 0; i < (int)f.vortices.size(); ++i) vortex_json(j, f.vortices[(size_t)i], named >= 0 ? r.names.name_of(named, i) : "");
  }
  j.end_array();
  // the paper's names with their areas (null where the bed has no such core)
  j.key("named_vortices").begin_object();
  for (int n = 0; n < 3; ++n) {
    const std::string key = "V" + std::to_string(n + 1);
    if (r.names.field[n] < 0) {
      j.key(key).null();
      continue;
    }
    const int fi = r.names.field[n] == 0 ? r.heavy_field : r.light_field;
    j.key(key);
    vortex_json(j, r.fields[(size_t)fi].vortices[(size_t)r.names.index[n]], key);
  }
  j.end_object();
  j.key("vortices_other_fields").begin_array();
  for (const FieldResult &f : r.fields)
    if (!r.counted(f.field))
      for (const Vortex &v : f.vortices) vortex_json(j, v);
  j.end_array();

  j.key("series").begin_array();
  for (std::size_t k = 0; k < r.series.size(); ++k) {
    const SnapshotMeasures &m = r.series[k];
    j.begin_object().field("file", r.snapshots[k].path);
    if (r.snapshots[k].kind == FileKind::lammps_dump) j.field("frame", (std::int64_t)r.snapshots[k].frame).field("step", (std::int64_t)m.step);
    j.field("time", m.time).field("grains", (std::int64_t)m.grains).field("averaged", m.averaged);
    j.field("lacey_3d", m.lacey_3d.M)
        .field("lacey_visible", m.lacey_visible.M)
        .field("lacey_visible_front", m.lacey_front.M)
        .field("lacey_visible_back", m.lacey_back.M)
        .field("lacey_3d_segregated", m.segregated_3d)
        .field("lacey_visible_segregated", m.segregated_visible);
    if (!r.params.zones.empty()) {
      j.key("zone_counts").begin_object();
      for (std::size_t z = 0; z < r.params.zones.size(); ++z) {
        std::vector<std::int64_t> c;
        for (int sp = 0; sp < r.nspecies; ++sp) c.push_back((std::int64_t)m.zone_counts[z * r.nspecies + sp]);
        j.field(r.params.zones[z].name, c);
      }
      j.end_object();
    }
    lacey_json(j, "lacey_3d_detail", m.lacey_3d);
    lacey_json(j, "lacey_visible_detail", m.lacey_visible);
    j.field("z_hh", m.contacts.z_hh).field("z_ll", m.contacts.z_ll).field("z_hl", m.contacts.z_hl);
    j.key("contacts")
        .begin_object()
        .field("hh", (std::int64_t)m.contacts.counts.hh)
        .field("ll", (std::int64_t)m.contacts.counts.ll)
        .field("hl", (std::int64_t)m.contacts.counts.hl)
        .end_object();
    j.end_object();
  }
  j.end_array();

  if (r.has_fit) {
    j.key("fit").begin_object();
    j.field("model", "M = (1 - c) exp(b (D - 1)) + c; c = c0 + c1 log10(Re_g); b: two lines in log10(Re_g) meeting at log10_re_break; both lines weighted by "
                     "1/se^2 of each rate's c or b, se from the rate's design and the residual variance pooled over the rates");
    j.key("groups").begin_array();
    for (const auto &g : r.fit.groups) {
      j.begin_object().field("Re_g", g.Re_g).field("se_b_pooled", g.se_b_pooled).field("se_c_pooled", g.se_c_pooled).key("fit");
      exp_fit_json(j, g.fit);
      j.end_object();
    }
    j.end_array();
    j.field("s_pooled", r.fit.s_pooled);
    const LineFit &l = r.fit.c_vs_log_re;
    j.key("c_vs_log10_re")
        .begin_object()
        .field("c0", l.a0)
        .field("c1", l.a1)
        .field("se_c0", l.se_a0)
        .field("se_c1", l.se_a1)
        .field("rms", l.rms)
        .field("n", l.n)
        .field("weighted", l.weighted)
        .field("valid", l.valid)
        .end_object();
    const BilinearFit &b = r.fit.b_vs_log_re;
    j.key("b_vs_log10_re").begin_object().field("log10_re_break", b.xb).field("b_break", b.yb).field("slope_below", b.s1).field("slope_above", b.s2);
    j.field("se_log10_re_break", b.se_xb)
        .field("se_b_break", b.se_yb)
        .field("se_slope_below", b.se_s1)
        .field("se_slope_above", b.se_s2)
        .field("rms", b.rms)
        .field("n", b.n)
        .field("weighted", b.weighted)
        .field("valid", b.valid)
        .end_object();
    j.end_object();
  }
  j.end_object();
  PetscCall(j.finish(text));
  PetscFunctionReturn(0);
}

PetscErrorCode write_zone_table(const AnalysisReport &r, const std::string &path)
{
  PetscFunctionBeginUser;
  std::string out = "snapshot,time";
  for (const Zone &z : r.params.zones)
    for (int sp = 0; sp < r.nspecies; ++sp) out += "," + z.label + "_s" + std::to_string(sp);
  out += "\n";
  char buf[64];
  for (std::size_t k = 0; k < r.series.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%zu,%.10g", k, r.series[k].time);
    out += buf;
    for (double c : r.series[k].zone_counts) out += "," + std::to_string((long long)c);
    out += "\n";
  }
  PetscCall(io::write_text_atomically(path, out));
  PetscFunctionReturn(0);
}

PetscErrorCode write_plot_data(const AnalysisReport &r, const io::ParticleTable *last, const std::string &dir)
{
  PetscFunctionBeginUser;
  PetscCall(io::ensure_directory(dir));
  std::string json;
  PetscCall(report_json(r, &json));
  PetscCall(io::write_text_atomically(dir + "/analysis.json", json + "\n"));
  if (last) {
    std::string s = "x,y,z,species,radius\n";
    for (std::size_t p = 0; p < last->size(); ++p) {
      for (int d = 0; d < 3; ++d) io::append_double(&s, last->x[3 * p + d]), s += ',';
      s += std::to_string(last->species[p]) + ',';
      io::append_double(&s, last->radius[p]);
      s += '\n';
    }
    PetscCall(io::write_text_atomically(dir + "/section.csv", s));
  }
  for (const FieldResult &f : r.fields) {
    std::string   s = "x,y,u,v,samples,gamma1,gamma2\n";
    const Grid2D &g = f.velocity.grid;
    for (int jj = 0; jj < g.ny; ++jj)
      for (int i = 0; i < g.nx; ++i) {
        const long long c = (long long)jj * g.nx + i;
        if (!f.velocity.valid[c]) continue;
        io::append_double(&s, g.xc(i)), s += ',';
        io::append_double(&s, g.yc(jj)), s += ',';
        io::append_double(&s, f.velocity.u[c]), s += ',';
        io::append_double(&s, f.velocity.v[c]), s += ',';
        s += std::to_string(f.velocity.samples.empty() ? 0LL : f.velocity.samples[c]) + ',';
        io::append_double(&s, f.gamma.gamma1[c]), s += ',';
        io::append_double(&s, f.gamma.gamma2[c]), s += '\n';
      }
    const std::string name = f.field >= 0 ? "species" + std::to_string(f.field) : (f.field == -1 ? "all" : "given");
    PetscCall(io::write_text_atomically(dir + "/velocity_" + name + ".csv", s));
  }
  if (!r.runs.empty()) {
    std::string s = "D,M,Re_g\n";
    for (const RunPoint &q : r.runs) {
      io::append_double(&s, q.D), s += ',';
      io::append_double(&s, q.M), s += ',';
      io::append_double(&s, q.Re_g), s += '\n';
    }
    PetscCall(io::write_text_atomically(dir + "/fit_runs.csv", s));
  }
  PetscFunctionReturn(0);
}

} // namespace tumbler::analysis
