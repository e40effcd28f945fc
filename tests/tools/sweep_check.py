"""The sweep driver (tools/sweep.py) on the tiny sweep (tests/tools/tiny.sweep: 3 points of a
300-grain dry drum, 1 revolution at most, in chunks of 0.5), and its parts on synthetic input.

  - run, 2 points at once: the table has every point with finite M and the parameters of its set-up,
    and a section of each point for the gallery;
  - killed mid-sweep and run again: the finished point is not redone (same record, same time
    series), the interrupted one continues from its checkpoint (-restart), the table is complete;
  - a point that has run is not continued once its set-up changed (the friction edited in): run and
    point refuse, naming the option's old and new value, and rerun nothing;
  - the SLURM script is an array over every point and names each; the committed sweeps parse;
  - the steady-state test on synthetic M(t): converged, still falling, noisy about a level;
  - the local Stokes number (tools/sweeplib/stokes.py) on synthetic velocity fields: a simple shear
    u = -gammadot0 (y - y_b) seen in the drum frame gives back gammadot0, the band above y_b as the
    flowing layer (its cells, its thickness) and St = rho_s gammadot0 d^2 / mu_f with the
    count-weighted rho_s and d, to 1e-9 relative, also through the files tumbler-analyze writes; a
    solid-body rotation (lab or drum frame) has no strain and no flowing layer; the shear rate is
    weighted by the cells' samples; dry is nan;
  - the collected table has St, gammadot and the flowing layer of every point (dry: St nan, a finite
    shear rate), tumbler-analyze ran for the point's drum, and a second collect reuses its output
    and removes a section file that names no point of the sweep;
  - bad sweep files are refused naming the file, the line and the problem, before any run:
    unknown key, axis without values, a missing base case, an option tumbler does not know, a point
    tumbler refuses, an option the driver owns;
  - the figures and the report from a fixture table (tests/tools/fixture_table.csv: 8 points at 5 rpm and 8 at 30
    rpm with M = (1 - c) exp(b (D - 1)) + c, b = -0.30, c = 0.20 and b = -0.50, c = 0.15, plus
    Gaussian noise of sd 0.005; St from a shear rate of 5 omega), the fit recovering b and c within 3
    of its standard errors, fig5_stokes.png drawn from it and not from the dry tiny table, and the
    report's reproducibility table against a replicate of one fixture (M 0.01 apart, one N other),
    the report's section of a viscosity fixture (tests/tools/fixture_viscosity.csv: two pairs at five
    viscosities, St and M chosen so that Spearman's rho(M, St) is -1 and -0.9) stating its St range
    and those correlations, when a python with matplotlib is there.
The fit itself is tumbler-analyze's, tested in tests/analysis/test_fit.cpp.
Args: tumbler-executable source-dir
"""
import glob
import json
import math
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

exe, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
sys.path.insert(0, os.path.join(src, "tools"))
sys.path.insert(0, os.path.join(src, "tests", "support"))
from sweeplib import steady, stokes  # noqa: E402
from checks import check, failures, status  # noqa: E402

driver = os.path.join(src, "tools", "sweep.py")
sweep = os.path.join(src, "tests", "tools", "tiny.sweep")


def sweep_cmd(*args, study):
    return [sys.executable, driver, *args, "--study-dir", study, "--exe", exe]


def table(study):
    import csv
    path = os.path.join(study, "tiny", "tiny.csv")
    return list(csv.DictReader(open(path))) if os.path.isfile(path) else []


tmp = tempfile.mkdtemp(prefix="sweep-test-")
try:
    # ---- a whole run, 2 at once
    sa = os.path.join(tmp, "a")
    r = subprocess.run(sweep_cmd("run", sweep, "--jobs", "2", study=sa), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(r.stdout)
    rows = table(sa)
    check(r.returncode == 0 and len(rows) == 3, f"run --jobs 2: exit {r.returncode}, {len(rows)} of 3 points in the table")
    check(all(0.0 <= float(x["M_visible"]) <= 1.2 and 0.0 <= float(x["M_3d"]) <= 1.2 for x in rows), "every point has a finite M_visible and M_3d")
    check(sorted(float(x["rho_h"]) for x in rows) == [1382.0, 2500.0, 7803.0] and all(x["status"] in ("steady", "max_revolutions") for x in rows),
          "the table carries each point's densities and why it stopped")
    check(all(float(x["revolutions"]) <= 1.0 + 1e-9 and float(x["wall_seconds"]) > 0 for x in rows), "no point ran past max_revolutions; wall times recorded")
    secs = sorted(os.listdir(os.path.join(sa, "tiny", "sections"))) if os.path.isdir(os.path.join(sa, "tiny", "sections")) else []
    check(len(secs) == 3, f"a front-layer section of each point's last snapshot for the gallery ({len(secs)} of 3)")
    series = sorted(glob.glob(os.path.join(sa, "tiny", "runs", "*_timeseries.csv")))
    cores = sorted(glob.glob(os.path.join(sa, "tiny", "vortices", "*.json")))
    check(len(series) == 3 and len(cores) == 3 and all("cores" in json.load(open(c)) for c in cores),
          f"each finished point's time series in runs/ and its named cores in vortices/ ({len(series)} and {len(cores)} of 3)")
    omega = 60 * 2 * math.pi / 60  # the tiny drum's 60 rpm
    gd = [float(x.get("gammadot") or "nan") for x in rows]
    check(len(rows) == 3 and all(x.get("St") == "nan" for x in rows) and all(omega < g < 100 * omega for g in gd) and all(int(x["layer_cells"]) > 0 for x in rows),
          f"the dry points have St nan and a flowing layer shearing at {', '.join(f'{g / omega:.3g}' for g in gd)} omega")
    reps = sorted(glob.glob(os.path.join(sa, "tiny", "*", "vortices.json")))
    drums = [json.load(open(f))["inputs"]["drum"] for f in reps]
    check(len(reps) == 3 and all(abs(d["radius"] - 0.015) < 1e-12 and abs(d["length"] - 0.008) < 1e-12 and d["rpm"] == 60 for d in drums)
          and all(os.path.isfile(os.path.join(os.path.dirname(f), "window", "velocity_all.csv")) for f in reps),
          "tumbler-analyze ran on each point's own drum (R 15 mm, W 8 mm, 60 rpm) and left its velocity field in window/")
    stamps = [os.path.getmtime(f) for f in reps]
    stale = os.path.join(sa, "tiny", "sections", "007_a_point_no_longer_in_the_sweep.csv")
    open(stale, "w").write("x,y,species,radius\n")
    r = subprocess.run(sweep_cmd("collect", sweep, study=sa), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    check(not os.path.exists(stale) and len(os.listdir(os.path.join(sa, "tiny", "sections"))) == 3,
          "collect removes a section that names no point of the sweep and keeps the three")
    again = table(sa)
    check(r.returncode == 0 and [os.path.getmtime(f) for f in reps] == stamps and [x["gammadot"] for x in again] == [x["gammadot"] for x in rows],
          "a second collect reuses tumbler-analyze's output (same files, same shear rates)")

    # ---- the base case edited after the points ran: refused before any run, nothing redone
    edited = os.path.join(tmp, "edited.sweep")
    with open(edited, "w") as f:
        f.write(open(sweep).read().replace("base      tiny_base.opts", "base      " + os.path.join(src, "tests", "tools", "tiny_base.opts"))
                .replace("set       -seed 7", "set       -seed 7 -contact_friction 0.45"))
    series = sorted(glob.glob(os.path.join(sa, "tiny", "*", "run", "timeseries.csv")))
    stamps = [os.path.getmtime(f) for f in series]
    for how in (("run", edited), ("point", edited, "1")):
        r = subprocess.run(sweep_cmd(*how, study=sa), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        check(r.returncode != 0 and "-contact_friction was 0.3, now 0.45" in r.stdout and "changed since it started" in r.stdout
              and "edited.sweep" in r.stdout and [os.path.getmtime(f) for f in series] == stamps,
              f"{how[0]} with the friction changed after the points ran is refused, naming the option, and reruns nothing ({r.stdout.strip()[-300:]})")

    # ---- killed mid-sweep, then resumed
    sb = os.path.join(tmp, "b")
    p = subprocess.Popen(sweep_cmd("run", sweep, "--jobs", "1", study=sb), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    d0, d1 = os.path.join(sb, "tiny", "000_species_density=7803,1382"), os.path.join(sb, "tiny", "001_species_density=2500,1382")
    t0, killed = time.time(), False
    while time.time() - t0 < 300 and p.poll() is None:
        rec0 = json.load(open(os.path.join(d0, "point.json"))) if os.path.isfile(os.path.join(d0, "point.json")) else {}
        if rec0.get("status") in ("steady", "max_revolutions") and os.path.isfile(os.path.join(d1, "run", "checkpoint.h5")):
            os.killpg(p.pid, signal.SIGKILL)
            killed = True
            break
        time.sleep(0.05)
    p.wait()
    check(killed, "the driver was killed after point 0 finished and point 1 had a checkpoint")
    rec0 = json.load(open(os.path.join(d0, "point.json")))
    ts0 = os.path.getmtime(os.path.join(d0, "run", "timeseries.csv"))
    r = subprocess.run(sweep_cmd("run", sweep, "--jobs", "1", study=sb), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(r.stdout)
    rows = table(sb)
    check(r.returncode == 0 and len(rows) == 3, f"resumed run: exit {r.returncode}, {len(rows)} of 3 points")
    check(json.load(open(os.path.join(d0, "point.json"))) == rec0 and os.path.getmtime(os.path.join(d0, "run", "timeseries.csv")) == ts0,
          "the finished point was not redone")
    log1 = open(os.path.join(d1, "log.txt")).read().splitlines()
    cmds = [ln for ln in log1 if ln.startswith("# ")]
    check(len(cmds) >= 2 and "-restart" in cmds[-1], f"the interrupted point continued from its checkpoint ({len(cmds)} commands, the last with -restart)")
    m_a = {x["label"]: float(x["M_visible"]) for x in table(sa)}
    m_b = {x["label"]: float(x["M_visible"]) for x in rows}
    check(m_a == m_b, "the resumed sweep's table equals the uninterrupted one's (restarts are bit for bit)")

    # ---- SLURM
    script = os.path.join(tmp, "job.sh")
    r = subprocess.run(sweep_cmd("slurm", sweep, "--ranks", "2", "-o", script, study=sa), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    text = open(script).read() if os.path.isfile(script) else ""
    labels = ["species_density=7803,1382", "species_density=2500,1382", "species_density=1382,1382"]
    check(r.returncode == 0 and "#SBATCH --array=0-2" in text and "#SBATCH --ntasks=2" in text and all(f"  {i}  {lab}" in text for i, lab in enumerate(labels)),
          "the SLURM script is an array of 3 tasks of 2 ranks naming every point")
    check("point " in text and "$SLURM_ARRAY_TASK_ID" in text, "each array task runs its point through the driver")

    # ---- steady state on synthetic series
    rev = [i * 0.05 for i in range(201)]  # 10 revolutions
    conv = [0.3 + 0.6 * pow(2.718281828, -r / 0.8) for r in rev]
    fall = [0.9 - 0.05 * r for r in rev]
    rnd = random.Random(3)
    noisy = [0.5 + rnd.gauss(0, 0.03) for _ in rev]
    a = steady.assess(rev, conv, 2.0, 0.02, 3.0)
    check(a["steady"] and abs(a["mean"] - 0.3) < 0.01, f"converging series: steady, mean {a['mean']:.4f} (0.3), drift {a['drift']:.4f}")
    a = steady.assess(rev, fall, 2.0, 0.02, 3.0)
    check(not a["steady"] and abs(a["drift"] - 0.1) < 1e-9, f"falling series: not steady, drift {a['drift']:.4f} (0.1)")
    a = steady.assess(rev, noisy, 2.0, 0.02, 3.0)
    check(a["steady"] and abs(a["std"] - 0.03) < 0.01, f"noisy level (sd 0.03 > tolerance 0.02): steady, std {a['std']:.4f}, drift {a['drift']:.4f}")
    a = steady.assess(rev[:40], conv[:40], 2.0, 0.02, 3.0)
    check(not a["steady"], "before min_revolutions: not steady")

    # ---- the local Stokes number on synthetic fields
    h, g0, w, centre = 0.002, 7.5, 0.9, (0.003, 0.002)
    rnd = random.Random(5)

    def shear_cells(g, cols, samples=None):
        """Rows of 2 mm cells below y = 0; lab velocity u = -g (y - y_b) with y_b = -6 h (6 rows above it), given in the drum frame."""
        cells = []
        for i in cols:
            for j in range(12):
                x, y = (i + 0.5) * h, -(j + 0.5) * h
                u_lab = -g * (y + 6 * h)
                cells.append({"x": x, "y": y, "u": u_lab + w * (y - centre[1]), "v": -w * (x - centre[0]), "samples": samples or rnd.randint(5, 50)})
        return cells

    cells = shear_cells(g0, range(-10, 10))
    res = stokes.layer_shear(cells, h, w, centre, "drum")
    check(abs(res["gammadot"] / g0 - 1) < 1e-9 and res["cells"] == 120 and abs(res["thickness"] / (6 * h) - 1) < 1e-9,
          f"simple shear in the drum frame: gammadot {res['gammadot']:.12g} ({g0}), {res['cells']} layer cells (120), "
          f"thickness {res['thickness']:.12g} m ({6 * h:g})")
    setup = {"inputs": {"species_density": [7803, 1382], "species_count": [300, 100], "species_diameter": [0.002, 0.003]}}
    rho_s, d = (300 * 7803 + 100 * 1382) / 400, (300 * 0.002 + 100 * 0.003) / 400
    want = rho_s * g0 * d * d / 0.005
    fd = os.path.join(tmp, "field")
    os.makedirs(fd)
    with open(os.path.join(fd, "velocity_all.csv"), "w") as f:
        f.write("x,y,u,v,samples,gamma1,gamma2\n" + "".join(f"{c['x']!r},{c['y']!r},{c['u']!r},{c['v']!r},{c['samples']},0,0\n" for c in cells))
    drum = {"radius": 0.03, "length": 0.01, "rpm": w * 60 / (2 * math.pi), "center": list(centre)}
    json.dump({"inputs": {"drum": drum, "vortex_grid": h, "vortex_frame": "drum"}}, open(os.path.join(fd, "analysis.json"), "w"))
    res = stokes.from_analysis(fd, setup, 0.005)
    check(abs(res["St"] / want - 1) < 1e-9 and abs(res["gammadot"] / g0 - 1) < 1e-9,
          f"St = rho_s gammadot d^2 / mu_f from tumbler-analyze's files: {res['St']:.12g} ({want:.12g}; rho_s {rho_s}, d {d:g} weighted by counts)")
    check(math.isnan(stokes.from_analysis(fd, setup, 0.0)["St"]) and math.isnan(stokes.stokes_number(g0, rho_s, d, 0.0)), "dry (mu_f = 0): St is nan")
    body = [{"x": (i + 0.5) * h, "y": -(j + 0.5) * h, "u": 0.0, "v": 0.0, "samples": 20} for i in range(-10, 10) for j in range(12)]
    res_d = stokes.layer_shear(body, h, w, centre, "drum")
    lab = [dict(c, u=-w * (c["y"] - centre[1]), v=w * (c["x"] - centre[0])) for c in body]
    res_l = stokes.layer_shear(lab, h, w, centre, "lab")
    check(res_d["cells"] == 0 and math.isnan(res_d["gammadot"]) and res_l["cells"] == 0 and max(stokes.strain_rates(lab, h)) < 1e-9,
          f"solid-body rotation (drum and lab frame): no flowing layer, strain rate {max(stokes.strain_rates(lab, h)):.2g} 1/s")
    two = shear_cells(2.0, range(-10, -2), samples=10) + shear_cells(8.0, range(0, 8), samples=40)  # an empty column between: no mixed blocks
    want2 = (48 * 10 * 2.0 + 48 * 40 * 8.0) / (48 * 10 + 48 * 40)
    res = stokes.layer_shear(two, h, w, centre, "drum")
    check(res["cells"] == 96 and abs(res["gammadot"] / want2 - 1) < 1e-9, f"the shear rate is weighted by samples: {res['gammadot']:.12g} ({want2:.12g})")

    # ---- the committed sweeps parse (their dry set-up is `tools/sweep.py check`)
    from sweeplib.sweepfile import SweepError, parse
    for path in sorted(glob.glob(os.path.join(src, "cases", "sweeps", "*.sweep"))):
        try:
            n = len(parse(path).expand())
            check(n > 0, f"{os.path.relpath(path, src)}: {n} points")
        except SweepError as e:
            check(False, str(e))

    # ---- bad sweep files
    base = os.path.join(src, "tests", "tools", "tiny_base.opts")

    def bad(body, want, what):
        path = os.path.join(tmp, "bad.sweep")
        open(path, "w").write(body)
        r = subprocess.run(sweep_cmd("check", path, study=os.path.join(tmp, "bad")), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        check(r.returncode == 2 and want in r.stdout and "Traceback" not in r.stdout, f"{what}: '{r.stdout.strip()}'")

    head = f"name bad\nbase {base}\n"
    bad(head + "axis -drum_rpm\n", "bad.sweep:3: axis -drum_rpm has no values", "axis without values")
    bad(head + "colour blue\n", "bad.sweep:3: unknown key 'colour'", "unknown key")
    bad("name bad\nbase nowhere.opts\n", "bad.sweep:2: base case 'nowhere.opts' not found", "missing base case")
    bad(head + "set -t_end 5\n", "bad.sweep:3: -t_end is set by the sweep driver", "an option the driver owns")
    bad(head + "max_revolutions 1\nsteady_window 0.5\nmin_revolutions 0.5\npoint typo -drum_rmp 5\n", "bad.sweep:6: point 0 (typo): tumbler does not know the option -drum_rmp",
        "an option tumbler does not know")
    bad(head + "max_revolutions 1\nsteady_window 0.5\nmin_revolutions 0.5\naxis -drum_radius 0.015 -0.01\n", "bad.sweep:6: point 1 (drum_radius=-0.01) is refused by tumbler: -drum_radius",
        "a point tumbler refuses")
    bad(head + "steady_tolerance -1\n", "bad.sweep:3: steady_tolerance = -1 is out of range", "a negative tolerance")

    # ---- figures from the fixture table
    py = sys.executable
    if subprocess.run([py, "-c", "import matplotlib"], capture_output=True).returncode != 0 and os.path.exists("/usr/bin/python3"):
        py = "/usr/bin/python3"  # a python without matplotlib first on PATH
    if subprocess.run([py, "-c", "import matplotlib"], capture_output=True).returncode == 0:
        fx = os.path.join(tmp, "fig")
        os.makedirs(fx)
        shutil.copy(os.path.join(src, "tests", "tools", "fixture_table.csv"), fx)
        r = subprocess.run([py, driver, "plot", os.path.join(fx, "fixture_table.csv"), "--exe", exe], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        pngs = ["fig2a.png", "fig3a.png", "fig3b.png", "fig4a.png", "fig4b.png", "fig5_stokes.png"]
        check(r.returncode == 0 and all(os.path.isfile(os.path.join(fx, f)) and os.path.getsize(os.path.join(fx, f)) > 5000 for f in pngs),
              f"the six figures from the fixture table ({r.stdout.strip()[-200:]})")
        dry = os.path.join(tmp, "dry")
        os.makedirs(dry)
        shutil.copy(os.path.join(sa, "tiny", "tiny.csv"), dry)
        r = subprocess.run([py, driver, "plot", os.path.join(dry, "tiny.csv"), "--exe", exe], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        check(r.returncode == 0 and os.path.isfile(os.path.join(dry, "fig4a.png")) and not os.path.exists(os.path.join(dry, "fig5_stokes.png")),
              f"no St figure from the dry tiny table ({r.stdout.strip()[-200:]})")
        fit = json.load(open(os.path.join(fx, "fit.json"))) if os.path.isfile(os.path.join(fx, "fit.json")) else {}
        groups = fit.get("fit", {}).get("groups", [])
        check(len(groups) == 2 and all(g["fit"]["valid"] for g in groups), f"the fixture's two rotation rates are fitted ({len(groups)} groups)")
        for g, (b, c) in zip(sorted(groups, key=lambda g: g["Re_g"]), ((-0.30, 0.20), (-0.50, 0.15))):
            f = g["fit"]
            check(abs(f["b"] - b) < 3 * f["se_b"] and abs(f["c"] - c) < 3 * f["se_c"],
                  f"Re_g {g['Re_g']:g}: b = {f['b']:.4f} +- {f['se_b']:.4f} ({b}), c = {f['c']:.4f} +- {f['se_c']:.4f} ({c})")
        rep = os.path.join(tmp, "rep")
        os.makedirs(rep)
        for t in ("fixture_density", "fixture_omega"):
            shutil.copy(os.path.join(src, "tests", "tools", "fixture_table.csv"), os.path.join(rep, t + ".csv"))
        shutil.copy(os.path.join(src, "tests", "tools", "fixture_viscosity.csv"), rep)
        # a replicate of fixture_omega: every M 0.01 lower, one point's N other
        os.makedirs(os.path.join(rep, "replicates"))
        with open(os.path.join(src, "tests", "tools", "fixture_table.csv")) as f:
            lines = f.read().splitlines()
        head = lines[0].split(",")
        im, i_n = head.index("M_visible"), head.index("N")
        with open(os.path.join(rep, "replicates", "fixture_omega_again.csv"), "w") as f:
            f.write(lines[0] + "\n")
            for k, ln in enumerate(lines[1:]):
                c = ln.split(",")
                c[im] = repr(float(c[im]) - 0.01)
                if k == 3:
                    c[i_n] = str(int(float(c[i_n])) + 1)
                f.write(",".join(c) + "\n")
        # two packings of the paper's pairs: steel-glass 0.27 and 0.28 (segregated by 0.015, beyond their 0.01),
        # POM-glass 0.33 and 0.36 (mixed by 0.025, within their 0.03)
        for t, (mg, ms) in (("pairs_a", (0.33, 0.27)), ("pairs_b", (0.36, 0.28))):
            with open(os.path.join(rep, t + ".csv"), "w") as f:
                f.write("index,label,status,rho_h,rho_l,rho_f,mu_f,rpm,D,Re_g,M_visible,M_visible_std,M_3d,N,grains\n")
                f.write(f"0,water_pom_glass,steady,2363,1382,1000,0.001,5,3.568,78.54,{mg},0.01,0.3,0,28548\n")
                f.write(f"1,water_steel_glass,steady,7803,2363,1000,0.001,5,4.991,78.54,{ms},0.01,0.25,0,28548\n")
        # without the paper's claims beside the tables the report refuses, naming the file
        r = subprocess.run([py, driver, "report", rep, "--exe", exe], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        check(r.returncode != 0 and "paper_claims.json is missing" in r.stdout and not os.path.isfile(os.path.join(rep, "REPORT.md")),
              f"the report refuses a folder without paper_claims.json ({r.stdout.strip()[-200:]})")
        shutil.copy(os.path.join(src, "studies", "paper_claims.json"), rep)
        r = subprocess.run([py, driver, "report", rep, "--exe", exe], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        text = open(os.path.join(rep, "REPORT.md")).read() if os.path.isfile(os.path.join(rep, "REPORT.md")) else ""
        check(r.returncode == 0 and all(h in text for h in ("## 1.", "## 2.", "## 3.", "## 4.", "## 5.")) and "b = -0.295" in text,
              "the report from the fixture tables has the five claims and the fitted b")
        check("| fixture_omega | fixture_omega_again | 16 | +0.010 | 0.010 | 0.010 | 0.007 |" in text and "| 15 of 16 |" in text
              and "| fixture_density | fixture_omega_again" not in text,
              "the reproducibility table compares fixture_omega with its replicate (M 0.01 apart, one N other) and no other table")
        check("| 5 | 78.5 | 8 | -0.295 +- 0.0" in text and "| 30 | 471.2 | 8 | -0.501 +- 0.0" in text,
              "the report's section 4 lists b and c per rotation rate with their standard errors")
        check("- water_steel_glass (D = 4.99, 28548 grains, 5 rpm) from 2 packings (pairs_a, pairs_b): M = 0.270, 0.280; mean 0.275, "
              "segregated (the paper: segregated, agrees); 0.015 inside its band against 0.010 between the packings: the verdict holds" in text
              and "- water_pom_glass (D = 3.57, 28548 grains, 5 rpm) from 2 packings (pairs_a, pairs_b): M = 0.330, 0.360; mean 0.345, mixed "
              "(the paper: mixed, agrees); 0.025 inside its band against 0.030 between the packings: the spread is as large as the margin" in text,
              "the report reads a pair from two packings against its margin: firm for steel-glass, not for POM-glass")
        sec = text.split("## Beyond the paper: fixture_viscosity")[-1] if "## Beyond the paper: fixture_viscosity" in text else ""
        want = ["| point | D | M_visible | N | St | gammadot [1/s] |", "| water_pom_steel_fluid_viscosity=0.001 | 17.81 | 0.200 | 2 | 110 | 6 |",
                "| water_pom_glass_fluid_viscosity=0.1 | 3.57 | 0.800 | 0 | n/a | n/a |",
                "runs from 0.449 to 110 over 10 of 11 points",
                "at D = 17.8, St 1.84 to 110 and M 0.200 to 0.300 over 5 points (Spearman rho(M, St) = -1.00, M falls as St grows)",
                "at D = 3.57, St 0.449 to 22.5 and M 0.580 to 0.700 over 5 points (Spearman rho(M, St) = -0.90, M falls as St grows)"]
        miss = [x for x in want if x not in sec]
        check(not miss, "the viscosity section has St and gammadot columns, the St range and rho(M, St) per D" + (f"; missing {miss}" if miss else ""))
    else:
        print("skip figures: no python with matplotlib")
finally:
    shutil.rmtree(tmp, ignore_errors=True)
print(f"{len(failures)} failed")
sys.exit(status())
