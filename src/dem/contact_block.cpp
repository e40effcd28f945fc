#include "tumbler/dem/contact_block.hpp"
#include "contact_block_lanes.hpp"

#include <vector>

namespace tumbler::dem {

// The kernel compiled for the build's own target (portable x86-64: SSE2, two lanes per instruction).
static const BlockKernels baseline_kernels = TUMBLER_BLOCK_KERNELS;

#ifdef TUMBLER_BLOCK_DISPATCH
// the same lanes compiled for wider vectors (contact_block_x86_64_v3.cpp, _v4.cpp), chosen at run time
extern const BlockKernels block_kernels_x86_64_v3, block_kernels_x86_64_v4;
#endif

namespace {

struct Variant {
  const char         *name;
  const BlockKernels *kernels;
};

// the variants this processor can run, best first
const std::vector<Variant> &variants()
{
  static const std::vector<Variant> v = [] {
    std::vector<Variant> r;
#ifdef TUMBLER_BLOCK_DISPATCH
    __builtin_cpu_init();
    if (__builtin_cpu_supports("x86-64-v4")) r.push_back({"x86-64-v4", &block_kernels_x86_64_v4});
    if (__builtin_cpu_supports("x86-64-v3")) r.push_back({"x86-64-v3", &block_kernels_x86_64_v3});
#endif
    r.push_back({"baseline", &baseline_kernels});
    return r;
  }();
  return v;
}

const Variant *&chosen()
{
  static const Variant *c = &variants().front();
  return c;
}

} // namespace

std::vector<std::string> contact_block_isas()
{
  std::vector<std::string> names;
  for (const Variant &v : variants()) names.emplace_back(v.name);
  return names;
}

std::string contact_block_isa() { return chosen()->name; }

bool contact_block_select(const std::string &isa)
{
  if (isa == "auto") {
    chosen() = &variants().front();
    return true;
  }
  for (const Variant &v : variants())
    if (isa == v.name) {
      chosen() = &v;
      return true;
    }
  return false;
}

template <class Rolling, bool Made> void contact_block(ContactBlock &blk, double dt)
{
  static_assert(rolling_index<Rolling>() >= 0, "a rolling model of TUMBLER_ROLLING_MODELS");
  chosen()->kernels->f[rolling_index<Rolling>()][Made](blk, dt);
}

#define TUMBLER_X(name, type, text)                                 \
  template void contact_block<type, false>(ContactBlock &, double); \
  template void contact_block<type, true>(ContactBlock &, double);
TUMBLER_ROLLING_MODELS(TUMBLER_X)
#undef TUMBLER_X

} // namespace tumbler::dem
