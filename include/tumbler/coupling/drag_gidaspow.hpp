/// @file
/// @brief Gidaspow drag (Ergun 1952 / Wen & Yu 1966, combined by Gidaspow 1994) as the
/// study's paper writes it, with its typos mended (docs/physics.md section 2).
///
/// Per grain, F = K (u_f - v) with K = beta V / (eps (1 - eps)), V = pi d^3 / 6, and
///
///     eps <= 0.8 (Ergun):  beta = 150 (1-eps)^2 mu_f / (eps d^2) + 1.75 (1-eps) rho_f slip / d
///     eps >  0.8 (Wen-Yu): beta = 0.75 C_D eps (1-eps) rho_f slip / d * eps^-2.65
///     C_D = 24/Re (1 + 0.15 Re^0.687) for Re <= 1000, else 0.44;   Re = rho_f eps d slip / mu_f
///
/// D. Gidaspow, Multiphase Flow and Fluidization, Academic Press (1994); S. Ergun, Chem.
/// Eng. Prog. 48 (1952) 89; C. Y. Wen & Y. H. Yu, Chem. Eng. Prog. Symp. Ser. 62 (1966) 100.
/// The paper prints the Ergun term with u_f where mu_f belongs and (1-eps) where (1-eps)^2
/// belongs; the standard forms above are used.
///
/// The (1-eps) of beta is cancelled algebraically against the 1/(1-eps) of K (never
/// divided), so eps = 1 is exact:
///
///     eps <= 0.8:  K = (V / eps) [150 (1-eps) mu_f / (eps d^2) + 1.75 rho_f slip / d]
///     eps >  0.8:  K = (pi/8) rho_f d^2 (C_D slip) eps^-2.65
///                    = 3 pi mu_f d (1 + 0.15 Re^0.687) eps^-3.65   (Re <= 1000)
///
/// C_D slip = 24 mu_f (1 + 0.15 Re^0.687) / (rho_f eps d) stays finite as slip -> 0, and at
/// eps = 1 the Wen-Yu branch is the Schiller-Naumann lone sphere (drag_schiller_naumann.hpp)
/// exactly, Newton regime included.
///
/// eps convention: K = beta V/(eps (1-eps)) is the total fluid-grain force (the size CFDEM
/// calls model B): summed over the (1-eps)/V grains per unit volume of a fixed bed,
/// n K (u_f - v) = beta (u_f - v)/eps is the Ergun pressure gradient. The hard switch at
/// eps = 0.8 is not blended (K jumps there, as in the paper and in CFDEM). Units: K in kg/s.
#pragma once
#include "tumbler/coupling/drag_law.hpp"

namespace tumbler::coupling {

/// K [kg/s] of the paper's Gidaspow law, mended (see the file comment); eps in (0, 1], slip >= 0.
double drag_gidaspow(const DragInput &in);

} // namespace tumbler::coupling
