#!/usr/bin/env bash
# The study of issue 8 at the reduced scale (cases/reduced_study_base.opts): the four sweeps of
# cases/sweeps/reduced_*.sweep run to steady state, then their tables, figures and the report
# beside this script:
#   studies/<sweep>/<sweep>.csv|json, sections/, fig*.png   (one folder per sweep)
#   studies/REPORT.md                                       (the paper's claims against them)
#
#   bash studies/run.sh [STUDY_DIR] [SWEEP...]      # default: study/ and all four sweeps
#   COLLECT_ONLY=1 bash studies/run.sh [STUDY_DIR]  # tables, figures, report of what is done
#
# Resumable: finished points are skipped, an interrupted point continues from its checkpoint, so
# the study may span several sittings (repeat the command). The runs live in STUDY_DIR (large:
# snapshots and checkpoints), only the tables and figures here. Two points run at once (the 2
# cores of the reference machine); JOBS=N changes it. The figures need Debian's python3 with
# matplotlib (/usr/bin/python3).
#
# The runs use a copy of build/'s executables and library, taken when this script starts
# (STUDY_DIR/bin; EXE_DIR=... to take them from another build): the checkout may be rebuilt
# while a sweep runs without the points launched during the link failing.
set -euo pipefail
here=studies   # relative to the checkout: the report names no machine path
root=$(cd "$(dirname "$0")/.." && pwd)
study=$(realpath -m "${1:-study}")   # STUDY_DIR as given from where the command runs
shift || true
sweeps=${*:-reduced_density reduced_omega reduced_fill reduced_viscosity}
py=${PYTHON:-/usr/bin/python3}
cd "$root"
bin=$study/bin
if [ -z "${COLLECT_ONLY:-}" ]; then
  src=$(realpath "${EXE_DIR:-build}")
  mkdir -p "$bin"
  for f in tumbler tumbler-analyze libtumbler.so; do
    cp "$src/$f" "$bin/$f.new" && mv -f "$bin/$f.new" "$bin/$f"   # a running point keeps its inode
  done
fi
[ -x "$bin/tumbler" ] || bin=$root/build
export LD_LIBRARY_PATH=$bin${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}   # ahead of the executables' runpath
for s in $sweeps; do
  if [ -z "${COLLECT_ONLY:-}" ]; then
    "$py" tools/sweep.py run "cases/sweeps/$s.sweep" --exe "$bin/tumbler" --jobs "${JOBS:-2}" --study-dir "$study"
  fi
  [ -d "$study/$s" ] || continue
  "$py" tools/sweep.py collect "cases/sweeps/$s.sweep" --exe "$bin/tumbler" --study-dir "$study" --out "$here/$s"
  if [ "$(wc -l < "$here/$s/$s.csv")" -gt 1 ]; then
    "$py" tools/sweep.py plot "$here/$s/$s.csv" --exe "$bin/tumbler"
  fi
  "$py" tools/sweep.py status "cases/sweeps/$s.sweep" --study-dir "$study" | tail -1 | sed "s|^|$s: |" > "$here/$s/status.txt"
done
"$py" tools/sweep.py report "$here" --exe "$bin/tumbler"
