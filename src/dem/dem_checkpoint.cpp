// The DEM's part of a checkpoint: every swarm field of the local grains and their contact
// history, bit for bit.
#include "tumbler/config/error.hpp"
#include "tumbler/config/options.hpp"
#include "tumbler/dem/dem_solver.hpp"

#include <cstring>
#include <string>

namespace tumbler::dem {

static_assert(sizeof(PetscInt) == sizeof(std::int32_t), "checkpoints store PetscInt fields as int32");

PetscErrorCode DemSolver::write_state(io::CheckpointWriter *w)
{
  SwarmView s;
  PetscFunctionBeginUser;
  PetscCall(pack_history());
  PetscCall(swarm_get_view(sw_, &s));
  const PetscInt n = n_local_;
  PetscCall(w->add_array("dem_id", s.id, n, 1));
  PetscCall(w->add_array("dem_species", (const std::int32_t *)s.species, n, 1));
  PetscCall(w->add_array("dem_radius", s.radius, n, 1));
  PetscCall(w->add_array("dem_mass", s.mass, n, 1));
  PetscCall(w->add_array("dem_position", s.x, n, 3));
  PetscCall(w->add_array("dem_velocity", s.v, n, 3));
  PetscCall(w->add_array("dem_omega", s.w, n, 3));
  PetscCall(w->add_array("dem_force", s.f, n, 3));
  PetscCall(w->add_array("dem_torque", s.t, n, 3));
  PetscCall(w->add_array("dem_wall_history", s.wall_history, n, 9));
  // the contact history: entries per grain, then each grain's entries in grain order
  PetscCall(w->add_array("dem_history_count", history_.counts(), 1));
  PetscCall(w->add_array("dem_history_partner", history_.partners(), 1));
  PetscCall(w->add_array("dem_history_stretch", history_.stretches(), 3));
  PetscCall(swarm_restore_view(sw_, &s));
  for (const auto &ef : p_.extra_fields) {
    double *e;
    PetscCall(DMSwarmGetField(sw_, ef.first.c_str(), nullptr, nullptr, (void **)&e));
    PetscCall(w->add_array("dem_extra_" + ef.first, e, n, ef.second));
    PetscCall(DMSwarmRestoreField(sw_, ef.first.c_str(), nullptr, nullptr, (void **)&e));
  }
  PetscCall(w->add_attribute("dem_decomposition", decomp_.text()));
  PetscCall(w->add_attribute("dem_rebuilds", (std::int64_t)rebuilds_));
  PetscCall(w->add_attribute("dem_scene", scene_text()));
  PetscCall(w->add_attribute("dem_extra_fields_setting", p_.extra_fields_setting));
  request_rebuild();
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::read_history(const io::CheckpointReader &r, std::vector<std::int32_t> &count, std::vector<std::int64_t> *partner,
                                       std::vector<double> *stretch) const
{
  PetscFunctionBeginUser;
  if (r.has_attribute("dem_history_slots")) {
    // written before the store had entries: K slots per grain, the first count of them used
    std::int64_t              K = 0;
    std::vector<std::int64_t> p;
    std::vector<double>       s;
    PetscCall(r.read_attribute("dem_history_slots", &K));
    PetscCall(r.read_array("dem_history_partner", &p));
    PetscCall(r.read_array("dem_history_stretch", &s));
    TUMBLER_CHECK_INPUT(K > 0 && p.size() == count.size() * (size_t)K && s.size() == 3 * p.size(),
                        "-restart: the checkpoint's history slots (%lld per grain) do not match its grains", (long long)K);
    partner->clear();
    stretch->clear();
    for (size_t i = 0; i < count.size(); ++i) {
      TUMBLER_CHECK_INPUT(count[i] >= 0 && count[i] <= K, "-restart: the checkpoint's grain row %zu uses %d of %lld history slots: the file is damaged", i,
                          count[i], (long long)K);
      partner->insert(partner->end(), p.begin() + K * i, p.begin() + K * i + count[i]);
      stretch->insert(stretch->end(), s.begin() + 3 * K * i, s.begin() + 3 * (K * i + count[i]));
    }
    PetscFunctionReturn(0);
  }
  // entries in grain order: this rank's grains' entries follow those of the ranks before
  std::int64_t mine = 0;
  for (auto c : count) {
    TUMBLER_CHECK_INPUT(c >= 0, "-restart: the checkpoint has a negative contact-history count: the file is damaged");
    mine += c;
  }
  PetscCall(r.read_array_rows("dem_history_partner", mine, partner));
  PetscCall(r.read_array_rows("dem_history_stretch", mine, stretch));
  PetscFunctionReturn(0);
}

std::string DemSolver::scene_text() const
{
  // what a restart must share with the run that wrote the checkpoint (shortest round-trip numbers: exact)
  auto        num = [](double v) { return options::format_list(std::vector<double>{v}); };
  std::string out = "drum R " + num(drum_.radius) + " W " + num(drum_.length) + " centre " + num(drum_.cx) + "," + num(drum_.cy);
  for (size_t k = 0; k < p_.species.size(); ++k)
    out += "; species " + std::to_string(k) + " density " + num(p_.species[k].density) + " diameter " + num(p_.species[k].diameter);
  return out;
}

PetscErrorCode DemSolver::read_state(const io::CheckpointReader &r)
{
  std::vector<std::int64_t> id, partner;
  std::vector<std::int32_t> species, count;
  std::vector<double>       radius, mass, x, v, w, f, t, wh, stretch;
  std::int64_t              rebuilds = 0;
  PetscFunctionBeginUser;
  PetscCall(r.read_array("dem_id", &id));
  PetscCall(r.read_array("dem_species", &species));
  PetscCall(r.read_array("dem_radius", &radius));
  PetscCall(r.read_array("dem_mass", &mass));
  PetscCall(r.read_array("dem_position", &x));
  PetscCall(r.read_array("dem_velocity", &v));
  PetscCall(r.read_array("dem_omega", &w));
  PetscCall(r.read_array("dem_force", &f));
  PetscCall(r.read_array("dem_torque", &t));
  PetscCall(r.read_array("dem_wall_history", &wh));
  PetscCall(r.read_array("dem_history_count", &count));
  PetscCall(read_history(r, count, &partner, &stretch));
  PetscCall(r.read_attribute("dem_rebuilds", &rebuilds));
  if (r.has_attribute("dem_scene")) { // checkpoints before it have none
    std::string scene;
    PetscCall(r.read_attribute("dem_scene", &scene));
    TUMBLER_CHECK_INPUT(scene == scene_text(), "-restart: the checkpoint was written for another drum or other species (%s); this run has %s", scene.c_str(),
                        scene_text().c_str());
  }
  const PetscInt n = (PetscInt)id.size();
  for (auto sp : species)
    TUMBLER_CHECK_INPUT(sp >= 0 && sp < (int)p_.species.size(), "-restart: the checkpoint has grains of species %d but only %zu species are defined", sp,
                        p_.species.size());
  // the boxes, to continue on them exactly (same rank count; checkpoints before the boxes
  // held x-slab cells: the first rebuild cuts the boxes anew)
  if (r.same_layout() && r.has_attribute("dem_decomposition")) {
    std::string cuts;
    PetscCall(r.read_attribute("dem_decomposition", &cuts));
    TUMBLER_CHECK_INPUT(decomp_.parse(cuts, size_), "-restart: the checkpoint's dem_decomposition '%.60s' is not a layout of %d ranks", cuts.c_str(), size_);
  }
  PetscCall(DMSwarmSetLocalSizes(sw_, n, 1024));
  SwarmView s;
  PetscCall(swarm_get_view(sw_, &s));
  auto copy = [n](void *dst, const void *src, size_t rec) { std::memcpy(dst, src, rec * n); };
  copy(s.id, id.data(), sizeof(std::int64_t));
  copy(s.species, species.data(), sizeof(PetscInt));
  copy(s.radius, radius.data(), sizeof(double));
  copy(s.mass, mass.data(), sizeof(double));
  copy(s.x, x.data(), 3 * sizeof(double));
  copy(s.x_ref, x.data(), 3 * sizeof(double));
  copy(s.v, v.data(), 3 * sizeof(double));
  copy(s.w, w.data(), 3 * sizeof(double));
  copy(s.f, f.data(), 3 * sizeof(double));
  copy(s.t, t.data(), 3 * sizeof(double));
  copy(s.wall_history, wh.data(), 9 * sizeof(double));
  PetscCall(swarm_restore_view(sw_, &s));
  // the per-grain fields other modules add (the coupling's frozen fluid data; added mass: the grain's
  // last fluid reads) must be the same set: a field missing would start from nothing, one left over
  // would be dropped, and either changes the run. The options that decide the set are named.
  {
    std::string mine, theirs, setting = "the options of an older build";
    for (const auto &ef : p_.extra_fields) mine += (mine.empty() ? "" : ", ") + ef.first;
    std::vector<std::string> ckpt;
    for (const auto &name : r.array_names())
      if (name.rfind("dem_extra_", 0) == 0) ckpt.push_back(name.substr(10));
    bool same = ckpt.size() == p_.extra_fields.size();
    for (const auto &name : ckpt) {
      theirs += (theirs.empty() ? "" : ", ") + name;
      bool used = false;
      for (const auto &ef : p_.extra_fields) used = used || name == ef.first;
      same = same && used;
    }
    if (r.has_attribute("dem_extra_fields_setting")) PetscCall(r.read_attribute("dem_extra_fields_setting", &setting));
    TUMBLER_CHECK_INPUT(
        same,
        "-restart: the checkpoint was written with %s (per-grain fields: %s); this run has %s (per-grain fields: %s): restart with the options of the run that "
        "wrote it",
        setting.c_str(), theirs.empty() ? "none" : theirs.c_str(), p_.extra_fields_setting.c_str(), mine.empty() ? "none" : mine.c_str());
  }
  for (const auto &ef : p_.extra_fields) {
    std::vector<double> data;
    PetscCall(r.read_array("dem_extra_" + ef.first, &data));
    TUMBLER_CHECK_INPUT(data.size() == (size_t)n * ef.second, "-restart: the checkpoint's per-grain field %s has %zu values, expected %lld", ef.first.c_str(),
                        data.size(), (long long)n * ef.second);
    double *e;
    PetscCall(DMSwarmGetField(sw_, ef.first.c_str(), nullptr, nullptr, (void **)&e));
    copy(e, data.data(), ef.second * sizeof(double));
    PetscCall(DMSwarmRestoreField(sw_, ef.first.c_str(), nullptr, nullptr, (void **)&e));
  }
  n_local_  = n;
  rebuilds_ = rebuilds;
  pairs_    = PairList{};
  TUMBLER_CHECK_INPUT(count.size() == (size_t)n && history_.assign(count, std::move(partner), std::move(stretch)),
                      "-restart: the checkpoint's contact history does not match its grains (%zu counts for %lld grains): the file is damaged", count.size(),
                      (long long)n);
  history_packed_ = true;
  request_rebuild();
  PetscFunctionReturn(0);
}

} // namespace tumbler::dem
