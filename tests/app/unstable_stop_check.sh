#!/usr/bin/env bash
# A run that goes unstable mid-way (issue 10) stops with what, where and when, and loses nothing
# already written. The instability is the solver's overlap guard (-dem_max_overlap) set, from the
# run left alone, between the deepest overlap before and after a checkpoint, so that the run
# passes a checkpoint and then trips the guard. Then:
#   - it stops with status 2 and one line naming the grain, the overlap, the bound, t and the step,
#     at a time after that checkpoint;
#   - its time series equals the run left alone's up to the stop (less the wall-clock column);
#   - the checkpoint it wrote before the stop restarts (with the default bound) and ends bit for
#     bit where the run left alone ends;
#   - a run that loses a grain (a step far beyond the collision time) stops with status 2 and one
#     line naming the grain, its position and velocity and the step, without PETSc's report.
# Args: tumbler-executable
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1
scratch
o=(-species_count 300,300 -drum_radius 0.02 -drum_length 0.008 -settle_time 0.05 -checkpoint_interval 0.05 -monitor_interval 0.01
   -output_snapshot_interval 0 -progress_interval 1e9)
"$exe" "${o[@]}" -t_end 0.4 -output_dir "$d/whole" -particles_final_csv "$d/whole.csv" > "$d/whole.log" 2>&1
"$exe" "${o[@]}" -t_end 0.1 -output_dir "$d/start" > "$d/start.log" 2>&1
# the bound: between the deepest overlap over (0.1, 0.15] s and that over (0.15, 0.4] s
bound=$(python3 - "$d/whole/timeseries.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
ov = lambda a, b: max(float(r["max_overlap_ratio"]) for r in rows if a < float(r["t"]) <= b + 1e-9)
before, after = ov(0.1, 0.15), ov(0.15, 0.4)
if after <= before * 1.02:
    sys.exit("the scene does not exercise the guard: deepest overlap %.4g after the checkpoint at 0.15 s, %.4g before" % (after, before))
print("%.6g" % ((before + after) / 2))
PY
)
echo "bound $bound (between the deepest overlaps before and after the checkpoint at t = 0.15 s)"
set +e
"$exe" "${o[@]}" -t_end 0.4 -output_dir "$d/start" -restart "$d/start/checkpoint.h5" -dem_max_overlap "$bound" > "$d/stop.log" 2>&1
rc=$?
set -e
[ "$rc" -eq 2 ] || { bad "the unstable run exited with status $rc, expected 2"; }
line=$(grep "unstable run" "$d/stop.log" || true)
echo "$line"
[ "$(grep -c "unstable run" "$d/stop.log")" -eq 1 ] || { bad "expected one line saying 'unstable run'"; }
if ! echo "$line" | grep -Eq "grain [0-9]+ overlaps by [0-9.e-]+ of its diameter at t = [0-9.e-]+ s \(DEM step [0-9]+\), beyond -dem_max_overlap $bound"; then
  bad "the line does not name the grain, the overlap, t, the step and the bound"
fi
grep -q "PETSC ERROR" "$d/stop.log" && { bad "PETSc's error report printed"; }
python3 - "$d/whole/timeseries.csv" "$d/start/timeseries.csv" "$line" <<'PY' || fail=1
import csv, re, sys
a, b = (list(csv.DictReader(open(p))) for p in sys.argv[1:3])
t_stop = float(re.search(r"at t = ([0-9.e-]+) s", sys.argv[3]).group(1))
strip = lambda r: {k: v for k, v in r.items() if k != "wall_seconds"}
ok = t_stop > 0.15 + 1e-9 and len(b) <= len(a) and all(strip(x) == strip(y) for x, y in zip(a, b)) and len({r["t"] for r in b}) == len(b)
last = float(b[-1]["t"])
print("stopped at t = %g s; its time series: %d rows to t = %g s, equal to the run left alone's" % (t_stop, len(b), last) if ok else
      "FAIL: stop at %g s (expected after 0.15 s) or its time series (%d rows) differs from the run left alone's, or has a row twice" % (t_stop, len(b)))
sys.exit(0 if ok else 1)
PY
"$exe" "${o[@]}" -t_end 0.4 -output_dir "$d/start" -restart "$d/start/checkpoint.h5" -particles_final_csv "$d/resumed.csv" > "$d/resume.log" 2>&1 ||
  { echo "FAIL: the checkpoint left by the stopped run does not restart:"; tail -3 "$d/resume.log"; fail=1; }
cmp -s "$d/resumed.csv" "$d/whole.csv" || { bad "restarted from that checkpoint, the run does not end bit for bit where the run left alone ends"; }
# a grain lost: a step 1 / 0.92 of the collision time (the start-up check lifted) flings grains out
# of the drum within a few steps; the stop names the grain, where it is, its velocity and the step
set +e
"$exe" "${o[@]}" -t_end 0.1 -dem_dt 2e-4 -dem_min_steps_per_collision 0.01 -dem_max_overlap 1 -checkpoint_interval 0 -output_dir "$d/lost" > "$d/lost.log" 2>&1
rc=$?
set -e
lost=$(grep "unstable run" "$d/lost.log" || true)
echo "$lost"
[ "$rc" -eq 2 ] || { bad "the run that loses a grain exited with status $rc, expected 2"; }
[ "$(grep -c "unstable run" "$d/lost.log")" -eq 1 ] || { bad "expected one line saying 'unstable run' for the lost grain"; }
echo "$lost" | grep -Eq "grain [0-9]+ \(species [01]\) is at \([^)]*\) m with velocity \([^)]*\) m/s at DEM step [0-9]+, outside the drum or not finite" ||
  { bad "the lost grain's line does not name the grain, its position, velocity and step"; }
grep -q "PETSC ERROR" "$d/lost.log" && { bad "PETSc's error report printed for the lost grain"; }
finish_one "stopped with what, where and when (an overlap past the bound, a grain lost); the checkpoint restarts exactly"
