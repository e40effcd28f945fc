/// @file
/// @brief The drag-law family, chosen by `-drag_type`: K [kg/s] of one grain, F = K (u_f - v).
///
/// A drag law is a small stateless function of what one grain sees (DragInput, SI units)
/// returning the coefficient K >= 0 of its drag F = K (u_f - v); the coupling calls it
/// through the registry (one pointer per run, no virtual call per grain), and a unit test
/// calls each law directly. Every law is finite and positive for slip = 0 (Stokes limit)
/// and for eps = 1, with no division by zero anywhere on eps in (0, 1], slip >= 0.
///
/// A name alone does not pin a drag law, so each law's header writes out the formula it
/// implements. The laws also differ in what force K stands for, which matters when the
/// caller adds a pressure-gradient (buoyancy) force of its own:
///
/// | name               | K is                                                             |
/// |--------------------|------------------------------------------------------------------|
/// | `gidaspow`         | beta V/(eps (1-eps)): total fluid-grain force (CFDEM model-B size) |
/// | `gidaspow_cfdem`   | the same, as CFDEMcoupling's GidaspowDrag with modelType B        |
/// | `schiller_naumann` | lone sphere, no eps at all                                        |
/// | `di_felice`        | drag without the mean-pressure-gradient part (CFDEM model A)      |
/// | `beetstra`         | drag without the mean-pressure-gradient part (Beetstra's F_d)     |
///
/// "Total" means: summed over the n = (1-eps)/V grains per unit volume of a fixed bed,
/// n K (u_f - v) is the whole pressure gradient -dp/dx (e.g. Ergun's); the model-A laws
/// give eps times that (the remaining (1-eps) part is what -V grad p applies to the grain).
/// At eps = 1 the distinction vanishes.
#pragma once
#include "tumbler/config/registry.hpp"

namespace tumbler::coupling {

/// What a drag law sees of one grain (SI units).
struct DragInput {
  double eps;   ///< fluid fraction at the grain [-], in (0, 1]
  double d;     ///< grain diameter [m]
  double slip;  ///< |u_f - v| [m/s], >= 0
  double rho_f; ///< fluid density [kg/m3]
  double mu_f;  ///< dynamic viscosity [Pa s]
};

/// Drag coefficient K [kg/s] of one grain: the drag force on it is F = K (u_f - v).
using DragFn = double (*)(const DragInput &);

/// A registered drag law: its coefficient and what force it stands for (see the table above).
struct DragLaw {
  DragFn coefficient = nullptr;
  /// true: K gives the total fluid-grain force (model-B size); a model-A coupling, whose grains
  /// also feel -V grad p, uses eps K. false: K is already the model-A drag.
  bool total_force = false;
};

/// The drag-law registry (-drag_type): gidaspow, gidaspow_cfdem, schiller_naumann, di_felice, beetstra.
const Registry<DragLaw> &drag_laws();

} // namespace tumbler::coupling
