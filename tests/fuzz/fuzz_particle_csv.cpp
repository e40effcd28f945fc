// libFuzzer target: the particle CSV reader (initial packings from other codes).
#include "fuzz_common.hpp"
#include "tumbler/io/particle_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  tumbler::io::ParticleTable t;
  if (tumbler::io::read_particle_csv(fuzz::as_file(data, size, ".csv"), &t) == 0) {
    // what was accepted must be consistent
    if (t.x.size() != 3 * t.size() || t.radius.size() != t.size()) __builtin_trap();
    for (std::size_t i = 0; i < t.size(); ++i)
      if (!(t.radius[i] > 0) || t.species[i] < 0) __builtin_trap();
  }
  return 0;
}
