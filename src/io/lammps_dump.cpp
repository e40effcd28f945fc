#include "tumbler/io/lammps_dump.hpp"
#include "text_fields.hpp"
#include "tumbler/config/error.hpp"

#include <cerrno>
#include <cinttypes>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <unordered_map>

namespace tumbler::io {

namespace {

// A line reader that knows where it is, for messages and for seeking to a frame.
struct Lines {
  std::ifstream      in;
  const std::string &path;
  int                lineno = 0;
  std::string        line;
  explicit Lines(const std::string &p) : in(p, std::ios::binary), path(p) {}
  bool next()
  {
    if (!std::getline(in, line)) return false;
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  // Next line that is not blank.
  bool next_nonblank()
  {
    while (next())
      if (!detail::trim(line).empty()) return true;
    return false;
  }
};

PetscErrorCode open_lines(Lines *l)
{
  PetscFunctionBeginUser;
  PetscCheck(l->in, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot open the dump file '%s': %s", l->path.c_str(), std::strerror(errno));
  PetscFunctionReturn(0);
}

bool starts_with(const std::string &s, const char *prefix) { return s.compare(0, std::strlen(prefix), prefix) == 0; }

PetscErrorCode check_map(const std::string &path, const std::vector<int> &map)
{
  PetscFunctionBeginUser;
  for (std::size_t k = 0; k < map.size(); ++k)
    TUMBLER_CHECK_INPUT(map[k] >= 0, "%s: the type map gives type %zu the species %d; species must be >= 0", path.c_str(), k + 1, map[k]);
  PetscFunctionReturn(0);
}

PetscErrorCode read_real(Lines *l, const std::string &field, const char *what, double *v)
{
  PetscFunctionBeginUser;
  TUMBLER_CHECK_INPUT(detail::parse_double(field, v), "%s:%d: %s: cannot read '%s' as a number", l->path.c_str(), l->lineno, what, field.c_str());
  TUMBLER_CHECK_INPUT(std::isfinite(*v), "%s:%d: %s: '%s' is not a finite number", l->path.c_str(), l->lineno, what, field.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode read_int(Lines *l, const std::string &field, const char *what, std::int64_t *v)
{
  PetscFunctionBeginUser;
  TUMBLER_CHECK_INPUT(detail::parse_int64(field, v), "%s:%d: %s: cannot read '%s' as an integer", l->path.c_str(), l->lineno, what, field.c_str());
  PetscFunctionReturn(0);
}

// Where each needed quantity sits on an atom line.
struct Layout {
  int         id = -1, type = -1, pos[3] = {-1, -1, -1}, vel[3] = {-1, -1, -1}, omega[3] = {-1, -1, -1}, size = -1;
  bool        scaled = false, diameter = false, has_omega = false;
  std::size_t ncols = 0;
};

PetscErrorCode parse_columns(Lines *l, const std::vector<std::string> &cols, const DumpBox &box, Layout *lay)
{
  PetscFunctionBeginUser;
  *lay       = Layout();
  lay->ncols = cols.size();
  // position triples in order of preference
  const char *const triples[4][3] = {{"x", "y", "z"}, {"xu", "yu", "zu"}, {"xs", "ys", "zs"}, {"xsu", "ysu", "zsu"}};
  auto              find          = [&](const char *name) {
    int at = -1;
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (cols[k] == name) at = static_cast<int>(k);
    return at;
  };
  for (std::size_t a = 0; a < cols.size(); ++a)
    for (std::size_t b = a + 1; b < cols.size(); ++b)
      TUMBLER_CHECK_INPUT(cols[a] != cols[b], "%s:%d: column '%s' appears twice in ITEM: ATOMS", l->path.c_str(), l->lineno, cols[a].c_str());
  lay->id   = find("id");
  lay->type = find("type");
  TUMBLER_CHECK_INPUT(lay->id >= 0, "%s:%d: ITEM: ATOMS has no 'id' column", l->path.c_str(), l->lineno);
  TUMBLER_CHECK_INPUT(lay->type >= 0, "%s:%d: ITEM: ATOMS has no 'type' column", l->path.c_str(), l->lineno);
  for (int t = 0; t < 4 && lay->pos[0] < 0; ++t) {
    int at[3], found = 0;
    for (int d = 0; d < 3; ++d) found += (at[d] = find(triples[t][d])) >= 0;
    TUMBLER_CHECK_INPUT(found == 0 || found == 3, "%s:%d: ITEM: ATOMS has only some of the columns %s %s %s", l->path.c_str(), l->lineno, triples[t][0],
                        triples[t][1], triples[t][2]);
    if (found == 3) {
      for (int d = 0; d < 3; ++d) lay->pos[d] = at[d];
      lay->scaled = t >= 2;
    }
  }
  TUMBLER_CHECK_INPUT(lay->pos[0] >= 0, "%s:%d: ITEM: ATOMS has no positions (x y z, xu yu zu, xs ys zs or xsu ysu zsu)", l->path.c_str(), l->lineno);
  TUMBLER_CHECK_INPUT(!(lay->scaled && box.triclinic), "%s:%d: scaled coordinates in a triclinic box are not supported; dump x y z instead", l->path.c_str(),
                      l->lineno);
  const char *vel[3] = {"vx", "vy", "vz"}, *om[3] = {"omegax", "omegay", "omegaz"};
  int         n_om = 0;
  for (int d = 0; d < 3; ++d) {
    lay->vel[d] = find(vel[d]);
    TUMBLER_CHECK_INPUT(lay->vel[d] >= 0, "%s:%d: ITEM: ATOMS has no '%s' column", l->path.c_str(), l->lineno, vel[d]);
    n_om += (lay->omega[d] = find(om[d])) >= 0;
  }
  TUMBLER_CHECK_INPUT(n_om == 0 || n_om == 3, "%s:%d: ITEM: ATOMS needs all of omegax omegay omegaz or none (found %d)", l->path.c_str(), l->lineno, n_om);
  lay->has_omega = n_om == 3;
  const int r = find("radius"), dm = find("diameter");
  TUMBLER_CHECK_INPUT(r >= 0 || dm >= 0, "%s:%d: ITEM: ATOMS has neither 'radius' nor 'diameter'", l->path.c_str(), l->lineno);
  lay->size     = r >= 0 ? r : dm;
  lay->diameter = r < 0;
  PetscFunctionReturn(0);
}

// Parses the frame whose ITEM: TIMESTEP line is the current line of @p l.
PetscErrorCode parse_frame(Lines *l, const std::vector<int> &map, DumpFrame *f)
{
  PetscFunctionBeginUser;
  *f                               = DumpFrame();
  const int                start   = l->lineno;
  std::int64_t             natoms  = -1;
  bool                     has_box = false;
  std::vector<std::string> fields;
  TUMBLER_CHECK_INPUT(starts_with(l->line, "ITEM: TIMESTEP"), "%s:%d: expected 'ITEM: TIMESTEP' (more atom lines than NUMBER OF ATOMS?), found '%s'",
                      l->path.c_str(), l->lineno, l->line.c_str());
  TUMBLER_CHECK_INPUT(l->next_nonblank(), "%s:%d: the file ends inside ITEM: TIMESTEP", l->path.c_str(), l->lineno);
  PetscCall(read_int(l, detail::trim(l->line), "timestep", &f->timestep));
  for (;;) {
    TUMBLER_CHECK_INPUT(l->next_nonblank(), "%s:%d: the frame that starts on line %d ends before its ITEM: ATOMS", l->path.c_str(), l->lineno, start);
    const std::string item = detail::trim(l->line);
    TUMBLER_CHECK_INPUT(starts_with(item, "ITEM:"), "%s:%d: expected an ITEM: line, found '%s'", l->path.c_str(), l->lineno, item.c_str());
    if (starts_with(item, "ITEM: NUMBER OF ATOMS")) {
      TUMBLER_CHECK_INPUT(l->next_nonblank(), "%s:%d: the file ends inside ITEM: NUMBER OF ATOMS", l->path.c_str(), l->lineno);
      PetscCall(read_int(l, detail::trim(l->line), "number of atoms", &natoms));
      TUMBLER_CHECK_INPUT(natoms >= 0, "%s:%d: negative number of atoms %" PRId64, l->path.c_str(), l->lineno, natoms);
    } else if (item == "ITEM: TIME") {
      TUMBLER_CHECK_INPUT(l->next_nonblank(), "%s:%d: the file ends inside ITEM: TIME", l->path.c_str(), l->lineno);
      PetscCall(read_real(l, detail::trim(l->line), "time", &f->time));
      f->has_time = true;
    } else if (starts_with(item, "ITEM: UNITS")) {
      TUMBLER_CHECK_INPUT(l->next_nonblank(), "%s:%d: the file ends inside ITEM: UNITS", l->path.c_str(), l->lineno);
    } else if (starts_with(item, "ITEM: BOX BOUNDS")) {
      detail::split_blanks(item.substr(std::strlen("ITEM: BOX BOUNDS")), &fields);
      f->box.triclinic = fields.size() >= 3 && fields[0] == "xy" && fields[1] == "xz" && fields[2] == "yz";
      f->box.boundary.clear();
      for (std::size_t k = f->box.triclinic ? 3 : 0; k < fields.size(); ++k) f->box.boundary += (f->box.boundary.empty() ? "" : " ") + fields[k];
      for (int d = 0; d < 3; ++d) {
        TUMBLER_CHECK_INPUT(l->next_nonblank(), "%s:%d: the file ends inside ITEM: BOX BOUNDS", l->path.c_str(), l->lineno);
        detail::split_blanks(l->line, &fields);
        const std::size_t want = f->box.triclinic ? 3 : 2;
        TUMBLER_CHECK_INPUT(fields.size() == want, "%s:%d: a BOX BOUNDS line needs %zu numbers, found %zu", l->path.c_str(), l->lineno, want, fields.size());
        PetscCall(read_real(l, fields[0], "box bound", &f->box.lo[d]));
        PetscCall(read_real(l, fields[1], "box bound", &f->box.hi[d]));
        if (f->box.triclinic) PetscCall(read_real(l, fields[2], "box tilt", &f->box.tilt[d]));
      }
      has_box = true;
    } else if (starts_with(item, "ITEM: ATOMS")) {
      break;
    } else {
      TUMBLER_CHECK_INPUT(false, "%s:%d: unknown item '%s'", l->path.c_str(), l->lineno, item.c_str());
    }
  }
  TUMBLER_CHECK_INPUT(natoms >= 0, "%s:%d: ITEM: ATOMS before ITEM: NUMBER OF ATOMS", l->path.c_str(), l->lineno);
  std::vector<std::string> cols;
  detail::split_blanks(detail::trim(l->line).substr(std::strlen("ITEM: ATOMS")), &cols);
  Layout lay;
  PetscCall(parse_columns(l, cols, f->box, &lay));
  TUMBLER_CHECK_INPUT(has_box || !lay.scaled, "%s:%d: scaled coordinates need ITEM: BOX BOUNDS before ITEM: ATOMS", l->path.c_str(), l->lineno);

  ParticleTable &t = f->particles;
  t.resize(static_cast<std::size_t>(natoms));
  t.has_omega = lay.has_omega;
  std::unordered_map<std::int64_t, int> first_line;
  first_line.reserve(static_cast<std::size_t>(natoms));
  const char *pos_names[3] = {"x", "y", "z"}, *vel_names[3] = {"vx", "vy", "vz"}, *om_names[3] = {"omegax", "omegay", "omegaz"};
  for (std::int64_t i = 0; i < natoms; ++i) {
    TUMBLER_CHECK_INPUT(l->next(), "%s:%d: the file ends after %" PRId64 " of the %" PRId64 " atoms of timestep %" PRId64, l->path.c_str(), l->lineno, i,
                        natoms, f->timestep);
    detail::split_blanks(l->line, &fields);
    TUMBLER_CHECK_INPUT(!fields.empty() && fields[0] != "ITEM:", "%s:%d: found '%s' after %" PRId64 " of the %" PRId64 " atoms of timestep %" PRId64,
                        l->path.c_str(), l->lineno, detail::trim(l->line).c_str(), i, natoms, f->timestep);
    TUMBLER_CHECK_INPUT(fields.size() == lay.ncols, "%s:%d: %zu fields, but ITEM: ATOMS names %zu columns", l->path.c_str(), l->lineno, fields.size(),
                        lay.ncols);
    std::int64_t id, type;
    PetscCall(read_int(l, fields[lay.id], "id", &id));
    PetscCall(read_int(l, fields[lay.type], "type", &type));
    TUMBLER_CHECK_INPUT(type >= 1, "%s:%d: type %" PRId64 " must be >= 1", l->path.c_str(), l->lineno, type);
    TUMBLER_CHECK_INPUT(map.empty() || type <= static_cast<std::int64_t>(map.size()), "%s:%d: type %" PRId64 " has no species (the type map has %zu entries)",
                        l->path.c_str(), l->lineno, type, map.size());
    TUMBLER_CHECK_INPUT(type - 1 <= INT_MAX, "%s:%d: type %" PRId64 " is too large", l->path.c_str(), l->lineno, type);
    const auto seen = first_line.emplace(id, l->lineno);
    TUMBLER_CHECK_INPUT(seen.second, "%s:%d: duplicate id %" PRId64 " in timestep %" PRId64 " (first on line %d)", l->path.c_str(), l->lineno, id, f->timestep,
                        seen.first->second);
    t.id[i]      = id;
    t.species[i] = map.empty() ? static_cast<int>(type - 1) : map[type - 1];
    double size;
    PetscCall(read_real(l, fields[lay.size], lay.diameter ? "diameter" : "radius", &size));
    TUMBLER_CHECK_INPUT(size > 0, "%s:%d: %s = %s must be > 0", l->path.c_str(), l->lineno, lay.diameter ? "diameter" : "radius", fields[lay.size].c_str());
    t.radius[i] = lay.diameter ? 0.5 * size : size;
    for (int d = 0; d < 3; ++d) {
      double p;
      PetscCall(read_real(l, fields[lay.pos[d]], pos_names[d], &p));
      t.x[3 * i + d] = lay.scaled ? f->box.lo[d] + p * (f->box.hi[d] - f->box.lo[d]) : p;
      PetscCall(read_real(l, fields[lay.vel[d]], vel_names[d], &t.v[3 * i + d]));
      if (lay.has_omega) PetscCall(read_real(l, fields[lay.omega[d]], om_names[d], &t.w[3 * i + d]));
    }
  }
  PetscFunctionReturn(0);
}

// Stream offsets and line numbers of every ITEM: TIMESTEP line.
PetscErrorCode index_frames(Lines *l, std::vector<std::streampos> *pos, std::vector<int> *lines)
{
  PetscFunctionBeginUser;
  pos->clear();
  lines->clear();
  for (;;) {
    const std::streampos here = l->in.tellg();
    if (!l->next()) break;
    if (starts_with(l->line, "ITEM: TIMESTEP")) {
      pos->push_back(here);
      lines->push_back(l->lineno);
    }
  }
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode count_lammps_dump_frames(const std::string &path, PetscInt *n)
{
  PetscFunctionBeginUser;
  Lines l(path);
  PetscCall(open_lines(&l));
  std::vector<std::streampos> pos;
  std::vector<int>            lines;
  PetscCall(index_frames(&l, &pos, &lines));
  *n = static_cast<PetscInt>(pos.size());
  PetscFunctionReturn(0);
}

PetscErrorCode read_lammps_dump_frame(const std::string &path, PetscInt index, const std::vector<int> &type_to_species, DumpFrame *out)
{
  PetscFunctionBeginUser;
  PetscCall(check_map(path, type_to_species));
  Lines l(path);
  PetscCall(open_lines(&l));
  std::vector<std::streampos> pos;
  std::vector<int>            lines;
  PetscCall(index_frames(&l, &pos, &lines));
  const PetscInt n = static_cast<PetscInt>(pos.size());
  TUMBLER_CHECK_INPUT(n > 0, "%s: no ITEM: TIMESTEP found: not a LAMMPS text dump", path.c_str());
  const PetscInt k = index < 0 ? n + index : index;
  TUMBLER_CHECK_INPUT(k >= 0 && k < n,
                      "%s: frame %" PetscInt_FMT " requested, but the file holds %" PetscInt_FMT " frames (valid: 0..%" PetscInt_FMT " or -1..-%" PetscInt_FMT
                      ")",
                      path.c_str(), index, n, n - 1, n);
  l.in.clear();
  l.in.seekg(pos[k]);
  l.lineno = lines[k] - 1;
  PetscCheck(l.next(), PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "%s: cannot seek back to line %d", path.c_str(), lines[k]);
  PetscCall(parse_frame(&l, type_to_species, out));
  PetscFunctionReturn(0);
}

PetscErrorCode read_lammps_dump(const std::string &path, const std::vector<int> &type_to_species, std::vector<DumpFrame> *frames)
{
  PetscFunctionBeginUser;
  PetscCall(check_map(path, type_to_species));
  Lines l(path);
  PetscCall(open_lines(&l));
  frames->clear();
  while (l.next_nonblank()) {
    frames->emplace_back();
    PetscCall(parse_frame(&l, type_to_species, &frames->back()));
  }
  TUMBLER_CHECK_INPUT(!frames->empty(), "%s: no ITEM: TIMESTEP found: not a LAMMPS text dump", path.c_str());
  PetscFunctionReturn(0);
}

} // namespace tumbler::io
