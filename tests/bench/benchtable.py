"""The tables the benchmark scripts write: one CSV row per dict, the given columns, floats printed
with one format (an absent key is an empty cell)."""
import csv


def write_csv(path, cols, rows, fmt="%.6g"):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow([(fmt % r[c]) if isinstance(r.get(c), float) else r.get(c, "") for c in cols])
