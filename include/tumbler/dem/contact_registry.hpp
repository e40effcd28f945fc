/// @file
/// @brief Name -> model registry of the rolling-resistance models (-contact_rolling_type), made from
/// their one list (contact_rolling.hpp).
#pragma once
#include "tumbler/config/registry.hpp"
#include "tumbler/dem/contact_rolling.hpp"

namespace tumbler::dem {

const Registry<RollingModel> &rolling_models();

} // namespace tumbler::dem
