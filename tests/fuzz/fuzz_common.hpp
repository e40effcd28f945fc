// Shared by the libFuzzer targets (tests/fuzz/run.sh builds them with clang, outside the
// default build): PETSc and MPI started once, errors returned silently (a refused input is the
// expected outcome; only a crash, a sanitizer report or a hang is a finding), and the input
// bytes written to a file, since the readers under test take a path as the programs do.
#pragma once
#include <petscsys.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace fuzz {

inline int start(int *argc, char ***argv)
{
  if (PetscInitializeNoArguments()) return 1;
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  (void)argc;
  (void)argv;
  return 0;
}

/// The input as a file (one per process, rewritten for every input).
inline std::string as_file(const std::uint8_t *data, std::size_t size, const char *suffix)
{
  static const std::string path = "/tmp/tumbler_fuzz_" + std::to_string(getpid()) + suffix;
  std::FILE               *f    = std::fopen(path.c_str(), "wb");
  if (!f) return path;
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

} // namespace fuzz

extern "C" int LLVMFuzzerInitialize(int *argc, char ***argv) { return fuzz::start(argc, argv); }
