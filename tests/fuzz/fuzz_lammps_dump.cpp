// libFuzzer target: the LAMMPS/LIGGGHTS text dump reader (frame count, then every frame).
#include "fuzz_common.hpp"
#include "tumbler/io/lammps_dump.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  const std::string path = fuzz::as_file(data, size, ".dump");
  PetscInt          n    = 0;
  if (tumbler::io::count_lammps_dump_frames(path, &n) != 0) return 0;
  for (PetscInt k = 0; k < n && k < 8; ++k) {
    tumbler::io::DumpFrame f;
    if (tumbler::io::read_lammps_dump_frame(path, k, {}, &f) != 0) break;
  }
  std::vector<tumbler::io::DumpFrame> all;
  (void)tumbler::io::read_lammps_dump(path, {1, 0}, &all);
  return 0;
}
