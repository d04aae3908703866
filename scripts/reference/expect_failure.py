#!/usr/bin/python3
"""Negative test of compare.py: it must reject a table that is wrong by a little.

expect_failure.py STUDY CSV --out BAD_CSV --row R --column C (--add X | --scale F | --set V | --drop)
                  [--expect 1] [--mention TEXT] [compare options...]

Copies CSV to BAD_CSV with one cell changed (row index R, column C: plus X, times F, or replaced
by the text V; or the whole row removed), runs compare.py on it and succeeds only when compare exits with --expect
(default 1: mismatch) and its output mentions TEXT (default "row R C" for a mismatch), so that the
test fails if compare.py accepts a wrong table or rejects it for another reason.
"""

import argparse
import contextlib
import io
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare  # noqa: E402


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study")
    ap.add_argument("csv")
    ap.add_argument("--out", required=True)
    ap.add_argument("--row", type=int, required=True)
    ap.add_argument("--column", required=True)
    change = ap.add_mutually_exclusive_group(required=True)
    change.add_argument("--add", type=float)
    change.add_argument("--scale", type=float)
    change.add_argument("--set")
    change.add_argument("--drop", action="store_true", help="remove the row instead")
    ap.add_argument("--expect", type=int, default=1)
    ap.add_argument("--mention")
    args, rest = ap.parse_known_args(argv)

    with open(args.csv, encoding="utf-8", newline="") as fh:
        lines = fh.read().split("\n")
    header = [v for v, _ in compare.split_line(lines[0])]
    if args.column not in header:
        print(f"expect_failure: no column '{args.column}' in {args.csv}", file=sys.stderr)
        return 2
    col = header.index(args.column)
    for k, line in enumerate(lines[1:], start=1):
        fields = [v for v, _ in compare.split_line(line)] if line else []
        if fields and fields[0] == str(args.row) and args.drop:
            old, new = "(row)", "(removed)"
            del lines[k]
            break
        if fields and fields[0] == str(args.row):
            old = fields[col]
            if args.set is not None:
                new = args.set
            elif args.add is not None:
                new = repr(float(old) + args.add)
            else:
                new = repr(float(old) * args.scale)
            fields[col] = new
            lines[k] = ",".join(f'"{f}"' if ("," in f or '"' in f) else f for f in fields)
            break
    else:
        print(f"expect_failure: no row {args.row} in {args.csv}", file=sys.stderr)
        return 2
    with open(args.out, "w", encoding="utf-8", newline="") as fh:
        fh.write("\n".join(lines))
    print(f"row {args.row} {args.column}: '{old}' -> '{new}'")

    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        rc = compare.main([args.study, args.out] + rest)
    text = out.getvalue()
    print(text, end="")
    mention = args.mention if args.mention is not None else f"row {args.row} {args.column}"
    if rc != args.expect or mention not in text:
        print(f"expect_failure: FAILED: compare.py exited {rc} (expected {args.expect})"
              f"{'' if mention in text else f' and did not mention {mention!r}'}")
        return 1
    print(f"expect_failure: compare.py exited {rc} as expected and named '{mention}'")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
