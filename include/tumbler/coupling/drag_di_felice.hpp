/// @file
/// @brief Di Felice drag (R. Di Felice, Int. J. Multiphase Flow 20 (1994) 153-159).
///
///     Re  = rho_f eps d slip / mu_f                       (superficial slip eps |u_f - v|)
///     C_D = (0.63 + 4.8 / sqrt(Re))^2                     (Dallavalle's single-sphere fit)
///     chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2)
///     F   = 0.5 C_D rho_f (pi d^2/4) eps^2 slip (u_f - v) eps^-chi
///     K   = (pi/8) rho_f d^2 (C_D slip) eps^(2 - chi)
///
/// eps convention: the CFDEM form eps^(2-chi) (CFDEMcoupling DiFeliceDrag, modelType A, i.e.
/// without its model-B division by eps): Di Felice's lone-sphere drag at the superficial slip
/// eps |u_f - v| times the voidage function eps^-chi. K is the drag without the
/// mean-pressure-gradient part (model A, see drag_law.hpp); a model-B caller divides by eps.
///
/// Re -> 0: C_D slip is evaluated as (0.63 sqrt(slip) + 4.8 sqrt(mu_f / (rho_f eps d)))^2,
/// which is finite at slip = 0, and chi -> 3.7 there (log10 Re -> -inf). Hence the law's own
/// Stokes limit is K -> (4.8^2/24) 3 pi mu_f d eps^-2.7 = 0.96 (3 pi mu_f d) eps^-2.7: at
/// eps = 1 it is 4 % below Stokes, because Dallavalle's fit 4.8^2/Re = 23.04/Re is not 24/Re.
/// Units: K in kg/s.
#pragma once
#include "tumbler/coupling/drag_law.hpp"

namespace tumbler::coupling {

/// K [kg/s] of Di Felice's law in the CFDEM eps^(2-chi) form (model A); eps in (0, 1], slip >= 0.
double drag_di_felice(const DragInput &in);

} // namespace tumbler::coupling
