"""The sweep driver (tools/sweep.py) on the tiny sweep (tests/tools/tiny.sweep: 3 points of a
300-grain dry drum, 1 revolution at most, in chunks of 0.5), and its parts on synthetic input.

  - run, 2 points at once: the table has every point with finite M and the parameters of its set-up,
    and a section of each point for the gallery;
  - killed mid-sweep and run again: the finished point is not redone (same record, same time
    series), the interrupted one continues from its checkpoint (-restart), the table is complete;
  - the SLURM script is an array over every point and names each; the committed sweeps parse;
  - the steady-state test on synthetic M(t): converged, still falling, noisy about a level;
  - bad sweep files are refused naming the file, the line and the problem, before any run:
    unknown key, axis without values, a missing base case, an option tumbler does not know, a point
    tumbler refuses, an option the driver owns;
  - the figures and the report from a fixture table (tests/tools/fixture_table.csv: 8 points at 5 rpm and 8 at 30
    rpm with M = (1 - c) exp(b (D - 1)) + c, b = -0.30, c = 0.20 and b = -0.50, c = 0.15, plus
    Gaussian noise of sd 0.005), the fit recovering b and c within 3 of its standard errors, when
    a python with matplotlib is there.
The fit itself is tumbler-analyze's, tested in tests/analysis/test_fit.cpp.
Args: tumbler-executable source-dir
"""
import json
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
from sweeplib import steady  # noqa: E402

driver = os.path.join(src, "tools", "sweep.py")
sweep = os.path.join(src, "tests", "tools", "tiny.sweep")
fails = 0


def check(cond, what):
    global fails
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    fails += 0 if cond else 1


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

    # ---- the committed sweeps parse (their dry set-up is `tools/sweep.py check`)
    import glob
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
        pngs = ["fig2a.png", "fig3a.png", "fig3b.png", "fig4a.png", "fig4b.png"]
        check(r.returncode == 0 and all(os.path.getsize(os.path.join(fx, f)) > 5000 for f in pngs), f"the five figures from the fixture table ({r.stdout.strip()[-200:]})")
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
        r = subprocess.run([py, driver, "report", rep, "--exe", exe], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        text = open(os.path.join(rep, "REPORT.md")).read() if os.path.isfile(os.path.join(rep, "REPORT.md")) else ""
        check(r.returncode == 0 and all(h in text for h in ("## 1.", "## 2.", "## 3.", "## 4.", "## 5.")) and "b = -0.295" in text,
              "the report from the fixture tables has the five claims and the fitted b")
    else:
        print("skip figures: no python with matplotlib")
finally:
    shutil.rmtree(tmp, ignore_errors=True)
print(f"{fails} failed")
sys.exit(1 if fails else 0)
