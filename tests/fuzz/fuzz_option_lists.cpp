// libFuzzer target: the option-value parsers every run goes through (comma lists of reals and
// integers, zone lists).
#include "fuzz_common.hpp"
#include "tumbler/analysis/zones.hpp"
#include "tumbler/config/options.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  const std::string   text(reinterpret_cast<const char *>(data), size);
  std::vector<double> r;
  (void)tumbler::options::parse_real_list("-fuzz", text, &r);
  std::vector<PetscInt> n;
  (void)tumbler::options::parse_int_list("-fuzz", text, &n);
  std::vector<tumbler::analysis::Zone> z;
  (void)tumbler::analysis::parse_zones("-fuzz", text, &z);
  return 0;
}
