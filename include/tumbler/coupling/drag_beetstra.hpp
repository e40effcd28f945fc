/// @file
/// @brief Beetstra drag (R. Beetstra, M. A. van der Hoef, J. A. M. Kuipers, AIChE J. 53 (2007)
/// 489-501, eq. 16: monodisperse arrays of spheres, lattice-Boltzmann fit).
///
/// With phi = 1 - eps (solid fraction) and Re = rho_f eps d slip / mu_f (superficial slip):
///
///     F(eps, Re) = 10 phi / eps^2 + eps^2 (1 + 1.5 sqrt(phi))
///                + 0.413 Re / (24 eps^2) * (1/eps + 3 eps phi + 8.4 Re^-0.343)
///                                        / (1 + 10^(3 phi) Re^-(1 + 4 phi)/2)
///     F_d = 3 pi mu_f d eps (u_f - v) F(eps, Re),   i.e.   K = 3 pi mu_f d eps F(eps, Re)
///
/// eps convention: F is normalised by the Stokes drag at the superficial slip, 3 pi mu_f d
/// eps |u_f - v|, and F_d is the drag without the mean-pressure-gradient part (Beetstra's
/// and van der Hoef et al.'s definition; the total fluid-grain force is F_d / eps). So K is
/// model-A size, as CFDEMcoupling's BeetstraDrag with modelType A (see drag_law.hpp).
///
/// The Re term is evaluated with its numerator and denominator multiplied by Re^a,
/// a = (1 + 4 phi)/2, as 0.413/(24 eps^2) (Re^(1+a) (1/eps + 3 eps phi) + 8.4 Re^(0.657+a))
/// / (Re^a + 10^(3 phi)): 0 at Re = 0, and the denominator is >= 1. The law's own Stokes limit is
/// K(Re -> 0) = 3 pi mu_f d eps (10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi))), exactly
/// 3 pi mu_f d at eps = 1. phi is taken as max(0, 1 - eps), so eps a round-off above 1 is
/// harmless. Units: K in kg/s.
#pragma once
#include "tumbler/coupling/drag_law.hpp"

namespace tumbler::coupling {

/// Beetstra's normalised drag F(eps, Re) [-] (eq. 16), finite at Re = 0.
double beetstra_f(double eps, double re);

/// K [kg/s] = 3 pi mu_f d eps F(eps, Re) (Beetstra's F_d, model A); eps in (0, 1], slip >= 0.
double drag_beetstra(const DragInput &in);

} // namespace tumbler::coupling
