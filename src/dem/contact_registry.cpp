#include "tumbler/dem/contact_registry.hpp"

namespace tumbler::dem {

const Registry<RollingModel> &rolling_models()
{
  static const Registry<RollingModel> r = [] {
    Registry<RollingModel> reg("rolling resistance model");
#define TUMBLER_X(name, type, text) reg.add(#name, text, RollingModel::name);
    TUMBLER_ROLLING_MODELS(TUMBLER_X) // the one list of the models (contact_rolling.hpp)
#undef TUMBLER_X
    return reg;
  }();
  return r;
}

} // namespace tumbler::dem
