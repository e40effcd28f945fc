#!/usr/bin/env bash
# The contact loop against a loop of the same shape (issue 9's "what this core sustains on a loop
# of the same shape"; outside ctest, about 2 minutes): bench_loop_shape (loop_shape.cpp) runs
# the loop's memory accesses alone on the shared bed (same grains, cell order, pair list, block
# of 32 lanes, scatter), with a STREAM-like triad for the core's bandwidth; tumbler runs the real
# loop on the same bed (-log_view: DEMContacts time per evaluation, 1 rank, 5 rpm). The two in
# turn, ROUNDS times; medians. Writes loop_shape.md here.
#   bash bench/dem_drum/loop_shape.sh [ROUNDS] [BED_CSV]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
rounds=${1:-3}
bed=${2:-$root/../shared/bench/lammps-drum/bed.csv}
build=${TUMBLER_BUILD:-$root/build}
cmake --build "$build" --target bench_loop_shape tumbler > /dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
shape="" real=""
for k in $(seq "$rounds"); do
  shape+="$("$build/tests/dem/bench_loop_shape" -bed "$bed" -reps 200 | grep '^RESULT' | sed 's/^RESULT //' | tr ' ' ',');"
  rm -rf "$out/run"
  "$build/tumbler" -options_file "$here/paper_drum.opts" -particles_init "$bed" -t_end 0.05 -drum_rpm 5 -output_dir "$out/run" \
                   -log_view ascii:"$out/lv.txt" > "$out/run.log" 2>&1
  real+="$(awk '$1 == "DEMContacts" {print $4 / $2}' "$out/lv.txt") "
done
python3 - "$here/loop_shape.md" "$(date -u +%Y-%m-%d)" "$rounds" "$shape" "$real" "$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)" <<'PY'
import statistics as st, sys
path, day, rounds, shape, real, rev = sys.argv[1:7]
rows = [dict(kv.split("=") for kv in r.split(",")) for r in shape.split(";") if r]
med = lambda k: st.median(float(r[k]) for r in rows)
real_s = [float(x) for x in real.split()]
r_real, r_shape = st.median(real_s), med("shape_seconds_per_step")
bytes_ = med("bytes_per_step")
g = lambda x: f"{x / 1e9:.1f} GB/s"
lines = ["# The contact loop against a loop of the same shape", "",
         f"Produced by `bash bench/dem_drum/loop_shape.sh {rounds}` on {day} (build {rev}; {rounds} rounds, medians; 1 rank).",
         "bench_loop_shape (loop_shape.cpp) runs the memory accesses of `DemSolver::forces` on the shared bed without",
         "the contact law: the same grains in cell order, the same pair list, the touching pick into 32 lanes, the",
         "gathers of velocities, spins and stretch, a trivial kernel, the stretch store and the force and torque",
         "additions pair by pair, and a root and test per grain for the cylinder. tumbler's `DEMContacts` event (-log_view)",
         "times the real loop on the same bed (paper_drum.opts, 5 rpm, 1000 steps).", "",
         "| quantity | value |", "|---|---|",
         f"| grains / listed pairs / touching pairs | {int(med('grains')):,} / {int(med('listed_pairs')):,} / {int(med('touching_pairs')):,} |",
         f"| the real loop, per step | {1e3 * r_real:.3f} ms (rounds: {', '.join(f'{1e3 * x:.3f}' for x in real_s)}) |",
         f"| the loop of the same shape, per step | {1e3 * r_shape:.3f} ms |",
         f"| the real loop's time over the shape's | {r_real / r_shape:.2f} (the shape is {100 * r_shape / r_real:.0f} % of it) |",
         f"| bytes the step must move (each datum once) | {bytes_ / 1e6:.1f} MB: 9 B per listed pair, 48 B per touching pair, 184 B per grain |",
         f"| those bytes over the shape's time / the real loop's time | {g(bytes_ / r_shape)} / {g(bytes_ / r_real)} |",
         f"| triad over arrays of that size (from the caches) / over 256 MB (from memory) | {g(med('triad_cache_bytes_per_second'))} / {g(med('triad_memory_bytes_per_second'))} |",
         "",
         "Reading: the loop's accesses alone take the shape's time, so that much of the real loop is the cost",
         "of touching its data in this order, whatever the contact law costs; the rest is the law, the pair",
         "constants' gather and the walls' three tests per grain. The bytes move far below what the core streams",
         "from its caches: the floor is the latency of the indirect loads and the dependent additions of the",
         "scatter, not bandwidth, so a layout change (a grain's x, v and w in one line, fewer and wider",
         "gathers) is what could lower it, not fewer bytes."]
open(path, "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
