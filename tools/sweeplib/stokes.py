"""The local Stokes number of a point's steady window (Trulsson, Andreotti & Claudin 2012, PRL 109 118305).

    St = rho_s gammadot d^2 / mu_f

the ratio of a grain's inertia to the viscous force of the fluid at the shear rate of the flowing
layer: St << 1 is the viscous regime, St >> 1 the inertial one. rho_s and d are the mixture's grain
density and diameter, each averaged over the species weighted by their grain counts (setup.json);
mu_f is the fluid's viscosity (dry points, mu_f = 0, have St = nan but still a shear rate).

The velocity field is tumbler-analyze's window average (velocity_all.csv: all species, the visible
layer, on its grid of spacing h = vortex_grid; analysis.json says the frame, the drum and h).

Shear rate. In each grid cell the strain-rate magnitude sqrt(2 D:D), D the symmetric part of the
2-D velocity gradient, the gradient from a least-squares plane through the cell and its valid
neighbours of the 3 x 3 block (exact for a linear field, a third of the variance of a central
difference on noisy averages; a cell whose block is one row or one column has none). D is frame
invariant: a rigid rotation, the drum's or any other, has D = 0.

The flowing layer: the cells whose grains move backwards in the laboratory, against the drum's
rotation (u_lab . e_theta < 0, e_theta the direction of the wall's motion about the axis; in the
drum frame u . e_theta < -|omega| r). Its base is the line where the streamwise velocity in the lab
vanishes, the usual definition of the layer in rotating drums (e.g. Orpe & Khakhar 2001, PRE 64
031302). Below it the bed is carried up by the drum. A threshold on the drum-frame speed (a
fraction of omega R) would be the same thing for a bed in solid-body rotation, but submerged beds
at the reduced scale slip along the wall at a good part of omega R in their first revolutions and
would count as flowing; the sign of the lab velocity does not depend on how fast the bed turns.
gammadot is the mean of sqrt(2 D:D) over the layer's cells weighted by their sample counts. The
layer's mean thickness is its area over its length (the extent of its cells along their principal
axis, plus one cell): a lens-shaped layer is thicker in its middle.
"""
import csv
import json
import math
import os

NAN = float("nan")


def read_velocity_csv(path):
    """The cells of a velocity CSV of tumbler-analyze (x, y, u, v, samples) as a list of dicts."""
    with open(path) as f:
        return [{"x": float(r["x"]), "y": float(r["y"]), "u": float(r["u"]), "v": float(r["v"]), "samples": int(float(r.get("samples") or 1))}
                for r in csv.DictReader(f)]


def _plane_gradient(points):
    """(d/di, d/dj) of the least-squares plane through [(di, dj, value)], or None if the points are collinear."""
    n = len(points)
    si = sum(p[0] for p in points)
    sj = sum(p[1] for p in points)
    sii = sum(p[0] * p[0] for p in points)
    sjj = sum(p[1] * p[1] for p in points)
    sij = sum(p[0] * p[1] for p in points)
    s0 = sum(p[2] for p in points)
    s1 = sum(p[0] * p[2] for p in points)
    s2 = sum(p[1] * p[2] for p in points)
    a = [[n, si, sj], [si, sii, sij], [sj, sij, sjj]]

    def det(m):
        return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))

    d = det(a)
    if abs(d) < 0.5:  # integer offsets: the determinant is an integer, 0 when the points are on a line
        return None
    rhs = [s0, s1, s2]
    grad = []
    for col in (1, 2):  # Cramer's rule for the two slopes
        m = [row[:] for row in a]
        for r in range(3):
            m[r][col] = rhs[r]
        grad.append(det(m) / d)
    return grad[0], grad[1]


def strain_rates(cells, h):
    """sqrt(2 D:D) [1/s] of each cell (nan where its 3 x 3 block gives no gradient); h the grid spacing [m]."""
    x0 = min(c["x"] for c in cells) if cells else 0.0
    y0 = min(c["y"] for c in cells) if cells else 0.0
    at = {(round((c["x"] - x0) / h), round((c["y"] - y0) / h)): c for c in cells}
    out = []
    for c in cells:
        i, j = round((c["x"] - x0) / h), round((c["y"] - y0) / h)
        block = [(di, dj, at[(i + di, j + dj)]) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (i + di, j + dj) in at]
        gu = _plane_gradient([(di, dj, n["u"]) for di, dj, n in block])
        gv = _plane_gradient([(di, dj, n["v"]) for di, dj, n in block])
        if gu is None or gv is None:
            out.append(NAN)
            continue
        ux, uy, vx, vy = gu[0] / h, gu[1] / h, gv[0] / h, gv[1] / h
        out.append(math.sqrt(2 * ux * ux + 2 * vy * vy + (uy + vx) ** 2))
    return out


def in_flowing_layer(cell, omega, centre=(0.0, 0.0), frame="drum"):
    """True when the cell's grains move against the drum's rotation in the lab (omega [rad/s], ccw seen from +z)."""
    if omega == 0:
        return False
    rx, ry = cell["x"] - centre[0], cell["y"] - centre[1]
    u, v = cell["u"], cell["v"]
    if frame == "drum":  # back to the lab: add the wall's velocity omega x r
        u, v = u - omega * ry, v + omega * rx
    return math.copysign(1.0, omega) * (-ry * u + rx * v) < 0


def layer_shear(cells, h, omega, centre=(0.0, 0.0), frame="drum"):
    """{"gammadot": mean sqrt(2 D:D) over the flowing layer weighted by samples [1/s], "thickness": its mean
    thickness [m], "cells": how many cells it has}; nan and 0 without a flowing layer."""
    rates = strain_rates(cells, h)
    layer = [(c, g) for c, g in zip(cells, rates) if g == g and in_flowing_layer(c, omega, centre, frame)]
    w = sum(c["samples"] for c, _ in layer)
    if not layer or w <= 0:
        return {"gammadot": NAN, "thickness": NAN, "cells": 0}
    gammadot = sum(c["samples"] * g for c, g in layer) / w
    thickness = NAN
    if len(layer) >= 2:
        mx = sum(c["x"] for c, _ in layer) / len(layer)
        my = sum(c["y"] for c, _ in layer) / len(layer)
        sxx = sum((c["x"] - mx) ** 2 for c, _ in layer)
        syy = sum((c["y"] - my) ** 2 for c, _ in layer)
        sxy = sum((c["x"] - mx) * (c["y"] - my) for c, _ in layer)
        ang = 0.5 * math.atan2(2 * sxy, sxx - syy)  # the major axis
        proj = [(c["x"] - mx) * math.cos(ang) + (c["y"] - my) * math.sin(ang) for c, _ in layer]
        thickness = len(layer) * h * h / (max(proj) - min(proj) + h)
    return {"gammadot": gammadot, "thickness": thickness, "cells": len(layer)}


def mixture(setup):
    """(rho_s [kg/m3], d [m]): the grain density and diameter averaged over the species, weighted by their counts."""
    inp = setup["inputs"]
    rho, dia = inp["species_density"], inp["species_diameter"]
    count = inp.get("species_count") or [1] * len(rho)
    n = sum(count)
    return sum(c * r for c, r in zip(count, rho)) / n, sum(c * d for c, d in zip(count, dia)) / n


def stokes_number(gammadot, rho_s, d, mu_f):
    """rho_s gammadot d^2 / mu_f; nan for a dry point (mu_f = 0) or without a shear rate."""
    if not mu_f or mu_f <= 0 or gammadot != gammadot:
        return NAN
    return rho_s * gammadot * d * d / mu_f


def from_analysis(folder, setup, mu_f):
    """{"St", "gammadot", "thickness", "cells"} from a tumbler-analyze -analyze_png_dir folder and the point's setup."""
    path = os.path.join(folder, "velocity_all.csv")
    if not os.path.isfile(path):
        return {"St": NAN, "gammadot": NAN, "thickness": NAN, "cells": 0}
    with open(os.path.join(folder, "analysis.json")) as f:
        inp = json.load(f)["inputs"]
    drum = inp["drum"]
    omega = drum["rpm"] * 2 * math.pi / 60
    r = layer_shear(read_velocity_csv(path), inp["vortex_grid"], omega, tuple(drum.get("center", (0.0, 0.0))), inp.get("vortex_frame", "lab"))
    rho_s, d = mixture(setup)
    r["St"] = stokes_number(r["gammadot"], rho_s, d, mu_f)
    return r
