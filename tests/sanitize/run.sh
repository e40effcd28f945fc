#!/usr/bin/env bash
# The unit and mpi tests under AddressSanitizer + UndefinedBehaviorSanitizer (issue 10): configures
# a separate build tree with -DTUMBLER_SANITIZE=ON, builds it and runs `ctest -L "unit|mpi"` there.
# Outside the default ctest (a second full build: about 10 minutes of 2 cores); the summary it
# prints is committed beside it as output.txt.
#   bash tests/sanitize/run.sh [BUILD_DIR]      # default: build-asan in the checkout
# Leak checking is off: Open MPI and PETSc keep allocations alive to the end of the process by
# design, which LeakSanitizer would report in every test; heap misuse, stack and global overflows,
# use after free and every undefined behaviour (overflow, misaligned or null access, bad shifts,
# out-of-range casts) stop the test that meets them.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build-asan}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTUMBLER_SANITIZE=ON > "$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j "${JOBS:-2}" > "$build.build.log" 2>&1 || { tail -30 "$build.build.log"; exit 1; }
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Open MPI's shared-memory transport maps segments ASan cannot see into: use TCP on loopback
export OMPI_MCA_btl=self,tcp
cd "$build"
start=$(date +%s)
set +e
ctest -L "unit|mpi" --output-on-failure > ctest.log 2>&1
rc=$?
set -e
echo "sanitized unit and mpi tests ($(date -u +%Y-%m-%d), $(( $(date +%s) - start )) s): $(grep -E 'tests passed|tests failed' ctest.log | tail -1)"
grep -E "ERROR: AddressSanitizer|runtime error:" ctest.log | sort | uniq -c | head -20 || true
grep -E "^\s+[0-9]+ - " ctest.log || true   # the failed tests (Failed, Timeout, Subprocess aborted)
exit $rc
