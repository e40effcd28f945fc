"""Steady state of a mixing-index series.

A run is steady when M (the visible-layer Lacey index, the paper's measure) has drifted less
than a tolerance over the last K revolutions: the drift is the change of the least-squares line
through the samples of that window, |slope| K, so that noise about a constant level does not count
as drift (its slope estimate shrinks as the window fills) while a series still falling does.
Never before a minimum number of revolutions, and only with a full window of samples.
The steady values are the mean and the standard deviation over the window.
"""
import math


def linear_fit(x, y):
    """Least-squares line y = a + s x: (a, s)."""
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((xi - mx) ** 2 for xi in x)
    if sxx == 0.0:
        return my, 0.0
    s = sum((xi - mx) * (yi - my) for xi, yi in zip(x, y)) / sxx
    return my - s * mx, s


def window_stats(rev, values, start):
    """Mean and standard deviation of the values with rev >= start."""
    w = [v for r, v in zip(rev, values) if r >= start and v == v]
    if not w:
        return float("nan"), float("nan")
    m = sum(w) / len(w)
    sd = math.sqrt(sum((v - m) ** 2 for v in w) / (len(w) - 1)) if len(w) > 1 else 0.0
    return m, sd


def assess(rev, M, window, tolerance, min_revolutions, min_samples=5):
    """Whether the series M(rev) is steady. Returns a dict: steady, drift (over the window), mean,
    std (over the window), window_start, revolutions (the last sample's), samples (in the window)."""
    pts = [(r, m) for r, m in zip(rev, M) if m == m]
    last = pts[-1][0] if pts else 0.0
    start = last - window
    w = [(r, m) for r, m in pts if r >= start - 1e-9]
    out = {"steady": False, "drift": float("nan"), "mean": float("nan"), "std": float("nan"), "window_start": start, "revolutions": last, "samples": len(w)}
    if not pts or len(w) < min_samples or (pts[0][0] > start + 1e-9):
        return out  # no full window yet
    _, s = linear_fit([r for r, _ in w], [m for _, m in w])
    out["drift"] = abs(s) * window
    out["mean"], out["std"] = window_stats([r for r, _ in w], [m for _, m in w], start - 1e-9)
    out["steady"] = last >= min_revolutions - 1e-9 and out["drift"] < tolerance
    return out
