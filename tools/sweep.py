#!/usr/bin/env python3
"""Parameter sweeps of tumbler runs: many points, each to steady state, into one table.

    python3 tools/sweep.py check   SWEEP [--jobs N]               parse, then set up every point dry
    python3 tools/sweep.py run     SWEEP [--jobs N] [--ranks R]   run every point (resumable), then collect
    python3 tools/sweep.py status  SWEEP                          points done / running / left, ETA
    python3 tools/sweep.py collect SWEEP [--out DIR]              the table (CSV, JSON) of finished points
    python3 tools/sweep.py plot    TABLE.csv [--out DIR]          the study's figures from a table
    python3 tools/sweep.py report  DIR                            DIR/REPORT.md from the tables in DIR
    python3 tools/sweep.py slurm   SWEEP [--ranks R] [-o FILE]    a SLURM job-array script, one point per task
    python3 tools/sweep.py point   SWEEP INDEX                    run one point (what an array task calls)

Common options: --study-dir DIR (default: study, under the current folder), --exe PATH (default:
build/tumbler of this checkout), --launcher mpiexec|srun (for --ranks > 1).
The sweep file format is described in tools/sweeplib/sweepfile.py; the sweeps are in cases/sweeps/.
A point runs in chunks to its steady state (tools/sweeplib/steady.py) or to max_revolutions; a
killed run continues from its checkpoint when the command is repeated, finished points are skipped.
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sweeplib import collect, runner  # noqa: E402
from sweeplib.sweepfile import SweepError, parse  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main(argv=None):
    ap = argparse.ArgumentParser(description="tumbler parameter sweeps", formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("command", choices=("check", "run", "status", "collect", "plot", "report", "slurm", "point"))
    ap.add_argument("file", help="sweep file (a table for plot)")
    ap.add_argument("index", nargs="?", type=int, help="point index (point)")
    ap.add_argument("--jobs", type=int, default=1, help="points run at once on this machine")
    ap.add_argument("--ranks", type=int, default=1, help="MPI ranks per run")
    ap.add_argument("--study-dir", default="study")
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "tumbler"))
    ap.add_argument("--launcher", default="mpiexec")
    ap.add_argument("--out", help="output folder (collect: default the study folder; plot: beside the table)")
    ap.add_argument("-o", dest="output", help="slurm: write the script here (default stdout)")
    a = ap.parse_args(argv)
    if a.jobs < 1 or a.ranks < 1:
        print(f"{'--jobs' if a.jobs < 1 else '--ranks'} must be at least 1", file=sys.stderr)
        return 2
    if a.command == "plot":
        from sweeplib import plots  # matplotlib only here
        made = plots.plot_all(a.file, a.out or os.path.dirname(os.path.abspath(a.file)), analyze=os.path.join(os.path.dirname(os.path.abspath(a.exe)), "tumbler-analyze"))
        print("wrote " + ", ".join(made))
        return 0
    if a.command == "report":
        from sweeplib import report  # matplotlib only here
        print("wrote " + report.build(a.file, analyze=os.path.join(os.path.dirname(os.path.abspath(a.exe)), "tumbler-analyze"), shown=a.file))
        return 0
    try:
        sw = parse(a.file)
        if a.command in ("check", "run", "point", "slurm") and not os.access(a.exe, os.X_OK):
            print(f"tumbler executable not found: {a.exe} (build first, or give --exe)", file=sys.stderr)
            return 2
        st = runner.Study(sw, a.study_dir, a.exe, ranks=a.ranks, launcher=a.launcher)
        if a.command == "check":
            n = st.check_points(a.jobs)
            print(f"{sw.path}: {n} points, every one set up")
        elif a.command == "run":
            n = st.check_points(a.jobs)
            print(f"{sw.path}: {n} points set up; running {a.jobs} at a time in {st.dir}", flush=True)
            t0 = time.time()
            st.run_all(a.jobs, log=lambda m: print(m, flush=True))
            rows = collect.collect(st)
            paths = collect.write_table(rows, a.out or st.dir, sw.name)
            collect.export_sections(st, a.out or st.dir)
            print(f"{len(rows)} of {n} points in {paths[0]} ({time.time() - t0:.0f} s)")
        elif a.command == "point":
            if a.index is None or not 0 <= a.index < len(st.points):
                print(f"point index {a.index} out of range: the sweep has {len(st.points)} points (0-{len(st.points) - 1})", file=sys.stderr)
                return 2
            p = st.points[a.index]
            st.points = [p]
            st.check_points(1)  # also refuses to continue a point whose set-up changed since it started
            rec = st.run_point(p, log=lambda m: print(m, flush=True))
            return 0 if rec["status"] in runner.FINISHED else 1
        elif a.command == "status":
            done, running, left, eta, lines = st.status()
            print("\n".join(lines))
            eta_s = "unknown (no point has run yet)" if eta != eta else f"{eta / 3600:.2f} h of run time left ({eta / 3600 / max(1, a.jobs):.2f} h at --jobs {a.jobs})"
            print(f"{done} done, {running} running, {left} left; ETA {eta_s}")
        elif a.command == "collect":
            rows = collect.collect(st)
            paths = collect.write_table(rows, a.out or st.dir, sw.name)
            ns = collect.export_sections(st, a.out or st.dir)
            print(f"{len(rows)} of {len(st.points)} points in {paths[0]} and {paths[1]}, {ns} sections")
        elif a.command == "slurm":
            text = st.slurm_script(a.file, os.path.abspath(__file__))
            os.makedirs(st.dir, exist_ok=True)  # the tasks' output files go there
            if a.output:
                with open(a.output, "w") as f:
                    f.write(text)
                print(f"wrote {a.output}: {len(st.points)} array tasks")
            else:
                sys.stdout.write(text)
    except SweepError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
