#!/usr/bin/env bash
# Every solver case file in cases/ (paper_*, reduced_*, demo_*, fluid_*, scaling_*) is accepted: its options are all used and
# valid, and its scene sets up (grains inserted, physics checks passed); no time is simulated.
# Args: tumbler-executable source-dir
set -uo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1 src=$2
scratch
for c in "$src"/cases/paper_*.opts "$src"/cases/reduced_*.opts "$src"/cases/demo_*.opts "$src"/cases/fluid_*.opts "$src"/cases/scaling_*.opts; do
  [ -e "$c" ] || continue
  if "$exe" -options_file "$c" -settle_time 0 -t_end 0 -output_dir "$d/out" -options_left > "$d/log" 2>&1 && ! grep -q "Option left" "$d/log"; then
    ok
  else
    echo "FAIL: $(basename "$c")"; grep -m5 -E "ERROR|Option left" "$d/log"; fail=$((fail + 1))
  fi
done
finish
