#!/usr/bin/env bash
# The sweep driver's SLURM path against a real one-machine SLURM (outside ctest): installs Debian's
# slurm-wlm if missing, starts slurmctld and slurmd on this host with a private configuration
# (auth/none, one node of this machine's cores, state in a temporary folder; no munge, nothing in
# /etc touched), writes the job-array script of the tiny test sweep (tests/tools/tiny.sweep, 3
# points) with `tools/sweep.py slurm`, submits it with sbatch, waits for the array, collects the
# table with `tools/sweep.py collect` and compares it with the same sweep run locally
# (`tools/sweep.py run`): restarts are bit for bit, so the two tables must agree. Then stops the
# daemons. What it printed is committed beside it as output.txt.
#   bash bench/sweep_slurm/run.sh [BUILD_DIR]     (as root: it starts the daemons)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build}
py=python3
if ! command -v slurmctld > /dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm > /dev/null
fi
w=$(mktemp -d)
host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$w/state" "$w/spool"
cat > "$w/slurm.conf" <<CONF
ClusterName=tumblertest
SlurmctldHost=$host
AuthType=auth/none
CredType=cred/none
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$w/state
SlurmdSpoolDir=$w/spool
SlurmctldPidFile=$w/slurmctld.pid
SlurmdPidFile=$w/slurmd.pid
SlurmctldLogFile=$w/slurmctld.log
SlurmdLogFile=$w/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=tumbler Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$w/slurm.conf
stop() { [ -e "$w/slurmd.pid" ] && kill "$(cat "$w/slurmd.pid")" 2> /dev/null; [ -e "$w/slurmctld.pid" ] && kill "$(cat "$w/slurmctld.pid")" 2> /dev/null; sleep 1; rm -rf "$w"; }
trap stop EXIT
slurmctld -c -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for i in $(seq 60); do sinfo -h -o %t 2> /dev/null | grep -q idle && break; sleep 1; done
echo "## SLURM $(slurmctld -V) on one node ($host, $cpus CPUs)"
sinfo
sweep=$root/tests/tools/tiny.sweep
pyexe=$("$py" -c "import sys; print(sys.executable)")
clean() { sed "s|$w|\$STUDY|g; s|$build|\$BUILD|g; s|$root|\$REPO|g; s|$pyexe|python3|g"; }  # no paths of this machine in the record
"$py" "$root/tools/sweep.py" slurm "$sweep" --study-dir "$w/slurm-study" --exe "$build/tumbler" -o "$w/job.sh" | clean
echo "## the job-array script"
clean < "$w/job.sh"
job=$(sbatch --parsable "$w/job.sh")
echo "## submitted array job $job"
t0=$(date +%s)
while squeue -h -j "$job" 2> /dev/null | grep -q .; do sleep 2; done
echo "## the array finished in $(( $(date +%s) - t0 )) s; its tasks' output:"
for f in "$w"/slurm-study/tiny/slurm-*.out; do echo "### $(basename "$f")"; clean < "$f"; done
"$py" "$root/tools/sweep.py" collect "$sweep" --study-dir "$w/slurm-study" --exe "$build/tumbler" | clean
"$py" "$root/tools/sweep.py" run "$sweep" --study-dir "$w/local-study" --exe "$build/tumbler" --jobs 2 > /dev/null
echo "## table from the SLURM array (label, status, revolutions, M_visible, M_3d, N)"
"$py" - "$w/slurm-study/tiny/tiny.csv" "$w/local-study/tiny/tiny.csv" <<'PY'
import csv, sys
a, b = (list(csv.DictReader(open(p))) for p in sys.argv[1:3])
for r in a:
    print(f"{r['label']:28s} {r['status']:16s} {float(r['revolutions']):5.2f} {float(r['M_visible']):.6f} {float(r['M_3d']):.6f} {r['N']}")
keys = ("label", "status", "revolutions", "M_visible", "M_3d", "z_hh", "z_ll", "z_hl", "N", "areas")
same = len(a) == len(b) == 3 and all(all(x[k] == y[k] for k in keys) for x, y in zip(a, b))
print(("PASS" if same else "FAIL") + f": the array's table ({len(a)} points) {'equals' if same else 'differs from'} the local run's ({len(b)} points)")
sys.exit(0 if same else 1)
PY
