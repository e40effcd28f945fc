#!/usr/bin/env bash
# A failing write (issue 10): a run restarted from its checkpoint under a file-size limit
# (ulimit -f, the stand-in for a full disk) smaller than its next checkpoint must
#   - stop with a short output error naming the file, what it needs and the limit (exit 3),
#     before writing any of it, on 1 and on 2 ranks (no rank left waiting in a collective write);
#   - leave the checkpoint it started from byte for byte as it was, and no temporary file;
# and that checkpoint, restarted without the limit, must end bit for bit where the run left
# alone ends. The limit is set between the sizes measured on the first run (above its snapshot,
# below its checkpoint) and never below 4 MB, the room MPI's own start-up files need (for one
# rank and for two over TCP; shared-memory transport files are larger); a scene whose files no
# longer straddle it fails here with the sizes, instead of testing nothing.
# Args: tumbler-executable [mpiexec flags...]
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1
shift
mpi=("$@")
scratch
# 24,000 grains: checkpoints of 5.4 MB and more (about 230 B per grain and 32 B per spring end),
# snapshots of 2.2 MB: the checkpoint passes the limit, the snapshot does not
o=(-species_count 12000,12000 -drum_radius 0.05 -drum_length 0.06 -settle_time 0.02 -checkpoint_interval 0.01 -monitor_interval 0.005
   -output_snapshot_interval 0.01 -progress_interval 1e9)
"$exe" "${o[@]}" -t_end 0.01 -output_dir "$d/a" > "$d/a.log" 2>&1
cp "$d/a/checkpoint.h5" "$d/start.h5"
ckpt_kb=$(( $(stat -c %s "$d/a/checkpoint.h5") / 1024 ))
snap_kb=$(( $(stat -c %s "$(ls "$d"/a/particles_*.h5 | tail -n 1)") / 1024 ))
limit_kb=$(( (ckpt_kb + snap_kb) / 2 ))
[ "$limit_kb" -ge 4096 ] || limit_kb=4096
if [ "$snap_kb" -ge "$limit_kb" ] || [ "$ckpt_kb" -le "$limit_kb" ]; then
  echo "FAIL: the scene no longer fits the test: snapshot $snap_kb kB, checkpoint $ckpt_kb kB, limit $limit_kb kB (snapshot < limit < checkpoint, limit >= 4096 kB); change the grain count"
  exit 1
fi
echo "file-size limit $limit_kb kB between the snapshot ($snap_kb kB) and the checkpoint ($ckpt_kb kB)"
"$exe" "${o[@]}" -t_end 0.03 -output_dir "$d/whole" -particles_final_csv "$d/whole.csv" > "$d/whole.log" 2>&1
check_limited() { # label command... : run under the limit, expect the output error
  local label=$1
  shift
  set +e
  (ulimit -f "$limit_kb"; "$@" > "$d/$label.log" 2>&1)
  local rc=$?
  set -e
  if ! grep -q "output error: .*checkpoint.h5.*file-size limit" "$d/$label.log"; then
    echo "FAIL: $label: no output error naming the checkpoint and the limit (exit $rc):"; grep -v "Configure options" "$d/$label.log" | tail -5; fail=1
  fi
  [ "$rc" -ne 0 ] || { bad "$label: exit status 0 after a failed write"; }
  cmp -s "$d/start.h5" "$d/a/checkpoint.h5" || { bad "$label: the checkpoint it started from changed"; }
  if ls -a "$d/a" | grep -q '\.tmp$'; then bad "$label: a temporary file was left behind"; fi
  echo "$label: $(grep -o 'output error: .*' "$d/$label.log" | head -1) (exit $rc)"
}
check_limited np1 "$exe" "${o[@]}" -t_end 0.03 -output_dir "$d/a" -restart "$d/a/checkpoint.h5"
if [ ${#mpi[@]} -gt 0 ]; then
  OMPI_MCA_btl=self,tcp check_limited np2 timeout 120 "${mpi[@]}" -n 2 "$exe" "${o[@]}" -t_end 0.03 -output_dir "$d/a2" -restart "$d/a/checkpoint.h5" || true
fi
# the intact checkpoint restarts and ends where the run left alone ends
"$exe" "${o[@]}" -t_end 0.03 -output_dir "$d/a" -restart "$d/a/checkpoint.h5" -particles_final_csv "$d/a.csv" > "$d/resume.log" 2>&1 ||
  { echo "FAIL: the checkpoint left by the failed run does not restart:"; tail -3 "$d/resume.log"; fail=1; }
cmp -s "$d/a.csv" "$d/whole.csv" || { bad "the restarted run does not end bit for bit where the run left alone ends"; }
finish_one "refused before writing, checkpoint intact, restart exact"
