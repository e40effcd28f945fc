"""Pairs of a particle CSV: those in the neighbour list (centres closer than r_i + r_j + skin) and
those in contact (closer than r_i + r_j), per grain: the loop counts of tumbler's contact loop.
    /usr/bin/python3 bench/dem_drum/pair_counts.py BED.csv [SKIN]     (SKIN default 0.0004 m)
Mono-sized beds only (one radius: the pair distance is 2 r)."""
import sys

import numpy as np
from scipy.spatial import cKDTree

bed = np.genfromtxt(sys.argv[1], delimiter=",", names=True)
skin = float(sys.argv[2]) if len(sys.argv) > 2 else 4e-4
r = np.unique(bed["radius"])
if len(r) != 1:
    sys.exit("%s: %d radii; this count is for one" % (sys.argv[1], len(r)))
x = np.c_[bed["x"], bed["y"], bed["z"]]
tree = cKDTree(x)
listed = len(tree.query_pairs(2 * r[0] + skin, output_type="ndarray"))
touching = len(tree.query_pairs(2 * r[0], output_type="ndarray"))
print("grains %d, listed pairs %d (%.2f per grain), in contact %d (%.2f per grain)" % (len(x), listed, listed / len(x), touching, touching / len(x)))
