#include "tumbler/dem/dem_solver.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/dem/collision_time.hpp"
#include "tumbler/dem/drum_walls.hpp"

#include "petsc_swarm_compat.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <numeric>
#include <type_traits>

namespace tumbler::dem {

static double grain_mass(double density, double radius) { return density * 4.0 / 3.0 * M_PI * radius * radius * radius; }

PetscErrorCode DemSolver::setup(MPI_Comm comm, const DemParams &p, const DrumGeometry &drum)
{
  PetscFunctionBeginUser;
  comm_ = comm;
  p_    = p;
  drum_ = drum;
  PetscCallMPI(MPI_Comm_rank(comm, &rank_));
  PetscCallMPI(MPI_Comm_size(comm, &size_));
  // --- physics checks before any work (dem_inspection.cpp) ------------------------------
  PetscCall(inspect_inputs(p, drum, &table_, &derived_));
  make_pair_consts();
  TUMBLER_CHECK_INPUT(contact_block_select(p.simd), "-dem_simd: '%s' is not available in this build on this processor", p.simd.c_str());

  // --- PETSc objects ---------------------------------------------------------------------
  PetscCall(log.neighbor.registered("DEM neighbour search", "DEMNeighbor"));
  PetscCall(log.contacts.registered("DEM contacts", "DEMContacts"));
  PetscCall(log.migrate.registered("DEM migration", "DEMMigrate"));
  PetscCall(log.ghosts.registered("DEM ghosts", "DEMGhosts"));
  PetscCall(log.integrate.registered("DEM integration", "DEMIntegrate"));
  cut_ = 2.0 * p.max_radius() + p.skin;
  decomp_.reset(size_);
  PetscCall(DMCreate(comm, &sw_));
  PetscCall(DMSetType(sw_, DMSWARM));
  PetscCall(DMSetDimension(sw_, 3));
  PetscCall(DMSwarmSetType(sw_, DMSWARM_PIC));
  // The swarm's cell DM is nominal: a DMDA of one cell per rank spanning the drum's box. The
  // grains are not located in it (migration is by the rank field, set from the boxes).
  PetscCall(DMDACreate3d(comm_, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DMDA_STENCIL_BOX, size_, 1, 1, size_, 1, 1, 1, 1, nullptr, nullptr,
                         nullptr, &da_));
  PetscCall(DMSetUp(da_));
  PetscCall(DMDASetUniformCoordinates(da_, drum.cx - drum.radius, drum.cx + drum.radius, drum.cy - drum.radius, drum.cy + drum.radius, 0.0, drum.length));
  PetscCall(DMSwarmSetCellDM(sw_, da_));
  PetscCall(DMSwarmInitializeFieldRegister(sw_));
  PetscCall(swarm_register_fields(sw_));
  for (const auto &ef : p.extra_fields) PetscCall(DMSwarmRegisterPetscDatatypeField(sw_, ef.first.c_str(), ef.second, PETSC_REAL));
  PetscCall(DMSwarmFinalizeFieldRegister(sw_));
  PetscCall(DMSwarmSetLocalSizes(sw_, 0, 1024));
  PetscCall(DMSetUp(sw_)); // sets the PIC migrate type; overridden below
  // Migrate by the rank field we set from the boxes (cheap), not by point location in
  // the cell DM (petsc_swarm_compat.hpp: the private header PETSc 3.18 needs for it).
  PetscCall(compat::swarm_set_basic_migration(sw_));
  n_local_       = 0;
  force_rebuild_ = true;
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::destroy()
{
  PetscFunctionBeginUser;
  if (sw_) PetscCall(DMDestroy(&sw_));
  if (da_) PetscCall(DMDestroy(&da_));
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::add(const io::ParticleTable &t)
{
  PetscInt  n0;
  SwarmView s;
  PetscFunctionBeginUser;
  PetscCall(DMSwarmGetLocalSize(sw_, &n0));
  PetscCheck(n0 == n_local_, comm_, PETSC_ERR_ARG_WRONGSTATE, "add() after ghosts were built");
  PetscCall(DMSwarmAddNPoints(sw_, (PetscInt)t.size()));
  PetscCall(swarm_get_view(sw_, &s));
  for (size_t k = 0; k < t.size(); ++k) {
    const PetscInt i = n0 + (PetscInt)k;
    PetscCheck(t.species[k] >= 0 && t.species[k] < (int)p_.species.size(), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "grain %lld has species %d but only %zu species are defined (-species_density)", (long long)t.id[k], t.species[k], p_.species.size());
    s.id[i]      = t.id[k];
    s.species[i] = t.species[k];
    s.radius[i]  = t.radius[k];
    s.mass[i]    = grain_mass(p_.species[t.species[k]].density, t.radius[k]);
    for (int d = 0; d < 3; ++d) {
      s.x[3 * i + d]     = t.x[3 * k + d];
      s.v[3 * i + d]     = t.v[3 * k + d];
      s.w[3 * i + d]     = t.has_omega ? t.w[3 * k + d] : 0.0;
      s.f[3 * i + d]     = 0.0;
      s.t[3 * i + d]     = 0.0;
      s.x_ref[3 * i + d] = t.x[3 * k + d];
    }
    std::fill(s.wall_history + 9 * i, s.wall_history + 9 * i + 9, 0.0);
  }
  PetscCall(swarm_restore_view(sw_, &s));
  n_local_ += (PetscInt)t.size();
  if (history_packed_) history_.append((PetscInt)t.size()); // the store is the record (after read_state)
  force_rebuild_ = true;
  PetscFunctionReturn(0);
}

PetscInt64 DemSolver::global_count() const
{
  PetscInt64 n = n_local_, g = 0;
  MPI_Allreduce(&n, &g, 1, MPIU_INT64, MPI_SUM, comm_);
  return g;
}

PetscErrorCode DemSolver::local_table(io::ParticleTable *t) const
{
  SwarmView s;
  PetscFunctionBeginUser;
  PetscCall(swarm_get_view(sw_, &s));
  t->resize(n_local_);
  t->has_omega = true;
  for (PetscInt i = 0; i < n_local_; ++i) {
    t->id[i]      = s.id[i];
    t->species[i] = (int)s.species[i];
    t->radius[i]  = s.radius[i];
    for (int d = 0; d < 3; ++d) {
      t->x[3 * i + d] = s.x[3 * i + d];
      t->v[3 * i + d] = s.v[3 * i + d];
      t->w[3 * i + d] = s.w[3 * i + d];
    }
  }
  PetscCall(swarm_restore_view(sw_, &s));
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------------------------------
// Forces. Instantiated once per rolling model; everything per pair is inlined.
void DemSolver::make_pair_consts()
{
  const int n = table_.n;
  pair_consts_.resize((size_t)n * n);
  wall_consts_.resize((size_t)n_walls * n);
  for (int a = 0; a < n; ++a) {
    const double ra = p_.species[a].diameter / 2, ma = derived_.grain_mass[a];
    for (int b = 0; b < n; ++b) pair_consts_[(size_t)a * n + b] = grain_pair_const(table_.of(a, b), ra, ma, p_.species[b].diameter / 2, derived_.grain_mass[b]);
    for (int k = 0; k < n_walls; ++k) wall_consts_[(size_t)k * n + a] = wall_pair_const(table_.wall[a], wall_hertz_radius(drum_, k, ra), ra, ma);
  }
}

PetscErrorCode DemSolver::check_mono_sized()
{
  SwarmView s;
  PetscFunctionBeginUser;
  PetscCall(swarm_get_view(sw_, &s));
  int mono = 1;
  for (PetscInt i = 0; i < s.n && mono; ++i) {
    const int k = s.species[i];
    mono        = s.radius[i] == p_.species[k].diameter / 2 && s.mass[i] == derived_.grain_mass[k];
  }
  PetscCall(swarm_restore_view(sw_, &s));
  // one verdict for every rank: a pair split over two ranks takes the same path on both
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &mono, 1, MPI_INT, MPI_LAND, comm_));
  mono_sized_ = mono;
  PetscFunctionReturn(0);
}

// Mono: every grain has its species' radius and mass, so a contact's constants are its species
// pair's (pair_consts_, wall_consts_); otherwise they are made per contact from the law and the
// two grains (the same expressions: both paths give the same bits on a mono-sized bed).
template <class Rolling, bool Mono> void DemSolver::forces(SwarmView &s, double omega)
{
  const ContactLaw *laws = table_.grain.data(), *wall_laws = table_.wall.data();
  const PairConst  *pcs = pair_consts_.data(), *wcs = wall_consts_.data();
  const int         ns = table_.n;
  const PetscInt    n  = n_local_;
  const double     *g  = p_.gravity;
  for (PetscInt i = 0; i < n; ++i) {
    const double m = s.mass[i];
    s.f[3 * i]     = m * g[0];
    s.f[3 * i + 1] = m * g[1];
    s.f[3 * i + 2] = m * g[2];
    s.t[3 * i] = s.t[3 * i + 1] = s.t[3 * i + 2] = 0.0;
  }
  // Grain pairs: the touching ones are gathered into a block, evaluated together
  // (contact_block.hpp: several per vector instruction), then added to the grains in the
  // pairs' order, so the sums are those of a pair-by-pair loop.
  const int     *A = pairs_.a.data(), *B = pairs_.b.data();
  double        *H    = pairs_.stretch.data();
  unsigned char *held = pairs_.held.data();
  const size_t   np   = pairs_.size();
  ContactBlock  &blk  = block_;
  blk.n               = 0;
  const auto flush    = [&] {
    contact_block<Rolling, !Mono>(blk, p_.dt);
    for (int l = 0; l < blk.n; ++l) {
      const int a = blk.a[l], b = blk.b[l];
      store3(H + 3 * blk.pair[l], {blk.hx[l], blk.hy[l], blk.hz[l]});
      const Vec3 f{blk.fx[l], blk.fy[l], blk.fz[l]};
      if (a < n) {
        add3(s.f + 3 * a, f);
        add3(s.t + 3 * a, {blk.tax[l], blk.tay[l], blk.taz[l]});
      }
      if (b < n) {
        add3(s.f + 3 * b, -1.0 * f);
        add3(s.t + 3 * b, {blk.tbx[l], blk.tby[l], blk.tbz[l]});
      }
    }
    blk.n = 0;
  };
  // The pairs of a stretch of the list are tested and their geometry written to the next
  // lane whether they touch or not, the lane kept only if they do: no branch on touching
  // (unpredictable: about 40 % of listed pairs are apart). Then the touching ones' velocities,
  // spins, constants and stretch are gathered.
  for (size_t k0 = 0; k0 < np;) {
    int m = 0;
    for (; k0 < np && m < ContactBlock::capacity; ++k0) {
      const int           a = A[k0], b = B[k0];
      const Vec3          dx = load3(s.x + 3 * a) - load3(s.x + 3 * b);
      const double        ra = s.radius[a], rb = s.radius[b], rs = ra + rb;
      const double        d2       = dot(dx, dx);
      const unsigned char touching = !(d2 >= rs * rs);
      blk.pair[m] = k0, blk.a[m] = a, blk.b[m] = b;
      blk.dx[m] = dx.x, blk.dy[m] = dx.y, blk.dz[m] = dx.z, blk.d2[m] = d2, blk.ra[m] = ra, blk.rb[m] = rb;
      m += touching;
      if (held[k0] > touching) { // just came apart: the stretch goes
        double *h = H + 3 * k0;
        h[0] = h[1] = h[2] = 0.0;
      }
      held[k0] = touching;
    }
    for (int l = 0; l < m; ++l) {
      const int  a = blk.a[l], b = blk.b[l];
      const int  pair = s.species[a] * ns + s.species[b];
      const Vec3 dv = load3(s.v + 3 * a) - load3(s.v + 3 * b), wa = load3(s.w + 3 * a), wb = load3(s.w + 3 * b);
      if (Mono) blk.set_motion(l, dv, wa, wb, pcs[pair], H + 3 * blk.pair[l]);
      else blk.set_motion(l, dv, wa, wb, s.mass[a], s.mass[b], laws[pair], H + 3 * blk.pair[l]);
    }
    blk.n = m;
    flush();
  }
  const Vec3 w_wall{0.0, 0.0, omega};
  for (PetscInt i = 0; i < n; ++i) {
    const Vec3   x = load3(s.x + 3 * i);
    const double r = s.radius[i];
    for (int k = 0; k < n_walls; ++k) {
      WallTouch wt;
      double   *h = s.wall_history + 9 * i + 3 * k;
      if (!wall_touch(drum_, k, x, r, &wt)) {
        h[0] = h[1] = h[2] = 0.0;
        continue;
      }
      const double la = r - 0.5 * wt.delta;
      const Vec3   w  = load3(s.w + 3 * i);
      double       uw[3];
      drum_.wall_velocity(omega, wt.point.x, wt.point.y, uw);
      const Vec3 vrel = load3(s.v + 3 * i) - cross(la * w, wt.n) - load3(uw);
      PairConst  made;
      if (!Mono) made = wall_pair_const(wall_laws[s.species[i]], wt.r_star, r, s.mass[i]);
      const ContactResult c = contact<Rolling>(Mono ? wcs[k * ns + s.species[i]] : made, wt.delta, wt.n, vrel, w - w_wall, h);
      add3(s.f + 3 * i, c.force);
      add3(s.t + 3 * i, (-la) * cross(wt.n, c.ft) + c.rolling);
    }
  }
}

void DemSolver::compute_forces(SwarmView &s, double omega)
{
  switch (p_.rolling) { // the contact loop compiled for each model of the list (contact_rolling.hpp)
#define TUMBLER_X(name, type, text) \
  case RollingModel::name: mono_sized_ ? forces<type, true>(s, omega) : forces<type, false>(s, omega); break;
    TUMBLER_ROLLING_MODELS(TUMBLER_X)
#undef TUMBLER_X
  }
}

PetscErrorCode DemSolver::initialize()
{
  SwarmView s;
  PetscFunctionBeginUser;
  PetscCall(rebuild());
  PetscCall(swarm_get_view(sw_, &s));
  PetscCall(log.contacts.begin());
  compute_forces(s, omega_now_);
  PetscCall(log.contacts.end());
  if (grain_force_) PetscCall(grain_force_->add(sw_, s, n_local_));
  PetscCall(swarm_restore_view(sw_, &s));
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::step(double omega)
{
  SwarmView s;
  PetscFunctionBeginUser;
  omega_now_ = omega;
  ++steps_;
  const double   dt = p_.dt, hdt = 0.5 * dt;
  const PetscInt n = n_local_;
  PetscCall(log.integrate.begin());
  PetscCall(swarm_get_view(sw_, &s));
  double moved2 = 0.0;
  for (PetscInt i = 0; i < n; ++i) {
    const double im = hdt / s.mass[i], ii = hdt / (0.4 * s.mass[i] * s.radius[i] * s.radius[i]);
    for (int d = 0; d < 3; ++d) {
      s.v[3 * i + d] += im * s.f[3 * i + d];
      s.w[3 * i + d] += ii * s.t[3 * i + d];
      s.x[3 * i + d] += dt * s.v[3 * i + d];
    }
    const double ex = s.x[3 * i] - s.x_ref[3 * i], ey = s.x[3 * i + 1] - s.x_ref[3 * i + 1], ez = s.x[3 * i + 2] - s.x_ref[3 * i + 2];
    moved2 = std::max(moved2, ex * ex + ey * ey + ez * ez);
  }
  PetscCall(swarm_restore_view(sw_, &s));
  PetscCall(log.integrate.end());
  int need = force_rebuild_ || moved2 > 0.25 * p_.skin * p_.skin;
  if (size_ > 1) PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &need, 1, MPI_INT, MPI_LOR, comm_));
  if (need) PetscCall(rebuild());
  PetscCall(swarm_get_view(sw_, &s));
  if (!need && size_ > 1) {
    PetscCall(log.ghosts.begin());
    PetscCall(ghosts_.update(comm_, n, s.x, s.v, s.w));
    PetscCall(log.ghosts.end());
  }
  PetscCall(log.contacts.begin());
  compute_forces(s, omega);
  PetscCall(log.contacts.end());
  if (grain_force_) PetscCall(grain_force_->add(sw_, s, n_local_));
  PetscCall(log.integrate.begin());
  for (PetscInt i = 0; i < n_local_; ++i) {
    const double im = hdt / s.mass[i], ii = hdt / (0.4 * s.mass[i] * s.radius[i] * s.radius[i]);
    for (int d = 0; d < 3; ++d) {
      s.v[3 * i + d] += im * s.f[3 * i + d];
      s.w[3 * i + d] += ii * s.t[3 * i + d];
    }
  }
  PetscCall(swarm_restore_view(sw_, &s));
  PetscCall(log.integrate.end());
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------------------------------
// Rebuild: ghosts dropped -> history packed -> rebalance/migrate -> sort -> ghosts -> pairs.
PetscErrorCode DemSolver::pack_history()
{
  SwarmView s;
  PetscFunctionBeginUser;
  if (history_packed_) PetscFunctionReturn(0); // packed already, or restored from a checkpoint: the store is the record
  PetscCall(swarm_get_view(sw_, &s));
  history_.pack(pairs_, s.id, n_local_);
  PetscCall(swarm_restore_view(sw_, &s));
  history_packed_ = true;
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::rebalance()
{
  SwarmView s;
  PetscFunctionBeginUser;
  // work per grain: the grain itself (integration, walls, its list pairs) plus its contacts;
  // from the packed history, which a checkpoint restores, so a restart rebalances alike
  std::vector<PetscInt64> work(n_local_);
  PetscInt64              local = 0, worst = 0, total = 0, sums[2];
  for (PetscInt i = 0; i < n_local_; ++i) {
    work[i] = 1 + (i < history_.grains() ? history_.count(i) : 0);
    local += work[i];
  }
  PetscCallMPI(MPI_Allreduce(&local, &worst, 1, MPIU_INT64, MPI_MAX, comm_));
  const PetscInt64 mine[2] = {local, n_local_};
  PetscCallMPI(MPI_Allreduce(mine, sums, 2, MPIU_INT64, MPI_SUM, comm_));
  total = sums[0];
  if (decomp_.built() && (double)worst <= p_.rebalance_tolerance * (double)total / size_) PetscFunctionReturn(0);
  if (!decomp_.built() && sums[1] < size_) // handled (a rank without grains steps with the others), but worth saying
    PetscCall(PetscPrintf(
        comm_, "tumbler: note: %" PetscInt64_FMT " grains on %d ranks: %" PetscInt64_FMT " of the ranks hold no grain and only wait for the others\n", sums[1],
        size_, (PetscInt64)size_ - sums[1]));
  PetscCall(swarm_get_view(sw_, &s));
  PetscCall(decomp_.build(comm_, p_.decomposition, n_local_, s.x, work.data()));
  PetscCall(swarm_restore_view(sw_, &s));
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::sort_local()
{
  SwarmView s;
  PetscFunctionBeginUser;
  PetscCall(swarm_get_view(sw_, &s));
  const PetscInt n = n_local_;
  grid_.bin(s.x, n, cut_);
  std::vector<std::pair<std::int64_t, std::int64_t>> key(n);
  for (PetscInt i = 0; i < n; ++i) key[i] = {grid_.cell_of(s.x + 3 * i), s.id[i]};
  std::vector<PetscInt> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::sort(perm.begin(), perm.end(), [&](PetscInt a, PetscInt b) { return key[a] < key[b]; });
  PetscCheck(history_packed_, PETSC_COMM_SELF, PETSC_ERR_PLIB, "sort_local() with the contact history still in the pairs");
  history_.permute(perm);
  // note: the grid's origin is the grains' bounding box, so the order depends only on the grains
  std::vector<char> tmp;
  auto              apply = [&](void *base, size_t rec) {
    tmp.resize(rec * n);
    char *src = (char *)base;
    if (n == 0) return; // a rank without grains: its fields may be null (memcpy of null is undefined even for 0 bytes)
    for (PetscInt i = 0; i < n; ++i) std::memcpy(tmp.data() + rec * i, src + rec * perm[i], rec);
    std::memcpy(src, tmp.data(), rec * n);
  };
  apply(s.id, sizeof(std::int64_t));
  apply(s.species, sizeof(PetscInt));
  apply(s.radius, sizeof(double));
  apply(s.mass, sizeof(double));
  apply(s.x, 3 * sizeof(double));
  apply(s.v, 3 * sizeof(double));
  apply(s.w, 3 * sizeof(double));
  apply(s.f, 3 * sizeof(double));
  apply(s.t, 3 * sizeof(double));
  apply(s.x_ref, 3 * sizeof(double));
  apply(s.wall_history, 9 * sizeof(double));
  for (const auto &ef : p_.extra_fields) {
    double *e;
    PetscCall(DMSwarmGetField(sw_, ef.first.c_str(), nullptr, nullptr, (void **)&e));
    apply(e, ef.second * sizeof(double));
    PetscCall(DMSwarmRestoreField(sw_, ef.first.c_str(), nullptr, nullptr, (void **)&e));
  }
  PetscCall(swarm_restore_view(sw_, &s));
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::rebuild()
{
  SwarmView s;
  PetscFunctionBeginUser;
  // a grain that is not finite or flew far off would wreck the cell binning (a bed gone
  // unstable between two monitor rows): stop here, naming it (O(n), once per rebuild; the
  // monitor rows check the drum itself, check_state())
  PetscCall(check_state(steps_, 10.0));
  PetscCall(log.migrate.begin());
  PetscCall(pack_history());                            // reads the ghosts' ids: before they are dropped
  PetscCall(DMSwarmSetLocalSizes(sw_, n_local_, 1024)); // drop the ghosts
  if (size_ > 1) {
    PetscCall(rebalance());
    PetscInt *rank_field;
    double   *x;
    PetscCall(DMSwarmGetField(sw_, DMSwarmField_rank, nullptr, nullptr, (void **)&rank_field));
    PetscCall(DMSwarmGetField(sw_, DMSwarmPICField_coor, nullptr, nullptr, (void **)&x));
    for (PetscInt i = 0; i < n_local_; ++i) rank_field[i] = decomp_.owner(x + 3 * i);
    std::int64_t *ticket;
    PetscCall(DMSwarmGetField(sw_, field::history_ticket, nullptr, nullptr, (void **)&ticket));
    PetscCall(history_.send_migrating(comm_, rank_field, n_local_, ticket));
    PetscCall(DMSwarmRestoreField(sw_, field::history_ticket, nullptr, nullptr, (void **)&ticket));
    PetscCall(DMSwarmRestoreField(sw_, DMSwarmPICField_coor, nullptr, nullptr, (void **)&x));
    PetscCall(DMSwarmRestoreField(sw_, DMSwarmField_rank, nullptr, nullptr, (void **)&rank_field));
    PetscCall(DMSwarmMigrate(sw_, PETSC_TRUE));
    PetscCall(DMSwarmGetLocalSize(sw_, &n_local_));
    PetscCall(DMSwarmGetField(sw_, field::history_ticket, nullptr, nullptr, (void **)&ticket));
    PetscCall(history_.receive_migrated(ticket, n_local_));
    PetscCall(DMSwarmRestoreField(sw_, field::history_ticket, nullptr, nullptr, (void **)&ticket));
  }
  if (rebuilds_ % p_.sort_every == 0) PetscCall(sort_local()); // the counter is checkpointed: restarts sort alike
  PetscCall(log.migrate.end());

  PetscCall(log.ghosts.begin());
  if (size_ > 1) {
    std::vector<GhostRecord> recv;
    PetscCall(swarm_get_view(sw_, &s));
    PetscCall(ghosts_.exchange(comm_, decomp_, cut_, n_local_, s.id, s.species, s.radius, s.mass, s.x, s.v, s.w, &recv));
    PetscCall(swarm_restore_view(sw_, &s));
    PetscCall(DMSwarmAddNPoints(sw_, (PetscInt)recv.size()));
    PetscCall(swarm_get_view(sw_, &s));
    for (size_t k = 0; k < recv.size(); ++k) {
      const PetscInt i = n_local_ + (PetscInt)k;
      s.id[i]          = recv[k].id;
      s.species[i]     = recv[k].species;
      s.radius[i]      = recv[k].radius;
      s.mass[i]        = recv[k].mass;
      std::memcpy(s.x + 3 * i, recv[k].x, 3 * sizeof(double));
      std::memcpy(s.v + 3 * i, recv[k].v, 3 * sizeof(double));
      std::memcpy(s.w + 3 * i, recv[k].w, 3 * sizeof(double));
    }
    PetscCall(swarm_restore_view(sw_, &s));
  }
  PetscCall(log.ghosts.end());

  PetscCall(check_mono_sized());
  PetscCall(log.neighbor.begin());
  PetscCall(swarm_get_view(sw_, &s));
  build_pairs(s.x, s.radius, s.id, n_local_, s.n, p_.skin, p_.max_radius(), grid_, &pairs_);
  history_.unpack(s.id, n_local_, &pairs_);
  history_packed_ = false;
  std::memcpy(s.x_ref, s.x, 3 * sizeof(double) * n_local_);
  PetscCall(swarm_restore_view(sw_, &s));
  PetscCall(log.neighbor.end());
  force_rebuild_ = false;
  ++rebuilds_;
  PetscFunctionReturn(0);
}

// ---------------------------------------------------------------------------------------
PetscErrorCode DemSolver::kinetic_energy(double *ke) const
{
  SwarmView s;
  PetscFunctionBeginUser;
  PetscCall(swarm_get_view(sw_, &s));
  double e = 0;
  for (PetscInt i = 0; i < n_local_; ++i) {
    const double m = s.mass[i], I = 0.4 * m * s.radius[i] * s.radius[i];
    e += 0.5 * m * (s.v[3 * i] * s.v[3 * i] + s.v[3 * i + 1] * s.v[3 * i + 1] + s.v[3 * i + 2] * s.v[3 * i + 2]);
    e += 0.5 * I * (s.w[3 * i] * s.w[3 * i] + s.w[3 * i + 1] * s.w[3 * i + 1] + s.w[3 * i + 2] * s.w[3 * i + 2]);
  }
  PetscCall(swarm_restore_view(sw_, &s));
  PetscCallMPI(MPI_Allreduce(&e, ke, 1, MPI_DOUBLE, MPI_SUM, comm_));
  PetscFunctionReturn(0);
}

namespace {

/// Calls f(i, j, overlap [m]) for every listed pair of grains i, j (overlap < 0: apart) and
/// f(i, -1, overlap) for every wall a local grain i touches.
template <class F> void visit_overlaps(const SwarmView &s, const PairList &pairs, const DrumGeometry &drum, PetscInt n_local, F &&f)
{
  for (size_t k = 0; k < pairs.size(); ++k) {
    const int    a = pairs.a[k], b = pairs.b[k];
    const double dx = s.x[3 * a] - s.x[3 * b], dy = s.x[3 * a + 1] - s.x[3 * b + 1], dz = s.x[3 * a + 2] - s.x[3 * b + 2];
    f(a, b, s.radius[a] + s.radius[b] - std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  for (PetscInt i = 0; i < n_local; ++i)
    for (int k = 0; k < n_walls; ++k) {
      WallTouch t;
      if (wall_touch(drum, k, load3(s.x + 3 * i), s.radius[i], &t)) f((int)i, -1, t.delta);
    }
}

} // namespace

PetscErrorCode DemSolver::max_overlap(double *ratio, std::int64_t *where) const
{
  SwarmView s;
  PetscFunctionBeginUser;
  PetscCall(swarm_get_view(sw_, &s));
  struct {
    double v;
    int    rank;
  } loc{0.0, rank_}, glob;
  std::int64_t at = -1;
  visit_overlaps(s, pairs_, drum_, n_local_, [&](int a, int b, double ov) {
    const double r = ov / (2.0 * (b < 0 ? s.radius[a] : std::min(s.radius[a], s.radius[b])));
    if (r > loc.v) {
      loc.v = r;
      at    = s.id[a];
    }
  });
  PetscCall(swarm_restore_view(sw_, &s));
  PetscCallMPI(MPI_Allreduce(&loc, &glob, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm_));
  PetscCallMPI(MPI_Bcast(&at, 1, MPIU_INT64, glob.rank, comm_));
  *ratio = glob.v;
  if (where) *where = at;
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::check_start_overlaps(const std::string &source) const
{
  SwarmView s;
  PetscFunctionBeginUser;
  PetscCall(swarm_get_view(sw_, &s));
  std::vector<double> deepest(derived_.pairs.size(), 0.0); // per entry of derived_.pairs [m]
  visit_overlaps(s, pairs_, drum_, n_local_, [&](int a, int b, double ov) {
    double &d = deepest[derived_.pair_index(s.species[a], b < 0 ? -1 : s.species[b])];
    d         = std::max(d, ov);
  });
  PetscCall(swarm_restore_view(sw_, &s));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, deepest.data(), (int)deepest.size(), MPI_DOUBLE, MPI_MAX, comm_));
  for (size_t k = 0; k < derived_.pairs.size(); ++k) {
    const PairDerived &e = derived_.pairs[k];
    const double       d = deepest[k];
    // the approach speed whose elastic impact reaches d: d = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5)
    const double v = std::sqrt(16.0 * e.law.e_star * std::sqrt(e.r_star) * std::pow(d, 2.5) / (15.0 * e.m_star));
    if (v <= derived_.impact_speed) continue;
    const double tc = hertz_collision_time(e.m_star, e.r_star, e.law.e_star, v);
    TUMBLER_CHECK_INPUT(
        tc / p_.dt >= p_.min_steps_per_collision,
        "%s: the grains overlap by up to %.3g m (%s), as deep as an impact at %.3g m/s reaches, faster than the %.3g m/s the step check plans for "
        "(the bed was settled with softer contacts?): there the collision time is %.4g s, so -dem_dt must lie in (0, %.4g] s (%g steps per collision, "
        "-dem_min_steps_per_collision); lower -dem_dt, or relax the bed at this modulus first (a short run with a smaller -dem_dt and -particles_final_csv)",
        source.c_str(), d, derived_.pair_name(k).c_str(), v, derived_.impact_speed, tc, tc / p_.min_steps_per_collision, p_.min_steps_per_collision);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::check_state(PetscInt64 step, double reach) const
{
  SwarmView s;
  PetscFunctionBeginUser;
  PetscCall(swarm_get_view(sw_, &s));
  PetscInt bad = -1;
  for (PetscInt i = 0; i < n_local_ && bad < 0; ++i) {
    const double dx = s.x[3 * i] - drum_.cx, dy = s.x[3 * i + 1] - drum_.cy, z = s.x[3 * i + 2];
    bool         ok = std::isfinite(dx) && std::isfinite(dy) && std::isfinite(z) && std::isfinite(s.v[3 * i]) && std::isfinite(s.v[3 * i + 1]) &&
              std::isfinite(s.v[3 * i + 2]);
    const double R = reach * drum_.radius, pad = (reach - 1.0) * drum_.length + s.radius[i];
    ok = ok && dx * dx + dy * dy <= R * R && z >= -pad && z <= drum_.length + pad;
    if (!ok) bad = i;
  }
  char msg[512] = "";
  if (bad >= 0)
    std::snprintf(msg, sizeof msg,
                  "unstable run: grain %lld (species %d) is at (%g, %g, %g) m with velocity (%g, %g, %g) m/s at DEM step %lld, outside the drum or not finite; "
                  "lower -dem_dt or -contact_young",
                  (long long)s.id[bad], (int)s.species[bad], s.x[3 * bad], s.x[3 * bad + 1], s.x[3 * bad + 2], s.v[3 * bad], s.v[3 * bad + 1], s.v[3 * bad + 2],
                  (long long)step);
  PetscCall(swarm_restore_view(sw_, &s));
  // the first rank holding a bad grain says it, on every rank at once (one brief line, status 2,
  // like the overlap guard)
  int mine = bad >= 0 ? (int)rank_ : INT_MAX, first = INT_MAX;
  PetscCallMPI(MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm_));
  if (first != INT_MAX) PetscCallMPI(MPI_Bcast(msg, (int)sizeof msg, MPI_CHAR, first, comm_));
  TUMBLER_CHECK_INPUT(first == INT_MAX, "%s", msg);
  PetscFunctionReturn(0);
}

} // namespace tumbler::dem
