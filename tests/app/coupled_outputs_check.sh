#!/usr/bin/env bash
# A submerged run's outputs: the time series has the fluid columns, and run.xdmf is one temporal
# collection whose every step holds a particle grid and a fluid grid at the same time, every HDF5
# file it names on disk; summary.json records the solves' tolerances with the inputs. Args: tumbler-executable python3
set -euo pipefail
source "$(dirname "$0")/../support/checks.sh"
exe=$1 py=${2:-python3}
scratch
"$exe" -species_count 150,150 -drum_radius 0.02 -drum_length 0.008 -settle_time 0.02 -t_end 0.02 -output_snapshot_interval 0.01 -monitor_interval 0.01 \
       -fluid navier_stokes -fluid_cell 0.004 -pressure_ksp_rtol 1e-9 -output_dir "$d/o" -options_left 0 > "$d/log"
"$py" - "$d/o" <<'PY'
import csv, json, os, sys, xml.etree.ElementTree as ET
o = sys.argv[1]
# the solves' tolerances are inputs of the run's record (a sweep's set-up check compares them)
inp = json.load(open(os.path.join(o, "summary.json")))["inputs"]
assert inp.get("pressure_ksp_rtol") == 1e-9 and inp.get("momentum_ksp_rtol") == 1e-10, \
    f"summary.json inputs: pressure_ksp_rtol {inp.get('pressure_ksp_rtol')}, momentum_ksp_rtol {inp.get('momentum_ksp_rtol')}"
cols = next(csv.reader(open(os.path.join(o, "timeseries.csv"))))
need = ["fluid_kinetic_energy", "pressure_iterations", "eps_min", "clamped_cells", "max_grain_reynolds", "continuity_residual", "solid_volume_error"]
missing = [c for c in need if c not in cols]
assert not missing, f"time series lacks {missing}"
root = ET.parse(os.path.join(o, "run.xdmf")).getroot()
series = root.find("Domain/Grid")
assert series.get("CollectionType") == "Temporal", "run.xdmf is not a temporal collection"
steps = series.findall("Grid")
assert len(steps) == 5, f"expected 5 snapshots (t = -0.02 .. 0.02 every 0.01 s), got {len(steps)}"
for s in steps:
    t = float(s.find("Time").get("Value"))
    grids = s.findall("Grid")
    names = sorted(g.get("Name").split("_")[0] for g in grids)
    assert names == ["fluid", "particles"], f"step at t = {t}: grids {names}"
    for g in grids:
        tg = float(g.find("Time").get("Value"))
        assert abs(tg - t) < 1e-12, f"grid {g.get('Name')} at {tg}, step at {t}"
        for item in g.iter("DataItem"):
            if item.get("Format") == "HDF":
                f = item.text.strip().split(":")[0]
                assert os.path.isfile(os.path.join(o, f)), f"{f} named in run.xdmf is missing"
print(f"1 passed, 0 failed: {len(steps)} steps of grains and fluid in run.xdmf")
PY
