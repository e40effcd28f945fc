// Private to src/fluid: the helpers the fluid_*.cpp files share (log stages, advected face values, ghost
// filling of scalars, the viscous stencil of a velocity point). Not installed, not under include/.
#pragma once
#include "tumbler/fluid/fluid_solver.hpp"

#include <petscdmda.h>

namespace tumbler::fluid {

namespace detail {

// One set of log handles per process, registered by the first setup().
inline PetscClassId  fluid_classid  = 0;
inline PetscLogStage stage_momentum = -1, stage_pressure = -1;
inline PetscLogEvent event_momentum = -1, event_pressure = -1, event_project = -1;

inline PetscErrorCode register_logging()
{
  PetscFunctionBeginUser;
  if (stage_momentum < 0) {
    PetscCall(PetscClassIdRegister("Fluid", &fluid_classid));
    PetscCall(PetscLogStageRegister("Fluid momentum", &stage_momentum));
    PetscCall(PetscLogStageRegister("Pressure solve", &stage_pressure));
    PetscCall(PetscLogEventRegister("FluidMomentum", fluid_classid, &event_momentum));
    PetscCall(PetscLogEventRegister("FluidPressure", fluid_classid, &event_pressure));
    PetscCall(PetscLogEventRegister("FluidProject", fluid_classid, &event_project));
  }
  PetscFunctionReturn(0);
}

/// van Leer limited slope from the differences on either side.
inline double van_leer(double a, double b)
{
  return a * b > 0.0 ? 2.0 * a * b / (a + b) : 0.0;
}

/// Advected value on the face between u0 and u1 (um1, u2: the next values outward).
inline double face_value(Advection s, double um1, double u0, double u1, double u2, double V)
{
  switch (s) {
  case Advection::central:
    return 0.5 * (u0 + u1);
  case Advection::upwind:
    return V >= 0.0 ? u0 : u1;
  case Advection::vanleer:
    return V >= 0.0 ? u0 + 0.5 * van_leer(u0 - um1, u1 - u0) : u1 - 0.5 * van_leer(u1 - u0, u2 - u1);
  case Advection::none:
    return 0.0;
  }
  return 0.0;
}

inline PetscInt clampi(PetscInt i, PetscInt n)
{
  return i < 0 ? 0 : (i >= n ? n - 1 : i);
}

/// Global to local, then the nearest interior value into the ghosts outside the box (zero-gradient scalars).
inline PetscErrorCode scalar_to_local(DM da, Vec g, Vec l)
{
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocal(da, g, INSERT_VALUES, l));
  PetscInt gs[3], gm[3], N[3];
  PetscCall(DMDAGetInfo(da, nullptr, &N[0], &N[1], &N[2], nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  PetscCall(DMDAGetGhostCorners(da, &gs[0], &gs[1], &gs[2], &gm[0], &gm[1], &gm[2]));
  PetscScalar ***a;
  PetscCall(DMDAVecGetArray(da, l, &a));
  for (PetscInt k = gs[2]; k < gs[2] + gm[2]; ++k)
    for (PetscInt j = gs[1]; j < gs[1] + gm[1]; ++j)
      for (PetscInt i = gs[0]; i < gs[0] + gm[0]; ++i)
        if (i < 0 || j < 0 || k < 0 || i >= N[0] || j >= N[1] || k >= N[2])
          a[k][j][i] = a[clampi(k, N[2])][clampi(j, N[1])][clampi(i, N[0])];
  PetscCall(DMDAVecRestoreArray(da, l, &a));
  PetscFunctionReturn(0);
}

/// Flat indexing of a DMDA's ghosted local array: the values of cell (i, j, k) start at
/// at(i, j, k) (times dof entries per cell), a neighbour at offset (di, dj, dk) off(di, dj, dk) away.
/// The base is the address of the first ghosted value (a[gs[2]][gs[1]][gs[0]] of the DMDA's array).
struct GhostedStrides {
  PetscInt gs[3] = {0, 0, 0}, sx = 1, sy = 1, sz = 1;
  PetscInt at(PetscInt i, PetscInt j, PetscInt k) const { return (k - gs[2]) * sz + (j - gs[1]) * sy + (i - gs[0]) * sx; }
  PetscInt off(PetscInt di, PetscInt dj, PetscInt dk) const { return dk * sz + dj * sy + di * sx; }
};

inline PetscErrorCode ghosted_strides(DM da, GhostedStrides *g)
{
  PetscFunctionBeginUser;
  PetscInt gm[3], dof;
  PetscCall(DMDAGetGhostCorners(da, &g->gs[0], &g->gs[1], &g->gs[2], &gm[0], &gm[1], &gm[2]));
  PetscCall(DMDAGetInfo(da, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &dof, nullptr, nullptr, nullptr, nullptr, nullptr));
  g->sx = dof;
  g->sy = dof * gm[0];
  g->sz = dof * gm[0] * gm[1];
  PetscFunctionReturn(0);
}

/// How a viscous neighbour enters a fluid row.
enum NbKind { NB_UNKNOWN, NB_KNOWN, NB_REFLECT, NB_NONE };

} // namespace detail

/// One of the six neighbours of a velocity point in the viscous stencil div(eps mu grad u_c).
struct FluidSolver::ViscousNeighbour {
  double         a; ///< coefficient mu eps / h^2 [kg/m3/s]
  detail::NbKind kind;
  PetscInt       J[3];  ///< neighbour index
  double         xb[3]; ///< where the known / wall value is taken
};

// The six neighbours of velocity point (c; i, j, k), in the order -x, +x, -y, +y, -z, +z. epc points at
// cell (i, j, k) of the ghosted cell-centred fluid fraction, st its strides along x, y, z (GhostedStrides);
// on the faces normal to d != c the fraction is the mean of four cells.
// Outside the box: along c the ghost face is a known wall value; across, a quadratic reflection
// through the wall value (none for a slip end cap). The face on the upper box wall (index n-1
// along c) is known too.
inline void FluidSolver::viscous_neighbours(int c, PetscInt i, PetscInt j, PetscInt k, const PetscScalar *epc, const PetscInt st[3], ViscousNeighbour nbs[6]) const
{
  const PetscInt I[3] = {i, j, k};
  int            q    = 0;
  for (int d = 0; d < 3; ++d)
    for (int s = -1; s <= 1; s += 2, ++q) {
      ViscousNeighbour &nb = nbs[q];
      for (int e = 0; e < 3; ++e)
        nb.J[e] = I[e];
      nb.J[d] += s;
      double ef;
      if (d == c) ef = epc[s > 0 ? st[c] : 0];
      else ef = 0.25 * (epc[0] + epc[st[c]] + epc[s * st[d]] + epc[st[c] + s * st[d]]);
      nb.a = p_.viscosity * ef / (h_[d] * h_[d]);
      if (nb.J[d] < 0 || nb.J[d] >= n_[d]) {
        position(c, nb.J[0], nb.J[1], nb.J[2], nb.xb);
        if (d == c)
          nb.kind = detail::NB_KNOWN;
        else {
          nb.xb[d] = nb.J[d] < 0 ? x0_[d] : x0_[d] + n_[d] * h_[d];
          nb.kind  = (d == 2 && p_.end_caps == EndCaps::slip) ? detail::NB_NONE : detail::NB_REFLECT;
        }
      } else if (d == c && nb.J[d] == n_[d] - 1) {
        position(c, nb.J[0], nb.J[1], nb.J[2], nb.xb);
        nb.kind = detail::NB_KNOWN;
      } else
        nb.kind = detail::NB_UNKNOWN;
    }
}

} // namespace tumbler::fluid
