// libFuzzer target: numeric tables (the run tables of -analyze_fit) and the velocity-field
// reader built on them (-velocity_field).
#include "fuzz_common.hpp"
#include "tumbler/analysis/analyze.hpp"
#include "tumbler/analysis/numeric_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  const std::string               text(reinterpret_cast<const char *>(data), size);
  tumbler::analysis::NumericTable t;
  (void)tumbler::analysis::parse_numeric_csv("fuzz.csv", text, &t);
  tumbler::analysis::VectorField2D f;
  (void)tumbler::analysis::read_velocity_field_csv(fuzz::as_file(data, size, ".csv"), &f);
  return 0;
}
