"""Each example of examples/python runs and prints what it should (its own interpreter, as a user
runs it). The ACTS/VACTS example is held against the committed studies' sweeps."""
import os
import pathlib
import subprocess
import sys

import pytest

import vacts
from conftest import PAPER, SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "python"


def run(name, *args):
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], env=env,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_every_example_has_a_test():
    tested = {"analyze_case_study.py", "sweep_inclination.py", "golden_section.py",
              "compare_acts_vacts.py"}
    assert {p.name for p in EXAMPLES.glob("*.py")} == tested


def test_analyze_case_study():
    out = run("analyze_case_study.py")
    margin = vacts.analyze(PAPER / "case_study.yaml")["capacity_margin"]
    assert f"capacity margin {margin:.6g} N" in out


def test_sweep_inclination(tmp_path):
    png = tmp_path / "inclination.png"
    out = run("sweep_inclination.py", png)
    assert "81 rows" in out and png.stat().st_size > 1000


def test_golden_section():
    out = run("golden_section.py")
    # The loop's optimum is no worse than the best radius of a 1 mm grid of the interval, to within
    # what its final bracket (1e-5 m) allows at a kink of the margin (a facet change): slope
    # below 100 N/m, so 1e-3 N.
    best = float(out.split("capacity margin ")[1].split(" N")[0])
    d = vacts.check(PAPER / "case_study.yaml")
    assert d["name"] == "case_study"
    grid = vacts.sweep({**_case_study(), "sweep": [
        {"path": "winch.drum_radius", "values": {"from": 0.005, "to": 0.04, "count": 36}}]})
    assert best >= grid["capacity_margin"].max() - 1e-3


def _case_study():
    import yaml
    with open(PAPER / "case_study.yaml", encoding="utf-8") as f:
        return yaml.safe_load(f)


def test_compare_acts_vacts(tmp_path):
    png = tmp_path / "acts_vacts.png"
    out = run("compare_acts_vacts.py", png)
    for label, study in (("VACTS", "inclination"), ("ACTS", "inclination_acts")):
        df = vacts.sweep(PAPER / f"{study}.yaml")
        at50 = df.loc[df["cables[*].inclination"] == 50, "capacity_margin"].item()
        line = next(x for x in out.splitlines() if x.startswith(f"{label}: "))
        assert line.endswith(f"at 50 deg {at50:.4f} N")
    assert png.stat().st_size > 1000


def test_the_reference_stays_independent():
    # scripts/reference is the independent Python check of the engine: it must never use it.
    import re
    for p in (SOURCE_DIR / "scripts" / "reference").glob("*.py"):
        text = p.read_text(encoding="utf-8")
        assert not re.search(r"^\s*(import|from)\s+vacts\b(?!_)", text, re.M), p
