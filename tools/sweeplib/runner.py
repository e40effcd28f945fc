"""Running the points of a sweep: dry set-up checks, chunked resumable runs, progress, SLURM.

Each point lives in STUDY/<sweep name>/<index>_<label>/: run/ is tumbler's output folder,
point.json the driver's record (status, revolutions, steady-state assessment, wall time),
log.txt the solver's output. A point runs in chunks of chunk_revolutions, each continued from the
checkpoint the previous one ended with (tumbler writes one at the end of a run); after each chunk
the steady-state test (steady.py) decides whether it goes on. A point interrupted mid-chunk
continues from its last checkpoint (written four times per chunk); a finished one is skipped.
"""
import json
import math
import os
import shlex
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

from . import steady
from .sweepfile import SweepError


# A point's status once it runs no more: steady, or stopped at max_revolutions.
FINISHED = ("steady", "max_revolutions")

# Inputs of the set-up summary that change how fast the solves converge, not what they converge to
# (the pressure solve keeps its tolerance at any preconditioner lag): a point may continue across them.
SOLVER_ONLY = ("fluid_pressure_pc_lag",)


def read_timeseries(path):
    """Columns of a tumbler timeseries.csv as lists of floats ({} if missing or empty)."""
    if not os.path.isfile(path):
        return {}
    with open(path) as f:
        lines = [ln for ln in f.read().splitlines() if ln]
    if len(lines) < 2:
        return {}
    head = lines[0].split(",")
    cols = {h: [] for h in head}
    for ln in lines[1:]:
        parts = ln.split(",")
        if len(parts) != len(head):
            continue  # a torn last line
        for h, v in zip(head, parts):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(float("nan"))
    return cols


class Study:
    """One sweep's points on this machine (or in a SLURM array sharing the study folder)."""

    def __init__(self, sweep, study_dir, exe, ranks=1, launcher="mpiexec", analyze=None):
        self.sweep = sweep
        self.dir = os.path.join(os.path.abspath(study_dir), sweep.name)
        self.exe = os.path.abspath(exe)
        self.analyze = os.path.abspath(analyze) if analyze else os.path.join(os.path.dirname(self.exe), "tumbler-analyze")
        self.ranks = ranks
        self.launcher = launcher
        self.points = sweep.expand()

    # ---- paths and records
    def point_dir(self, p):
        return os.path.join(self.dir, f"{p.index:03d}_{p.label}")

    def record(self, p):
        path = os.path.join(self.point_dir(p), "point.json")
        if os.path.isfile(path):
            with open(path) as f:
                return json.load(f)
        return {"index": p.index, "label": p.label, "status": "new", "revolutions": 0.0, "wall_seconds": 0.0, "chunks": 0}

    def save_record(self, p, rec):
        d = self.point_dir(p)
        os.makedirs(d, exist_ok=True)
        tmp = os.path.join(d, "point.json.tmp")
        with open(tmp, "w") as f:
            json.dump(rec, f, indent=1)
        os.replace(tmp, os.path.join(d, "point.json"))

    def command(self, p, extra):
        run = [self.exe, "-options_file", self.sweep.base] + p.argv() + extra
        if self.ranks > 1:
            run = [self.launcher, "-n", str(self.ranks)] + run
        return run

    def launch_env(self):
        """The environment of a run. OpenMPI's mpiexec refuses to start as root unless told it may
        (containers and CI machines run as root); the ctest MPI tests pass --allow-run-as-root."""
        env = dict(os.environ)
        if self.ranks > 1 and hasattr(os, "geteuid") and os.geteuid() == 0:
            env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
            env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        return env

    # ---- dry set-up of every point
    def check_points(self, jobs=1):
        """Sets every point up without running it; raises SweepError for the first point the
        solver refuses or that carries an option the solver does not know."""
        tmp = tempfile.mkdtemp(prefix="sweep-check-")
        try:
            return self._check_points_in(tmp, jobs)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def _check_points_in(self, tmp, jobs):
        def one(p):
            out = os.path.join(tmp, str(p.index))
            cmd = [self.exe, "-options_file", self.sweep.base] + p.argv() + ["-settle_time", "0", "-t_end", "0", "-output_dir", out,
                                                                           "-output_snapshot_interval", "0", "-checkpoint_interval", "0", "-options_left"]
            r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            return p, r.returncode, r.stdout

        with ThreadPoolExecutor(max_workers=max(1, jobs)) as ex:
            results = list(ex.map(one, self.points))
        for p, rc, text in results:
            if rc != 0:  # refused: the solver's short input error, or PETSc's report of another
                msg = [ln.split("input error: ", 1)[1] for ln in text.splitlines() if ": input error: " in ln]
                if not msg:
                    for ln in text.splitlines():
                        if "Option Table" in ln or "See https" in ln:
                            break  # what follows is PETSc's report, not the problem
                        if "PETSC ERROR" in ln and "-----" not in ln:
                            msg.append(ln.replace("[0]PETSC ERROR: ", ""))
                where = p.lines[0] if p.lines else 0
                if msg and "that no part of this run reads" in msg[0]:  # options nobody read: name the line that set one
                    unread = [t for t in msg[0].split(": an option")[0].split(": options")[0].replace(",", " ").split() if t.startswith("-")]
                    lines = [p.line_of(o) for o in unread if p.line_of(o)]
                    raise SweepError(self.sweep.path, lines[0] if lines else where, f"point {p.index} ({p.label}): tumbler does not know the option"
                                     f"{'s' if len(unread) > 1 else ''} {', '.join(unread)}")
                raise SweepError(self.sweep.path, where, f"point {p.index} ({p.label}) is refused by tumbler: " + " | ".join(msg[:3]))
            left = [ln.split("name:")[1].split()[0] for ln in text.splitlines() if ln.startswith("Option left: name:")]
            for o in left:
                ln = p.line_of(o)
                raise SweepError(self.sweep.path, ln or (p.lines[0] if p.lines else 0), f"point {p.index} ({p.label}): tumbler does not know the option {o}")
        # a point that has run continues only with the set-up it started with: the base case or
        # the sweep file edited since would change the physics halfway through its time series
        for p, _, _ in results:
            self._check_unchanged(p, os.path.join(tmp, str(p.index), "summary.json"))
        # the set-up summary carries each point's parameters; keep it for the collection
        for p, _, _ in results:
            src = os.path.join(tmp, str(p.index), "summary.json")
            d = self.point_dir(p)
            os.makedirs(d, exist_ok=True)
            if os.path.isfile(src):
                os.replace(src, os.path.join(d, "setup.json"))
        return len(results)

    def _check_unchanged(self, p, new_summary):
        """Raises SweepError if point p has run (its record is past 'new') and the set-up just made
        differs from the one kept when it started, in any input both summaries have."""
        old_path = os.path.join(self.point_dir(p), "setup.json")
        rec = self.record(p)
        if rec["status"] == "new" or not os.path.isfile(old_path) or not os.path.isfile(new_summary):
            return
        with open(old_path) as f:
            old = json.load(f).get("inputs", {})
        with open(new_summary) as f:
            new = json.load(f).get("inputs", {})
        changed = [k for k in old if k in new and old[k] != new[k] and k not in SOLVER_ONLY]
        if changed:
            what = "; ".join(f"-{k} was {old[k]}, now {new[k]}" for k in changed[:4]) + ("; ..." if len(changed) > 4 else "")
            raise SweepError(self.sweep.path, p.lines[0] if p.lines else 0,
                             f"point {p.index} ({p.label}) has run {rec.get('revolutions', 0):.2f} revolutions with another set-up ({what}): "
                             f"the base case or the sweep changed since it started. Restore them to continue it, or remove "
                             f"{self.point_dir(p)} to run it afresh")

    def setup_summary(self, p):
        path = os.path.join(self.point_dir(p), "setup.json")
        if not os.path.isfile(path):
            raise SweepError(self.sweep.path, 0, f"point {p.index} ({p.label}) has not been set up: run 'check' or 'run' first")
        with open(path) as f:
            return json.load(f)

    # ---- one point, to its end
    def run_point(self, p, log=print):
        sw = self.sweep
        d = self.point_dir(p)
        rundir = os.path.join(d, "run")
        rec = self.record(p)
        if rec["status"] in FINISHED:
            return rec
        lock = os.path.join(d, "running")
        os.makedirs(d, exist_ok=True)
        if not self._take_lock(lock):
            log(f"point {p.index} ({p.label}): running elsewhere ({open(lock).read().strip()}); skipped")
            return rec
        try:
            inputs = self.setup_summary(p)["inputs"]
            rpm = abs(float(inputs["drum_rpm"]))
            if rpm == 0:
                raise SweepError(sw.path, p.line_of("-drum_rpm") or 0, f"point {p.index} ({p.label}): the drum does not turn (-drum_rpm 0): no revolutions to run")
            t_rev = 60.0 / rpm
            ck = sw.chunk_revolutions * t_rev / 4
            snap = t_rev / sw.snapshots_per_revolution if sw.snapshots_per_revolution > 0 else 0
            before = None  # revolutions done before the chunk this call ran last
            while True:
                ts = read_timeseries(os.path.join(rundir, "timeseries.csv"))
                rev = [r for r, t in zip(ts.get("revolutions", []), ts.get("t", [])) if t >= 0]
                mvis = [m for m, t in zip(ts.get("lacey_visible", []), ts.get("t", [])) if t >= 0]
                done = rev[-1] if rev else 0.0
                if rec["chunks"] > 0 and rev:
                    a = steady.assess(rev, mvis, sw.steady_window, sw.steady_tolerance, sw.min_revolutions)
                    rec["steady_test"] = a
                    rec["revolutions"] = done
                    if a["steady"] or done >= sw.max_revolutions - 1e-3 * sw.chunk_revolutions:
                        rec["status"] = "steady" if a["steady"] else "max_revolutions"
                        self.save_record(p, rec)
                        log(f"point {p.index} ({p.label}): {rec['status']} after {done:.2f} revolutions, M_visible {a['mean']:.3f} +- {a['std']:.3f}, drift {a['drift']:.4f}")
                        return rec
                if before is not None and done <= before + 1e-9:
                    # the chunk just run did not advance the run: repeating it would loop for ever
                    rec["status"] = "failed"
                    rec["error"] = f"the run did not advance past {done:.4f} revolutions: see {os.path.join(d, 'log.txt')}"
                    self.save_record(p, rec)
                    log(f"point {p.index} ({p.label}): FAILED ({rec['error']})")
                    return rec
                before = done
                # the last monitor row of a chunk may sit a little short of its end (a step's
                # round-off in the time): within 1e-3 of a chunk counts as done
                target = min(sw.max_revolutions, (math.floor(done / sw.chunk_revolutions + 1e-3) + 1) * sw.chunk_revolutions)
                extra = ["-output_dir", rundir, "-t_end", repr(target * t_rev), "-checkpoint_interval", repr(ck), "-output_snapshot_interval", repr(snap),
                         "-progress_interval", "600"]
                ckpt = os.path.join(rundir, "checkpoint.h5")
                if os.path.isfile(ckpt):
                    extra += ["-restart", ckpt]
                cmd = self.command(p, extra)
                rec["status"] = "running"
                rec["ranks"] = self.ranks
                rec["command"] = " ".join(shlex.quote(c) for c in cmd)
                self.save_record(p, rec)
                t0 = time.time()
                with open(os.path.join(d, "log.txt"), "a") as lf:
                    lf.write(f"# {time.strftime('%Y-%m-%d %H:%M:%S')} {rec['command']}\n")
                    lf.flush()
                    rc = subprocess.run(cmd, stdout=lf, stderr=subprocess.STDOUT, env=self.launch_env()).returncode
                rec["wall_seconds"] += time.time() - t0
                rec["chunks"] += 1
                if rc != 0:
                    rec["status"] = "failed"
                    rec["error"] = f"tumbler exited with {rc}: see {os.path.join(d, 'log.txt')}"
                    self.save_record(p, rec)
                    log(f"point {p.index} ({p.label}): FAILED ({rec['error']})")
                    return rec
                self.save_record(p, rec)
        finally:
            if os.path.exists(lock):
                os.remove(lock)

    @staticmethod
    def _take_lock(lock):
        me = f"{socket.gethostname()} {os.getpid()}"
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            try:
                host, pid = open(lock).read().split()
                alive = host == socket.gethostname() and os.path.exists(f"/proc/{pid}")
            except (ValueError, OSError):
                alive = False
            if alive:
                return False
            os.remove(lock)  # left by a killed driver
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        os.write(fd, me.encode())
        os.close(fd)
        return True

    # ---- all points
    def run_all(self, jobs=1, log=print):
        with ThreadPoolExecutor(max_workers=max(1, jobs)) as ex:
            list(ex.map(lambda p: self.run_point(p, log), self.points))

    def status(self):
        """(done, running, left, eta_seconds, lines) with the ETA from the measured wall time per revolution."""
        done = running = left = 0
        lines, per_rev, remaining = [], [], 0.0
        for p in self.points:
            rec = self.record(p)
            st = rec["status"]
            if os.path.exists(os.path.join(self.point_dir(p), "running")):
                st = "running"
            revs = rec.get("revolutions", 0.0)
            if rec.get("wall_seconds", 0) > 0 and revs > 0:
                per_rev.append(rec["wall_seconds"] / revs)
            if st in FINISHED:
                done += 1
            else:
                running += st == "running"
                left += st != "running"
                remaining += self.sweep.max_revolutions - revs
            lines.append(f"{p.index:4d} {p.label:40s} {st:16s} {revs:6.2f} rev {rec.get('wall_seconds', 0.0):9.0f} s")
        eta = (sum(per_rev) / len(per_rev)) * remaining if per_rev else float("nan")
        return done, running, left, eta, lines

    # ---- SLURM
    def slurm_script(self, sweep_path, driver, time_limit="24:00:00"):
        n = len(self.points)
        lines = ["#!/bin/bash", f"#SBATCH --job-name={self.sweep.name}", f"#SBATCH --array=0-{n - 1}", f"#SBATCH --ntasks={self.ranks}",
                 f"#SBATCH --time={time_limit}", f"#SBATCH --output={self.dir}/slurm-%A_%a.out",
                 f"# sweep {self.sweep.name}: {n} points, one MPI run of {self.ranks} rank(s) per array task; resubmitting resumes",
                 "# task  point"]
        lines += [f"#   {p.index:3d}  {p.label}" for p in self.points]
        lines += ["set -euo pipefail",
                  f"exec {shlex.quote(sys.executable)} {shlex.quote(os.path.abspath(driver))} point {shlex.quote(os.path.abspath(sweep_path))} \"$SLURM_ARRAY_TASK_ID\" "
                  f"--study-dir {shlex.quote(os.path.dirname(self.dir))} --exe {shlex.quote(self.exe)} --ranks {self.ranks} --launcher {shlex.quote(self.launcher)}"]
        return "\n".join(lines) + "\n"
