// Small helpers shared by the DEM verification tests: build a DemParams / drum, add a
// few grains by hand, step, and read grains back by id (the solver reorders its grains
// at every neighbour-list rebuild, so table rows are not stable).
#pragma once
#include <catch2/catch.hpp>

#include "tumbler/config/drum.hpp"
#include "tumbler/dem/collision_time.hpp"
#include "tumbler/dem/contact_normal_hertz.hpp"
#include "tumbler/dem/dem_params.hpp"
#include "tumbler/dem/dem_solver.hpp"
#include "tumbler/io/particle_table.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace demtest {

using tumbler::DrumGeometry;
using tumbler::dem::DemParams;
using tumbler::dem::DemSolver;
using tumbler::dem::Material;
using tumbler::dem::RollingModel;
using tumbler::dem::Species;
using tumbler::io::ParticleTable;

inline double sphere_mass(double density, double r) { return density * 4.0 / 3.0 * M_PI * r * r * r; }

/// A grain to add by hand.
struct Grain {
  std::int64_t id      = 0;
  int          species = 0;
  double       x[3]{}, v[3]{}, w[3]{};
};

/// Parameters with no gravity, no grains to insert, the given material and step.
inline DemParams make_params(std::vector<Species> species, const Material &m, double dt, RollingModel rolling = RollingModel::none)
{
  DemParams p;
  p.species      = std::move(species);
  p.material     = m;
  p.dt           = dt;
  p.rolling      = rolling;
  p.rolling_name = rolling == RollingModel::cdt ? "cdt" : "none";
  p.gravity[0] = p.gravity[1] = p.gravity[2] = 0.0;
  return p;
}

inline DrumGeometry make_drum(double radius, double length, double rpm)
{
  DrumGeometry d;
  d.radius = radius;
  d.length = length;
  d.rpm    = rpm;
  d.cx = d.cy = 0.0;
  return d;
}

/// Owns a DemSolver on a communicator; grains are added on the first rank of it.
class Scene {
public:
  Scene(MPI_Comm comm, const DemParams &p, const DrumGeometry &drum, const std::vector<Grain> &grains) : p_(p)
  {
    REQUIRE(dem.setup(comm, p, drum) == 0);
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    ParticleTable t;
    if (rank == 0) {
      t.resize(grains.size());
      t.has_omega = true;
      for (size_t k = 0; k < grains.size(); ++k) {
        t.id[k]      = grains[k].id;
        t.species[k] = grains[k].species;
        t.radius[k]  = p.species[grains[k].species].diameter / 2;
        for (int d = 0; d < 3; ++d) {
          t.x[3 * k + d] = grains[k].x[d];
          t.v[3 * k + d] = grains[k].v[d];
          t.w[3 * k + d] = grains[k].w[d];
        }
      }
    }
    REQUIRE(dem.add(t) == 0);
    REQUIRE(dem.initialize() == 0);
  }
  ~Scene() { dem.destroy(); }
  Scene(const Scene &)            = delete;
  Scene &operator=(const Scene &) = delete;

  void step(double omega)
  {
    if (dem.step(omega) != 0) throw std::runtime_error("DemSolver::step failed");
    t_ += p_.dt;
  }
  /// Local grains, refreshed.
  const ParticleTable &table()
  {
    if (dem.local_table(&tab_) != 0) throw std::runtime_error("local_table failed");
    return tab_;
  }
  /// Row of grain @p id in the last table() (-1 when not local).
  int row(std::int64_t id) const
  {
    for (size_t k = 0; k < tab_.size(); ++k)
      if (tab_.id[k] == id) return (int)k;
    return -1;
  }
  double time() const { return t_; }

  DemSolver dem;

private:
  DemParams     p_;
  ParticleTable tab_;
  double        t_ = 0.0;
};

/// Hertz stiffness prefactor k = 4/3 E* sqrt(R*).
inline double hertz_k(const Material &m, double r_star) { return 4.0 / 3.0 * m.e_star() * std::sqrt(r_star); }

/// Static overlap of a Hertz contact carrying force @p f.
inline double static_overlap(const Material &m, double r_star, double f) { return std::pow(f / hertz_k(m, r_star), 2.0 / 3.0); }

} // namespace demtest
