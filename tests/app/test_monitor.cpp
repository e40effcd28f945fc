// The solver's monitor on a known lattice: contact ratios counted from the DEM's neighbour
// list (across ranks) equal the lattice's exact pair counts, and the zone counts its exact
// counts per quadrant and box.
#include <catch2/catch.hpp>

#include "tumbler/app/monitor.hpp"

using namespace tumbler;

TEST_CASE("contact ratios of a simple cubic lattice split in two species", "[regression][app]")
{
  // 8 x 8 x 4 grains of d = 2 mm at spacing d (touching; diagonals at sqrt(2) d are not
  // contacts at l <= 1.05 d); species 0 (the denser, heavy) for the 4 columns x < 0.
  // Pairs: along x 7*8*4 = 224 (32 across the species interface), along y 8*7*4 = 224,
  // along z 8*8*3 = 192, all within one species: hh = ll = (224 - 32)/2 + 224/2 + 192/2 = 304.
  const int      nx = 8, ny = 8, nz = 4;
  const double   d = 2e-3;
  app::RunParams r;
  r.drum.radius = 0.03;
  r.drum.length = 0.012;
  r.drum.rpm    = 0;
  dem::DemParams p;
  p.species    = {{7803.0, d, 0}, {1382.0, d, 0}};
  p.gravity[1] = 0.0;
  io::ParticleTable t;
  t.resize(nx * ny * nz);
  int k = 0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int l = 0; l < nz; ++l, ++k) {
        t.id[k]        = k;
        t.species[k]   = i < nx / 2 ? 0 : 1;
        t.radius[k]    = d / 2;
        t.x[3 * k]     = (i - (nx - 1) / 2.0) * d;
        t.x[3 * k + 1] = (j - (ny - 1) / 2.0) * d;
        t.x[3 * k + 2] = 0.002 + l * d;
      }
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank != 0) t.resize(0); // rank 0 holds the grains; the first rebuild distributes them
  dem::DemSolver dem;
  REQUIRE(dem.setup(PETSC_COMM_WORLD, p, r.drum) == 0);
  REQUIRE(dem.add(t) == 0);
  REQUIRE(dem.initialize() == 0);
  // zones: the lattice's quadrants about the axis hold 4 x 4 x 4 grains each (the lattice is
  // centred on it, no grain on an axis line), species 0 only on the x < 0 side (q2, q3); a box
  // over the lowest layer (z in [1 mm, 3 mm)) holds 8 x 8 grains, half of each species
  REQUIRE(analysis::parse_zones("-monitor_zones", "q1;q2;q3;q4;box:-1,1,-1,1,1e-3,3e-3", &r.zones) == 0);
  app::Monitor m;
  REQUIRE(m.setup(r, p) == 0);
  CHECK(m.heavy_species() == 0);
  app::MonitorRow row;
  REQUIRE(m.measure(dem, &row) == 0);
  CHECK(row.z.counts.hh == 304);
  CHECK(row.z.counts.ll == 304);
  CHECK(row.z.counts.hl == 32);
  CHECK(row.z.z_hl == Approx(32.0 / 640.0).epsilon(1e-12));
  CHECK(row.z.z_hh + row.z.z_ll + row.z.z_hl == Approx(1.0).epsilon(1e-12));
  CHECK(row.max_overlap_ratio < 1e-12); // touching, not overlapping
  REQUIRE(row.zone_counts.size() == 10);
  const std::vector<long long> want{0, 64, 64, 0, 64, 0, 0, 64, 32, 32}; // [zone][species], summed over the ranks
  CHECK(row.zone_counts == want);
  REQUIRE(dem.destroy() == 0);
}
