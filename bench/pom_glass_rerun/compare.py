"""The paper-scale POM-glass point (water, 5 rpm) before and after the issue-24 fixes, side by side.
usage: compare.py OLD_SERIES.csv NEW_SERIES.csv OUT_DIR
Writes compare.md (per revolution: M_visible, the largest grain Reynolds number and, for the new
series, its 99th percentile, the liquid's kinetic energy, the continuity residual) and compare.png."""
import csv, math, sys

old_f, new_f, out = sys.argv[1:4]
RHO_F, MU, D = 1000.0, 1e-3, 0.002
VT_HEAVY = 0.2521  # glass, gidaspow_cfdem, the start-up line's terminal velocity [m/s]
RE_BOUND = 1.5 * RHO_F * VT_HEAVY * D / MU


def load(f):
    return [r for r in csv.DictReader(open(f)) if float(r["t"]) > 0]


def per_rev(rows):
    out = {}
    for r in rows:
        k = int(float(r["revolutions"]))
        out.setdefault(k, []).append(r)
    return out


old, new = load(old_f), load(new_f)
o, n = per_rev(old), per_rev(new)
with open(f"{out}/compare.md", "w") as f:
    f.write("# Paper-scale POM-glass in water at 5 rpm: before and after the issue-24 fixes\n\n")
    f.write("Per revolution of turning (rows of the time series, every 0.1 s). Bound on the grain Reynolds number: 1.5 times the\n")
    f.write(f"heavier species' terminal value, 1.5 x {RHO_F * VT_HEAVY * D / MU:.0f} = {RE_BOUND:.0f}. Regenerate: `python3 compare.py OLD NEW .`\n\n")
    f.write("| revolution | M_vis before | M_vis after | Re max before | Re max after | Re p99 after | rows above the bound before / after | liquid KE before [J] | after [J] | continuity before [1/s] | after [1/s] |\n")
    f.write("|---|---|---|---|---|---|---|---|---|---|---|\n")
    for k in sorted(set(o) | set(n)):
        a, b = o.get(k, []), n.get(k, [])
        def mean(rs, c):
            return sum(float(r[c]) for r in rs) / len(rs) if rs else float("nan")
        def mx(rs, c):
            return max((float(r[c]) for r in rs), default=float("nan"))
        above = lambda rs: sum(float(r["max_grain_reynolds"]) > RE_BOUND for r in rs)
        p99 = mx(b, "grain_reynolds_p99") if b and "grain_reynolds_p99" in b[0] else float("nan")
        f.write(f"| {k}-{k + 1} | {mean(a, 'lacey_visible'):.3f} | {mean(b, 'lacey_visible'):.3f} | {mx(a, 'max_grain_reynolds'):.0f} | {mx(b, 'max_grain_reynolds'):.0f} | {p99:.0f} | "
                f"{above(a)} of {len(a)} / {above(b)} of {len(b)} | {mean(a, 'fluid_kinetic_energy'):.2e} | {mean(b, 'fluid_kinetic_energy'):.2e} | "
                f"{mean(a, 'continuity_residual'):.1e} | {mean(b, 'continuity_residual'):.1e} |\n")
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for rows, lab in ((old, "before"), (new, "after")):
        rv = [float(r["revolutions"]) for r in rows]
        ax[0].plot(rv, [float(r["lacey_visible"]) for r in rows], lw=0.8, label=lab)
        ax[1].semilogy(rv, [max(float(r["max_grain_reynolds"]), 1e-3) for r in rows], lw=0.6, label=f"max, {lab}")
    ax[1].semilogy([float(r["revolutions"]) for r in new], [max(float(r["grain_reynolds_p99"]), 1e-3) for r in new], lw=0.6, label="p99, after")
    ax[1].axhline(RE_BOUND, ls="--", c="k", lw=0.8, label="1.5 x terminal (glass)")
    ax[0].axhline(0.32, ls=":", c="grey", lw=0.8)
    ax[0].set_ylabel("M_visible")
    ax[1].set_ylabel("grain Reynolds number")
    ax[1].set_xlabel("revolutions")
    ax[0].legend(fontsize=7)
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{out}/compare.png", dpi=120)
except ImportError:
    pass
print(f"wrote {out}/compare.md")
