#!/usr/bin/env python3
"""A bed for a drum K times as long: K copies of a particle CSV laid end to end along the axis.

    python3 tools/replicate_bed.py BED.csv K LENGTH OUT.csv

Copy k has z + k * LENGTH (LENGTH: the drum length the bed was made in) and ids + k * N. Grains
press into an end cap only as far as their contact with it (refused past a tenth of a radius), so
two copies meet with overlaps no deeper than the bed's own contacts (printed): the scaling
cases grow the settled paper bed instead of settling a new one (cases/scaling_long_drum.opts,
bench/decomposition/weak.sh). The copies join where the caps were: at the start the bed is
layered there as it was against a wall; it mixes along the axis as the drum turns.
"""
import csv
import os
import sys


def main(src, k, length, dst):
    with open(src, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    for name in ("id", "z", "radius"):
        if name not in head:
            sys.exit("%s: no column '%s' (a particle CSV has id, species, radius, x, y, z, ...)" % (src, name))
    ci, cz, cr = head.index("id"), head.index("z"), head.index("radius")
    n = len(body)
    depth = 0.0
    for r in body:
        z, rad = float(r[cz]), float(r[cr])
        into = max(rad - z, z + rad - length)
        if into > 0.1 * rad:
            sys.exit("%s: grain %s at z = %g (radius %g) is %g m into an end cap of a drum of length %g" % (src, r[ci], z, rad, into, length))
        depth = max(depth, into / rad)
    ids = [int(r[ci]) for r in body]
    if len(set(ids)) != n or min(ids) < 0 or max(ids) >= n:
        sys.exit("%s: ids must be 0..N-1, each once, to be offset per copy" % src)
    tmp = dst + ".new"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head)
        for c in range(k):
            for r in body:
                o = list(r)
                o[ci] = str(int(r[ci]) + c * n)
                o[cz] = repr(float(r[cz]) + c * length)
                w.writerow(o)
    os.replace(tmp, dst)
    print("%s: %d grains (%d copies of %d), drum length %g m; grains pressed into a cap by up to %.3g of a radius"
          " (overlaps where copies meet: at most twice that)" % (dst, k * n, k, n, k * length, depth))


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    main(sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4])
