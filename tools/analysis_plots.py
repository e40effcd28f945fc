#!/usr/bin/env python3
"""Pictures from the plot data that `tumbler-analyze -analyze_png_dir DIR` writes.

    python3 tools/analysis_plots.py DIR

Reads DIR/analysis.json and, when present, DIR/section.csv, DIR/velocity_*.csv and
DIR/fit_runs.csv; writes DIR/section.png (drum section seen through the front end cap,
grains coloured by species), DIR/lacey_series.png (M against time over a series),
DIR/velocity_<field>.png (averaged velocity with the
|Gamma2| > 2/pi cores outlined and their centres marked) and DIR/fit.png (M against D with
the fitted M = (1 - c) exp(b (D - 1)) + c per Re_g). Needs numpy and matplotlib (Debian's
python3-numpy, python3-matplotlib); no network, no other files.
"""
import glob
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    return np.atleast_1d(data)


def drum_circle(ax, report):
    drum = report["inputs"]["drum"]
    cx, cy = drum["center"]
    t = np.linspace(0, 2 * math.pi, 361)
    ax.plot(cx + drum["radius"] * np.cos(t), cy + drum["radius"] * np.sin(t), "k-", lw=1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def section(d, report):
    path = os.path.join(d, "section.csv")
    if not os.path.exists(path):
        return None
    g = read_csv(path)
    layer = report["inputs"].get("lacey_layer") or 0.0
    front = g[g["z"] <= layer] if layer > 0 else g
    if front.size == 0:
        front = g
    fig, ax = plt.subplots(figsize=(6, 6))
    drum_circle(ax, report)
    species = front["species"].astype(int)
    colours = ["tab:red", "tab:blue", "tab:green", "tab:orange"]
    # marker area [pt^2] from the grain diameter: the axes span about 2.2 R over ~0.8 of 6 in
    r = report["inputs"]["drum"]["radius"]
    size = (2 * front["radius"] / (2.2 * r) * 6 * 72 * 0.8) ** 2
    for s in sorted(set(species)):
        m = species == s
        ax.scatter(front["x"][m], front["y"][m], s=size[m], c=colours[s % len(colours)], label="species %d" % s, linewidths=0)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("Section at the front end cap (z <= %.3g m), M_visible = %s" % (layer, fmt(report.get("lacey_visible"))))
    out = os.path.join(d, "section.png")
    fig.savefig(out, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return out


def fmt(v):
    return "n/a" if v is None else "%.3f" % v


def velocity(d, report, path):
    name = os.path.basename(path)[len("velocity_"):-len(".csv")]
    f = read_csv(path)
    if f.size < 4:
        return None
    xs, ys = np.unique(f["x"]), np.unique(f["y"])
    h = min(np.diff(xs).min() if xs.size > 1 else 1, np.diff(ys).min() if ys.size > 1 else 1)
    x0, y0 = xs.min(), ys.min()
    nx, ny = int(round((xs.max() - x0) / h)) + 1, int(round((ys.max() - y0) / h)) + 1
    i = np.rint((f["x"] - x0) / h).astype(int)
    j = np.rint((f["y"] - y0) / h).astype(int)
    g2 = np.full((ny, nx), np.nan)
    g2[j, i] = f["gamma2"]
    X, Y = np.meshgrid(x0 + h * np.arange(nx), y0 + h * np.arange(ny))
    fig, ax = plt.subplots(figsize=(6, 6))
    if name != "given":
        drum_circle(ax, report)
    else:
        ax.set_aspect("equal")
    speed = np.hypot(f["u"], f["v"])
    step = max(1, int(max(nx, ny) / 40))
    keep = (i % step == 0) & (j % step == 0)
    q = ax.quiver(f["x"][keep], f["y"][keep], f["u"][keep], f["v"][keep], speed[keep], cmap="viridis")
    fig.colorbar(q, ax=ax, shrink=0.7, label="|u| [m/s]")
    a = np.abs(np.nan_to_num(g2, nan=0.0))
    if np.any(a > 2 / math.pi):
        ax.contour(X, Y, a, levels=[2 / math.pi], colors="r", linewidths=1.2)
    want = name.replace("species", "")
    n = 0
    for key in ("vortices", "vortices_other_fields"):
        for v in report.get(key, []):
            if str(v["species"]) == want:
                ax.plot(v["x"], v["y"], "r+" if v["sense"] > 0 else "bx", ms=10)
                n += 1
    frame = report["inputs"].get("vortex_frame", "")
    ax.set_title("Averaged velocity (%s, %s frame): %d core(s), |Gamma2| = 2/pi outlined" % (name, frame, n))
    out = os.path.join(d, "velocity_%s.png" % name)
    fig.savefig(out, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return out


def fit(d, report):
    path = os.path.join(d, "fit_runs.csv")
    if not os.path.exists(path) or "fit" not in report:
        return None
    runs = read_csv(path)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    groups = report["fit"]["groups"]
    cmap = plt.get_cmap("plasma")
    Dmax = max(float(np.max(runs["D"])), 2.0)
    Dc = np.linspace(1.0, Dmax, 200)
    for k, g in enumerate(groups):
        col = cmap(k / max(1, len(groups) - 1) * 0.85)
        m = np.isclose(runs["Re_g"], g["Re_g"], rtol=1e-6)
        ax.plot(runs["D"][m], runs["M"][m], "o", color=col, ms=4)
        p = g["fit"]
        if p["valid"]:
            ax.plot(Dc, (1 - p["c"]) * np.exp(p["b"] * (Dc - 1)) + p["c"], "--", color=col,
                    label="Re_g = %.3g: b = %.3f, c = %.3f" % (g["Re_g"], p["b"], p["c"]))
    ax.plot([1], [1], marker="*", mfc="none", mec="k", ms=12, ls="none")
    ax.set_xlabel("effective density ratio D")
    ax.set_ylabel("Lacey mixing index M")
    ax.legend(fontsize=7)
    out = os.path.join(d, "fit.png")
    fig.savefig(out, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return out


def series(d, report):
    rows = report.get("series", [])
    if len(rows) < 2:
        return None
    t = [r["time"] for r in rows]
    use_time = all(v is not None for v in t)
    x = t if use_time else list(range(len(rows)))
    fig, ax = plt.subplots(figsize=(6, 4))
    for key, lab in (("lacey_3d", "M (3-D)"), ("lacey_visible", "M (visible layer)")):
        ax.plot(x, [np.nan if r[key] is None else r[key] for r in rows], "o-", ms=3, label=lab)
    ax.set_xlabel("t [s]" if use_time else "snapshot")
    ax.set_ylabel("Lacey mixing index M")
    ax.legend(fontsize=8)
    out = os.path.join(d, "lacey_series.png")
    fig.savefig(out, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return out


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = argv[1]
    with open(os.path.join(d, "analysis.json")) as fh:
        report = json.load(fh)
    made = [section(d, report), series(d, report), fit(d, report)]
    made += [velocity(d, report, p) for p in sorted(glob.glob(os.path.join(d, "velocity_*.csv")))]
    for m in made:
        if m:
            print(m)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
