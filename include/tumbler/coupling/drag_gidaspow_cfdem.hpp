/// @file
/// @brief Gidaspow drag as CFDEMcoupling's GidaspowDrag force model computes it (the code that
/// produced the study's numbers), with modelType B.
///
/// Form confirmed in CFDEMcoupling-PUBLIC, src/lagrangian/cfdemParticle/subModels/forceModel/
/// GidaspowDrag/GidaspowDrag.C (GidaspowDrag::setForce; switchingVoidfraction 0.8, phi = 1,
/// scale = scaleDrag = 1). With nu = mu_f / rho_f, V = pi d^3 / 6 and eps clamped to [0.1, 1]:
///
///     eps >  0.8:  Re = d eps slip / nu
///                  (C_D slip) = 24 nu / (d eps) (1 + 0.15 Re^0.687)     (no 0.44 cap at any Re)
///                  betaP = 0.75 rho_f eps (C_D slip) / (d eps^2.65)
///     eps <= 0.8:  betaP = 150 (1-eps) nu rho_f / (eps d^2) + 1.75 slip rho_f / d
///     K = V betaP / eps                                                  (model B: / eps)
///
/// betaP is beta / (1-eps) in the notation of drag_gidaspow.hpp, so the (1-eps) never
/// appears in a denominator. CFDEM's own notes: the switch at 0.8 is hard (no blending), the
/// Wen-Yu branch keeps 24/Re (1 + 0.15 Re^0.687) beyond Re = 1000 (where the printed law caps
/// C_D at 0.44), and the interpolated eps is clamped to [0.1, 1]. In CFDEM the clamp applies
/// only with the `interpolation` switch (cell values are used as they are); here it applies
/// always, which changes nothing for eps in [0.1, 1]. CFDEM adds SMALL (1e-15) to 1-eps in
/// the Ergun term; that is omitted (a 1e-15 absolute change).
///
/// Consequence worth knowing: for Re <= 1000 and eps in [0.1, 1] this is identical to
/// drag_gidaspow (the mended printed law); the two differ only above Re = 1000 in the
/// Wen-Yu branch (no cap) and below eps = 0.1 (clamp). With modelType A CFDEM would not
/// divide by eps; K here is the model-B (total-force) size, see drag_law.hpp. Units: kg/s.
#pragma once
#include "tumbler/coupling/drag_law.hpp"

namespace tumbler::coupling {

/// K [kg/s] of CFDEMcoupling's GidaspowDrag (modelType B, eps clamped to [0.1, 1]); slip >= 0.
double drag_gidaspow_cfdem(const DragInput &in);

} // namespace tumbler::coupling
