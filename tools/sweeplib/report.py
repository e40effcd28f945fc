"""The study report: each claim of the paper next to what our sweep tables say.

    python3 tools/sweep.py report DIR      # reads DIR/*.csv (sweep tables), writes DIR/REPORT.md

The tables are recognised by name: *density* (a density sweep at one rotation rate), *omega*
(rotation-rate sweeps), *fill* and *viscosity* (beyond the paper: M and N with the local Stokes
number St of the flowing layer, tools/sweeplib/stokes.py); a table may be partial (a study in
progress), and the report says how many points each holds. DIR/NOTES.md, when present, is appended
verbatim (the discussion of where we differ and why, written by hand). The paper's claims the
tables are set against (its thresholds of M, the D of its transition, its verdict on each water
pair) are data: DIR/paper_claims.json (studies/paper_claims.json for this study).
"""
import glob
import json
import math
import os

from . import plots


def claims(out_dir):
    """The paper's claims of DIR/paper_claims.json (see the module's docstring)."""
    path = os.path.join(out_dir, "paper_claims.json")
    if not os.path.isfile(path):
        raise SystemExit(f"report: {path} is missing: the paper's thresholds and verdicts the tables are set against (see studies/paper_claims.json)")
    with open(path) as f:
        c = json.load(f)
    for k in ("mixed_threshold", "segregated_threshold", "transition_D", "pair_verdicts"):
        if k not in c:
            raise SystemExit(f"report: {path} has no '{k}'")
    return c


def _crossing(b, c, m):
    """D where (1 - c) exp(b (D - 1)) + c = m, or nan."""
    if not (m > c) or b >= 0:
        return float("nan")
    return 1.0 + math.log((m - c) / (1.0 - c)) / b


def _fmt(v, f="%.3f"):
    return "n/a" if v is None or v != v else f % v


def _sign(slope, se):
    """+1 or -1 for a slope beyond two standard errors, 0 within them, None when not fitted."""
    if slope is None or se is None or slope != slope or se != se:
        return None
    return 0 if abs(slope) <= 2 * se else (1 if slope > 0 else -1)


def _trend(slope, se, what):
    """How a fitted slope in log10(Re_g) reads: rising, falling, or flat within two standard errors."""
    sign = _sign(slope, se)
    if sign is None:
        return f"{what} has no fitted trend"
    if sign == 0:
        return f"{what} is flat within two standard errors"
    return f"{what} {'rises' if sign > 0 else 'falls'} with Re_g beyond two standard errors"


def _find(rows, label):
    for r in rows:
        if r["label"] == label or r["label"].startswith(label + "_"):
            return r
    return None


def spearman(x, y):
    """Spearman's rank correlation of x and y (ties share their mean rank); nan for fewer than 3 pairs or a constant series."""
    def ranks(v):
        order = sorted(range(len(v)), key=lambda i: v[i])
        r = [0.0] * len(v)
        i = 0
        while i < len(order):
            j = i
            while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
                j += 1
            for k in range(i, j + 1):
                r[order[k]] = (i + j) / 2 + 1
            i = j + 1
        return r

    if len(x) < 3:
        return float("nan")
    rx, ry = ranks(x), ranks(y)
    mx, my = sum(rx) / len(rx), sum(ry) / len(ry)
    sxy = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    sxx, syy = sum((a - mx) ** 2 for a in rx), sum((b - my) ** 2 for b in ry)
    return sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else float("nan")


def _stokes_sentence(name, rows):
    """The St range a fill or viscosity table covers and, per D, the sign of M's rank correlation with St."""
    wet = [r for r in rows if math.isfinite(r["St"]) and r["St"] > 0 and math.isfinite(r["M_visible"])]
    if not wet:
        return f"{name}: no point has a local Stokes number yet (dry, no flowing layer, or no snapshots)."
    parts = []
    for D in sorted({round(r["D"], 3) for r in wet}, reverse=True):
        sel = [r for r in wet if round(r["D"], 3) == D]
        rho = spearman([r["St"] for r in sel], [r["M_visible"] for r in sel])
        trend = ("too few points for a rank correlation" if len(sel) < 3 else "M or St constant" if rho != rho else
                 f"Spearman rho(M, St) = {rho:+.2f}, M {'falls' if rho < 0 else 'rises' if rho > 0 else 'has no monotone trend'} as St grows")
        parts.append(f"at D = {D:.3g}, St {min(r['St'] for r in sel):.3g} to {max(r['St'] for r in sel):.3g} and M {min(r['M_visible'] for r in sel):.3f} "
                     f"to {max(r['M_visible'] for r in sel):.3f} over {len(sel)} points ({trend})")
    return (f"{name}: the flowing layer's St = rho_s gammadot d^2 / mu_f runs from {min(r['St'] for r in wet):.3g} to {max(r['St'] for r in wet):.3g} "
            f"over {len(wet)} of {len(rows)} points; " + "; ".join(parts) + ".")


def _replicate_lines(name, rows, folder):
    """Rows of the reproducibility table: the table against each of its replicates/NAME*.csv, point by point (by label)."""
    out = []
    for path in sorted(glob.glob(os.path.join(folder, "replicates", name + "*.csv"))):
        other = {r["label"]: r for r in plots.read_table(path)}
        pairs = [(r, other[r["label"]]) for r in rows if r["label"] in other
                 and math.isfinite(r["M_visible"]) and math.isfinite(other[r["label"]]["M_visible"])]
        if not pairs:
            continue
        d = [a["M_visible"] - b["M_visible"] for a, b in pairs]
        rms = math.sqrt(sum(x * x for x in d) / len(d))
        spread = [a["M_visible_std"] for a, _ in pairs if math.isfinite(a["M_visible_std"])]
        same_n = sum(a["N"] == b["N"] for a, b in pairs if math.isfinite(a["N"]) and math.isfinite(b["N"]))
        out.append(f"| {name} | {os.path.splitext(os.path.basename(path))[0]} | {len(pairs)} | {sum(d) / len(d):+.3f} | {rms:.3f} | "
                   f"{max(abs(x) for x in d):.3f} | {rms / math.sqrt(2):.3f} | {(sum(spread) / len(spread)) if spread else float('nan'):.3f} | "
                   f"{same_n} of {len(pairs)} |")
    return out


def _verdict(m, mixed, segregated):
    return "mixed" if m >= mixed else ("segregated" if m <= segregated else "central core")


def _packing_lines(data, verdicts, mixed, segregated):
    """A water pair run from more than one packing (a point of exactly the pair's label, with the same
    grain count, rpm and D, in several tables: the campaign's sweeps that differ by -seed; a sweep
    that varies another parameter labels its points label_parameter=value and is not counted): the
    verdict on the packings' mean M, with its margin inside the verdict's band (the distance to the
    band's nearer edge) against the spread between the packings."""
    out = []
    for label, want in verdicts.items():
        groups = {}
        for name, rows in data.items():
            r = next((x for x in rows if x["label"] == label), None)
            if r is None or not math.isfinite(r["M_visible"]):
                continue
            key = (int(float(r.get("grains") or 0)), round(r["rpm"], 6), round(r["D"], 3))
            groups.setdefault(key, []).append((name, r["M_visible"]))
        for (grains, rpm, D), runs in sorted(groups.items()):
            if len(runs) < 2:
                continue
            ms = [m for _, m in runs]
            mean, spread = sum(ms) / len(ms), max(ms) - min(ms)
            got = _verdict(mean, mixed, segregated)
            margin = mean - mixed if got == "mixed" else (segregated - mean if got == "segregated" else min(mean - segregated, mixed - mean))
            out.append(f"- {label} (D = {D:.2f}, {grains} grains, {rpm:g} rpm) from {len(runs)} packings ({', '.join(n for n, _ in runs)}): M = "
                       + ", ".join(_fmt(m) for m in ms) + f"; mean {_fmt(mean)}, {got} (the paper: {want}, "
                       + ("agrees" if got == want else "differs") + f"); {_fmt(margin)} inside its band against {_fmt(spread)} between the packings: "
                       + ("the verdict holds beyond the packings' spread" if margin > spread else "the spread is as large as the margin, the verdict is not firm"))
    return out


def build(out_dir, analyze=None, shown=None):
    # a table is DIR/NAME.csv, or DIR/NAME/NAME.csv (a sweep's folder, with its figures and sections)
    tables = sorted(glob.glob(os.path.join(out_dir, "*.csv")) + [t for t in glob.glob(os.path.join(out_dir, "*", "*.csv"))
                                                                 if os.path.basename(t) == os.path.basename(os.path.dirname(t)) + ".csv"])
    tables = [t for t in tables if not os.path.basename(t).startswith("fit_input")]
    data = {os.path.splitext(os.path.basename(t))[0]: plots.read_table(t) for t in tables}
    paper = claims(out_dir)
    MIXED, SEGREGATED, DT = paper["mixed_threshold"], paper["segregated_threshold"], paper["transition_D"]
    folder = {os.path.splitext(os.path.basename(t))[0]: os.path.dirname(t) for t in tables}
    L = ["# The study against the paper", "",
         f"Generated by `python3 tools/sweep.py report {shown or out_dir}` from the sweep tables beside it (do not edit; the",
         "discussion is NOTES.md, appended below). M is the visible-layer Lacey index averaged over each point's steady",
         f"window; 'mixed' is M >= {MIXED:g} and 'nearly complete segregation' M <= {SEGREGATED:g}, the paper's thresholds (paper_claims.json).", "", "## Tables", "",
         "| table | points | steady / at max revolutions | grains per point | wall time [h] |", "|---|---|---|---|---|"]
    for name, rows in data.items():
        st = sum(r["status"] == "steady" for r in rows)
        wall = sum(float(r.get("wall_seconds") or 0) for r in rows) / 3600
        grains = sorted({int(float(r["grains"])) for r in rows if r.get("grains")})
        L.append(f"| {name} | {len(rows)} | {st} / {len(rows) - st} | {', '.join(map(str, grains))} | {wall:.2f} |")
    for name, rows in data.items():
        st_file = os.path.join(folder[name], "status.txt")
        per = sum(float(r.get("wall_seconds") or 0) * int(float(r.get("ranks") or 1)) for r in rows) / max(1, len(rows)) / 60
        if rows:
            L.append(f"- {name}: {per:.1f} min of one core per point on average (wall time times ranks)")
        if os.path.isfile(st_file):
            L.append(f"- {open(st_file).read().strip()} (the sweep's own status when the table was collected)")
        figs = sorted(f for f in os.listdir(folder[name]) if f.endswith(".png"))
        if figs:
            rel = os.path.relpath(folder[name], out_dir)
            L.append(f"- {name} figures: " + ", ".join(f"[{f[:-4]}]({rel}/{f})" if rel != "." else f"[{f[:-4]}]({f})" for f in figs))
    if not data:
        L += ["", "No tables yet: run the sweeps of cases/sweeps/ (`python3 tools/sweep.py run ...`) and copy their tables here."]

    dens = {k: v for k, v in data.items() if "density" in k}
    omeg = {k: v for k, v in data.items() if "omega" in k}

    rep = [line for name, rows in data.items() for line in _replicate_lines(name, rows, folder[name])]
    if rep:
        L += ["", "## How far a point's M is reproducible: the same points run again", "",
              "A table's replicates/ folder holds earlier runs of the same points (another trajectory of the same physics: another",
              "build's round-off, or another seed). The difference of a point's steady M between two runs measures the uncertainty",
              "of one point better than its window spread: the bed's slow changes outlast the steady window.", "",
              "| table | replicate | points in both | mean M difference | rms | largest | sd of one point (rms / sqrt 2) | mean window spread | N the same |",
              "|---|---|---|---|---|---|---|---|---|"] + rep
    L += ["", f"## 1. Mixed below D ~ {DT:g}, nearly complete segregation above (Figs. 2a, 3a)", ""]
    for name, rows in dens.items():
        lo = [r for r in rows if r["D"] < DT]
        hi = [r for r in rows if r["D"] >= DT]
        L.append(f"{name}: below D = {DT:g}, {sum(r['M_visible'] >= MIXED for r in lo)} of {len(lo)} points mixed; at D >= {DT:g}, "
                 f"{sum(r['M_visible'] <= SEGREGATED for r in hi)} of {len(hi)} nearly completely segregated.")
        f = plots.fit(rows, analyze, folder[name]) if analyze else None
        for g in (f or {}).get("groups", []):
            gf = g["fit"]
            if gf.get("valid"):
                L.append(f"  Fit at Re_g {g['Re_g']:.4g}: b = {gf['b']:.3f} +- {gf['se_b']:.3f}, c = {gf['c']:.3f} +- {gf['se_c']:.3f} (rms {gf['rms']:.3f}); "
                         f"the fit crosses M = {MIXED:g} at D = {_fmt(_crossing(gf['b'], gf['c'], MIXED), '%.2f')} and {SEGREGATED:g} at D = "
                         f"{_fmt(_crossing(gf['b'], gf['c'], SEGREGATED), '%.2f')} (the paper: about {DT:g}).")
        L += ["", "M_seg is the visible-layer M of the most segregated bed the same positions allow (tumbler-analyze's",
              "lacey_visible_segregated, over the window): the floor of M at this scale; M* = (M - M_seg) / (1 - M_seg).", "",
              "| point | D | M_visible | M_seg | M* | M_3d | verdict on M |", "|---|---|---|---|---|---|---|"]
        for r in sorted(rows, key=lambda r: r["D"]):
            v = _verdict(r["M_visible"], MIXED, SEGREGATED)
            f = r.get("M_visible_segregated", float("nan"))
            star = (r["M_visible"] - f) / (1 - f) if f == f and f < 1 else float("nan")
            L.append(f"| {r['label']} | {r['D']:.2f} | {_fmt(r['M_visible'])} +- {_fmt(r['M_visible_std'], '%.3f')} | {_fmt(f)} | {_fmt(star)} | "
                     f"{_fmt(r['M_3d'])} | {v} |")
        L.append("")

    L += ["## 2. The paper's water pairs at 5 rpm: POM-glass mixed, steel-glass and POM-steel segregated", ""]
    for name, rows in dens.items():
        for label, want in paper["pair_verdicts"].items():
            r = _find(rows, label)
            if r is None:
                L.append(f"- {name}: {label} not run yet")
                continue
            got = _verdict(r["M_visible"], MIXED, SEGREGATED)
            L.append(f"- {name}: {label} (D = {r['D']:.2f}): M = {_fmt(r['M_visible'])}, {got}; the paper: {want} -> "
                     f"{'agrees' if got == want else 'differs'}")
    L += _packing_lines(data, paper["pair_verdicts"], MIXED, SEGREGATED)
    L.append(f"- The dry steel-POM central core ({SEGREGATED:g} < M < {MIXED:g}): the dry reference sweep (paper_dry_5rpm), when its table is here.")

    L += ["", "## 3. Vortices: N = 1 at low D and omega, 2 and 3 at high (Fig. 4a)", ""]
    for name, rows in omeg.items():
        Ds = sorted({round(r["D"], 3) for r in rows})
        rpms = sorted({r["rpm"] for r in rows})
        L += [f"{name}: N (Gamma2 cores of the window-averaged velocity, drum frame, visible layer)", "",
              "| D \\ rpm | " + " | ".join(f"{x:g}" for x in rpms) + " |", "|---" * (len(rpms) + 1) + "|"]
        for D in Ds:
            cells = []
            for w in rpms:
                r = [x for x in rows if round(x["D"], 3) == D and x["rpm"] == w]
                cells.append(_fmt(r[0]["N"], "%.0f") if r else "")
            L.append(f"| {D:g} | " + " | ".join(cells) + " |")
        L.append("")

    L += ["## 4. c log-linear and b bilinear in Re_g (Fig. 3a inset)", "",
          "The paper: c rises with Re_g, linearly in log10(Re_g); b first falls, then rises, two lines in log10(Re_g)",
          "meeting at a critical Re_g. Each fit below is given with its standard error; a trend is read as one only",
          "where it exceeds two of them. A rate's b and c carry the standard errors of its design with the residual",
          "variance pooled over the rates (tumbler-analyze -fit_table), and the lines in log10(Re_g) weigh each rate by",
          "1 / se^2.", ""]
    for name, rows in omeg.items():
        f = plots.fit(rows, analyze, folder[name]) if analyze else None
        if not f:
            L.append(f"{name}: not enough points for the fit yet")
            continue
        groups = sorted(f.get("groups", []), key=lambda g: g["Re_g"])
        if groups:
            L += [f"{name}: M = (1 - c) e^(b (D - 1)) + c per rotation rate (residual standard deviation pooled over the rates, sqrt(sum SSR / sum (n - 2)): {_fmt(f.get('s_pooled'))})", "",
                  "| rpm | Re_g | D values | b | c | rms |", "|---|---|---|---|---|---|"]
            for g in groups:
                gf, near = g["fit"], min(rows, key=lambda r: abs(r["Re_g"] - g["Re_g"]))
                rpm = f"{near['rpm']:g}" if abs(near["Re_g"] - g["Re_g"]) <= 1e-3 * g["Re_g"] else "n/a"
                if gf.get("valid"):
                    L.append(f"| {rpm} | {g['Re_g']:.1f} | {gf.get('n', 0)} | {_fmt(gf.get('b'))} +- {_fmt(g.get('se_b_pooled'))} | "
                             f"{_fmt(gf.get('c'))} +- {_fmt(g.get('se_c_pooled'))} | {_fmt(gf.get('rms'))} |")
                else:
                    L.append(f"| {rpm} | {g['Re_g']:.1f} | {gf.get('n', 0)} | n/a | n/a | n/a |")
            L.append("")
        cl, bl = f.get("c_vs_log10_re", {}), f.get("b_vs_log10_re", {})
        if not cl.get("valid") or not bl.get("valid"):
            L.append(f"{name}: {len(groups)} rotation rates fitted; the lines in log10(Re_g) need more (c: 3, b: 5 rates)")
            continue
        L.append(f"{name}: c = {_fmt(cl.get('c0'))} +- {_fmt(cl.get('se_c0'))} + ({_fmt(cl.get('c1'))} +- {_fmt(cl.get('se_c1'))}) log10(Re_g) "
                 f"(rms {_fmt(cl.get('rms'))}, {cl.get('n', 0)} rates): {_trend(cl.get('c1'), cl.get('se_c1'), 'c')}.")
        below, above = bl.get("slope_below"), bl.get("slope_above")
        turn = below is not None and above is not None and below < 0 < above
        firm = _sign(below, bl.get("se_slope_below")) == -1 and _sign(above, bl.get("se_slope_above")) == 1
        L.append(f"{name}: b = two lines meeting at log10(Re_g) = {_fmt(bl.get('log10_re_break'), '%.2f')} +- {_fmt(bl.get('se_log10_re_break'), '%.2f')}, "
                 f"slopes {_fmt(below)} +- {_fmt(bl.get('se_slope_below'))} below and {_fmt(above)} +- {_fmt(bl.get('se_slope_above'))} above "
                 f"(rms {_fmt(bl.get('rms'))}): below the break {_trend(below, bl.get('se_slope_below'), 'b')}, above it "
                 f"{_trend(above, bl.get('se_slope_above'), 'b')}; the paper's turn (falling, then rising) "
                 + ("is there" if firm else "has the signs but not beyond two standard errors" if turn else "is not there") + ".")

    L += ["", "## 5. Contact-number ratios at the ends of the D range (Fig. 3b)", ""]
    for name, rows in dens.items():
        if not rows:
            continue
        a, b = min(rows, key=lambda r: r["D"]), max(rows, key=lambda r: r["D"])
        for r in ((a, b) if a is not b else (a,)):
            L.append(f"- {name}, D = {r['D']:.2f}: z_hh = {_fmt(r['z_hh'])}, z_ll = {_fmt(r['z_ll'])}, z_hl = {_fmt(r['z_hl'])}")
    L.append("- The paper draws (D, z) = (1, 0) for z_h, z_l and (1, 1) for z_d; a random mixture of two equal halves has 1/4, 1/4, 1/2.")

    for extra in ("fill", "viscosity"):
        for name, rows in data.items():
            if extra in name:
                L += ["", f"## Beyond the paper: {name}", "", "| point | D | M_visible | N | St | gammadot [1/s] |", "|---|---|---|---|---|---|"]
                for r in rows:
                    L.append(f"| {r['label']} | {r['D']:.2f} | {_fmt(r['M_visible'])} | {_fmt(r['N'], '%.0f')} | {_fmt(r['St'], '%.3g')} | "
                             f"{_fmt(r['gammadot'], '%.3g')} |")
                L += ["", _stokes_sentence(name, rows)]
    notes = os.path.join(out_dir, "NOTES.md")
    if os.path.isfile(notes):
        L += ["", open(notes).read().rstrip()]
    path = os.path.join(out_dir, "REPORT.md")
    with open(path, "w") as fh:
        fh.write("\n".join(L) + "\n")
    return path
