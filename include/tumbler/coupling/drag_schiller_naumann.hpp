/// @file
/// @brief Schiller-Naumann drag of a lone sphere (no eps correction).
///
///     Re <= 1000:  C_D = 24/Re (1 + 0.15 Re^0.687)   ->   K = 3 pi mu_f d (1 + 0.15 Re^0.687)
///     Re >  1000:  C_D = 0.44 (Newton regime)         ->   K = (pi/8) 0.44 rho_f d^2 slip
///     Re = rho_f d slip / mu_f;  F = 0.5 C_D rho_f (pi d^2/4) slip (u_f - v) = K (u_f - v)
///
/// L. Schiller & A. Naumann, Z. Ver. Dtsch. Ing. 77 (1933) 318; the Newton-regime constant
/// 0.44 as in Clift, Grace & Weber, Bubbles, Drops and Particles (1978). At Re = 1000 the two
/// branches differ by 0.3 % (C_D = 0.4385 against 0.44), continuous enough for a switch.
/// K -> 3 pi mu_f d (Stokes) as slip -> 0. eps is ignored: this is the reference a settling
/// sphere must reach, and the eps = 1 limit of the Gidaspow forms. Units: K in kg/s.
#pragma once
#include "tumbler/coupling/drag_law.hpp"

namespace tumbler::coupling {

/// K [kg/s] of a lone sphere by Schiller-Naumann (Newton C_D = 0.44 above Re = 1000); in.eps unused.
double drag_schiller_naumann(const DragInput &in);

} // namespace tumbler::coupling
