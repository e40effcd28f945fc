#!/usr/bin/env bash
# The Verlet skin's cost curve (issue 9): the paper drum from the shared bed on 1 rank at 5 and
# 30 rpm with skins 0.15-0.8 mm (the contact ratios need at least 0.1 mm, -contact_count_factor); each run's rate (particle-steps/s after 200 warm-up steps),
# neighbour rebuilds per 1000 steps and the split between list building and contacts (-log_view).
# A thin skin rebuilds often; a thick one carries more pairs that are not in contact.
#   bash bench/dem_drum/skin.sh [BED_CSV]          (about 4 minutes on 1 core)
# Env: TUMBLER_EXE (default build/tumbler), SKINS, RPMS, STEPS (timed, default 1500).
# Writes bench/dem_drum/skin.md.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
bed=${1:-$root/../shared/bench/lammps-drum/bed.csv}
exe=${TUMBLER_EXE:-$root/build/tumbler}
skins=${SKINS:-0.00015 0.0002 0.0003 0.0004 0.0006 0.0008}
rpms=${RPMS:-5 30}
steps=${STEPS:-1500}
warm=200
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
t_end=$(python3 -c "print(($steps + $warm) * 5e-5)")
for rpm in $rpms; do
  for skin in $skins; do
    d=$out/r${rpm}_s$skin
    "$exe" -options_file "$here/paper_drum.opts" -particles_init "$bed" -t_end "$t_end" -drum_rpm "$rpm" -dem_skin "$skin" \
      -timing_warmup_steps $warm -output_dir "$d" -log_view ascii:"$d/log_view.txt" > "$d.log" 2>&1 ||
      { echo "skin $skin at $rpm rpm failed:" >&2; grep -m3 -i "error" "$d.log" >&2; exit 1; }
  done
done
python3 - "$out" "$here/skin.md" "$steps" "$(date -u +%Y-%m-%d)" $rpms -- $skins <<'PY'
import json, os, sys
out, path, steps, day = sys.argv[1:5]
rest = sys.argv[5:]
k = rest.index("--")
rpms, skins = rest[:k], rest[k + 1:]
def events(p):
    ev = {}
    for line in open(p):
        if line.startswith("DEM"):
            w = line.split()
            ev[w[0]] = float(w[3])
    return ev
rows = []
for rpm in rpms:
    best = None
    for skin in skins:
        d = os.path.join(out, "r%s_s%s" % (rpm, skin))
        s = json.load(open(os.path.join(d, "summary.json")))
        ev = events(os.path.join(d, "log_view.txt"))
        tot = sum(ev.values())
        rate = s["timing"]["particle_steps_per_second"]
        rows.append((rpm, float(skin) * 1e3, rate, 1000.0 * s["final"]["neighbor_rebuilds"] / s["final"]["steps"],
                     100 * ev.get("DEMNeighbor", 0) / tot, 100 * ev.get("DEMContacts", 0) / tot, 100 * ev.get("DEMMigrate", 0) / tot))
lines = ["# The Verlet skin's cost curve", "",
         "From `bash bench/dem_drum/skin.sh` on %s: the paper drum from the shared bed, 1 rank, %s timed steps "
         "after 200 (dt 5e-5 s). Rebuilds per 1000 steps over the whole run; the phase shares from -log_view "
         "(neighbour search, contacts, and migration, which on 1 rank is the sort by cell every 10th rebuild)." % (day, steps), "",
         "| rpm | skin [mm] | particle-steps/s | rebuilds per 1000 steps | neighbour search | contacts | sort |", "|---|---|---|---|---|---|---|"]
for r in rows:
    lines.append("| %s | %.2f | %.3g | %.1f | %.0f %% | %.0f %% | %.0f %% |" % r)
lines.append("")
for rpm in rpms:
    sub = [r for r in rows if r[0] == rpm]
    b = max(sub, key=lambda r: r[2])
    d = [r for r in sub if abs(r[1] - 0.4) < 1e-9]
    lines.append("At %s rpm the fastest skin is %.2f mm (%.3g particle-steps/s, %.1f rebuilds per 1000 steps)%s." % (
        rpm, b[1], b[2], b[3], "; the default 0.4 mm runs at %.2f of it" % (d[0][2] / b[2]) if d else ""))
lines.append("")
open(path, "w").write("\n".join(lines))
print("\n".join(lines))
PY
