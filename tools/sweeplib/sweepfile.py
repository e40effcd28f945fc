"""The sweep file: a base case plus options for every point, axes and points.

A sweep file is read line by line (``#`` starts a comment; a value with spaces is quoted)::

    name      reduced_density_5rpm          # the sweep's name (folder and table names)
    base      ../reduced_water_steel_pom.opts   # the base case, relative to this file
    set       -drum_rpm 5 -monitor_interval 0.05   # options of every point
    axis      -drum_rpm 5 10 30             # one axis: an option and its values
    point     steel_pom -species_density 7803,1382 -fluid_density 1000
    steady_window       2      # K: revolutions over which M_visible must not drift
    steady_tolerance    0.02   # allowed drift of M_visible over the window
    min_revolutions     3      # never steady before this
    max_revolutions     10     # stop here, steady or not
    chunk_revolutions   1      # the run is continued in chunks; steadiness is tested after each
    snapshots_per_revolution 20   # particle snapshots for the vortex analysis (0: none)

The points are every ``point`` line (or one unnamed point if there is none) times every
combination of the ``axis`` values; a point's options are, in order, the base case, ``set``,
its ``point`` line and its axis values (a later one wins, as on the tumbler command line).
The driver owns -output_dir, -restart, -t_end, -checkpoint_interval and
-output_snapshot_interval; a sweep file that sets them is refused.
"""
import itertools
import os
import re
import shlex
from dataclasses import dataclass, field

OPTION = re.compile(r"^-[A-Za-z_][A-Za-z0-9_]*$")
DRIVER_OPTIONS = ("-output_dir", "-restart", "-t_end", "-checkpoint_interval", "-output_snapshot_interval", "-options_file")
NUMERIC_KEYS = {
    "steady_window": (float, 0.0, False),
    "steady_tolerance": (float, 0.0, False),
    "min_revolutions": (float, 0.0, True),
    "max_revolutions": (float, 0.0, False),
    "chunk_revolutions": (float, 0.0, False),
    "snapshots_per_revolution": (int, 0, True),
}


class SweepError(Exception):
    """A problem with a sweep file, named by file and line."""

    def __init__(self, path, line, msg):
        super().__init__(f"{path}:{line}: {msg}" if line else f"{path}: {msg}")
        self.path, self.line, self.msg = path, line, msg


@dataclass
class Point:
    index: int
    label: str
    options: list  # [(option, value, line)] in command-line order (base case not included)
    lines: list  # source lines that made the point

    def argv(self):
        out = []
        for o, v, _ in self.options:
            out += [o, v]
        return out

    def line_of(self, option):
        ln = None
        for o, _, line in self.options:
            if o == option:
                ln = line
        return ln


@dataclass
class Sweep:
    path: str
    name: str = ""
    base: str = ""
    common: list = field(default_factory=list)  # [(option, value, line)]
    axes: list = field(default_factory=list)  # [(option, [values], line)]
    points: list = field(default_factory=list)  # [(label, [(option, value, line)], line)]
    steady_window: float = 2.0
    steady_tolerance: float = 0.02
    min_revolutions: float = 3.0
    max_revolutions: float = 10.0
    chunk_revolutions: float = 1.0
    snapshots_per_revolution: int = 20

    def expand(self):
        """Every point of the sweep, numbered from 0."""
        pts = self.points or [("", [], 0)]
        combos = list(itertools.product(*[[(o, v, ln) for v in vals] for o, vals, ln in self.axes])) if self.axes else [()]
        out = []
        for label, opts, ln in pts:
            for combo in combos:
                parts = [label] if label else []
                parts += [f"{o.lstrip('-')}={v}" for o, v, _ in combo]
                name = "_".join(parts) if parts else "point"
                lines = sorted({x for x in [ln] + [c[2] for c in combo] if x})
                out.append(Point(len(out), name, list(self.common) + list(opts) + list(combo), lines))
        return out


def _pairs(path, ln, tokens):
    """-opt value -opt value ... -> [(opt, value, line)]."""
    if len(tokens) % 2:
        raise SweepError(path, ln, f"options come in pairs '-option value'; '{tokens[-1]}' has no value")
    out = []
    for o, v in zip(tokens[::2], tokens[1::2]):
        if not OPTION.match(o):
            raise SweepError(path, ln, f"'{o}' is not an option name (expected -name)")
        if o in DRIVER_OPTIONS:
            raise SweepError(path, ln, f"{o} is set by the sweep driver; remove it")
        out.append((o, v, ln))
    return out


def parse(path):
    """Reads and checks a sweep file; raises SweepError naming the file and line."""
    if not os.path.isfile(path):
        raise SweepError(path, 0, "no such sweep file")
    sw = Sweep(path=path)
    seen_labels = {}
    with open(path) as f:
        text = f.read()
    for ln, raw in enumerate(text.splitlines(), 1):
        try:
            tokens = shlex.split(raw, comments=True)
        except ValueError as e:
            raise SweepError(path, ln, f"cannot split the line: {e}")
        if not tokens:
            continue
        key, args = tokens[0], tokens[1:]
        if key == "name":
            if len(args) != 1 or not re.match(r"^[A-Za-z0-9_.-]+$", args[0]):
                raise SweepError(path, ln, "name takes one word of letters, digits, '_', '.', '-'")
            sw.name = args[0]
        elif key == "base":
            if len(args) != 1:
                raise SweepError(path, ln, "base takes one path (the base case file)")
            base = args[0] if os.path.isabs(args[0]) else os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), args[0]))
            if not os.path.isfile(base):
                raise SweepError(path, ln, f"base case '{args[0]}' not found (looked for {base})")
            sw.base = base
        elif key == "set":
            sw.common += _pairs(path, ln, args)
        elif key == "axis":
            if not args:
                raise SweepError(path, ln, "axis needs an option and at least one value")
            if not OPTION.match(args[0]):
                raise SweepError(path, ln, f"'{args[0]}' is not an option name (expected -name)")
            if args[0] in DRIVER_OPTIONS:
                raise SweepError(path, ln, f"{args[0]} is set by the sweep driver; remove it")
            if len(args) < 2:
                raise SweepError(path, ln, f"axis {args[0]} has no values")
            if any(a[0] == args[0] for a in sw.axes):
                raise SweepError(path, ln, f"a second axis over {args[0]}")
            sw.axes.append((args[0], args[1:], ln))
        elif key == "point":
            if not args or OPTION.match(args[0]):
                raise SweepError(path, ln, "point needs a label first: point LABEL -option value ...")
            label = args[0]
            if not re.match(r"^[A-Za-z0-9_.,=+-]+$", label):
                raise SweepError(path, ln, f"point label '{label}': use letters, digits and _.,=+-")
            if label in seen_labels:
                raise SweepError(path, ln, f"point label '{label}' already used on line {seen_labels[label]}")
            seen_labels[label] = ln
            opts = _pairs(path, ln, args[1:])
            if not opts:
                raise SweepError(path, ln, f"point {label} sets no option")
            sw.points.append((label, opts, ln))
        elif key in NUMERIC_KEYS:
            kind, lo, lo_closed = NUMERIC_KEYS[key]
            if len(args) != 1:
                raise SweepError(path, ln, f"{key} takes one number")
            try:
                v = kind(args[0])
            except ValueError:
                raise SweepError(path, ln, f"{key} = '{args[0]}' is not {'an integer' if kind is int else 'a number'}")
            if not (v >= lo if lo_closed else v > lo):
                raise SweepError(path, ln, f"{key} = {args[0]} is out of range: allowed {'[' if lo_closed else '('}{lo}, inf)")
            setattr(sw, key, v)
        else:
            raise SweepError(path, ln, f"unknown key '{key}' (keys: name, base, set, axis, point, {', '.join(NUMERIC_KEYS)})")
    if not sw.name:
        raise SweepError(path, 0, "no 'name' line")
    if not sw.base:
        raise SweepError(path, 0, "no 'base' line (the base case file)")
    if sw.min_revolutions > sw.max_revolutions:
        raise SweepError(path, 0, f"min_revolutions = {sw.min_revolutions} is above max_revolutions = {sw.max_revolutions}")
    if sw.steady_window > sw.max_revolutions:
        raise SweepError(path, 0, f"steady_window = {sw.steady_window} is longer than max_revolutions = {sw.max_revolutions}")
    return sw
