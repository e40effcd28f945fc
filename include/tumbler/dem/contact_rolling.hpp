/// @file
/// @brief The rolling-resistance models, chosen by `-contact_rolling_type`: the one list of them.
///
/// A model is a struct in a file of its own with two static `torque()` forms (contact_rolling_cdt.hpp):
/// the law in scalars, which the contact law calls in the block kernel's vector loop and in the wall
/// loop, and a Vec3 wrapper for tests. Its line in TUMBLER_ROLLING_MODELS below is all the rest of
/// the code needs: the registry (its name and description), the enum, the block kernel's tables for
/// every instruction set and the contact loop's dispatch are all expanded from this list. Adding a
/// model: its header, its line here, a test of its torque (tests/dem/test_contact.cpp); the block
/// kernel's bit-for-bit test (test_contact_block) covers every model of the list by itself.
#pragma once
#include "tumbler/dem/contact_rolling_cdt.hpp"
#include "tumbler/dem/contact_rolling_none.hpp"

#include <type_traits>

namespace tumbler::dem {

// X(name, struct, description): name is the option's value and the enum's.
#define TUMBLER_ROLLING_MODELS(X)                                                                          \
  X(cdt, RollingCdt, "constant directional torque mu_r R* F_n, capped per step (contact_rolling_cdt.hpp)") \
  X(none, RollingNone, "no rolling resistance (contact_rolling_none.hpp)")

enum class RollingModel {
#define TUMBLER_X(name, type, text) name,
  TUMBLER_ROLLING_MODELS(TUMBLER_X)
#undef TUMBLER_X
};

/// The number of rolling models (the block kernel's tables have one row each).
constexpr int rolling_model_count()
{
  int n = 0;
#define TUMBLER_X(name, type, text) ++n;
  TUMBLER_ROLLING_MODELS(TUMBLER_X)
#undef TUMBLER_X
  return n;
}

/// The position of model struct R in the list (its row in the block kernel's tables).
template <class R> constexpr int rolling_index()
{
  int i = 0, at = -1;
#define TUMBLER_X(name, type, text)    \
  if (std::is_same_v<R, type>) at = i; \
  ++i;
  TUMBLER_ROLLING_MODELS(TUMBLER_X)
#undef TUMBLER_X
  return at;
}

} // namespace tumbler::dem
