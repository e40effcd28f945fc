#!/usr/bin/env bash
# A small dry-drum study (outside ctest): how the mixing of two mono-sized species depends on
# their density ratio in a dry drum (the paper's D without a fluid, rho_h/rho_l).
# R = 30 mm, W = 10 mm, 733 + 733 grains of 2 mm, 20 rpm, 5 revolutions after 0.3 s settling,
# same seed for every pair; Lacey M and contact ratios averaged over the last 2 revolutions.
#   bash bench/dry_density_study/run.sh [BUILD_DIR]
# Writes results.md and mixing.png beside this script (plot needs python3-matplotlib).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
exe=${1:-$root/build}/tumbler
out=$(mktemp -d)
pairs=("1382,1382" "2363,1382" "7803,2363" "7803,1382")
run() { "$exe" -options_file "$root/cases/demo_small_drum.opts" -species_density "$1" -t_end 15 -monitor_interval 0.1 \
          -output_snapshot_interval 0 -output_dir "$out/$2" > "$out/$2.log"; }
i=0
for p in "${pairs[@]}"; do
  run "$p" "run$i" &
  i=$((i+1))
  if (( i % 2 == 0 )); then wait; fi
done
wait
/usr/bin/env python3 - "$here" "$out" "${pairs[@]}" <<'PY'
import csv, sys, os
here, out, pairs = sys.argv[1], sys.argv[2], sys.argv[3:]
rows, series = [], []
for i, p in enumerate(pairs):
    rh, rl = map(float, p.split(","))
    ts = list(csv.DictReader(open(os.path.join(out, f"run{i}", "timeseries.csv"))))
    last = [r for r in ts if float(r["revolutions"]) >= 3.0]
    mean = lambda k: sum(float(r[k]) for r in last) / len(last)
    rows.append((rh, rl, rh / rl, mean("lacey_3d"), mean("lacey_visible"), mean("z_hh"), mean("z_ll"), mean("z_hl")))
    series.append(([float(r["revolutions"]) for r in ts if float(r["t"]) >= 0], [float(r["lacey_3d"]) for r in ts if float(r["t"]) >= 0]))
with open(os.path.join(here, "results.md"), "w") as f:
    f.write("# Dry drum: mixing against the density ratio\n\n")
    f.write("Produced by `bash bench/dry_density_study/run.sh`: R = 30 mm, W = 10 mm, 733 + 733 grains of\n"
            "2 mm (species 0 the denser, the Lacey tracer), 20 rpm, 5 revolutions after 0.3 s of settling, seed 1;\n"
            "means over revolutions 3 to 5.\n\n")
    f.write("| rho_h | rho_l | rho_h/rho_l | lacey_3d | lacey_visible | z_hh | z_ll | z_hl |\n|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        f.write("| %.0f | %.0f | %.2f | %.3f | %.3f | %.3f | %.3f | %.3f |\n" % r)
    f.write("\nA random 50/50 mixture has z_hh = z_ll = 1/4 and z_hl = 1/2 (the equal-density row); the paper's\n"
            "(D, z) = (1, 0) and (1, 1) end points are not those of a random mixture. M falls and z_hl drops as the\n"
            "density ratio grows, the dry trend the submerged study starts from. For the two larger ratios M is\n"
            "still falling at 5 revolutions (mixing.png): longer runs are needed for steady values.\n")
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for (rev, m), r in zip(series, rows):
        ax.plot(rev, m, label="rho_h/rho_l = %.2f" % r[2])
    ax.set_xlabel("revolutions"); ax.set_ylabel("Lacey M (3-D)"); ax.set_ylim(0, 1.1); ax.legend()
    fig.tight_layout(); fig.savefig(os.path.join(here, "mixing.png"), dpi=120)
except ImportError:
    print("matplotlib missing: no plot")
print(open(os.path.join(here, "results.md")).read())
PY
