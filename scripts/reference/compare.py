#!/usr/bin/python3
"""compare.py STUDY RESULTS_CSV: checks a `vacts sweep` table row by row against vacts_ref.py.

Every row is recomputed (or a seeded random sample of --sample K rows; the seed is printed) by the
independent reference and compared, column by column, with these tolerances:

- tension_min_i, tension_max_i: |diff| <= TOL_T = 1e-9 N + 1e-12 N + 1e-14 |t|. vacts documents
  that each reported end is a feasible tension within 1e-9 N of the boundary (docs/wrench.md,
  tension_tolerance); the reference's bisection bracket is 1e-12 N; 1e-14 |t| covers rounding.
  Each reported end must also lie on the feasible side: not beyond the reference's infeasible
  bracket end by more than 1e-14 |t| (docs/wrench.md: the reported bounds are always feasible).
- capacity_margin: |diff| <= m TOL_T + 1e-12 N. Each facet offset is sum_i t_i (n . v_i) with
  |n . v_i| <= 1 and t_i an interval end, so m ends off by TOL_T move gamma by at most m TOL_T.
  -inf must match exactly.
- thrust_max_j: the reference's fz_hi evaluated at vacts' own t_max of that cable (so the check
  does not inherit the 1e-9 N freedom of t_max), |diff| <= TOL_F = 1e-10 N: both sides do a few
  dozen floating-point operations on numbers of order 10 N (rounding ~1e-14 N); 1e-10 leaves room
  for the attitude's sensitivity near a vertical thrust, and is 10^4 below a 1e-6 N error.
- manipulability: relative |diff| / |ref| <= TOL_W = 1e-9, or both exactly 0 (A of lower rank at
  inclination 0: the pseudo-inverse loses rank). The relative error of a product of singular
  values from numpy's SVD is about eps cond(A): 2.2e-11 for cond(A) = 1e5, the order of the
  largest seen on full-rank rows (printed as "largest cond(A)"); 1e-9 leaves a factor 45.
- axis columns: the reference's own expansion of the sweep, relative 1e-12 (an ulp of a different
  but equivalent formula for from/to/count or from/to/step).
- status (ok / infeasible / error) and every limit_i must be equal; a limit the reference finds
  ambiguous (two constraints crossing within 1e-12 N) accepts either. An empty T_i must be written
  as vacts writes it: tension_min = tension_max = 0, no limit, thrust_max 0.

Exit status: 0 every compared row agrees; 1 some value differs (each such row is printed with both
values); 2 bad input (unreadable or malformed study or table, a study the reference refuses).
"""

import argparse
import math
import os
import sys

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vacts_ref as ref  # noqa: E402

TOL_T_ABS = 1e-9 + 1e-12
TOL_T_REL = 1e-14
TOL_F = 1e-10
TOL_W = 1e-9
TOL_AXIS = 1e-12


def split_line(line):
    """RFC 4180 fields of one CSV line with their 1-based character columns."""
    fields, k, n = [], 0, len(line)
    while True:
        start = k
        if k < n and line[k] == '"':
            k += 1
            buf = []
            while k < n:
                if line[k] == '"':
                    if k + 1 < n and line[k + 1] == '"':
                        buf.append('"')
                        k += 2
                        continue
                    k += 1
                    break
                buf.append(line[k])
                k += 1
            value = "".join(buf)
        else:
            end = line.find(",", k)
            end = n if end < 0 else end
            value = line[k:end]
            k = end
        fields.append((value, start + 1))
        if k >= n:
            return fields
        if line[k] != ",":
            return fields + [(None, k + 1)]
        k += 1


class Table:
    def __init__(self, filename):
        self.filename = filename
        try:
            with open(filename, encoding="utf-8", newline="") as fh:
                text = fh.read()
        except (OSError, UnicodeDecodeError) as err:
            raise ref.BadInput(f"{filename}:1:1: (table): cannot read it ({err})")
        lines = text.split("\n")
        if lines and lines[-1] == "":
            lines.pop()
        if not lines:
            raise ref.BadInput(f"{filename}:1:1: (table): expected a header line, found nothing")
        self.header = [v for v, _ in split_line(lines[0].rstrip("\r"))]
        self.rows = []  # (line number, {column: (value, col)})
        for ln, line in enumerate(lines[1:], start=2):
            fields = split_line(line.rstrip("\r"))
            if len(fields) != len(self.header) or any(v is None for v, _ in fields):
                self.fail(ln, 1, "(row)", f"expected {len(self.header)} fields, found "
                          f"{len(fields)}")
            self.rows.append((ln, dict(zip(self.header, fields))))

    def fail(self, line, col, column, message):
        raise ref.BadInput(f"{self.filename}:{line}:{col}: {column}: {message}")

    def number(self, line, row, column, allow_empty=False):
        value, col = row[column]
        if value == "" and allow_empty:
            return None
        try:
            x = float(value)
        except ValueError:
            self.fail(line, col, column, f"expected a number, found '{value}'")
        if math.isnan(x):
            self.fail(line, col, column, "expected a number, found NaN")
        return x


class Checker:
    def __init__(self, study_name):
        self.study = study_name
        self.worst = {}  # quantity -> (measure, index, vacts, ref, tol)
        self.mismatches = []
        self.max_cond = 0.0

    def record(self, quantity, measure, index, got, want, tol):
        if quantity not in self.worst or measure > self.worst[quantity][0]:
            self.worst[quantity] = (measure, index, got, want, tol)

    def mismatch(self, index, column, got, want, why):
        self.mismatches.append((index, column, got, want, why))

    def close(self, index, column, quantity, got, want, tol, relative=False):
        if got is None or want is None:
            if got != want:
                self.mismatch(index, column, got, want, "one side is empty")
            return
        if math.isinf(want) or math.isinf(got):
            if got != want:
                self.mismatch(index, column, got, want, "infinite on one side only")
            return
        diff = abs(got - want)
        if relative:
            measure = diff / abs(want) if want != 0 else (0.0 if got == 0 else math.inf)
        else:
            measure = diff
        self.record(quantity, measure, index, got, want, tol)
        if not measure <= tol:
            self.mismatch(index, column, got, want,
                          f"{'relative ' if relative else ''}difference {measure:.3g} > {tol:.3g}")


def compare_row(study, table, line, row, index, r, chk):
    m, n = study.shape()
    # Axis columns: the reference's own expansion of the sweep.
    for axis, value in zip(study.axes, study.row_values(index)):
        for col, x in zip(axis.columns(), value if axis.vector else [value]):
            got = table.number(line, row, col)
            tol = TOL_AXIS * max(1.0, abs(x))
            chk.record("axis values", abs(got - x), index, got, x, tol)
            if not abs(got - x) <= tol:
                chk.mismatch(index, col, got, x, "axis value differs from the sweep expansion")
    status = row["status"][0]
    got_status = "error" if status.startswith("error") else status
    if got_status not in ("ok", "infeasible", "error"):
        table.fail(line, row["status"][1], "status", f"expected ok, infeasible or error: ..., "
                   f"found '{status}'")
    if got_status != r["status"]:
        chk.mismatch(index, "status", status, r["status"] + (f": {r['message']}" if r["status"] ==
                                                             "error" else ""), "status differs")
        if "error" in (got_status, r["status"]):
            return r["status"]  # no numbers on one side; otherwise show which cells differ
    if r["status"] == "error":
        for col in table.header[table.header.index("status") + 1:]:
            if row[col][0] != "":
                chk.mismatch(index, col, row[col][0], "", "an error row has empty result fields")
        return "error"
    gamma = table.number(line, row, "capacity_margin")
    chk.close(index, "capacity_margin", "capacity_margin", gamma, r["gamma"],
              m * TOL_T_ABS + 1e-12)
    for i, T in enumerate(r["cables"]):
        cols = (f"tension_min_{i}", f"tension_max_{i}", f"limit_{i}")
        tmin = table.number(line, row, cols[0])
        tmax = table.number(line, row, cols[1])
        limit = row[cols[2]][0]
        if T is None:
            if not (tmin == 0 and tmax == 0 and limit == ""):
                chk.mismatch(index, cols[1], f"[{tmin}, {tmax}] {limit}", "empty T",
                             "the reference finds no feasible tension")
            continue
        if tmin == 0 and tmax == 0 and limit == "" and T["tmax"] > 0:
            chk.mismatch(index, cols[1], "empty T", f"[{T['tmin']!r}, {T['tmax']!r}] "
                         f"{T['limit']}", "vacts finds no feasible tension, the reference does")
            continue
        for col, got, want in ((cols[0], tmin, T["tmin"]), (cols[1], tmax, T["tmax"])):
            chk.close(index, col, "tension", got, want, TOL_T_ABS + TOL_T_REL * abs(want))
        # vacts reports feasible ends (docs/wrench.md): they must not lie beyond the reference's
        # infeasible bracket end, up to rounding.
        for col, got, bad, sign in ((cols[0], tmin, T["bad_lo"], -1.0),
                                    (cols[1], tmax, T["bad"], 1.0)):
            if bad is not None:
                beyond = sign * (got - bad)
                chk.record("feasible side (beyond the boundary)", beyond, index, got, bad,
                           TOL_T_REL * abs(bad))
                if beyond > TOL_T_REL * abs(bad):
                    chk.mismatch(index, col, got, bad, "vacts' end lies past the reference's "
                                 "first infeasible tension")
        chk.record("pieces", T["pieces"], index, None, None, None)
        if limit != T["limit"] and not T["ambiguous"]:
            chk.mismatch(index, cols[2], limit, T["limit"], "limit differs")
    for j in range(n):
        col = f"thrust_max_{j}"
        got = table.number(line, row, col)
        i = next(k for k, Q in enumerate(r["models"]) if Q["quad"] == j)
        T = r["cables"][i]
        if T is None:
            if got != 0:
                chk.mismatch(index, col, got, 0.0, "empty T is written as thrust_max 0")
            continue
        tmax_vacts = table.number(line, row, f"tension_max_{i}")
        if tmax_vacts == 0 and row[f"limit_{i}"][0] == "":
            continue  # vacts' empty T: reported with the tensions
        chk.close(index, col, "thrust_max (at vacts' t_max)", got,
                  ref.thrust_at(r, i, tmax_vacts), TOL_F)
    w = table.number(line, row, "manipulability", allow_empty=True)
    if w is not None and w == 0 and r["manipulability"] == 0:
        chk.record("manipulability (relative)", 0.0, index, w, 0.0, TOL_W)
    else:
        chk.close(index, "manipulability", "manipulability (relative)", w, r["manipulability"],
                  TOL_W, relative=True)
    if r["manipulability"] != 0:  # rows where A has full rank
        chk.max_cond = max(chk.max_cond, r["cond_A"])
    return r["status"]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study")
    ap.add_argument("results_csv")
    ap.add_argument("--sample", type=int, default=0,
                    help="compare a seeded random sample of K rows (0: every row)")
    ap.add_argument("--seed", type=int, default=20261215, help="seed of the sample")
    ap.add_argument("--rows", help="compare only these comma-separated row indices")
    ap.add_argument("--partial", action="store_true",
                    help="the table may hold only some rows (a shard of `vacts sweep --shard`)")
    ap.add_argument("--show", type=int, default=20, help="mismatches to print")
    args = ap.parse_args(argv)
    name = os.path.basename(args.study)
    try:
        study = ref.Study(args.study)
        table = Table(args.results_csv)
        expected = ref.header(study, *study.shape())
        if table.header != expected:
            bad = next((k for k, (a, b) in enumerate(zip(table.header, expected)) if a != b),
                       min(len(table.header), len(expected)))
            table.fail(1, 1, "(header)", f"expected the columns of docs/model.md §9 for this study "
                       f"({len(expected)} columns); column {bad + 1} is "
                       f"'{table.header[bad] if bad < len(table.header) else '(missing)'}', "
                       f"expected '{expected[bad] if bad < len(expected) else '(none)'}'")
        by_index = {}
        for line, row in table.rows:
            idx_text, col = row["index"]
            if not idx_text.isdigit() or not int(idx_text) < study.rows:
                table.fail(line, col, "index", f"expected a row index in [0, {study.rows - 1}], "
                           f"found '{idx_text}'")
            if int(idx_text) in by_index:
                table.fail(line, col, "index", f"row {idx_text} appears twice")
            by_index[int(idx_text)] = (line, row)
        if not by_index:
            table.fail(2, 1, "(rows)", "expected at least one row")
        # A whole table has every row of the expansion, in order (a shard: --partial).
        order = [int(row["index"][0]) for _, row in table.rows]
        if not args.partial and order != list(range(study.rows)):
            bad = next((k for k, i in enumerate(order) if i != k), len(order))
            line = table.rows[bad][0] if bad < len(order) else len(order) + 2
            table.fail(line, 1, "index", f"expected rows 0..{study.rows - 1} in order (the sweep "
                       f"expands to {study.rows} rows), found "
                       f"{'row ' + str(order[bad]) if bad < len(order) else 'the end of the table'}")
        indices = sorted(by_index)
        sampled = ""
        if args.rows:
            try:
                wanted = sorted({int(x) for x in args.rows.split(",")})
            except ValueError:
                raise ref.BadInput(f"--rows: expected comma-separated row indices, found "
                                   f"'{args.rows}'")
            missing = [k for k in wanted if k not in by_index]
            if missing:
                raise ref.BadInput(f"--rows: row {missing[0]} is not in {args.results_csv}")
            indices, sampled = wanted, ", the rows asked for"
        elif args.sample and args.sample < len(indices):
            rng = np.random.default_rng(args.seed)
            indices = sorted(rng.choice(indices, size=args.sample, replace=False).tolist())
            sampled = f", a random sample (seed {args.seed})"
        chk = Checker(name)
        statuses = {}
        for idx, r in zip(indices, ref.analyze_rows(study, indices)):
            line, row = by_index[idx]
            s = compare_row(study, table, line, row, idx, r, chk)
            statuses[s] = statuses.get(s, 0) + 1
    except (ref.BadInput, ref.Unsupported) as err:
        kind = "unsupported by the reference: " if isinstance(err, ref.Unsupported) else ""
        print(f"compare: {kind}{err}", file=sys.stderr)
        return 2

    print(f"{name}: {len(indices)} of {study.rows} rows compared{sampled} "
          f"({len(by_index)} in the table); reference status: "
          + ", ".join(f"{k} {v}" for k, v in sorted(statuses.items())))
    print(f"  {'quantity':<32} {'worst':>10} {'tolerance':>10}  row  vacts / reference")
    for q, (measure, idx, got, want, tol) in sorted(chk.worst.items()):
        if q == "pieces":
            print(f"  {'most pieces of one T_i':<32} {measure:>10d} {'':>10}  {idx}")
            continue
        print(f"  {q:<32} {measure:>10.3g} {tol:>10.3g}  {idx}  {got!r} / {want!r}")
    print(f"  largest cond(A) where A has full rank: {chk.max_cond:.3g}")
    if chk.mismatches:
        rows = sorted({m[0] for m in chk.mismatches})
        print(f"MISMATCH in {len(rows)} row(s) of {name} ({len(chk.mismatches)} value(s)):")
        for idx, col, got, want, why in chk.mismatches[:args.show]:
            print(f"  {name} row {idx} {col}: vacts {got!r}, reference {want!r} ({why})")
        return 1
    print(f"{name}: every compared row agrees")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
