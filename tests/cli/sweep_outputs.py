#!/usr/bin/python3
"""Output options of `vacts sweep` (docs/model.md §14) through the real program, each checked
against the full table computed without options and selected here with pandas (an independent
implementation of the filter, the columns and the top-N).

Usage: sweep_outputs.py SCENARIO VACTS WORKDIR STUDY [MPIEXEC]
  options  every option alone and combined: the rows and bytes pandas selects from the full table
  compress results.csv.gz and results.csv.zst: pandas reads each as it is; the same decompressed
           bytes as the plain table (Python's gzip and zstandard modules, not vacts' reader); the
           plotting scripts' reader (scripts/plot_common.py) gives the plain table's columns
  resume   SIGINT mid-run then --resume, per option: the same table (gzip, zstd: a valid
           multi-member / multi-frame file with the same decompressed bytes); other options on
           resume are refused
  merge    3 shards merged, per option: the table of one process (top-N: the best N of all rows);
           with MPIEXEC, `mpirun -np 2` too
  digits   --digits 4 / output.digits: axes exact, quantities correctly rounded (against Python's
           own rounding), pandas reads floats; the filter and top-N act on the full values; resume
           and merge (and MPI ranks) with equal digits, refused with different ones
  bad      bad options in a study file and on the command line: exit 2, FILE:LINE:COLUMN
  continuation
           --continuation / analysis.continuation (docs/model.md §11b): one table whatever the
           threads, chunks, shards (and MPI ranks) or SIGINT + --resume; resume and merge refused
           with and without it mixed; against the default table (pandas): only the tension ends
           and what depends on them differ, within the tension tolerance; block starts identical
"""
import gzip
import io
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import zstandard

scenario, vacts, work, study = sys.argv[1:5]
mpiexec = sys.argv[5] if len(sys.argv) > 5 else ""
os.environ.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")  # CI runs as root
work = os.path.join(work, scenario)
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)


def run(*args, env=None, expect=0):
    p = subprocess.run([vacts, "sweep", study, "--no-progress", *args], capture_output=True,
                       text=True, env=env, timeout=120)
    if p.returncode != expect:
        sys.exit(f"vacts sweep {' '.join(args)}: exit {p.returncode}, expected {expect}\n"
                 f"{p.stdout}{p.stderr}")
    return p


def unzstd(data):
    """Every frame of `data`, each required whole (a cut frame is an error, not fewer bytes)."""
    out = []
    while data:
        d = zstandard.ZstdDecompressor().decompressobj()
        out.append(d.decompress(data))
        check(d.eof, "a zstd frame is cut short")
        data = d.unused_data
    return b"".join(out)


def table_bytes(folder):
    for name in ("results.csv", "results.csv.gz", "results.csv.zst"):
        path = os.path.join(folder, name)
        if os.path.exists(path):
            data = open(path, "rb").read()
            if name.endswith(".gz"):
                return gzip.decompress(data)
            return unzstd(data) if name.endswith(".zst") else data
    sys.exit(f"{folder}: no table")


def check(cond, what):
    if not cond:
        sys.exit("FAILED: " + what)


def interrupt_mid_run(d, args):
    """Starts `vacts sweep --out d ARGS` slowed down (15 ms per 50-row chunk, 2 threads), sends
    SIGINT once 1000 rows are checkpointed, checks exit 130 with the run stopped mid-way and
    returns the rows checkpointed."""
    env = dict(os.environ, VACTS_TEST_CHUNK_DELAY_MS="15")
    cmd = [vacts, "sweep", study, "--no-progress", "--out", d, "--threads", "2",
           "--chunk-rows", "50", "--checkpoint-interval", "0", *args]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    ck = os.path.join(d, "results.checkpoint.json")
    t0 = time.time()
    while time.time() - t0 < 60:
        try:
            if json.load(open(ck))["rows_done"] >= 1000:
                break
        except (OSError, ValueError, KeyError):
            pass
        time.sleep(0.01)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    interrupt_mid_run.stderr = err.decode()  # the resume hint, for the scenarios that check it
    check(p.returncode == 130, f"{d}: interrupted run exit {p.returncode}")
    done = json.load(open(ck))["rows_done"]
    check(0 < done < 7790, f"{d}: stopped mid-run ({done} rows)")
    return done


def shards_and_ranks(name, args, ref, mpi):
    """Sweeps the study as 3 shards with ARGS, merges them (`vacts merge`) and, with `mpi` and
    mpiexec, as 2 MPI ranks; checks that both give the table of one run in `ref`. The shards stay
    in name_s0..2; returns the merged folder."""
    dirs = []
    for i in range(3):
        s = os.path.join(work, f"{name}_s{i}")
        run("--out", s, "--shard", f"{i}/3", *args)
        dirs.append(s)
    m = os.path.join(work, name + "_merged")
    p = subprocess.run([vacts, "merge", *dirs, "--out", m], capture_output=True, text=True)
    check(p.returncode == 0, f"{name}: merge: {p.stderr}")
    check(table_bytes(m) == table_bytes(ref), f"{name}: merged table differs from one run")
    if mpi and mpiexec:
        r = os.path.join(work, name + "_mpi")
        q = subprocess.run(["timeout", "-s", "KILL", "60", mpiexec, "-q", "--oversubscribe",
                            "-np", "2", vacts, "sweep", study, "--no-progress", "--out", r,
                            "--threads", "1", "--chunk-rows", "97", *args],
                           capture_output=True, text=True)
        check(q.returncode == 0, f"{name}: mpirun: {q.stderr}")
        check(table_bytes(r) == table_bytes(ref), f"{name}: 2 MPI ranks differ")
    return m


FILTER = "capacity_margin > 0.2 and status == ok and cables[*].inclination <= 60"
OPTIONS = {
    "filter": ["--filter", FILTER],
    "columns": ["--columns", "winch.drum_radius,capacity_margin,limit_0"],
    "top_max": ["--top", "capacity_margin:25"],
    "top_min": ["--top", "manipulability:7:min"],
    "gzip": ["--compress", "gzip"],
    "zstd": ["--compress", "zstd"],
    "all": ["--filter", "status != error and manipulability < 1000", "--columns",
            "capacity_margin,cables[*].inclination", "--top", "capacity_margin:10",
            "--compress", "gzip"],
}


def expected(full_bytes, name):
    """The table with the options of OPTIONS[name], selected by pandas from the full table."""
    text = full_bytes.decode()
    lines = text.splitlines(keepends=True)
    header, rows = lines[0], lines[1:]
    df = pd.read_csv(io.StringIO(text), keep_default_na=False, na_values=[""])
    mask = pd.Series(True, index=df.index)
    if name == "filter":
        mask = (df.capacity_margin > 0.2) & (df.status == "ok") & (df["cables[*].inclination"] <= 60)
    if name == "all":
        mask = (~df.status.str.startswith("error")) & (df.manipulability < 1000)
    sel = df[mask]
    top = {"top_max": ("capacity_margin", 25, False), "top_min": ("manipulability", 7, True),
           "all": ("capacity_margin", 10, False)}.get(name)
    if top:
        col, n, ascending = top
        sel = sel[sel[col].notna()]
        sel = sel.sort_values([col, "index"], ascending=[ascending, True], kind="stable").head(n)
        sel = sel.sort_index()
    cols = header.rstrip("\n").split(",")
    keep = list(range(len(cols)))
    if name == "columns":
        keep = [0] + [cols.index(c) for c in ("winch.drum_radius", "capacity_margin", "limit_0")]
    if name == "all":
        keep = [0] + [cols.index(c) for c in ("capacity_margin", "cables[*].inclination")]
    out = [",".join(cols[k] for k in keep) + "\n"]
    for i in sel.index:  # the study has no error rows: no quoted fields, split on commas
        f = rows[i].rstrip("\n").split(",")
        out.append(",".join(f[k] for k in keep) + "\n")
    return "".join(out).encode(), len(sel)


full_dir = os.path.join(work, "full")
run("--out", full_dir, "--threads", "2")
full = open(os.path.join(full_dir, "results.csv"), "rb").read()
check("output" not in json.load(open(os.path.join(full_dir, "results.json"))),
      "a default results.json has no output section")

if scenario == "options":
    for name, args in OPTIONS.items():
        d = os.path.join(work, name)
        run("--out", d, *args)
        want, nrows = expected(full, name)
        got = table_bytes(d)
        check(got == want, f"{name}: the table differs from pandas' selection of the full one "
                           f"({len(got)} vs {len(want)} bytes)")
        meta = json.load(open(os.path.join(d, "results.json")))
        o = meta["output"]
        check(o["rows_written"] == nrows and o["rows_computed"] == meta["study"]["rows"],
              f"{name}: results.json output {o}")
        check(meta["rows"]["total"] == meta["study"]["rows"], f"{name}: counts of every row")
        print(f"{name}: {nrows} rows, {len(got)} bytes: as pandas selects them")
    check(0 < expected(full, "filter")[1] < full.count(b"\n") - 1, "the filter keeps some rows")
    # The same options from the study's output: section (top level) give the same table.
    with open(study) as f:
        text = f.read()
    spec = os.path.join(work, "with_output.yaml")
    with open(spec, "w") as f:
        f.write(text + "\noutput:\n  filter: \"" + FILTER + "\"\n  columns: [winch.drum_radius]\n"
                "  top: {by: capacity_margin, n: 5}\n  compress: zstd\n")
    p = subprocess.run([vacts, "sweep", spec, "--no-progress", "--out", os.path.join(work, "st")],
                       capture_output=True, text=True)
    check(p.returncode == 0, "study output section: " + p.stderr)
    q = subprocess.run([vacts, "sweep", study, "--no-progress", "--out", os.path.join(work, "cl"),
                        "--filter", FILTER, "--columns", "winch.drum_radius", "--top",
                        "capacity_margin:5", "--compress", "zstd"], capture_output=True, text=True)
    check(q.returncode == 0, q.stderr)
    check(table_bytes(os.path.join(work, "st")) == table_bytes(os.path.join(work, "cl")),
          "the study's output: section and the same command-line options give the same table")
    # The command line overrides the study key by key.
    r = subprocess.run([vacts, "sweep", spec, "--no-progress", "--out", os.path.join(work, "ov"),
                        "--compress", "none", "--top", "capacity_margin:3"],
                       capture_output=True, text=True)
    check(r.returncode == 0, r.stderr)
    check(os.path.exists(os.path.join(work, "ov", "results.csv")) and
          table_bytes(os.path.join(work, "ov")).count(b"\n") == 4, "--compress/--top override")

elif scenario == "compress":
    for kind, file, magic, unpack in (("gzip", "results.csv.gz", b"\x1f\x8b", gzip.decompress),
                                      ("zstd", "results.csv.zst", b"\x28\xb5\x2f\xfd", unzstd)):
        d = os.path.join(work, kind)
        # 2 threads, small chunks and a checkpoint after every chunk: many members / frames.
        run("--out", d, "--compress", kind, "--threads", "2", "--chunk-rows", "300",
            "--checkpoint-interval", "0")
        path = os.path.join(d, file)
        data = open(path, "rb").read()
        check(data[:len(magic)] == magic, f"{kind} magic")
        check(json.load(open(os.path.join(d, "results.json")))["output"]["compress"] == kind,
              f"{kind}: results.json output.compress")
        a = pd.read_csv(path)  # compression inferred from the name, as a user would read it
        b = pd.read_csv(os.path.join(full_dir, "results.csv"))
        pd.testing.assert_frame_equal(a, b)
        check(unpack(data) == full, f"{kind}: same decompressed bytes")
        members = data.count(magic)
        print(f"{kind}: {len(full)} -> {len(data)} bytes ({len(full) / len(data):.1f}x), "
              f"~{members} members; pandas reads it")
        check(len(data) * 2 < len(full) and members > 1, f"{kind}: at least 2x smaller, members")
        # The plotting scripts read the table results.json names (scripts/plot_common.py).
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                        "scripts"))
        import plot_common
        got, want = plot_common.Table(d), plot_common.Table(full_dir)
        same = [np.array_equal(got.cols[c], want.cols[c], equal_nan=True)
                if isinstance(want.cols[c], np.ndarray) else got.cols[c] == want.cols[c]
                for c in want.header]
        check(got.path.endswith(file) and got.header == want.header and got.n == want.n and
              all(same), f"{kind}: plot_common.Table reads the table as the plain one")

elif scenario == "resume":
    for name in ("filter", "top_max", "gzip", "zstd", "all"):
        args = OPTIONS[name]
        ref = os.path.join(work, name + "_ref")
        run("--out", ref, *args)
        d = os.path.join(work, name)
        done = interrupt_mid_run(d, args)
        if name in ("gzip", "all"):
            part = open(os.path.join(d, "results.csv.gz.partial"), "rb").read()
            gzip.decompress(part)  # the bytes up to the checkpoint are a complete gzip file
        if name == "zstd":
            unzstd(open(os.path.join(d, "results.csv.zst.partial"), "rb").read())  # frames whole
        # Other options than the unfinished sweep's: refused.
        bad = run("--out", d, "--resume", "--top", "capacity_margin:3", expect=2)
        check("differ" in bad.stderr, f"{name}: resume with other options: {bad.stderr}")
        run("--out", d, "--resume", *args)
        check(table_bytes(d) == table_bytes(ref), f"{name}: resumed table differs")
        meta = json.load(open(os.path.join(d, "results.json")))
        check(meta["resumed"] and meta["output"] == json.load(
            open(os.path.join(ref, "results.json")))["output"], f"{name}: results.json output")
        if name in ("gzip", "zstd", "all"):
            file, magic = (("results.csv.zst", b"\x28\xb5\x2f\xfd") if name == "zstd" else
                           ("results.csv.gz", b"\x1f\x8b\x08"))
            members = open(os.path.join(d, file), "rb").read().count(magic)
            print(f"{name}: resumed after {done} rows, with ~{members} members")
        else:
            print(f"{name}: resumed after {done} rows: same table")

elif scenario == "merge":
    for name, args in OPTIONS.items():
        whole = os.path.join(work, name + "_whole")
        run("--out", whole, *args)
        m = shards_and_ranks(name, args, whole, name in ("top_max", "all"))
        mo = json.load(open(os.path.join(m, "results.json")))["output"]
        wo = json.load(open(os.path.join(whole, "results.json")))["output"]
        check(mo == wo, f"{name}: merged output {mo} vs {wo}")
        print(f"{name}: 3 shards merged{' and 2 ranks' if mpiexec and name in ('top_max', 'all') else ''}: the table of one run")
    # Shards with different options are refused.
    p = subprocess.run([vacts, "merge", os.path.join(work, "filter_s0"),
                        os.path.join(work, "columns_s1"), os.path.join(work, "filter_s2"),
                        "--out", os.path.join(work, "mixed")], capture_output=True, text=True)
    check(p.returncode == 2 and "output options" in p.stderr, "mixed options: " + p.stderr)

elif scenario == "bad":
    with open(study) as f:
        text = f.read()
    cases = [
        ("output:\n  columns: [index, nope]\n", r":\d+:20: output.columns: unknown column 'nope'"),
        ("output:\n  filter: \"capacity_margin >< 0\"\n", r":\d+:29: output.filter: expected a num"),
        ("output:\n  filter: capacity_margin > 0 or status == ok\n",
         r":\d+:31: output.filter: expected 'and'"),
        ("output:\n  filter: status == fine\n", r":\d+:11: output.filter: expected a status"),
        ("output:\n  filter: drum > 0\n", r":\d+:11: output.filter: unknown column 'drum'"),
        ("output:\n  top: {by: capacity_margin, n: 0}\n", r":\d+:\d+: output.top.n: "),
        ("output:\n  top: {by: status, n: 3}\n", r":\d+:\d+: output.top.by: expected a numeric column"),
        ("output:\n  top: {by: capacity_margin, n: -2}\n", r":\d+:\d+: output.top.n: "),
        ("output:\n  compress: zip\n", r":\d+:\d+: output.compress: "),
        ("output:\n  colums: [index]\n", r":\d+:3: output.colums: unknown key 'colums'"),
        ("output:\n  digits: 3.5\n", r":\d+:11: output.digits: expected an integer in \[1, 17\]"),
        ("output:\n  digits: 0\n", r":\d+:11: output.digits: expected an integer in \[1, 17\]"),
        ("output:\n  digits: 18\n", r":\d+:11: output.digits: expected an integer in \[1, 17\]"),
        ("output:\n  digits: abc\n", r":\d+:11: output.digits: expected an integer in \[1, 17\]"),
        ("output:\n  digits: \"4\"\n", r":\d+:11: output.digits: expected an integer in \[1, 17\]"),
    ]
    for k, (section, pattern) in enumerate(cases):
        path = os.path.join(work, f"bad{k}.yaml")
        with open(path, "w") as f:
            f.write(text + "\n" + section)
        p = subprocess.run([vacts, "sweep", path, "--no-progress", "--out",
                            os.path.join(work, f"o{k}")], capture_output=True, text=True)
        line = p.stderr.strip()
        check(p.returncode == 2 and re.search(re.escape(path) + pattern, line),
              f"{section!r}: exit {p.returncode}, {line!r} !~ {pattern}")
        check(not os.path.exists(os.path.join(work, f"o{k}")), "no output folder on bad input")
    flags = [
        (["--columns", "index,,capacity_margin"], r"^--columns:1:7: output.columns"),
        (["--columns", "capacity"], r"^--columns:1:1: output.columns: unknown column"),
        (["--filter", "capacity_margin >"], r"^--filter:1:18: output.filter: expected a number"),
        (["--filter", "limit_0 == rope"], r"^--filter:1:1: output.filter: expected a limit"),
        (["--filter", "capacity_margin == ok"], r"^--filter:1:1: output.filter: column "),
        (["--top", "capacity_margin:0"], r"^--top:1:1: output.top: expected COLUMN:N"),
        (["--top", "capacity_margin"], r"^--top:1:1: output.top: expected COLUMN:N"),
        (["--top", "capacity_margin:4:best"], r"^--top:1:1: output.top: expected COLUMN:N"),
        (["--top", "nope:4"], r"^--top:1:1: output.top.by: unknown column"),
        (["--compress", "zip"], r"^--compress:1:1: output.compress: expected none, gzip or zstd"),
        (["--digits", "0"], r"^--digits:1:1: output.digits: expected an integer in \[1, 17\]"),
        (["--digits", "18"], r"^--digits:1:1: output.digits: expected an integer in \[1, 17\]"),
        (["--digits", "abc"], r"^--digits:1:1: output.digits: expected an integer in \[1, 17\]"),
        (["--digits", "3.5"], r"^--digits:1:1: output.digits: expected an integer in \[1, 17\]"),
        (["--digits", ""], r"^--digits:1:1: output.digits: expected an integer in \[1, 17\]"),
    ]
    for k, (args, pattern) in enumerate(flags):
        p = run("--out", os.path.join(work, f"f{k}"), *args, expect=2)
        check(re.search(pattern, p.stderr.strip()), f"{args}: {p.stderr.strip()!r} !~ {pattern}")
    print(f"{len(cases)} bad study sections and {len(flags)} bad options: exit 2, located")
elif scenario == "digits":
    import math
    N = 4

    def rows_of(data):
        lines = data.decode().splitlines()
        return lines[0].split(","), [ln.split(",") for ln in lines[1:]]

    cols, full_rows = rows_of(full)
    first_quantity = cols.index("status") + 1
    quantity = [k >= first_quantity and not cols[k].startswith(("limit_", "certified_"))
                for k in range(len(cols))]

    def rounded_ok(text, full_text):
        """text is full_text's number correctly rounded to N digits (Python's own rounding)."""
        if full_text in ("", "inf", "-inf"):
            return text == full_text
        v, g = float(full_text), float(text)
        digits = re.sub(r"^0+", "", re.sub(r"[-.]", "", text.split("e")[0])).rstrip("0")
        half = 0.5 * 10.0 ** (math.floor(math.log10(abs(v))) - N + 1) if v != 0 else 0.0
        return (g == float(f"{v:.{N - 1}e}") and len(digits) <= N and abs(g - v) <= half * 1.000001
                and ("." in text or "e" in text))

    d4 = os.path.join(work, "d4")
    run("--out", d4, "--digits", str(N))
    h4, rows4 = rows_of(table_bytes(d4))
    check(h4 == cols and len(rows4) == len(full_rows), "same columns and rows")
    bad = [(r[0], cols[k], f[k], r[k]) for f, r in zip(full_rows, rows4) for k in range(len(cols))
           if not (rounded_ok(r[k], f[k]) if quantity[k] else r[k] == f[k])]
    check(not bad, f"{len(bad)} fields not as expected, e.g. {bad[:5]}")
    df = pd.read_csv(os.path.join(d4, "results.csv"))
    floats = [c for k, c in enumerate(cols) if quantity[k]]
    check(all(df[c].dtype == "float64" for c in floats), f"pandas dtypes {df.dtypes.to_dict()}")
    meta = json.load(open(os.path.join(d4, "results.json")))
    check(meta["output"]["digits"] == N and meta["output"]["rows_written"] == len(rows4),
          f"results.json output {meta['output']}")
    print(f"digits {N}: {len(rows4)} rows, axes exact, quantities correctly rounded; "
          f"{len(full)} -> {len(table_bytes(d4))} bytes")
    # The study key, and the command line over it.
    with open(study) as f:
        text = f.read()
    spec = os.path.join(work, "digits.yaml")
    with open(spec, "w") as f:
        f.write(text + f"\noutput:\n  digits: {N}\n")
    for args, want in (([], d4), (["--digits", "6"], None)):
        o = os.path.join(work, "st" + "".join(args))
        p = subprocess.run([vacts, "sweep", spec, "--no-progress", "--out", o, *args],
                           capture_output=True, text=True)
        check(p.returncode == 0, p.stderr)
        if want is None:
            want = os.path.join(work, "d6")
            run("--out", want, "--digits", "6")
        check(table_bytes(o) == table_bytes(want), f"output.digits with {args}")
    # The filter sees the full values: a threshold between a margin and its rounding.
    ci = cols.index("capacity_margin")
    k = next(i for i, (f, r) in enumerate(zip(full_rows, rows4))
             if f[ci] not in ("", "inf", "-inf") and float(f[ci]) != float(r[ci]))
    v, r = float(full_rows[k][ci]), float(rows4[k][ci])
    t = repr((v + r) / 2)
    check(min(v, r) < float(t) < max(v, r), "threshold between the value and its rounding")
    fd = os.path.join(work, "filter")
    run("--out", fd, "--digits", str(N), "--filter", f"capacity_margin > {t}")
    _, kept = rows_of(table_bytes(fd))
    want_idx = [f[0] for f in full_rows if f[ci] not in ("", "inf", "-inf") and float(f[ci]) > float(t)]
    check([x[0] for x in kept] == want_idx, "filter on the full values")
    check((full_rows[k][0] in want_idx) != (r > float(t)), "the rounded value would decide otherwise")
    by_index = {x[0]: x for x in rows4}
    check(all(x == by_index[x[0]] for x in kept), "kept rows rounded as the whole table's")
    # Top-N ranks the full values; its column stays exact (merge ranks by it).
    td = os.path.join(work, "top")
    run("--out", td, "--digits", str(N), "--top", "capacity_margin:25")
    _, top = rows_of(table_bytes(td))
    full_by = {x[0]: x for x in full_rows}
    ranked = sorted((f for f in full_rows if f[ci] not in ("",)),
                    key=lambda f: (-float(f[ci]), int(f[0])))[:25]
    check(sorted(int(x[0]) for x in top) == sorted(int(f[0]) for f in ranked), "top 25 rows")
    check(all(x[ci] == full_by[x[0]][ci] and x[:ci] + x[ci + 1:] == by_index[x[0]][:ci] +
              by_index[x[0]][ci + 1:] for x in top), "top column exact, the others rounded")
    print(f"filter {t} and top 25 on the full values: {len(kept)} and {len(top)} rows")
    # Resume: the same digits continue, others are refused.
    for name, args in (("plain", ["--digits", str(N)]),
                       ("top", ["--digits", str(N), "--top", "capacity_margin:25"])):
        ref = d4 if name == "plain" else td
        d = os.path.join(work, "resume_" + name)
        interrupt_mid_run(d, args)
        other = [a if a != str(N) else "5" for a in args]
        for wrong in (other, [a for a in args if a not in ("--digits", str(N))]):
            q = run("--out", d, "--resume", *wrong, expect=2)
            check("differ" in q.stderr and "--continuation" in q.stderr, f"{name}: resume with {wrong}: {q.stderr}")
        run("--out", d, "--resume", *args)
        check(table_bytes(d) == table_bytes(ref), f"{name}: resumed table differs")
        print(f"resume {name}: other digits refused, same digits: the same table")
    # Merge: shards with the same digits join into one run's table; mixed digits are refused.
    for name, args in (("plain", ["--digits", str(N)]),
                       ("top", ["--digits", str(N), "--top", "capacity_margin:25"])):
        ref = d4 if name == "plain" else td
        shards_and_ranks(name, args, ref, True)
        print(f"merge {name}: 3 shards{' and 2 MPI ranks' if mpiexec else ''}: one run's table")
    s5 = os.path.join(work, "plain_s1_d5")
    run("--out", s5, "--shard", "1/3", "--digits", "5")
    s0 = os.path.join(work, "plain_s0_full")
    run("--out", s0, "--shard", "0/3")
    for mixed in ((os.path.join(work, "plain_s0"), s5, os.path.join(work, "plain_s2")),
                  (s0, os.path.join(work, "plain_s1"), os.path.join(work, "plain_s2"))):
        p = subprocess.run([vacts, "merge", *mixed, "--out", os.path.join(work, "mixed")],
                           capture_output=True, text=True)
        check(p.returncode == 2 and "--digits" in p.stderr, "mixed digits: " + p.stderr)
    print("merge of shards with different digits: refused (exit 2)")
elif scenario == "continuation":
    t_start = time.time()
    C = ["--continuation"]

    def lines_of(data):
        return data.decode().splitlines(keepends=True)

    def differing_rows(a, b):
        """The row indexes (first field) where the tables a and b (bytes) differ, for messages."""
        la, lb = lines_of(a), lines_of(b)
        return [x.split(",", 1)[0] for x, y in zip(la[1:], lb[1:]) if x != y][:10] + \
            ([f"{len(la) - 1} vs {len(lb) - 1} rows"] if len(la) != len(lb) else [])

    def same_table(folder, what):
        got = table_bytes(folder)
        check(got == ref_bytes, f"{what}: the table differs from the --continuation reference "
                                f"(rows {differing_rows(got, ref_bytes)})")

    # 1. The reference: --continuation with the defaults; the default table's header; results.json
    # records the convention only when on.
    ref = os.path.join(work, "ref")
    run("--out", ref, *C)
    ref_bytes = table_bytes(ref)
    check(ref_bytes.split(b"\n", 1)[0] == full.split(b"\n", 1)[0],
          "--continuation: the same header as the default table")
    meta = json.load(open(os.path.join(ref, "results.json")))
    conv = meta["conventions"].get("continuation")
    check(isinstance(conv, str) and conv != "", f"results.json conventions.continuation: {conv!r}")
    default_conv = json.load(open(os.path.join(full_dir, "results.json")))["conventions"]
    check("continuation" not in default_conv, "no conventions.continuation by default")
    print(f"reference: {len(lines_of(ref_bytes)) - 1} rows, the default header, "
          f"conventions.continuation only with --continuation")

    # 2. Threads and work units do not change the table (blocks re-evaluated from their start).
    layouts = (["--threads", "1"], ["--threads", "3"], ["--chunk-rows", "1"],
               ["--chunk-rows", "50"], ["--chunk-rows", "97"],
               ["--threads", "3", "--chunk-rows", "7"])
    for args in layouts:
        d = os.path.join(work, "layout" + "".join(args).replace("--", "_"))
        run("--out", d, *C, *args)
        same_table(d, " ".join(C + list(args)))
    print(f"{len(layouts)} thread counts and chunk sizes: the reference bytes")

    # 3. The study's own key, alone and with the flag as well.
    with open(study) as f:
        text = f.read()
    check(not re.search(r"^analysis\s*:", text, re.M), "the study has no analysis: section yet")
    spec = os.path.join(work, "continuation.yaml")
    with open(spec, "w") as f:
        f.write(text + "\nanalysis: {continuation: true}\n")
    for args in ([], C):
        o = os.path.join(work, "key" + "".join(args).replace("--", "_"))
        p = subprocess.run([vacts, "sweep", spec, "--no-progress", "--out", o, *args],
                           capture_output=True, text=True, timeout=120)
        check(p.returncode == 0, f"analysis.continuation {args}: exit {p.returncode}: {p.stderr}")
        same_table(o, f"analysis: {{continuation: true}} with {args}")
        check(json.load(open(os.path.join(o, "results.json")))["conventions"].get("continuation")
              == conv, f"analysis.continuation {args}: results.json conventions.continuation")
    print("analysis: {continuation: true}, without and with --continuation: the reference bytes")

    # 4. Shards merged, and MPI ranks.
    m = shards_and_ranks("continuation", C, ref, True)
    check(json.load(open(os.path.join(m, "results.json")))["conventions"].get("continuation")
          == conv, "merged results.json conventions.continuation")
    print(f"3 shards merged{' and 2 MPI ranks' if mpiexec else ''}: the reference bytes")

    # 5. SIGINT + --resume: the same table; a checkpoint with it is not resumed without it and
    # vice versa (each refusal in a fresh interrupted folder, which then resumes as it should).
    d = os.path.join(work, "resume")
    done = interrupt_mid_run(d, C)
    check("--continuation --resume`" in interrupt_mid_run.stderr,
          "the resume hint repeats --continuation: " + interrupt_mid_run.stderr)
    run("--out", d, "--resume", *C)
    same_table(d, f"resumed after {done} rows")
    check(json.load(open(os.path.join(d, "results.json")))["resumed"], "resumed: results.json")
    for name, made, wrong, want in (("with", C, [], ref_bytes), ("without", [], C, full)):
        d = os.path.join(work, "resume_refused_" + name)
        interrupt_mid_run(d, made)
        q = run("--out", d, "--resume", *wrong, expect=2)
        check("differ" in q.stderr and "--continuation" in q.stderr, f"checkpoint {name} --continuation resumed with {wrong}: "
                                    f"{q.stderr}")
        run("--out", d, "--resume", *made)
        check(table_bytes(d) == want, f"checkpoint {name} --continuation: resumed after a "
                                      f"refusal, the table differs")
    print(f"resume after {done} rows: the reference bytes; with/without --continuation mixed: "
          f"refused (exit 2)")

    # 6. Shards swept with and without it are not merged (either order).
    s1 = os.path.join(work, "plain_s1")
    run("--out", s1, "--shard", "1/3")
    s0p = os.path.join(work, "plain_s0")
    run("--out", s0p, "--shard", "0/3")
    cs = [os.path.join(work, f"continuation_s{i}") for i in range(3)]
    for mixed in ((cs[0], s1, cs[2]), (s0p, cs[1], cs[2])):
        p = subprocess.run([vacts, "merge", *mixed, "--out", os.path.join(work, "mixed")],
                           capture_output=True, text=True, timeout=120)
        check(p.returncode == 2 and "--continuation" in p.stderr,
              f"merge of shards with and without --continuation: exit {p.returncode}: {p.stderr}")
        check(not os.path.exists(os.path.join(work, "mixed", "results.csv")), "no merged table")
    print("merge of shards with and without --continuation: refused (exit 2)")

    # 7. Against the default table, read by pandas as text (every field as written).
    a = pd.read_csv(io.BytesIO(full), dtype=str, keep_default_na=False)
    b = pd.read_csv(io.BytesIO(ref_bytes), dtype=str, keep_default_na=False)
    check(list(a.columns) == list(b.columns) and len(a) == len(b),
          f"same columns and rows: {a.shape} vs {b.shape}")
    cols = list(a.columns)
    ncable = sum(c.startswith("tension_max_") for c in cols)
    tension = [f"tension_{e}_{i}" for i in range(ncable) for e in ("min", "max")]
    thrust = [c for c in cols if c.startswith("thrust_max_")]
    # capacity_margin = min over facets/vertices of (d_j - n_j . w): affine in the tension ends with
    # |n_j . v| <= 1 per cable (unit normals, unit cable directions), so 3 cables x 2e-9 N < 1e-8.
    # thrust_max_<j> = fz_hi = 4 min_k (f_max - b_k(m_b)) at the tension upper bound (§9): the
    # moment demand m_b grows with the tension (winch torque t r_d, attachment offsets) and b_k
    # divides it by the arm length (0.125 m) and by kappa = k_m/k_f (0.0152 m): a slope of a few
    # N/N (~5 measured), so 10 x 2e-9 N = 2e-8 N; it may differ only where its cables' ends do.
    tol = {**{c: 2e-9 for c in tension}, "capacity_margin": 1e-8, **{c: 2e-8 for c in thrust}}
    same_text = {c: int((a[c] != b[c]).sum()) for c in cols}
    others = {c: n for c, n in same_text.items() if c not in tol and n}
    check(not others, f"columns other than the tension ends, capacity_margin and thrust_max_<j> "
                      f"differ: {others}")
    worst = {}
    for c, t in tol.items():
        diff = a[c] != b[c]
        x = pd.to_numeric(a[c][diff]).to_numpy()
        y = pd.to_numeric(b[c][diff]).to_numpy()
        check(bool(((x - y) == (x - y)).all()), f"{c}: a non-finite value changed")  # inf-inf: NaN
        worst[c] = float(abs(x - y).max()) if len(x) else 0.0
        check(worst[c] <= t, f"{c}: |difference| {worst[c]:.3g} > {t:g} N")
    quad_of = [c["quadrotor"] for c in meta["resolved"]["system"]["cables"]]
    for c in thrust:
        j = int(c.rsplit("_", 1)[1])
        ends = pd.Series(False, index=a.index)
        for i, q in enumerate(quad_of):
            if q == j:
                ends |= a[f"tension_max_{i}"] != b[f"tension_max_{i}"]
        check(not ((a[c] != b[c]) & ~ends).any(), f"{c} differs where its cables' ends do not")
    la, lb = lines_of(full)[1:], lines_of(ref_bytes)[1:]
    changed = sum(x != y for x, y in zip(la, lb))
    check(changed > 0 and sum(same_text[c] for c in tension) > 0,
          "--continuation changes some tension ends (the option is engaged)")
    last = meta["resolved"]["sweep"][-1]
    n_last = len(last["values"])
    check(a[cols[cols.index("status") - 1]].nunique() == n_last, "n_last from the last axis column")
    starts = [k for k in range(len(la)) if int(la[k].split(",", 1)[0]) % 64 == 0 or
              int(la[k].split(",", 1)[0]) % n_last == 0]
    moved = [la[k].split(",", 1)[0] for k in starts if la[k] != lb[k]]
    check(not moved, f"rows at block starts (index % 64 == 0 or % {n_last} == 0) differ: "
                     f"{moved[:10]}")
    print(f"against the default table: {changed} of {len(la)} rows differ, only in "
          f"{', '.join(c for c in tol if same_text[c])}; max |difference| tension "
          f"{max(worst[c] for c in tension):.2g} N, capacity_margin "
          f"{worst['capacity_margin']:.2g} N, "
          f"thrust_max {max([worst[c] for c in thrust] or [0]):.2g} N; "
          f"{len(starts)} block-start rows (64, n_last {n_last}) identical")
    print(f"continuation: {time.time() - t_start:.1f} s")
else:
    sys.exit("unknown scenario " + scenario)
