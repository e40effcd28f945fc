# The coupled accuracy benchmark's one run, shared by run.sh and paper_point.sh (sourced):
#   one NAME OPTIONS...   runs "${launch[@]}" OPTIONS into $runs/NAME, its log in $runs/NAME.log,
#                         unless that run has finished (resumable); a failed run is reported, not fatal
# The script sets runs (the run folder) and launch (the command and the options every run shares).
one() {
  local n=$1
  shift
  [ -f "$runs/$n/summary.json" ] && return 0
  rm -rf "$runs/$n"
  echo "$(date +%T) $n: $*"
  "${launch[@]}" -output_dir "$runs/$n" "$@" > "$runs/$n.log" 2>&1 || { echo "  $n failed: $(tail -1 "$runs/$n.log")"; return 0; }
}
