# The shared set-up of the shell checks in tests/app, sourced by each after its `set` line
# (the shell's counterpart of checks.py):
#   scratch              $d: a folder of the script's own, removed when the script exits
#   launcher EXE N MPI.. run=(...): the command that starts EXE on N ranks (N = 1: no launcher)
#   ok / bad MESSAGE     count a check that held / print "FAIL: MESSAGE" and count it
#   finish               "P passed, F failed" and the status: non-zero if a check failed or none ran
#   finish_one WHAT      for a script that is one check made of steps that set fail: the line
#                        "1 passed, 0 failed: WHAT" (or "0 passed, 1 failed: WHAT") and the status
pass=0 fail=0

scratch() {
  d=$(mktemp -d)
  trap 'rm -rf "$d"' EXIT
}

launcher() { # exe ranks mpiexec [flags...]
  local exe=$1 ranks=$2
  shift 2
  run=("$exe")
  if [ "$ranks" -gt 1 ]; then run=("$@" -n "$ranks" "$exe"); fi
}

ok() { pass=$((pass + 1)); }

bad() {
  echo "FAIL: $*"
  fail=$((fail + 1))
}

finish() {
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ] && [ "$pass" -gt 0 ]
}

finish_one() {
  if [ "$fail" -eq 0 ]; then
    echo "1 passed, 0 failed: $*"
    exit 0
  fi
  echo "0 passed, 1 failed: $*"
  exit 1
}
