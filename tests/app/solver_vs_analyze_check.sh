#!/usr/bin/env bash
# The solver's monitor and tumbler-analyze share one Lacey and contact-ratio code: on the
# final snapshot of a short run they must give the same numbers to the last digit.
# Args: tumbler tumbler-analyze python3
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
tumbler=$1 analyze=$2 py=$3
scratch
o=(-species_count 300,300 -drum_radius 0.02 -drum_length 0.008 -drum_rpm 20 -settle_time 0.05)
"$tumbler" "${o[@]}" -t_end 0.1 -output_snapshot_interval 0.1 -monitor_interval 0.1 -output_dir "$d/run" > "$d/run.log"
last=$(ls "$d"/run/particles_*.h5 | tail -n 1)
"$analyze" -drum_radius 0.02 -drum_length 0.008 -o "$d/a.json" "$last" > "$d/a.log" 2>&1
"$py" - "$d/run/timeseries.csv" "$d/a.json" <<'PY'
import csv, json, sys
row = list(csv.DictReader(open(sys.argv[1])))[-1]
a = json.load(open(sys.argv[2]))
bad = [k for k in ("lacey_3d", "lacey_visible", "z_hh", "z_ll", "z_hl") if float(row[k]) != float(a[k])]
for k in bad:
    print(f"{k}: solver {row[k]} vs tumbler-analyze {a[k]}")
print(f"{5 - len(bad)} passed, {len(bad)} failed")
sys.exit(1 if bad else 0)
PY
