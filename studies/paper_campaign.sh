#!/usr/bin/env bash
# The paper-scale campaign of issue 26: the three water pairs from two packings, D = 1 and the dry
# reference at R = 75 mm, 28,548 grains, 5 rpm, each to steady state (at least 6 revolutions, cap 12),
# one point at a time on 2 ranks (the machine's main job). Resumable: a finished point is skipped,
# a killed one continues from its checkpoint; repeat the command.
#   bash studies/paper_campaign.sh STUDY_DIR
#   COLLECT_ONLY=1 bash studies/run.sh STUDY_DIR paper_density_5rpm paper_seed2_5rpm paper_dry_5rpm
# (the second: tables, figures and REPORT.md from what is finished).
# Order: the two POM-steel points first (paper_density_5rpm 2, paper_seed2_5rpm 2: the builds before
# issue 24's wall-band fix and solids correction could not run them, and no result of theirs
# stands), then POM-glass, steel-glass and their second packings (paper_density_5rpm 0, 1,
# paper_seed2_5rpm 0, 1: their earlier runs were made before those fixes and are superseded), D = 1 (paper_density_5rpm 3) and
# the dry reference (paper_dry_5rpm 0-1). A point that fails is reported and the campaign goes on
# with the next.
# The points run from STUDY_DIR/bin, a copy of build/ made when it does not exist yet (EXE_DIR=...
# to copy another build) and kept afterwards, so that a resumed point keeps the build it began with.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
study=$(realpath -m "${1:?usage: paper_campaign.sh STUDY_DIR}")
py=${PYTHON:-/usr/bin/python3}
bin=$study/bin
cd "$root"
if [ ! -x "$bin/tumbler" ]; then
  src=$(realpath "${EXE_DIR:-build}")
  mkdir -p "$bin"
  for f in tumbler tumbler-analyze libtumbler.so; do cp "$src/$f" "$bin/$f"; done
  git rev-parse --short HEAD > "$bin/COMMIT" 2>/dev/null || true
fi
export LD_LIBRARY_PATH=$bin${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH} # ahead of the executables' runpath
failed=0
for item in paper_density_5rpm:2 paper_seed2_5rpm:2 paper_density_5rpm:0 paper_density_5rpm:1 paper_seed2_5rpm:0 \
            paper_seed2_5rpm:1 paper_density_5rpm:3 paper_dry_5rpm:0 paper_dry_5rpm:1; do
  s=${item%%:*} i=${item##*:}
  echo "== $s point $i ($(date -u +%H:%M:%S))"
  "$py" tools/sweep.py point "cases/sweeps/$s.sweep" "$i" --ranks 2 --study-dir "$study" --exe "$bin/tumbler" ||
    { echo "== $s point $i did not finish (above); going on with the next"; failed=$((failed + 1)); }
done
[ "$failed" -eq 0 ] || { echo "== $failed point(s) did not finish"; exit 1; }
