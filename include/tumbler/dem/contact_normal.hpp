/// @file
/// @brief The normal-contact model family, chosen by `-contact_normal_type`.
///
/// A model is a small stateless struct with `force(delta, vn, k, eta_coef)`; the contact
/// loop is instantiated once per model (no virtual call per contact). Adding a model is
/// one header, one enum value and one registration line in contact_registry.cpp.
#pragma once

namespace tumbler::dem {

enum class NormalModel { hertz };


} // namespace tumbler::dem
