"""vacts from Python: the design-space exploration engine of Variable Aerial Cable Towed Systems.

Every function takes a study either as a path (str or os.PathLike) to a study file (YAML or JSON,
docs/study-format.md) or as a dict holding such a file's content, and returns what the matching
`vacts` command writes, with the same fields and the same numbers (docs/model.md §15):

    analyze(study)   -> dict                 `vacts analyze --json`
    check(study)     -> dict                 `vacts check --json` (the resolved study)
    sweep(study)     -> pandas.DataFrame     results.csv; .attrs holds results.json
    optimize(study)  -> dict                 optimum.json (.history: history.csv as a DataFrame)
    simulate(study)  -> (dict, DataFrame)    summary.json, trajectory.csv

A bad study raises ValueError with the program's one-line message: FILE:LINE:COLUMN: PATH: MESSAGE
for a file, PATH: MESSAGE (the field's path in the study) for a dict. The C++ work runs without the
GIL; Ctrl-C during a sweep raises KeyboardInterrupt.
"""
from __future__ import annotations

import io as _io
import json as _json
import os as _os
from typing import Any, Mapping, Optional, Tuple, Union

from . import _vacts

__version__ = _vacts.version
#: A bad study (a ValueError): the program's one-line message.
StudyError = _vacts.StudyError
__all__ = ["analyze", "check", "sweep", "optimize", "simulate", "StudyError", "__version__"]

Study = Union[str, "_os.PathLike[str]", Mapping[str, Any]]

#: The file name that messages and reports give a study passed as a dict.
DICT_STUDY_NAME = "<dict>"


def _source(study: Study) -> Tuple[str, bool, str]:
    """(text or path, is_path, name) for the C++ side."""
    if isinstance(study, Mapping):
        # JSON is a subset of the study grammar (YAML); allow_nan=False: a NaN or an infinity has
        # no JSON text, and the study loader must see the error rather than a bare token.
        try:
            text = _json.dumps(study, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{DICT_STUDY_NAME}: the study is not JSON data: {e}") from None
        return text, False, DICT_STUDY_NAME
    if isinstance(study, (str, _os.PathLike)):
        return _os.fspath(study), True, ""
    raise TypeError(f"a study is a path or a dict, not {type(study).__name__}")


def _read_csv(data, **kwargs):
    import pandas as pd

    # round_trip: the CSV holds shortest round-trip numbers; this parser gives back the exact
    # doubles (pandas' default fast parser may be off by one unit in the last place).
    return pd.read_csv(data, float_precision="round_trip", **kwargs)


def analyze(study: Study) -> dict:
    """The four-space wrench analysis of the study's base configuration (its sweep is ignored):
    the object `vacts analyze --json` prints (docs/model.md §5, §9)."""
    return _json.loads(_vacts.analyze_json(*_source(study)))


def check(study: Study) -> dict:
    """Loads and validates the study: the resolved study with every default filled in (angles in
    degrees), its SHA-256 and its row count, as `vacts check --json` prints."""
    return _json.loads(_vacts.check_json(*_source(study)))


def sweep(study: Study, threads: Optional[int] = None, progress: bool = False,
          out: Optional[Union[str, "_os.PathLike[str]"]] = None):
    """Every row of the study's sweep as a pandas.DataFrame with results.csv's columns and values
    (docs/model.md §9, §14); .attrs holds results.json's metadata (resolved study, conventions,
    counts, best row, times). Nothing is written unless `out` names a folder: then the program's
    engine writes results.csv and results.json there (as `vacts sweep --out`) and they are read
    back. threads: worker threads (None: every core). progress: draw rows done on stderr."""
    if threads is None:
        threads = 0
    elif not (isinstance(threads, int) and threads > 0):
        raise ValueError(f"threads: expected a positive integer or None, found {threads!r}")
    out_dir = "" if out is None else _os.fspath(out)
    csv, meta = _vacts.sweep(*_source(study), threads, bool(progress), out_dir)
    if out is None:
        df = _read_csv(_io.BytesIO(csv))
        df.attrs.update(_json.loads(meta))
    else:
        with open(_os.path.join(out_dir, "results.json"), encoding="utf-8") as f:
            meta = _json.load(f)
        # The table's file as results.json names it: results.csv.gz with `compress: gzip`
        # (pandas reads it by its extension).
        table = meta.get("output", {}).get("file", "results.csv")
        df = _read_csv(_os.path.join(out_dir, table))
        df.attrs.update(meta)
    return df


def optimize(study: Study) -> dict:
    """The optimal design of the study's `optimize:` section (docs/optimize.md): optimum.json as a
    dict. The key "history" is not in optimum.json: it holds history.csv as a DataFrame."""
    j, history = _vacts.optimize_json(*_source(study))
    result = _json.loads(j)
    result["history"] = _read_csv(_io.StringIO(history))
    return result


def simulate(study: Study):
    """Closed-loop simulation of the study's base configuration with its `simulate:` section
    (docs/simulation.md): (summary.json as a dict, trajectory.csv as a DataFrame; SI units)."""
    j, csv = _vacts.simulate(*_source(study))
    return _json.loads(j), _read_csv(_io.StringIO(csv))
