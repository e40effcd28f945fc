#!/usr/bin/env bash
# Killed runs lose nothing (issue 10): a dry drum run is killed with SIGKILL at random moments,
# while it writes snapshots and checkpoints often, and restarted from its last checkpoint each
# time, until it ends. Then:
#   - its final state equals that of the same run left alone, bit for bit;
#   - its time series equals the other's (less the wall-clock column): no row lost, none twice;
#   - every snapshot it wrote is readable (tumbler-analyze reads the whole series) and there are as
#     many as the run left alone wrote, with no temporary file left behind.
# Args: tumbler-executable tumbler-analyze-executable [seed]
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1 analyze=$2
RANDOM=${3:-20261218}
scratch
o=(-species_count 300,300 -drum_radius 0.02 -drum_length 0.008 -settle_time 0.05 -t_end 2.0 -checkpoint_interval 0.01 -monitor_interval 0.005
   -output_snapshot_interval 0.02 -progress_interval 1e9)
t0=$(date +%s.%N)
"$exe" "${o[@]}" -output_dir "$d/a" -particles_final_csv "$d/a.csv" > "$d/a.log" 2>&1
ta=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { print b - a }') # the whole run's wall time here
kills=0
for attempt in $(seq 1 60); do
  extra=()
  [ -f "$d/b/checkpoint.h5" ] && extra=(-restart "$d/b/checkpoint.h5")
  "$exe" "${o[@]}" "${extra[@]}" -output_dir "$d/b" -particles_final_csv "$d/b.csv" > "$d/b.$attempt.log" 2>&1 &
  pid=$!
  # a random moment within the first 25 % of the uninterrupted run's wall time, plus 2 % of it per
  # attempt (so that the run gets through however fast or loaded the machine): the run's set-up,
  # its steps and its writes all get hit, and the kills do not depend on the machine's speed
  sleep "$(awk -v t="$ta" -v r=$((RANDOM % 1000)) -v a="$attempt" 'BEGIN { printf "%.3f", t * (0.25 * r / 1000 + 0.02 * a) }')"
  if kill -0 "$pid" 2>/dev/null; then
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    kills=$((kills + 1))
    continue
  fi
  wait "$pid" || { echo "FAIL: restart $attempt ended with an error:"; tail -5 "$d/b.$attempt.log"; exit 1; }
  break
done
[ -f "$d/b.csv" ] || { echo "FAIL: the killed run never finished in 60 attempts"; exit 1; }
[ "$kills" -ge 3 ] || { bad "only $kills kills: the run ended too soon to test anything"; }
cmp -s "$d/a.csv" "$d/b.csv" || { bad "the final state after $kills kills differs from the uninterrupted run's"; }
if ! diff <(cut -d, -f1-12 "$d/a/timeseries.csv") <(cut -d, -f1-12 "$d/b/timeseries.csv") > "$d/ts.diff"; then
  echo "FAIL: the time series differ:"; head -5 "$d/ts.diff"; fail=1
fi
na=$(ls "$d/a"/particles_*.h5 | wc -l) nb=$(ls "$d/b"/particles_*.h5 | wc -l)
[ "$na" -eq "$nb" ] || { bad "$nb snapshots after the kills, $na without"; }
left=$(find "$d/b" -name '.*' -type f | wc -l)
[ "$left" -eq 0 ] || { bad "$left temporary files left behind"; }
"$analyze" -o "$d/report.json" "$d/b"/particles_*.h5 > "$d/analyze.log" 2>&1 || { echo "FAIL: tumbler-analyze cannot read the snapshot series:"; tail -3 "$d/analyze.log"; fail=1; }
finish_one "$kills kills, restarts reach the uninterrupted state bit for bit, $nb snapshots readable"
