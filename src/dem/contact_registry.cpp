#include "tumbler/dem/contact_registry.hpp"

namespace tumbler::dem {

const Registry<NormalModel> &normal_models()
{
  static const Registry<NormalModel> r = [] {
    Registry<NormalModel> reg("normal contact model");
    reg.add("hertz", "Hertz with Tsuji-form damping calibrated to return e exactly (contact_normal_hertz.hpp)", NormalModel::hertz);
    return reg;
  }();
  return r;
}

const Registry<RollingModel> &rolling_models()
{
  static const Registry<RollingModel> r = [] {
    Registry<RollingModel> reg("rolling resistance model");
    reg.add("cdt", "constant directional torque mu_r R* F_n, capped per step (contact_rolling_cdt.hpp)", RollingModel::cdt);
    reg.add("none", "no rolling resistance (contact_rolling_none.hpp)", RollingModel::none);
    return reg;
  }();
  return r;
}

} // namespace tumbler::dem
