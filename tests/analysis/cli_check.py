#!/usr/bin/env python3
"""End-to-end check of the tumbler-analyze executable (ctest: analysis_cli).

usage: cli_check.py TOOL SOURCE_DIR MPIEXEC [MPIEXEC_FLAGS...]
Writes synthetic inputs into a temporary folder, runs the tool (1 and 2 ranks), parses the
JSON and checks numbers; then runs tools/analysis_plots.py on the plot data.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

TOOL, SRC, MPIEXEC, FLAGS = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
sys.path.insert(0, os.path.join(SRC, "tests", "support"))
from checks import check, failures, status  # noqa: E402


def run(args, ranks=1, expect_ok=True):
    cmd = ([MPIEXEC] + FLAGS + ["-n", str(ranks), TOOL] if ranks > 1 else [TOOL]) + args
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if expect_ok and p.returncode != 0:
        print(p.stdout[-2000:], p.stderr[-4000:])
    return p


def bed(path, seed):
    """Segregated drum bed (R 30 mm, W 10 mm, d ~1 mm): species 0 left turning ccw, species 1 right turning cw."""
    rng = np.random.default_rng(seed)
    d, R, W = 1e-3, 0.03, 0.01
    g = (np.arange(int(2 * R / d)) + 0.5) * d - R
    X, Y, Z = np.meshgrid(g, g, (np.arange(int(W / d)) + 0.5) * d, indexing="ij")
    x, y, z = (a.ravel() + rng.uniform(-0.05 * d, 0.05 * d, a.size) for a in (X, Y, Z))
    z = np.clip(z, 0.0, W)
    keep = (np.hypot(x, y) <= R - 0.5 * d) & (y < 0.004)
    x, y, z = x[keep], y[keep], z[keep]
    s = (x >= 0).astype(int)
    x0 = np.where(s == 0, -0.012, 0.012)
    om = np.where(s == 0, 2.0, -3.0)
    dx, dy = x - x0, y + 0.012
    r = np.hypot(dx, dy)
    f = np.where(r < 0.005, om, om * 0.005 ** 2 / np.maximum(r, 1e-9) ** 2)
    with open(path, "w") as fh:
        fh.write("id,species,radius,x,y,z,vx,vy,vz\n")
        for k in range(x.size):
            fh.write("%d,%d,%.6e,%.9e,%.9e,%.9e,%.9e,%.9e,0\n" % (k + 1, s[k], 0.49e-3, x[k], y[k], z[k], -f[k] * dy[k], f[k] * dx[k]))
    return x.size


with tempfile.TemporaryDirectory() as tmp:
    drum = ["-drum_radius", "0.03", "-drum_length", "0.01", "-drum_rpm", "10"]
    a, b = os.path.join(tmp, "a.csv"), os.path.join(tmp, "b.csv")
    n = bed(a, 1)
    bed(b, 2)
    out1, out2 = os.path.join(tmp, "one.json"), os.path.join(tmp, "two.json")
    png = os.path.join(tmp, "png")
    p = run(drum + ["-o", out1, "-analyze_png_dir", png, a, b, "-options_left"])
    check(p.returncode == 0, "tool runs on two CSV snapshots")
    check("WARNING! There are options you set that were not used" not in (p.stdout + p.stderr), "no unused options")
    r = json.load(open(out1))
    for k in ("lacey_3d", "lacey_visible", "z_hh", "z_ll", "z_hl", "n_vortices", "vortices", "inputs", "series"):
        check(k in r, "JSON has " + k)
    check(len(r["series"]) == 2 and r["series"][0]["grains"] == n, "series of 2 snapshots with %d grains" % n)
    check(abs(r["lacey_3d"]) < 0.1, "segregated bed: lacey_3d = %.4f near 0" % r["lacey_3d"])
    check(abs(r["z_hh"] + r["z_ll"] + r["z_hl"] - 1) < 1e-12, "contact ratios sum to 1")
    check(r["n_vortices"] == 2, "two vortices (found %d)" % r["n_vortices"])
    sp = {v["species"]: v for v in r["vortices"]}
    check(sp.get(0, {}).get("sense") == 1 and sp.get(1, {}).get("sense") == -1, "species 0 ccw, species 1 cw")
    if 0 in sp:
        check(abs(sp[0]["x"] + 0.012) < 1.5e-3 and abs(sp[0]["y"] + 0.012) < 1.5e-3, "species 0 core at (-12, -12) mm: (%.4f, %.4f)" % (sp[0]["x"], sp[0]["y"]))
        check(abs(math.sqrt(sp[0]["area"] / math.pi) - 0.005) < 1e-3, "species 0 core radius %.5f m vs 0.005" % math.sqrt(sp[0]["area"] / math.pi))
    for f in ("analysis.json", "section.csv", "velocity_species0.csv", "velocity_all.csv"):
        check(os.path.exists(os.path.join(png, f)), "plot data " + f)

    p2 = run(drum + ["-o", out2, a, b], ranks=2)
    check(p2.returncode == 0, "tool runs on 2 ranks")
    if p2.returncode == 0:
        r2 = json.load(open(out2))
        check(r2["inputs"]["ranks"] == 2, "report says 2 ranks")
        r2["inputs"]["ranks"] = r["inputs"]["ranks"]
        r.pop("fit", None)
        check(json.dumps(r, sort_keys=True) == json.dumps(r2, sort_keys=True), "1 and 2 ranks: identical reports")

    dump = os.path.join(SRC, "tests", "analysis", "data", "two_frames.dump")
    p = run(["-drum_radius", "0.01", "-drum_length", "0.005", "-analyze_type_map", "1,0", dump])
    check(p.returncode == 0, "LAMMPS dump with a type map, JSON on stdout")
    if p.returncode == 0:
        r = json.loads(p.stdout)
        c = r["series"][0]["contacts"]
        check(len(r["series"]) == 2 and c == {"hh": 0, "ll": 1, "hl": 2}, "dump frame 0 contacts with type map: %s" % c)

    bad = os.path.join(tmp, "bad.csv")
    with open(bad, "w") as fh:
        fh.write("id,species,radius,x,y,z,vx,vy,vz\n1,0,5e-4,0,0,0.005,0,0,0\n2,1,5e-4,0.5,0,0.005,0,0,0\n")
    p = run(drum + [bad], expect_ok=False)
    check(p.returncode != 0 and (bad + ":3: grain centre") in p.stderr + p.stdout, "grain outside the drum: error names file:line")
    p = run(drum + ["-vortex_frame", "spinning", a], expect_ok=False)
    check(p.returncode != 0 and "valid choices: lab, drum" in p.stderr + p.stdout, "bad -vortex_frame lists the choices")

    field = os.path.join(tmp, "field.csv")
    with open(field, "w") as fh:
        fh.write("x,y,u,v\n")
        for j in range(61):
            for i in range(61):
                x, y = -0.015 + 0.5e-3 * i, -0.015 + 0.5e-3 * j
                r2 = x * x + y * y
                ff = 0.01 / (2 * math.pi * r2) * (1 - math.exp(-r2 / 16e-6)) if r2 > 0 else 0.0
                fh.write("%.10e,%.10e,%.10e,%.10e\n" % (x, y, -ff * y, ff * x))
    runs = os.path.join(tmp, "runs.csv")
    rng = np.random.default_rng(3)
    with open(runs, "w") as fh:
        fh.write("D,M,Re_g\n")
        for re in (150, 300, 600, 1200, 2400):
            b, c = -0.3 - 0.05 * math.log10(re), 0.05 + 0.05 * math.log10(re)
            for D in (1, 1.5, 2, 3, 4, 5, 7, 9, 12, 17):
                fh.write("%g,%.6f,%g\n" % (D, (1 - c) * math.exp(b * (D - 1)) + c + rng.normal(0, 0.005), re))
    png2 = os.path.join(tmp, "png2")
    p = run(["-velocity_field", field, "-analysis_grain_diameter", "0.002", "-analyze_fit", runs, "-analyze_png_dir", png2])
    check(p.returncode == 0, "velocity-field and fit modes")
    if p.returncode == 0:
        r = json.loads(p.stdout)
        check(r["n_vortices"] == 1, "a field without particles: its cores make N (%d)" % r["n_vortices"])
        g = [v for v in r["vortices"] if v["species"] == "given"]
        check(len(g) == 1 and abs(math.sqrt(g[0]["area"] / math.pi) - 1.1209064 * 4e-3) < 0.5e-3, "Lamb-Oseen core from CSV")
        fit = r["fit"]["groups"][0]["fit"]
        b0 = -0.3 - 0.05 * math.log10(150)
        check(abs(fit["b"] - b0) < 3 * fit["se_b"] + 1e-3, "fit b = %.4f +- %.4f (true %.4f)" % (fit["b"], fit["se_b"], b0))
        check(abs(r["fit"]["c_vs_log10_re"]["c1"] - 0.05) < 0.02, "c slope against log10 Re_g: %.4f" % r["fit"]["c_vs_log10_re"]["c1"])
        p = subprocess.run([sys.executable, os.path.join(SRC, "tools", "analysis_plots.py"), png], capture_output=True, text=True)
        q = subprocess.run([sys.executable, os.path.join(SRC, "tools", "analysis_plots.py"), png2], capture_output=True, text=True)
        print(p.stderr[-2000:], q.stderr[-2000:])
        check(p.returncode == 0 and os.path.getsize(os.path.join(png, "section.png")) > 1000 and os.path.exists(os.path.join(png, "velocity_species0.png")), "plots of the particle run")
        check(q.returncode == 0 and os.path.exists(os.path.join(png2, "fit.png")) and os.path.exists(os.path.join(png2, "velocity_given.png")), "plots of the field and fit run")

print("%d failure(s)" % len(failures))
sys.exit(status())
