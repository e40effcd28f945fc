"""What the benchmark scripts share: the tables they write (one CSV row per dict, the given
columns, floats printed with one format; an absent key is an empty cell) and the stages of a
PETSc -log_view summary they read."""
import csv
import re


def write_csv(path, cols, rows, fmt="%.6g"):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow([(fmt % r[c]) if isinstance(r.get(c), float) else r.get(c, "") for c in cols])


def log_view_stages(path):
    """The 'Summary of Stages' of a -log_view file: {stage name: (seconds, percent of the run)}."""
    out = {}
    with open(path) as f:
        for line in f:
            m = re.match(r"\s*\d+:\s+(.+?):\s+([0-9.eE+-]+)\s+([0-9.]+)%", line)
            if m:
                out[m.group(1)] = (float(m.group(2)), float(m.group(3)))
    return out
