#!/usr/bin/env bash
# A failing write (issue 10): a run restarted from its checkpoint under a file-size limit
# (ulimit -f, the stand-in for a full disk) smaller than its next checkpoint must
#   - stop with a short output error naming the file, what it needs and the limit (exit 3),
#     before writing any of it, on 1 and on 2 ranks (no rank left waiting in a collective write);
#   - leave the checkpoint it started from byte for byte as it was, and no temporary file;
# and that checkpoint, restarted without the limit, must end bit for bit where the run left
# alone ends. The limit (4 MB) must leave room for MPI's own start-up files (it does for one
# rank and for two over TCP; shared-memory transport files are larger).
# Args: tumbler-executable [mpiexec flags...]
set -euo pipefail
exe=$1
shift
mpi=("$@")
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
# 24,000 grains: checkpoints of 5.4 MB and more (about 230 B per grain and 32 B per spring end),
# snapshots of 2.2 MB: the checkpoint passes the limit, the snapshot does not
o=(-species_count 12000,12000 -drum_radius 0.05 -drum_length 0.06 -settle_time 0.02 -checkpoint_interval 0.01 -monitor_interval 0.005
   -output_snapshot_interval 0.01 -progress_interval 1e9)
fail=0
"$exe" "${o[@]}" -t_end 0.01 -output_dir "$d/a" > "$d/a.log" 2>&1
cp "$d/a/checkpoint.h5" "$d/start.h5"
"$exe" "${o[@]}" -t_end 0.03 -output_dir "$d/whole" -particles_final_csv "$d/whole.csv" > "$d/whole.log" 2>&1
check_limited() { # label command... : run under the limit, expect the output error
  local label=$1
  shift
  set +e
  (ulimit -f 4096; "$@" > "$d/$label.log" 2>&1)
  local rc=$?
  set -e
  if ! grep -q "output error: .*checkpoint.h5.*file-size limit" "$d/$label.log"; then
    echo "FAIL: $label: no output error naming the checkpoint and the limit (exit $rc):"; grep -v "Configure options" "$d/$label.log" | tail -5; fail=1
  fi
  [ "$rc" -ne 0 ] || { echo "FAIL: $label: exit status 0 after a failed write"; fail=1; }
  cmp -s "$d/start.h5" "$d/a/checkpoint.h5" || { echo "FAIL: $label: the checkpoint it started from changed"; fail=1; }
  if ls -a "$d/a" | grep -q '\.tmp$'; then echo "FAIL: $label: a temporary file was left behind"; fail=1; fi
  echo "$label: $(grep -o 'output error: .*' "$d/$label.log" | head -1) (exit $rc)"
}
check_limited np1 "$exe" "${o[@]}" -t_end 0.03 -output_dir "$d/a" -restart "$d/a/checkpoint.h5"
if [ ${#mpi[@]} -gt 0 ]; then
  OMPI_MCA_btl=self,tcp check_limited np2 timeout 120 "${mpi[@]}" -n 2 "$exe" "${o[@]}" -t_end 0.03 -output_dir "$d/a2" -restart "$d/a/checkpoint.h5" || true
fi
# the intact checkpoint restarts and ends where the run left alone ends
"$exe" "${o[@]}" -t_end 0.03 -output_dir "$d/a" -restart "$d/a/checkpoint.h5" -particles_final_csv "$d/a.csv" > "$d/resume.log" 2>&1 ||
  { echo "FAIL: the checkpoint left by the failed run does not restart:"; tail -3 "$d/resume.log"; fail=1; }
cmp -s "$d/a.csv" "$d/whole.csv" || { echo "FAIL: the restarted run does not end bit for bit where the run left alone ends"; fail=1; }
[ "$fail" -eq 0 ] && echo "1 passed, 0 failed: refused before writing, checkpoint intact, restart exact"
exit "$fail"
