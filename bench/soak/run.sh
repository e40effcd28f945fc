#!/usr/bin/env bash
# Soak of the restart path (issue 10, "Faults"; outside ctest): the paper drum (28,548 grains,
# bench/dem_drum/paper_drum.opts) from the shared bed on 2 ranks for about an hour of wall
# time, twice:
#   A  uninterrupted;
#   B  the same run killed with SIGKILL (its whole MPI job: the launcher and both ranks) at two
#      seeded random moments in the middle of the run, each time restarted on 2 ranks from the
#      last checkpoint.h5, until it ends at the same t_end.
# Then (compare.py): the final particle CSVs are identical byte for byte; B's time series has no
# row twice and none missing (equal to A's less the wall-clock column); both snapshot series open
# and are equal; no temporary file is left behind; the last checkpoint opens (h5py) and a 2-rank
# restart from it ends on A's final state. Writes bench/soak/results.md (and RUN_DIR/results.md).
#
#   bash bench/soak/run.sh RUN_DIR
#
# Environment (all optional):
#   TUMBLER     the tumbler binary (default: build/tumbler of this checkout); a libtumbler.so beside
#               it is used in preference to the build tree's (a frozen copy stays frozen)
#   ANALYZE     tumbler-analyze, run on B's snapshot series (default: beside TUMBLER; skipped if absent)
#   BED         the bed CSV (default: shared/bench/lammps-drum/bed.csv beside the checkout)
#   SOAK_WALL   wall seconds each run should last (default 3600); t_end is chosen from a probe
#   CKPT_WALL   wall seconds between checkpoints (default 180), turned into simulated seconds
#   CONCURRENT  1 (default): A and B run at the same time (4 ranks on the machine), so the probe's
#               rate is halved when choosing t_end; 0: A, then B
#   KILLS       number of kill-restart cycles of B (default 2)   SEED  their moments (default 20261218)
#   PROBE_T     simulated seconds of the probe (default 0.1)
#   MPIEXEC     launcher with its flags (default: mpiexec --allow-run-as-root --bind-to none
#               --mca mpi_yield_when_idle 1, ranks that wait give the core away on a shared machine)
#   PYTHON      a python3 with numpy and h5py (default /usr/bin/python3)
#   SOAK_NOTE   a sentence on the machine's other work, copied into results.md
# Resuming: rerun the same command on the same RUN_DIR. The probe's choice (params.json) is kept;
# a finished run A (a.done) is kept, an unfinished one starts again from scratch (it must be
# uninterrupted); an unfinished B continues from its last checkpoint (the interruption is recorded
# as an extra one) with the kills it still has to do. Delete RUN_DIR to start afresh.
# Start it with `nice -n 19` on a machine others use: results.md records the niceness and the load.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
[ $# -eq 1 ] || { echo "usage: bash bench/soak/run.sh RUN_DIR" >&2; exit 2; }
mkdir -p "$1"
run=$(cd "$1" && pwd)
exe=${TUMBLER:-$here/../../build/tumbler}
exe=$(cd "$(dirname "$exe")" 2> /dev/null && pwd)/$(basename "$exe") || { echo "no tumbler binary at $exe (set TUMBLER)" >&2; exit 2; }
analyze=${ANALYZE:-$(dirname "$exe")/tumbler-analyze}
bed=${BED:-$root/../shared/bench/lammps-drum/bed.csv}
py=${PYTHON:-/usr/bin/python3}
soak_wall=${SOAK_WALL:-3600}
ckpt_wall=${CKPT_WALL:-180}
concurrent=${CONCURRENT:-1}
kills=${KILLS:-2}
seed=${SEED:-20261218}
probe_t=${PROBE_T:-0.1}
read -r -a mpi <<< "${MPIEXEC:-mpiexec --allow-run-as-root --bind-to none --mca mpi_yield_when_idle 1}"
[ -x "$exe" ] || { echo "no tumbler binary at $exe (build it, or set TUMBLER)" >&2; exit 2; }
[ -f "$bed" ] || { echo "no bed CSV at $bed (set BED)" >&2; exit 2; }
"$py" -c "import numpy, h5py" || { echo "$py lacks numpy or h5py (set PYTHON)" >&2; exit 2; }
if [ -f "$(dirname "$exe")/libtumbler.so" ]; then
  export LD_LIBRARY_PATH="$(dirname "$exe")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  mpi+=(-x LD_LIBRARY_PATH)
fi
exec 9> "$run/lock"
flock -n 9 || { echo "another run.sh works on $run" >&2; exit 2; }

# the scene: the benchmark's paper drum from the bed, with the time series and snapshots at
# tumbler's default intervals (the benchmark's options file turns both nearly off)
opts=(-options_file "$here/../dem_drum/paper_drum.opts" -particles_init "$bed" -monitor_interval 0.05 -output_snapshot_interval 0.5)

alive() { # pid: running (not gone, not a zombie)
  local s
  s=$(sed 's/.*) //' "/proc/$1/stat" 2>/dev/null | cut -d' ' -f1) || return 1
  [ -n "$s" ] && [ "$s" != Z ]
}
session_pids() { ps -eo pid=,sid= | awk -v s="$1" '$2 == s { print $1 }'; }
kill_session() { # sid: SIGKILL the launcher's process group and every process of its session
  # (Open MPI puts each rank in a process group of its own, inside the launcher's session)
  local pids
  kill -KILL -- "-$1" 2>/dev/null || true
  pids=$(session_pids "$1")
  [ -z "$pids" ] || kill -KILL $pids 2>/dev/null || true
}
gone() { # sid: wait until no process of the session is left (60 s at most)
  local i
  for i in $(seq 1 600); do
    [ -z "$(session_pids "$1")" ] && return 0
    [ $((i % 50)) -eq 0 ] && kill_session "$1"
    sleep 0.1
  done
  echo "processes of session $1 outlive SIGKILL" >&2
  return 1
}
launch() { # log, args...: start one 2-rank run in a session of its own, a child of this shell;
  # its launcher's pid (= its session id) in $sid
  local log=$1
  shift
  setsid "${mpi[@]}" -n 2 "$exe" "$@" > "$log" 2>&1 &
  sid=$!
  sleep 0.2
  [ "$(ps -o sid= -p "$sid" | tr -d ' ')" = "$sid" ] || { echo "setsid did not make $sid a session leader" >&2; kill_session "$sid"; exit 1; }
}
now() { date +%s.%N; }
cleanup() { # the script stops: so do the runs it started
  local f s
  for f in "$run/a.sid" "$run/b.sid"; do
    [ -f "$f" ] || continue
    s=$(cat "$f")
    [ -n "$(session_pids "$s")" ] && kill_session "$s"
    rm -f "$f"
  done
}
trap cleanup EXIT
trap 'exit 143' TERM
trap 'exit 130' INT
last_t() { # time series -> the time of its last complete row (empty if none)
  "$py" - "$1" << 'PY' 2> /dev/null || true
import sys
try:
    lines = open(sys.argv[1], "rb").read().split(b"\n")[:-1]
    lines = [l for l in lines[1:] if l]
    print(f"{float(lines[-1].split(b',')[0]):.10g}" if lines else "")
except OSError:
    print("")
PY
}
ckpt_time() { "$py" -c "import h5py,sys; print(format(float(h5py.File(sys.argv[1],'r')['attributes'].attrs['run_time']), '.10g'))" "$1"; }

echo "soak: run dir $run, binary sha256 $(sha256sum "$exe" | cut -c1-16), niceness $(nice)"
# ---- 1. probe: the rate of this scene on 2 ranks, alone; t_end and the checkpoint interval from it
if [ ! -f "$run/params.json" ]; then
  rm -rf "$run/probe"
  load=$(cut -d' ' -f1 /proc/loadavg)
  launch "$run/probe.log" "${opts[@]}" -t_end "$probe_t" -output_snapshot_interval 0 -timing_warmup_steps 200 -output_dir "$run/probe"
  wait "$sid" || { echo "the probe failed:" >&2; tail -5 "$run/probe.log" >&2; exit 1; }
  "$py" - "$run/probe/summary.json" "$run/params.json" "$soak_wall" "$ckpt_wall" "$concurrent" "$kills" "$seed" "$probe_t" "$load" "$(nice)" << 'PY'
import json, math, random, sys
summ, out, soak_wall, ckpt_wall, concurrent, kills, seed, probe_t, load, niceness = sys.argv[1:]
s = json.load(open(summ))
t, dt = s["timing"], s["inputs"]["dem_dt"]
busy = t["dem_seconds"] + t["monitor_seconds"] + t["output_seconds"]
steps_per_s = t["dem_steps_timed"] / busy                # steps after the warm-up, with the monitor
alone = steps_per_s * dt                                 # simulated s per wall s, 2 ranks alone
share = 2 if int(concurrent) else 1
rate = alone / share                                     # with A and B sharing the cores
t_end = max(1.0, math.floor(float(soak_wall) * rate / 0.5) * 0.5)    # a multiple of the snapshot interval
ckpt = max(0.05, round(float(ckpt_wall) * rate / 0.05) * 0.05)        # a multiple of the monitor interval
rng = random.Random(int(seed))
k = int(kills)
# kill k of K once the time series passes a random time in the middle 60 % of the k-th of K
# equal parts of [0.2, 0.8] t_end (K = 2: 0.26-0.44 and 0.56-0.74 t_end), then a random 0-10 s of wall
targets = [round(t_end * (0.2 + 0.6 * (i + 0.2 + 0.6 * rng.random()) / k), 4) for i in range(k)]
jitter = [round(10 * rng.random(), 2) for _ in range(k)]
p = dict(probe_t=float(probe_t), probe_steps_per_s=steps_per_s, probe_sim_per_wall=alone, probe_load1=float(load),
         probe_niceness=int(niceness), share=share, soak_wall=float(soak_wall), ckpt_wall=float(ckpt_wall),
         t_end=float(f"{t_end:.2f}"), checkpoint_interval=float(f"{ckpt:.2f}"), kills=k, seed=int(seed),
         kill_at_t=targets, kill_jitter_s=jitter, grains=s["derived"]["grains"], dem_dt=dt)
json.dump(p, open(out, "w"), indent=1)
PY
fi
get() { "$py" -c "import json,sys; v=json.load(open(sys.argv[1]))[sys.argv[2]]; print(' '.join(map(str,v)) if isinstance(v,list) else v)" "$run/params.json" "$1"; }
t_end=$(get t_end)
ckpt=$(get checkpoint_interval)
read -r -a kill_at <<< "$(get kill_at_t)"
read -r -a jitter <<< "$(get kill_jitter_s)"
kills=$(get kills)
echo "soak: probe $(get probe_sim_per_wall) simulated s per wall s alone; t_end $t_end s, checkpoints every $ckpt s; kills at t > ${kill_at[*]} s (+ ${jitter[*]} s wall)"
opts+=(-t_end "$t_end" -checkpoint_interval "$ckpt")
echo "$(date -u +%Y-%m-%dT%H:%M:%SZ) niceness $(nice) nproc $(nproc)" >> "$run/invocations.txt"

# ---- 2. run A, uninterrupted
run_a() {
  [ -f "$run/a.done" ] && return 0
  [ -d "$run/a" ] && echo "restarted from scratch $(date -u +%Y-%m-%dT%H:%M:%SZ)" >> "$run/a.redone"
  rm -rf "$run/a" "$run/a.csv" "$run/a.times"
  local t0 t1 rc=0 sid
  t0=$(now)
  launch "$run/a.log" "${opts[@]}" -output_dir "$run/a" -particles_final_csv "$run/a.csv"
  echo "$sid" > "$run/a.sid"
  wait "$sid" || rc=$?
  t1=$(now)
  rm -f "$run/a.sid"
  echo "$t0 $t1 $rc" > "$run/a.times"
  [ "$rc" -eq 0 ] && [ -f "$run/a.csv" ] && touch "$run/a.done"
  return "$rc"
}

# ---- 3. run B, killed KILLS times and restarted from its last checkpoint each time
# b_attempts.csv: attempt,start,end,rc,restart_from_t,end_kind,t_at_end,target_t
run_b() {
  [ -f "$run/b.done" ] && return 0
  local f=$run/b_attempts.csv
  [ -f "$f" ] || echo "attempt,start,end,rc,restart_from_t,end_kind,t_at_end,target_t" > "$f"
  local attempt done_kills
  attempt=$(($(wc -l < "$f") - 1))
  done_kills=$(awk -F, 'NR > 1 && $6 == "kill"' "$f" | wc -l)
  if [ -f "$run/b.current" ]; then # the script stopped while an attempt ran: record it as interrupted
    read -r a0 s0 r0 < "$run/b.current"
    echo "$a0,$s0,$(stat -c %Y "$run/b.$a0.log"),-,$r0,script,$(last_t "$run/b/timeseries.csv"),-" >> "$f"
    rm -f "$run/b.current"
    attempt=$((attempt + 1))
  fi
  while :; do
    attempt=$((attempt + 1))
    [ "$attempt" -le $((kills + 10)) ] || { echo "B: too many attempts" >&2; return 1; }
    local extra=() from=0 target="" jit=0 t0 t1 rc=0 kind=done sid last=""
    if [ -f "$run/b/checkpoint.h5" ]; then
      extra=(-restart "$run/b/checkpoint.h5")
      from=$(ckpt_time "$run/b/checkpoint.h5")
    else
      rm -rf "$run/b" # nothing to restart from: from the start
    fi
    if [ "$done_kills" -lt "$kills" ]; then
      target=${kill_at[$done_kills]} jit=${jitter[$done_kills]}
      # an interruption of the script may have carried the run past the planned moment: then
      # kill a little after this restart's start instead (recorded as its target)
      if "$py" -c "import sys; sys.exit(0 if float(sys.argv[1]) <= float(sys.argv[2]) else 1)" "$target" "$from"; then
        target=$("$py" -c "import sys; print(round(float(sys.argv[1]) + 2 * float(sys.argv[2]), 4))" "$from" "$ckpt")
      fi
    fi
    t0=$(now)
    launch "$run/b.$attempt.log" "${opts[@]}" "${extra[@]}" -output_dir "$run/b" -particles_final_csv "$run/b.csv"
    echo "$sid" > "$run/b.sid"
    echo "$attempt $t0 $from" > "$run/b.current"
    local n=0
    while alive "$sid"; do
      sleep 1
      n=$((n + 1))
      [ $((n % 60)) -eq 0 ] && echo "$(date +%s),$(cut -d' ' -f1 /proc/loadavg)" >> "$run/load.csv"
      if [ -n "$target" ]; then
        last=$(last_t "$run/b/timeseries.csv")
        [ -n "$last" ] || continue
        if "$py" -c "import sys; sys.exit(0 if float(sys.argv[1]) >= float(sys.argv[2]) else 1)" "$last" "$target"; then
          sleep "$jit"
          alive "$sid" || break
          last=$(last_t "$run/b/timeseries.csv")
          kill_session "$sid"
          kind=kill
          break
        fi
      fi
    done
    wait "$sid" || rc=$?
    gone "$sid"
    t1=$(now)
    rm -f "$run/b.sid" "$run/b.current"
    [ "$kind" = kill ] || last=$(last_t "$run/b/timeseries.csv")
    [ "$kind" = kill ] || { [ "$rc" -eq 0 ] && [ -f "$run/b.csv" ]; } || kind=fail
    echo "$attempt,$t0,$t1,$rc,$from,$kind,$last,${target:--}" >> "$f"
    echo "B attempt $attempt: $kind at t = $last s (restarted from t = $from s)"
    case $kind in
      kill) done_kills=$((done_kills + 1)) ;;
      done) touch "$run/b.done"; return 0 ;;
      *) echo "B attempt $attempt failed:" >&2; tail -5 "$run/b.$attempt.log" >&2; return 1 ;;
    esac
  done
}

rc_a=0 rc_b=0
if [ "$concurrent" = 1 ]; then
  run_a &
  pid_a=$!
  run_b || rc_b=$?
  wait "$pid_a" || rc_a=$?
else
  run_a || rc_a=$?
  run_b || rc_b=$?
fi
[ "$rc_a" -eq 0 ] || echo "run A failed (status $rc_a): see a.log" >&2
[ "$rc_b" -eq 0 ] || echo "run B failed (status $rc_b): see b_attempts.csv and b.*.log" >&2

# ---- 4. the last checkpoint, opened by tumbler itself: a restart at t_end ends on A's state
if [ -f "$run/b.done" ] && [ -f "$run/b/checkpoint.h5" ]; then
  rm -rf "$run/c" "$run/c.csv"
  launch "$run/c.log" "${opts[@]}" -restart "$run/b/checkpoint.h5" -output_dir "$run/c" -particles_final_csv "$run/c.csv"
  wait "$sid" || echo "the restart from the last checkpoint failed: see c.log" >&2
fi
if [ -f "$run/b.done" ] && [ -x "$analyze" ]; then
  "$analyze" -o "$run/analyze.json" "$run/b"/particles_*.h5 > "$run/analyze.log" 2>&1 && echo 0 > "$run/analyze.rc" || echo $? > "$run/analyze.rc"
fi

# ---- 5. compare and write results.md
status=0
"$py" "$here/compare.py" "$run" "$(nice)" "$(nproc)" "$(sha256sum "$exe" | cut -c1-16)" "$(sha256sum "$bed" | cut -c1-16)" || status=$?
cp "$run/results.md" "$here/results.md"
exit "$status"
