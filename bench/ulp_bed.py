"""A particle CSV with every coordinate moved by one ulp (towards +1): the control run of a bench
that compares runs grain by grain, to show how far round-off alone carries a scene.
    python3 bench/ulp_bed.py BED.csv OUT.csv        (written atomically)"""
import csv
import math
import os
import sys

rows = list(csv.reader(open(sys.argv[1])))
cols = [rows[0].index(c) for c in ("x", "y", "z")]
with open(sys.argv[2] + ".new", "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(rows[0])
    for r in rows[1:]:
        for c in cols:
            r[c] = repr(math.nextafter(float(r[c]), 1.0))
        w.writerow(r)
os.replace(sys.argv[2] + ".new", sys.argv[2])
