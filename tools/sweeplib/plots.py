"""The study's figures from a sweep table alone (CSV written by collect.py).

    fig2a.png  M_visible over (rho_h - rho_f, rho_l - rho_f), the D = 5 line (the paper's Fig. 2a)
    fig3a.png  M_visible against D with M = (1 - c) exp(b (D - 1)) + c per omega, and b, c
               against Re_g (Fig. 3a); the fit is tumbler-analyze's (-analyze_fit), fit.json
    fig3b.png  contact ratios z_hh, z_ll, z_hl against D (Fig. 3b)
    fig4a.png  the number of vortices N over omega and D (Fig. 4a)
    fig4b.png  vortex areas over pi d^2 / 4 against omega per D (Fig. 4b)
    point_<label>.png  per point with a section and a time series in runs/: the steady section coloured by species with the
               named vortex cores drawn (circles of their area), and M_visible(t) of every packing
               of that label (this table's runs/ and those of sibling tables: the paper's Fig. 1b/2b)
    fig5_stokes.png  M_visible and N against the local Stokes number St of the flowing layer
               (stokes.py; log St), coloured by the table's own parameter (grains of a fill sweep,
               mu_f of a viscosity sweep), one marker per D; only when the table has a finite St
    gallery.png  the points' last sections seen through the front end cap, coloured by species
               (the paper's Fig. 1b, bottom row), from sections/ beside the table when it is there
"""
import csv
import glob
import json
import math
import os
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_table(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    num = ("rho_h", "rho_l", "rho_f", "mu_f", "rpm", "D", "Re_g", "revolutions", "M_visible", "M_visible_std", "M_3d", "M_3d_std", "z_hh", "z_ll", "z_hl", "N", "M_visible_segregated", "M_3d_segregated",
           "A_V1", "A_V2", "A_V3", "St", "gammadot", "layer_thickness", "layer_cells")
    for r in rows:
        for k in num:
            try:
                r[k] = float(r[k])
            except (KeyError, ValueError):
                r[k] = float("nan")
        r["area_list"] = [float(a) for a in r.get("areas", "").split(";") if a]
    return rows


def _number(r, key):
    try:
        return float(r.get(key))
    except (TypeError, ValueError):
        return float("nan")


def colour_parameter(rows):
    """(column, label) of the parameter a table varies: grains (a fill sweep), mu_f (a viscosity sweep), else rpm."""
    for key, label in (("grains", "grains"), ("mu_f", r"$\mu_f$ [Pa s]"), ("rpm", r"$\omega$ [rpm]")):
        vals = {_number(r, key) for r in rows}
        if len(vals) > 1 and all(math.isfinite(v) for v in vals):
            return key, label
    return "rpm", r"$\omega$ [rpm]"


def fit(rows, analyze, out_dir):
    """tumbler-analyze's fit of M(D) per Re_g; the fit.json report (None if too few points)."""
    pts = [r for r in rows if r["D"] == r["D"] and r["Re_g"] == r["Re_g"] and r["M_visible"] == r["M_visible"]]
    if len(pts) < 3 or not analyze or not os.path.isfile(analyze):
        return None
    src = os.path.join(out_dir, "fit_input.csv")
    # one fit per rotation rate, as the paper's Fig. 3a pools every fluid of its 5 rpm sweep: the
    # group's Re_g is that of its densest fluid (water in the paper's sweeps)
    re_of = {}
    for r in pts:
        re_of[r["rpm"]] = max(re_of.get(r["rpm"], 0.0), r["Re_g"])
    with open(src, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["D", "M", "Re_g", "rpm"])
        for r in pts:
            w.writerow([repr(r["D"]), repr(r["M_visible"]), repr(re_of[r["rpm"]]), repr(r["rpm"])])
    out = os.path.join(out_dir, "fit.json")
    # run in the table's folder with relative names: the report then names no machine path
    r = subprocess.run([os.path.abspath(analyze), "-analyze_fit", os.path.basename(src), "-o", "fit.json"], cwd=out_dir, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"tumbler-analyze -analyze_fit failed: {r.stdout[-1500:]}")
    with open(out) as f:
        return json.load(f).get("fit")


def plot_all(table, out_dir, analyze=None):
    rows = read_table(table)
    os.makedirs(out_dir, exist_ok=True)
    made = []
    rpms = sorted({r["rpm"] for r in rows})
    cmap = plt.get_cmap("viridis")

    # Fig. 2a: as the paper marks them, one marker per fluid density and each point labelled with
    # its rho_h / rho_l
    fig, ax = plt.subplots(figsize=(6, 5))
    sc = None
    for k, rf in enumerate(sorted({r["rho_f"] for r in rows})):
        sel = [r for r in rows if r["rho_f"] == rf]
        sc = ax.scatter([r["rho_h"] - r["rho_f"] for r in sel], [r["rho_l"] - r["rho_f"] for r in sel], c=[r["M_visible"] for r in sel], cmap="coolwarm_r",
                        vmin=0, vmax=1, s=60, edgecolors="k", marker="os^Dv<>"[k % 7], label=rf"$\rho_f$ = {rf:g} kg/m$^3$")
        for r in sel:
            ax.annotate(f"{r['rho_h']:g}/{r['rho_l']:g}", (r["rho_h"] - r["rho_f"], r["rho_l"] - r["rho_f"]), fontsize=6, xytext=(4, 3), textcoords="offset points")
    xs = [0, max([r["rho_h"] - r["rho_f"] for r in rows] + [1])]
    ax.plot(xs, [x / 5 for x in xs], "k--", label="D = 5")
    ax.set_xlabel(r"$\rho_h - \rho_f$ [kg/m$^3$]")
    ax.set_ylabel(r"$\rho_l - \rho_f$ [kg/m$^3$]")
    if sc is not None:
        fig.colorbar(sc, label="M (visible layer)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig2a.png"), dpi=120)
    plt.close(fig)
    made.append("fig2a.png")

    # Fig. 3a
    f = fit(rows, analyze, out_dir)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    for k, rpm in enumerate(rpms):
        sel = sorted((r for r in rows if r["rpm"] == rpm), key=lambda r: r["D"])
        col = cmap(k / max(1, len(rpms) - 1))
        ax[0].errorbar([r["D"] for r in sel], [r["M_visible"] for r in sel], yerr=[r["M_visible_std"] for r in sel], fmt="o", color=col, label=f"{rpm:g} rpm")
        # a group pools fluids of several densities under one rate: each point carries its own Re_g
        if len({round(r["Re_g"], 6) for r in sel}) > 1:
            for r in sel:
                ax[0].annotate(f"{r['Re_g']:.3g}", (r["D"], r["M_visible"]), fontsize=6, xytext=(3, 3), textcoords="offset points", color=col)
        if f:
            for g in f.get("groups", []):
                gf = g["fit"]
                if sel and abs(g["Re_g"] - max(r["Re_g"] for r in sel)) < 1e-6 * max(1.0, g["Re_g"]) and gf.get("valid"):
                    D = [1 + i * (max(r["D"] for r in sel) - 1) / 100 for i in range(101)]
                    ax[0].plot(D, [(1 - gf["c"]) * math.exp(gf["b"] * (d - 1)) + gf["c"] for d in D], "-", color=col)
    ax[0].axhline(0.32, color="gray", ls=":", lw=1)
    ax[0].axhline(0.29, color="gray", ls="--", lw=1)
    ax[0].set_xlabel("D")
    ax[0].set_ylabel("M (visible layer)")
    ax[0].legend()
    if f:
        gs = [g for g in f.get("groups", []) if g["fit"].get("valid")]
        # the errors the lines in log10(Re_g) were weighted with: pooled over the rates where given
        ax[1].errorbar([g["Re_g"] for g in gs], [g["fit"]["b"] for g in gs], yerr=[g.get("se_b_pooled", g["fit"]["se_b"]) for g in gs], fmt="o")
        ax[2].errorbar([g["Re_g"] for g in gs], [g["fit"]["c"] for g in gs], yerr=[g.get("se_c_pooled", g["fit"]["se_c"]) for g in gs], fmt="o")
        if gs:
            lo, hi = math.log10(min(g["Re_g"] for g in gs)), math.log10(max(g["Re_g"] for g in gs))
            xs = [lo + (hi - lo) * i / 100 for i in range(101)]
            cl, bl = f.get("c_vs_log10_re", {}), f.get("b_vs_log10_re", {})
            if cl.get("valid"):
                ax[2].plot([10 ** x for x in xs], [cl["c0"] + cl["c1"] * x for x in xs], "-", color="gray", label="c0 + c1 log10 Re_g")
                ax[2].legend()
            if bl.get("valid"):
                xb, yb = bl["log10_re_break"], bl["b_break"]
                ax[1].plot([10 ** x for x in xs], [yb + (bl["slope_below"] if x < xb else bl["slope_above"]) * (x - xb) for x in xs], "-", color="gray",
                           label="two lines in log10 Re_g")
                ax[1].legend()
    for a, lab in ((ax[1], "b"), (ax[2], "c")):
        a.set_xscale("log")
        a.set_xlabel(r"Re$_g$")
        a.set_ylabel(lab)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig3a.png"), dpi=120)
    plt.close(fig)
    made.append("fig3a.png")

    # Fig. 3b, coloured by rate as the paper's inset (faster rotation, larger z_d = z_hl)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    sc = None
    for key, mk in (("z_hh", "o"), ("z_ll", "s"), ("z_hl", "^")):
        sel = sorted(rows, key=lambda r: r["D"])
        sc = ax.scatter([r["D"] for r in sel], [r[key] for r in sel], c=[r["rpm"] for r in sel], cmap="viridis", marker=mk, edgecolors="k", linewidths=0.4,
                        vmin=min(rpms) if rpms else 0, vmax=max(rpms) if rpms and max(rpms) > min(rpms) else (min(rpms) + 1 if rpms else 1), label=key)
    ax.set_xlabel("D")
    ax.set_ylabel("contact-number ratio z")
    if sc is not None and len(rpms) > 1:
        fig.colorbar(sc, label=r"$\omega$ [rpm]")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig3b.png"), dpi=120)
    plt.close(fig)
    made.append("fig3b.png")

    # Fig. 4a
    fig, ax = plt.subplots(figsize=(6, 4.5))
    have = [r for r in rows if r["N"] == r["N"]]
    for n, mk in ((0, "x"), (1, "o"), (2, "s"), (3, "^")):
        sel = [r for r in have if int(r["N"]) == n or (n == 3 and r["N"] > 3)]
        if sel:
            ax.scatter([r["rpm"] for r in sel], [r["D"] for r in sel], marker=mk, s=70, label=f"N = {n}" + ("+" if n == 3 else ""))
    ax.set_xlabel(r"$\omega$ [rpm]")
    ax.set_ylabel("D")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig4a.png"), dpi=120)
    plt.close(fig)
    made.append("fig4a.png")

    # Fig. 4b
    fig, ax = plt.subplots(figsize=(6, 4.5))
    Ds = sorted({round(r["D"], 6) for r in have})
    for k, D in enumerate(Ds):
        sel = sorted((r for r in have if round(r["D"], 6) == D), key=lambda r: r["rpm"])
        col = cmap(k / max(1, len(Ds) - 1))
        for v, (ls, mk) in enumerate(zip(("-", "--", ":"), ("o", "s", "^"))):
            # by the paper's names (tumbler-analyze's named_vortices), not by size; tables collected
            # before the names existed fall back to the size ranking
            named = any(math.isfinite(r["A_V1"]) or math.isfinite(r["A_V2"]) or math.isfinite(r["A_V3"]) for r in sel)
            if named:
                pts = [(r["rpm"], r[f"A_V{v + 1}"]) for r in sel if math.isfinite(r[f"A_V{v + 1}"])]
            else:
                pts = [(r["rpm"], r["area_list"][v]) for r in sel if len(r["area_list"]) > v]
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], mk + ls, color=col, label=f"D = {D:.3g}, V{v + 1}" + ("" if named else " (by size)"))
    ax.set_xlabel(r"$\omega$ [rpm]")
    ax.set_ylabel(r"vortex area / ($\pi d^2/4$)")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig4b.png"), dpi=120)
    plt.close(fig)
    made.append("fig4b.png")

    # M and N against the local Stokes number
    wet = [r for r in rows if math.isfinite(r["St"]) and r["St"] > 0]
    if wet:
        key, label = colour_parameter(wet)
        vals = [_number(r, key) for r in wet]
        norm = matplotlib.colors.LogNorm if key == "mu_f" and min(vals) > 0 else matplotlib.colors.Normalize  # viscosities span decades
        norm = norm(vmin=min(vals), vmax=max(vals))
        fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
        Ds = sorted({round(r["D"], 3) for r in wet})
        for D, mk in zip(Ds, "osD^v<>px*"):
            sel = [r for r in wet if round(r["D"], 3) == D]
            for a, y in ((ax[0], "M_visible"), (ax[1], "N")):
                sc = a.scatter([r["St"] for r in sel], [r[y] for r in sel], c=[_number(r, key) for r in sel], cmap="viridis", norm=norm, marker=mk, s=60,
                               edgecolors="k", label=f"D = {D:.3g}")
        ax[0].axhline(0.32, color="gray", ls=":", lw=1)
        ax[0].axhline(0.29, color="gray", ls="--", lw=1)
        for a, y in ((ax[0], "M (visible layer)"), (ax[1], "N (vortices)")):
            a.set_xscale("log")
            a.set_xlabel(r"St = $\rho_s \dot\gamma d^2 / \mu_f$ (flowing layer)")
            a.set_ylabel(y)
            a.legend(fontsize=8)
        fig.colorbar(sc, ax=list(ax), label=label)
        fig.savefig(os.path.join(out_dir, "fig5_stokes.png"), dpi=120)
        plt.close(fig)
        made.append("fig5_stokes.png")

    # gallery of sections
    sec_dir = os.path.join(os.path.dirname(os.path.abspath(table)), "sections")
    by_label = {r["label"]: r for r in rows}
    secs = []
    if os.path.isdir(sec_dir):
        for name in sorted(os.listdir(sec_dir)):
            label = name[4:-4] if name.endswith(".csv") else None
            if label in by_label:
                secs.append((by_label[label], os.path.join(sec_dir, name)))
    if secs:
        secs.sort(key=lambda s: (s[0]["rpm"], s[0]["D"]))
        nc = min(5, len(secs))
        nr = (len(secs) + nc - 1) // nc
        fig, axs = plt.subplots(nr, nc, figsize=(3 * nc, 3 * nr), squeeze=False)
        for ax in axs.flat:
            ax.axis("off")
        for ax, (r, path) in zip(axs.flat, secs):
            with open(path) as f:
                g = list(csv.DictReader(f))
            draw_section(ax, g, 3.0)
            ax.set_title(f"D = {r['D']:.3g}, {r['rpm']:g} rpm\nM = {r['M_visible']:.2f}, N = {r['N']:.0f}" if r["N"] == r["N"] else
                         f"D = {r['D']:.3g}, {r['rpm']:g} rpm\nM = {r['M_visible']:.2f}", fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "gallery.png"), dpi=120)
        plt.close(fig)
        made.append("gallery.png")
        made += point_figures(secs, os.path.dirname(os.path.abspath(table)), out_dir)
    return made


def draw_section(ax, grains, inches):
    """A section's grains (rows of x, y, species, radius) coloured by species, seen through the front
    end cap, in the drum's outline, on a square panel of @p inches."""
    # marker area [pt^2] from the grain diameter: the panel spans ~2.2 R over ~0.8 of its width
    R = max([math.hypot(float(x["x"]), float(x["y"])) + float(x["radius"]) for x in grains] + [1e-9])
    for sp, colour in ((0, "tab:red"), (1, "tab:blue")):
        sel = [x for x in grains if int(x["species"]) == sp]
        ax.scatter([float(x["x"]) for x in sel], [float(x["y"]) for x in sel], s=[(2 * float(x["radius"]) / (2.2 * R) * inches * 72 * 0.8) ** 2 for x in sel],
                   c=colour, linewidths=0)
    ax.add_patch(plt.Circle((0, 0), R, fill=False, lw=0.5))
    ax.set_xlim(-1.1 * R, 1.1 * R)
    ax.set_ylim(-1.1 * R, 1.1 * R)
    ax.set_aspect("equal")


def _series(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    out = [(float(r["revolutions"]), float(r["lacey_visible"])) for r in rows if r.get("lacey_visible") not in (None, "", "nan") and float(r["t"]) >= 0]
    return [x for x in out if x[0] >= 0]


def point_figures(secs, table_dir, out_dir):
    """point_<label>.png per point with a section (see the module's docstring)."""
    made = []
    for r, path in secs:
        # M(t) of every packing of this label: this table's and its sibling tables' runs/; a point
        # without a time series there has only its section, which the gallery shows
        runs = sorted(glob.glob(os.path.join(os.path.dirname(table_dir), "*", "runs", f"*_{r['label']}_timeseries*.csv")))
        if not runs:
            continue
        with open(path) as f:
            g = list(csv.DictReader(f))
        vpath = os.path.join(table_dir, "vortices", os.path.basename(path)[:-4] + ".json")
        cores = []
        if os.path.isfile(vpath):
            with open(vpath) as f:
                cores = json.load(f).get("cores", [])
        fig, (a0, a1) = plt.subplots(1, 2, figsize=(10, 4.5))
        draw_section(a0, g, 4.5)
        for c in cores:
            if c.get("x") is None:
                continue
            rad = math.sqrt(float(c["area"]) / math.pi)
            named = bool(c.get("name"))
            a0.add_patch(plt.Circle((float(c["x"]), float(c["y"])), rad, fill=False, lw=1.5 if named else 0.7, ls="-" if named else ":", color="k"))
            if named:
                a0.annotate(c["name"], (float(c["x"]), float(c["y"])), fontsize=9, ha="center", va="center", weight="bold")
        a0.set_title(f"{r['label']}: D = {r['D']:.3g}, {r['rpm']:g} rpm, M = {r['M_visible']:.3f}, N = {r['N']:.0f}" if r["N"] == r["N"] else f"{r['label']}", fontsize=9)
        for rp in runs:
            ser = _series(rp)
            if ser:
                a1.plot([x[0] for x in ser], [x[1] for x in ser], lw=1, label=os.path.basename(os.path.dirname(os.path.dirname(rp))) + ("" if "in_progress" not in rp else " (running)"))
        a1.axhline(0.32, color="gray", ls=":", lw=1)
        a1.axhline(0.29, color="gray", ls="--", lw=1)
        a1.set_xlabel("revolutions")
        a1.set_ylabel("M (visible layer)")
        a1.legend(fontsize=7)
        fig.tight_layout()
        name = f"point_{r['label']}.png"
        fig.savefig(os.path.join(out_dir, name), dpi=110)
        plt.close(fig)
        made.append(name)
    return made
