#!/usr/bin/env bash
# One rank of a 2-rank run killed (issue 10): while a 2-rank dry run writes checkpoints, one of
# its two processes gets SIGKILL. Then
#   - the whole run stops within 10 s (the surviving rank, left waiting in a collective, is
#     stopped by the launcher: no hang), with a non-zero status;
#   - the last checkpoint is intact: a 2-rank restart from it ends bit for bit where the same
#     run left alone ends.
# Args: tumbler-executable mpiexec [mpiexec flags...]
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1
shift
mpi=("$@")
scratch
o=(-species_count 400,400 -drum_radius 0.025 -drum_length 0.008 -settle_time 0.05 -t_end 1.0 -checkpoint_interval 0.02 -monitor_interval 0.01
   -output_snapshot_interval 0.1 -progress_interval 1e9)
"${mpi[@]}" -n 2 "$exe" "${o[@]}" -output_dir "$d/a" -particles_final_csv "$d/a.csv" > "$d/a.log" 2>&1
"${mpi[@]}" -n 2 "$exe" "${o[@]}" -output_dir "$d/b" > "$d/b.log" 2>&1 &
launcher=$!
# wait for a few checkpoints, then kill one rank (the launcher's second tumbler child)
for _ in $(seq 1 300); do
  [ -f "$d/b/checkpoint.h5" ] && [ "$(wc -l < "$d/b/timeseries.csv" 2>/dev/null || echo 0)" -gt 20 ] && break
  sleep 0.1
done
victim=$(pgrep -f -- "-output_dir $d/b" | while read -r p; do [ "$(cat /proc/"$p"/comm 2>/dev/null)" = tumbler ] && echo "$p"; done | tail -1)
[ -n "$victim" ] || { echo "FAIL: no tumbler process of the run found to kill"; kill "$launcher" 2>/dev/null; exit 1; }
kill -KILL "$victim"
t0=$(date +%s.%N)
stopped=0
for _ in $(seq 1 100); do
  if ! kill -0 "$launcher" 2>/dev/null; then stopped=1; break; fi
  sleep 0.1
done
t1=$(date +%s.%N)
if [ "$stopped" -eq 0 ]; then
  echo "FAIL: the run still runs 10 s after one rank was killed"; pkill -KILL -f -- "-output_dir $d/b" || true; fail=1
fi
set +e
wait "$launcher"
rc=$?
set -e
[ "$rc" -ne 0 ] || { bad "the run exited 0 after one rank was killed"; }
echo "one rank killed: the run stopped after $(python3 -c "print(f'{$t1 - $t0:.2f}')") s with status $rc"
# the checkpoint left behind restarts and ends where the run left alone ends
"${mpi[@]}" -n 2 "$exe" "${o[@]}" -output_dir "$d/b" -restart "$d/b/checkpoint.h5" -particles_final_csv "$d/b.csv" > "$d/resume.log" 2>&1 ||
  { echo "FAIL: the checkpoint left behind does not restart:"; grep -v "Configure options" "$d/resume.log" | tail -3; fail=1; }
cmp -s "$d/a.csv" "$d/b.csv" || { bad "the restart does not end bit for bit where the run left alone ends"; }
finish_one "stopped within 10 s, checkpoint intact, restart exact"
