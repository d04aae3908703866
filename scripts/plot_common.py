"""Shared helpers of the scripts/plot_*.py figures: reading the tables `vacts sweep` writes
(docs/model.md §9: results.csv and results.json), marking infeasible regions, saving PNG + SVG.

The scripts read only what the program writes; they never recompute the wrench analysis.
Run them with /usr/bin/python3 (Debian's matplotlib and numpy, see scripts/setup.sh)."""

import csv
import gzip
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# One colour per series, readable in print and by colour-blind readers (Okabe-Ito).
COLORS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"]
INFEASIBLE_STYLE = dict(facecolor="none", edgecolor="0.55", hatch="///", linewidth=0.0)

plt.rcParams.update({
    "figure.dpi": 110,
    "savefig.dpi": 150,
    "font.size": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "legend.fontsize": 8,
    "legend.framealpha": 0.9,
    "svg.hashsalt": "vacts",  # reproducible SVG ids, so regenerated figures diff cleanly
})


def fail(message):
    """Bad input: one line naming what was expected, exit status 2 (the project's rule)."""
    print(f"{os.path.basename(sys.argv[0])}: {message}", file=sys.stderr)
    sys.exit(2)


def command_line(usage, positional, options=None):
    """The command line of a plot script: `positional` arguments and options `--name X [Y ...]`.

    usage: the usage line without "usage: " (script name first). options: {"--name": (count,
    default)}, each taking `count` finite numbers. Returns (positional arguments, {name: value}),
    value a float for count 1, a tuple of floats otherwise, or the default when absent. Anything
    else is bad input: one line, exit status 2."""
    args = sys.argv[1:]
    values = {}
    for name, (count, default) in (options or {}).items():
        values[name] = default
        if name not in args:
            continue
        k = args.index(name)
        given = args[k + 1:k + 1 + count]
        try:
            got = [float(x) for x in given]
        except ValueError:
            got = []
        if len(got) != count or not all(math.isfinite(x) for x in got):
            fail(f"{name} {' '.join(given)}: expected {count} finite number(s); usage: {usage}")
        values[name] = got[0] if count == 1 else tuple(got)
        del args[k:k + 1 + count]
    if len(args) != positional:
        fail(f"usage: {usage}")
    return args, values


def find(node, test):
    """Depth-first search of a JSON document (dicts and lists) for the first dict satisfying
    `test`, or None: the resolved study's sections sit at different depths in results.json and in
    `vacts analyze --json`."""
    if isinstance(node, dict):
        if test(node):
            return node
        for v in node.values():
            r = find(v, test)
            if r is not None:
                return r
    elif isinstance(node, list):
        for v in node:
            r = find(v, test)
            if r is not None:
                return r
    return None


def num(x):
    """A number of the program's JSON: finite doubles, the strings "inf"/"-inf", null for NaN."""
    if x is None:
        return float("nan")
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


def nums(xs):
    return np.array([num(x) for x in xs], dtype=float)


def _number(text):
    """CSV cells: the program writes numbers that read back to the same double; inf/nan allowed."""
    try:
        return float(text)
    except ValueError:
        return text


class Table:
    """A results.csv as columns (numpy arrays for numeric columns, lists of str otherwise)."""

    def __init__(self, directory):
        self.directory = directory
        meta = os.path.join(directory, "results.json")
        self.meta = {}
        if os.path.isfile(meta):
            with open(meta) as fh:
                self.meta = json.load(fh)
        # The table results.json names: results.csv, or results.csv.gz / .zst with `--compress`.
        name = self.meta.get("output", {}).get("file", "results.csv")
        path = os.path.join(directory, name)
        if not os.path.isfile(path):
            fail(f"{path}: missing; expected the output of `vacts sweep STUDY --out {directory}`")
        if name.endswith(".gz"):
            opened = gzip.open(path, "rt", newline="")
        elif name.endswith(".zst"):
            import zstandard  # python3-zstandard (scripts/setup.sh); only for .zst tables
            opened = zstandard.open(path, "rt", newline="")
        else:
            opened = open(path, newline="")
        with opened as fh:
            reader = csv.reader(fh)
            try:
                self.header = next(reader)
            except StopIteration:
                fail(f"{path}:1:1: empty file; expected a header row")
            rows = list(reader)
        for k, row in enumerate(rows):
            if len(row) != len(self.header):
                fail(f"{path}:{k + 2}:1: {len(row)} cells; expected {len(self.header)} (header)")
        self.path = path
        self.n = len(rows)
        self.cols = {}
        for c, name in enumerate(self.header):
            cells = [row[c] for row in rows]
            values = [_number(x) for x in cells]
            if all(isinstance(v, float) for v in values):
                self.cols[name] = np.array(values, dtype=float)
            else:
                self.cols[name] = cells
        for required in ("index", "status", "capacity_margin"):
            if required not in self.cols:
                fail(f"{path}:1:1: no column `{required}`; expected docs/model.md §9 columns")

    def col(self, name):
        if name not in self.cols:
            fail(f"{self.path}:1:1: no column `{name}`; columns are {', '.join(self.header)}")
        return self.cols[name]

    def has(self, name):
        return name in self.cols

    def status_ok(self):
        return np.array([s == "ok" for s in self.cols["status"]])

    def margin(self):
        """Capacity margin (N) with non-ok rows as -inf, so they never win a max."""
        g = np.array(self.cols["capacity_margin"], dtype=float)
        return np.where(self.status_ok() & np.isfinite(g), g, -np.inf)

    def cable_count(self):
        k = 0
        while f"tension_max_{k}" in self.cols:
            k += 1
        return k

    def limits(self, i):
        return self.col(f"limit_{i}")

    def select(self, mask):
        """Indices of the rows where mask holds, in sweep order."""
        return np.nonzero(mask)[0]


def near(a, b, tol=1e-9):
    """Axis values read back exactly, but steps like 0.1 are not exact: compare with a tolerance."""
    return np.abs(np.asarray(a, dtype=float) - b) <= tol * max(1.0, abs(b))


def unique(values):
    """Sorted distinct values of a numeric axis column (values within 1e-9 merged)."""
    out = []
    for v in sorted(set(np.asarray(values, dtype=float).tolist())):
        if not out or abs(v - out[-1]) > 1e-9 * max(1.0, abs(v)):
            out.append(v)
    return out


def shade_infeasible_x(ax, x, bad, label="infeasible (status != ok or margin < 0)"):
    """Hatches the x-ranges where `bad` holds (x sorted): each run spans half a step either side."""
    x = np.asarray(x, dtype=float)
    bad = np.asarray(bad, dtype=bool)
    if x.size == 0 or not bad.any():
        return
    step = np.diff(x)
    half_left = np.concatenate([[step[0] if step.size else 0.5], step]) / 2
    half_right = np.concatenate([step, [step[-1] if step.size else 0.5]]) / 2
    k = 0
    first = True
    while k < x.size:
        if bad[k]:
            j = k
            while j + 1 < x.size and bad[j + 1]:
                j += 1
            ax.axvspan(x[k] - half_left[k], x[j] + half_right[j], zorder=0,
                       label=label if first else None, **INFEASIBLE_STYLE)
            first = False
            k = j + 1
        else:
            k += 1


def shade_negative(ax, label="capacity margin < 0: required wrench outside W_a"):
    """Hatches the half plane y < 0 of a capacity-margin axis, and draws y = 0."""
    lo, hi = ax.get_ylim()
    if lo < 0:
        ax.axhspan(lo, 0, zorder=0, label=label, facecolor="#f7e8e8", edgecolor="#dcb8b8",
                   hatch="\\\\", linewidth=0.0)
        ax.set_ylim(lo, hi)
    ax.axhline(0, color="0.3", lw=0.8)


def finite_limits(ax, values, pad=0.08, floor=None):
    """y-limits from the finite values only (-inf rows are drawn as markers, not lines)."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return
    lo, hi = float(v.min()), float(v.max())
    if floor is not None:
        lo = max(lo, floor)
    span = hi - lo if hi > lo else 1.0
    ax.set_ylim(lo - pad * span, hi + pad * span)


def save(fig, outdir, name):
    """Writes outdir/name.png and outdir/name.svg; returns the PNG path."""
    os.makedirs(outdir, exist_ok=True)
    png = os.path.join(outdir, name + ".png")
    fig.savefig(png, bbox_inches="tight")
    fig.savefig(os.path.join(outdir, name + ".svg"), bbox_inches="tight", metadata={"Date": None})
    plt.close(fig)
    print(png)
    return png


def write_table(path, header, rows):
    """A small CSV summary next to the figure (the full sweep table may be too big to commit)."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for r in rows:
            w.writerow([fmt(x) for x in r])
    print(path)


def fmt(x):
    if isinstance(x, float):
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return f"{x:.6g}"
    return x


def provenance(table):
    """Short caption text naming the study and the program version found in results.json."""
    m = table.meta
    name = None
    for key in ("study", "resolved"):
        if isinstance(m.get(key), dict):
            name = m[key].get("name", name)
    name = name or os.path.basename(os.path.normpath(table.directory))
    version = m.get("version") or m.get("program_version")
    if isinstance(m.get("program"), dict):
        version = version or m["program"].get("version")
    return f"study {name}" + (f", vacts {version}" if version else "")
