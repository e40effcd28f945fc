/// @file
/// @brief Name -> model registries of the contact families (-contact_normal_type, -contact_rolling_type).
#pragma once
#include "tumbler/config/registry.hpp"
#include "tumbler/dem/contact_normal.hpp"
#include "tumbler/dem/contact_rolling.hpp"

namespace tumbler::dem {

const Registry<NormalModel>  &normal_models();
const Registry<RollingModel> &rolling_models();

} // namespace tumbler::dem
