"""Fixtures of the module's tests: the `vacts` program they compare with and the source tree.
Run by ctest (python_module) with PYTHONPATH=build/python, VACTS_EXE and VACTS_SOURCE_DIR set."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("VACTS_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
EXE = os.environ.get("VACTS_EXE", str(SOURCE_DIR / "build" / "vacts"))
PAPER = SOURCE_DIR / "studies" / "paper"


def run_cli(*args, check=True):
    """Runs `vacts ARGS...` and returns the CompletedProcess (text)."""
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True, timeout=300)
    if check and r.returncode != 0:
        raise AssertionError(f"vacts {' '.join(map(str, args))}: status {r.returncode}\n{r.stderr}")
    return r


def cli_json(*args):
    return json.loads(run_cli(*args).stdout)


@pytest.fixture
def paper():
    return PAPER
