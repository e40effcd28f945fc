/// @file
/// @brief The rolling-resistance model family, chosen by `-contact_rolling_type`.
///
/// Each model is a struct with a static `torque(mu_r, r_star, fn, n, w_rel, i_star, dt)`
/// returning the rolling torque on grain i (grain j receives the opposite), in a file of its
/// own; the registry (contact_registry.cpp) maps the name to the enum, and the contact loop
/// is instantiated once per model. Adding a model: one header, one enum value, one
/// registration line, one dispatch case in DemSolver, one test.
#pragma once

namespace tumbler::dem {

enum class RollingModel { cdt, none };

} // namespace tumbler::dem
