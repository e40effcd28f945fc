#include "tumbler/analysis/particle_checks.hpp"

#include <cctype>
#include <cmath>
#include <fstream>

namespace tumbler::analysis {

std::string RowLabels::operator()(const io::ParticleTable &t, std::size_t p) const
{
  if (p < lines.size()) return path + ":" + std::to_string(lines[p]) + note;
  return path + note + ": grain id " + std::to_string((long long)t.id[p]) + " (row " + std::to_string(p) + ")";
}

#define CHECK_ROW(cond, ...) PetscCheck((cond), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, __VA_ARGS__)

PetscErrorCode check_particles(const io::ParticleTable &t, const DrumGeometry &drum, const RowLabels &label)
{
  PetscFunctionBeginUser;
  CHECK_ROW(t.size() > 0, "%s: no grains", label.where().c_str());
  const double           slack = 1e-9 * drum.radius;
  std::vector<long long> per;
  for (std::size_t p = 0; p < t.size(); ++p) {
    const double *x = &t.x[3 * p], *v = &t.v[3 * p];
    bool          finite = std::isfinite(t.radius[p]);
    for (int d = 0; d < 3; ++d) finite = finite && std::isfinite(x[d]) && std::isfinite(v[d]);
    CHECK_ROW(finite, "%s: a position, velocity or radius is not finite", label(t, p).c_str());
    CHECK_ROW(t.radius[p] > 0, "%s: radius %g m is not positive", label(t, p).c_str(), t.radius[p]);
    const double r = std::hypot(x[0] - drum.cx, x[1] - drum.cy);
    CHECK_ROW(r <= drum.radius + slack, "%s: grain centre (%g, %g, %g) m lies outside the drum: %g m from the axis, -drum_radius is %g m (-drum_center %g,%g)",
              label(t, p).c_str(), x[0], x[1], x[2], r, drum.radius, drum.cx, drum.cy);
    CHECK_ROW(x[2] >= -slack && x[2] <= drum.length + slack,
              "%s: grain centre z = %g m lies outside the drum: the end caps are at z = 0 and -drum_length = %g m", label(t, p).c_str(), x[2], drum.length);
    CHECK_ROW(t.species[p] >= 0, "%s: species %d is negative", label(t, p).c_str(), t.species[p]);
    if ((std::size_t)t.species[p] >= per.size()) per.resize(t.species[p] + 1, 0);
    ++per[t.species[p]];
  }
  for (std::size_t s = 0; s < per.size(); ++s)
    CHECK_ROW(per[s] > 0, "%s: species %zu has no grains (species present up to %zu; a mixture needs every species 0..%zu)", label.where().c_str(), s,
              per.size() - 1, per.size() - 1);
  CHECK_ROW(per.size() >= 2, "%s: only species 0 is present; the mixing measures need two species", label.where().c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode csv_data_lines(const std::string &path, std::vector<long> *lines)
{
  PetscFunctionBeginUser;
  lines->clear();
  std::ifstream f(path);
  PetscCheck(f.good(), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot open", path.c_str());
  std::string line;
  long        no     = 0;
  bool        header = true;
  while (std::getline(f, line)) {
    ++no;
    std::size_t a = 0;
    while (a < line.size() && std::isspace((unsigned char)line[a])) ++a;
    if (a == line.size() || line[a] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    lines->push_back(no);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode dump_data_lines(const std::string &path, PetscInt frame, std::size_t n, std::vector<long> *lines)
{
  PetscFunctionBeginUser;
  lines->clear();
  std::ifstream f(path);
  PetscCheck(f.good(), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot open", path.c_str());
  std::string line;
  long        no = 0;
  PetscInt    k  = -1;
  while (std::getline(f, line)) {
    ++no;
    if (line.compare(0, 14, "ITEM: TIMESTEP") == 0) ++k;
    else if (k == frame && line.compare(0, 11, "ITEM: ATOMS") == 0) {
      for (std::size_t p = 0; p < n; ++p) lines->push_back(no + 1 + (long)p);
      break;
    }
  }
  PetscFunctionReturn(0);
}

} // namespace tumbler::analysis
