"""The Python module against the `vacts` program (docs/model.md §15): the same fields and exactly
the same numbers (JSON numbers and CSV fields are shortest round-trip text on both sides, read back
exactly: json.loads, pandas' round_trip parser), and bad input as ValueError with the program's
one-line message."""
import json
import os
import signal
import threading
import time

import pandas as pd
import pytest
import yaml

import vacts
from conftest import PAPER, SOURCE_DIR, cli_json, run_cli

# Fields that time a run, or that name the study's file (a dict has no file).
TIMES = {"wall_time_s", "wall_time", "simulated_seconds_per_wall_second", "seconds", "time"}


def without(d, keys):
    """d without `keys` at any depth (timings differ between two runs)."""
    if isinstance(d, dict):
        return {k: without(v, keys) for k, v in d.items() if k not in keys}
    if isinstance(d, list):
        return [without(v, keys) for v in d]
    return d


def as_dict(path):
    """A study file's content as a dict (PyYAML's YAML 1.1: exponents such as 3.55e-6 without a
    dot stay strings, which the study loader reads as numbers as it does in a file)."""
    with open(path, encoding="utf-8") as f:
        return yaml.safe_load(f)


@pytest.mark.parametrize("name", ["case_study", "four_spaces", "winch_placement", "yaw"])
def test_analyze_path_equals_cli(name):
    path = str(PAPER / f"{name}.yaml")
    assert vacts.analyze(path) == cli_json("analyze", path, "--json")


def test_analyze_dict_equals_cli():
    path = PAPER / "case_study.yaml"
    cli = cli_json("analyze", path, "--json")
    got = vacts.analyze(as_dict(path))
    assert got["study"] == "<dict>"
    assert without(got, {"study", "sha256"}) == without(cli, {"study", "sha256"})
    assert isinstance(got["capacity_margin"], float)


def test_analyze_pathlike_and_type_errors():
    assert vacts.analyze(PAPER / "case_study.yaml")["name"] == "case_study"
    with pytest.raises(TypeError):
        vacts.analyze(42)


def test_check_equals_cli():
    path = str(PAPER / "inclination.yaml")
    got = vacts.check(path)
    assert got == cli_json("check", path, "--json")
    assert got["rows"] == 81


def test_sweep_equals_results_csv(tmp_path):
    path = str(PAPER / "inclination.yaml")
    run_cli("sweep", path, "--out", tmp_path / "cli", "--no-progress")
    expected = pd.read_csv(tmp_path / "cli" / "results.csv", float_precision="round_trip")
    with open(tmp_path / "cli" / "results.json", encoding="utf-8") as f:
        meta = json.load(f)
    before = set(os.listdir(tmp_path))
    df = vacts.sweep(path, threads=2)
    assert set(os.listdir(tmp_path)) == before  # nothing written
    assert list(df.columns) == list(expected.columns) == meta["columns"]
    pd.testing.assert_frame_equal(df, expected, check_exact=True)
    assert without(df.attrs, TIMES) == without(meta, TIMES)


def test_sweep_thread_count_and_dict_give_the_same_table():
    path = PAPER / "corridor.yaml"
    one = vacts.sweep(path, threads=1)
    two = vacts.sweep(as_dict(path), threads=2)
    pd.testing.assert_frame_equal(one, two, check_exact=True)
    assert one.attrs["rows"] == two.attrs["rows"]
    assert one.attrs["rows"]["total"] == len(one) == 891


def test_sweep_out_writes_the_programs_files(tmp_path):
    path = str(PAPER / "inclination_acts.yaml")
    df = vacts.sweep(path, out=tmp_path / "py")
    run_cli("sweep", path, "--out", tmp_path / "cli", "--no-progress")
    for f in ("results.csv",):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes()
    pd.testing.assert_frame_equal(df, vacts.sweep(path), check_exact=True)


def test_sweep_applies_the_studys_analysis_section(tmp_path):
    # docs/model.md §11, docs/study-format.md `analysis`: polygon_rays and certify of the study
    # act in memory as in the program (the certified_<i> columns, the polygons' resolution).
    src = SOURCE_DIR / "studies" / "flycrane" / "flycrane_height.yaml"
    text = src.read_text(encoding="utf-8")
    assert "analysis: {polygon_rays: 64}" in text
    study = tmp_path / "flycrane_height.yaml"
    study.write_text(text.replace("analysis: {polygon_rays: 64}",
                                  "analysis: {polygon_rays: 8, certify: true}"), encoding="utf-8")
    run_cli("sweep", study, "--out", tmp_path / "cli", "--no-progress")
    expected = pd.read_csv(tmp_path / "cli" / "results.csv", float_precision="round_trip")
    df = vacts.sweep(study)
    pd.testing.assert_frame_equal(df, expected, check_exact=True)
    assert "certified_0" in df.columns and df.attrs["conventions"]["polygon_rays"] == 8
    assert df.attrs["conventions"]["certified_tension_intervals"] is True
    # Without the section's certify, no certified_<i> columns: the key is what asked for them.
    assert "certified_0" not in vacts.sweep(src).columns


def test_sweep_continuation_of_the_study(tmp_path):
    # docs/model.md §11b: the study's analysis.continuation acts in memory as in the program
    # (the same bytes, whatever the thread count), and without it the table is the default one.
    src = PAPER / "drum_radius.yaml"
    text = src.read_text(encoding="utf-8")
    assert "\nanalysis:" not in text
    study = tmp_path / "drum_radius.yaml"
    study.write_text(text + "analysis: {continuation: true}\n", encoding="utf-8")
    run_cli("sweep", study, "--out", tmp_path / "cli", "--no-progress")
    expected = pd.read_csv(tmp_path / "cli" / "results.csv", float_precision="round_trip")
    for threads in (1, 2):
        df = vacts.sweep(study, threads=threads)
        pd.testing.assert_frame_equal(df, expected, check_exact=True)
    assert "continuation" in df.attrs["conventions"]
    plain = vacts.sweep(src)
    assert "continuation" not in plain.attrs["conventions"]
    # Other last bits in the tension ends, within the tolerance (1e-9 N; 2e-9 N for two ends).
    diff = (df["tension_max_0"] - plain["tension_max_0"]).abs()
    assert diff.max() <= 2e-9 and (diff > 0).any()


@pytest.mark.parametrize("output", [
    "output: {columns: [capacity_margin, status], filter: 'capacity_margin > 0', digits: 4}\n",
    "output: {top: {by: capacity_margin, n: 7, order: min}, filter: 'status == ok', digits: 3}\n",
    "output: {columns: [tension_max_1, capacity_margin], top: {by: capacity_margin, n: 5}}\n",
])
def test_sweep_applies_the_studys_output_section(tmp_path, output):
    # docs/model.md §14, docs/study-format.md `output`: the columns, filter, top-N and digits of
    # the study act in memory as in the program (results.csv's bytes read back, and results.json's
    # record of what was kept), and with `out=` as well.
    src = PAPER / "inclination.yaml"
    text = src.read_text(encoding="utf-8")
    assert "\noutput:" not in text
    study = tmp_path / "inclination.yaml"
    study.write_text(text + output, encoding="utf-8")
    run_cli("sweep", study, "--out", tmp_path / "cli", "--no-progress")
    expected = pd.read_csv(tmp_path / "cli" / "results.csv", float_precision="round_trip")
    with open(tmp_path / "cli" / "results.json", encoding="utf-8") as f:
        meta = json.load(f)
    assert 0 < len(expected) < meta["rows"]["total"]  # the section keeps less than the table
    for df in (vacts.sweep(study, threads=2), vacts.sweep(study, out=tmp_path / "py")):
        assert list(df.columns) == meta["output"]["columns"]
        pd.testing.assert_frame_equal(df, expected, check_exact=True)
        assert df.attrs["output"] == meta["output"]
        assert df.attrs["conventions"] == meta["conventions"]
    assert (tmp_path / "py" / "results.csv").read_bytes() == \
        (tmp_path / "cli" / "results.csv").read_bytes()


@pytest.mark.parametrize("kind,file", [("gzip", "results.csv.gz"), ("zstd", "results.csv.zst")])
def test_sweep_out_reads_a_compressed_table_back(tmp_path, kind, file):
    # `compress: gzip` writes results.csv.gz, `compress: zstd` results.csv.zst (results.json names
    # it): read back as it is. In memory the text is never compressed: the whole table, recorded
    # as without the section.
    src = PAPER / "inclination.yaml"
    study = tmp_path / "inclination.yaml"
    study.write_text(src.read_text(encoding="utf-8") + f"output: {{compress: {kind}}}\n",
                     encoding="utf-8")
    df = vacts.sweep(study, out=tmp_path / "py")
    assert (tmp_path / "py" / file).exists()
    assert not (tmp_path / "py" / "results.csv").exists()
    assert df.attrs["output"]["file"] == file
    assert df.attrs["output"]["compress"] == kind
    plain = vacts.sweep(src)
    pd.testing.assert_frame_equal(df, plain, check_exact=True)
    in_memory = vacts.sweep(study)
    pd.testing.assert_frame_equal(in_memory, plain, check_exact=True)
    assert "output" not in in_memory.attrs  # the whole table, as without the section


@pytest.mark.parametrize("kwargs,flags", [
    (dict(columns=["capacity_margin", "limit_0"], filter="capacity_margin > 0.2", digits=5),
     ["--columns", "capacity_margin,limit_0", "--filter", "capacity_margin > 0.2",
      "--digits", "5"]),
    (dict(top=("tension_max_0", 6, "min"), certify=True),
     ["--top", "tension_max_0:6:min", "--certify"]),
    (dict(top={"by": "capacity_margin", "n": 3}, columns="status", continuation=True),
     ["--top", "capacity_margin:3", "--columns", "status", "--continuation"]),
    (dict(compress="gzip", filter="status == ok"), ["--compress", "gzip", "--filter", "status == ok"]),
    (dict(compress="zstd", columns="status"), ["--compress", "zstd", "--columns", "status"]),
])
def test_sweep_keywords_are_the_programs_options(tmp_path, kwargs, flags):
    # docs/model.md §15: each keyword is the `vacts sweep` option of that name, over the study's
    # `output:` section; the same table in memory and with `out=` (the same bytes).
    path = str(PAPER / "inclination.yaml")
    run_cli("sweep", path, "--out", tmp_path / "cli", "--no-progress", *flags)
    with open(tmp_path / "cli" / "results.json", encoding="utf-8") as f:
        meta = json.load(f)
    table = meta.get("output", {}).get("file", "results.csv")
    expected = pd.read_csv(tmp_path / "cli" / table, float_precision="round_trip")
    on_disk = vacts.sweep(path, out=tmp_path / "py", **kwargs)
    assert (tmp_path / "py" / table).read_bytes() == (tmp_path / "cli" / table).read_bytes()
    pd.testing.assert_frame_equal(on_disk, expected, check_exact=True)
    assert without(on_disk.attrs, TIMES) == without(meta, TIMES)
    in_memory = vacts.sweep(path, **kwargs)
    pd.testing.assert_frame_equal(in_memory, expected, check_exact=True)
    if "compress" not in kwargs:
        assert without(in_memory.attrs, TIMES) == without(meta, TIMES)


def test_sweep_keywords_override_the_studys_section(tmp_path):
    src = PAPER / "inclination.yaml"
    study = tmp_path / "inclination.yaml"
    study.write_text(src.read_text(encoding="utf-8")
                     + "output: {columns: [capacity_margin], digits: 3}\n", encoding="utf-8")
    df = vacts.sweep(study, digits=6)  # columns from the study, digits from the keyword
    assert list(df.columns) == ["index", "capacity_margin"]
    assert df.attrs["output"]["digits"] == 6
    assert list(vacts.sweep(study, columns="status").columns) == ["index", "status"]


@pytest.mark.parametrize("kwargs,message", [
    (dict(filter="capacity_margin >> 0"), r"^filter:1:18: output\.filter: expected a number"),
    (dict(columns=["nope"]), r"^columns:1:1: output\.columns: unknown column 'nope'"),
    (dict(columns="a,,b"), r"^columns:1:3: output\.columns: expected a comma-separated"),
    (dict(top="capacity_margin:0"), r"^top:1:1: output\.top: expected COLUMN:N"),
    (dict(top=("capacity_margin", "5")), r"^top: expected"),
    (dict(digits=18), r"^digits:1:1: output\.digits: expected an integer in \[1, 17\]"),
    (dict(digits=2.5), r"^digits: expected an integer"),
    (dict(compress="zip"), r"^compress:1:1: output\.compress: expected none, gzip or zstd"),
    (dict(certify="yes"), r"^certify: expected True or False"),
])
def test_sweep_bad_keywords(kwargs, message):
    with pytest.raises(ValueError, match=message):
        vacts.sweep(PAPER / "case_study.yaml", **kwargs)


def test_sweep_bad_threads():
    with pytest.raises(ValueError, match="threads"):
        vacts.sweep(PAPER / "case_study.yaml", threads=0)


def bad_study_text():
    text = (PAPER / "case_study.yaml").read_text(encoding="utf-8")
    assert "drum_radius: 0.02 " in text
    return text.replace("drum_radius: 0.02 ", "drum_radius: -0.02", 1)


def test_bad_study_file_raises_the_cli_message(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(bad_study_text(), encoding="utf-8")
    r = run_cli("analyze", bad, "--json", check=False)
    assert r.returncode == 2
    line = r.stderr.strip()
    assert line.startswith(f"{bad}:") and "drum_radius" in line
    for call in (vacts.analyze, vacts.check, vacts.sweep, vacts.simulate, vacts.optimize):
        with pytest.raises(ValueError) as e:
            call(str(bad))
        assert str(e.value) == line


def test_bad_study_dict_names_the_field():
    d = yaml.safe_load(bad_study_text())
    with pytest.raises(ValueError) as e:
        vacts.analyze(d)
    msg = str(e.value)
    assert msg.startswith("winch.drum_radius: ") or msg.startswith("system.winch.drum_radius: "), msg
    assert "\n" not in msg
    d = as_dict(PAPER / "case_study.yaml")
    d["system"]["payload"]["mass"] = float("nan")
    with pytest.raises(ValueError, match="not JSON data"):
        vacts.analyze(d)


def test_optimize_equals_cli(tmp_path):
    path = str(PAPER / "winch_placement.yaml")
    got = vacts.optimize(path)
    run_cli("optimize", path, "--out", tmp_path, "--quiet")
    with open(tmp_path / "optimum.json", encoding="utf-8") as f:
        cli = json.load(f)
    history = got.pop("history")
    assert without(got, TIMES) == without(cli, TIMES)
    expected = pd.read_csv(tmp_path / "history.csv", float_precision="round_trip")
    pd.testing.assert_frame_equal(history, expected, check_exact=True)


def test_simulate_equals_cli(tmp_path):
    path = str(PAPER / "experiment.yaml")
    summary, trajectory = vacts.simulate(path)
    run_cli("simulate", path, "--out", tmp_path, "--quiet")
    with open(tmp_path / "summary.json", encoding="utf-8") as f:
        cli = json.load(f)
    assert without(summary, TIMES) == without(cli, TIMES)
    expected = pd.read_csv(tmp_path / "trajectory.csv", float_precision="round_trip")
    pd.testing.assert_frame_equal(trajectory, expected, check_exact=True)


def long_sweep():
    """A sweep of 10^6 rows (about 2.5 s on one thread, 1.2 s on two, in session 20)."""
    d = as_dict(PAPER / "drum_radius.yaml")
    d["sweep"] = [{"path": "cables[*].inclination", "values": {"from": 0, "to": 80, "count": 1000}},
                  {"path": "winch.drum_radius", "values": {"from": 0.005, "to": 0.04,
                                                           "count": 1000}}]
    return d


@pytest.mark.parametrize("to_disk", [False, True])
def test_ctrl_c_in_a_sweep_raises_keyboard_interrupt(tmp_path, to_disk):
    # SIGINT 0.5 s into the sweep must end it within a batch of rows (in memory) or a poll (50 ms,
    # then run_sweep's flush: out=) and leave the interpreter usable; with out= the partial table
    # and its checkpoint stay for `vacts sweep --resume`.
    out = tmp_path / "out" if to_disk else None
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            vacts.sweep(long_sweep(), threads=1, out=out)
    finally:
        timer.cancel()
    assert time.monotonic() - t0 < 10
    if to_disk:
        assert sorted(os.listdir(out)) == ["results.checkpoint.json", "results.csv.partial"]
    assert vacts.analyze(PAPER / "case_study.yaml")["status"] == "ok"


def test_an_interrupted_sweep_resumes_to_the_programs_table(tmp_path):
    # resume=True is `vacts sweep --resume` (docs/sweep.md "Resume protocol"): the table that a
    # Ctrl-C left in `out` is continued, and the whole table is the program's, byte for byte.
    study = long_sweep()
    out = tmp_path / "out"
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            vacts.sweep(study, threads=2, out=out)
    finally:
        timer.cancel()
    with open(out / "results.checkpoint.json", encoding="utf-8") as f:
        done = json.load(f)["rows_done"]
    assert 0 < done < 10**6  # rows are kept and the resume has rows left to compute
    with pytest.raises(ValueError, match="unfinished sweep"):  # not resumed unless asked
        vacts.sweep(study, threads=2, out=out)
    df = vacts.sweep(study, threads=2, out=out, resume=True)
    assert len(df) == 10**6 and df.attrs["rows"]["total"] == 10**6
    path = tmp_path / "long.json"
    path.write_text(json.dumps(study), encoding="utf-8")
    run_cli("sweep", path, "--out", tmp_path / "cli", "--no-progress")
    assert (out / "results.csv").read_bytes() == (tmp_path / "cli" / "results.csv").read_bytes()
    with pytest.raises(ValueError, match="resume: expected out="):
        vacts.sweep(study, resume=True)


def test_the_gil_is_released_during_a_sweep():
    # A sweep of 200000 rows on one thread (0.7-1.5 s; 50000 rows took 0.33-0.45 s in session 20,
    # too close to the 0.3 s below, and under load too few wake-ups) in a second Python thread:
    # with the GIL released this thread keeps waking every 10 ms; held, it would wake once per
    # batch of rows (16384 rows), about a dozen times in all.
    d = long_sweep()
    d["sweep"][0]["values"]["count"] = 200
    result = {}
    worker = threading.Thread(target=lambda: result.update(df=vacts.sweep(d, threads=1)))
    t0 = time.monotonic()
    worker.start()
    wakeups = 0
    while worker.is_alive():
        time.sleep(0.01)
        wakeups += 1
    elapsed = time.monotonic() - t0
    assert len(result["df"]) == 200000
    assert elapsed > 0.3, "the sweep was too short to tell"
    assert wakeups >= max(20, elapsed / 0.01 / 10), (wakeups, elapsed)
    print(f"{wakeups} wake-ups in {elapsed:.2f} s")
