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
from typing import Any, Mapping, Optional, Sequence, Tuple, Union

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


def _top_text(top: Any) -> Optional[str]:
    """`top` as the command line's COLUMN:N[:max|min]: a str as it is, (by, n[, order]) or a
    mapping {by, n, order} as the study's `output.top`."""
    if top is None or isinstance(top, str):
        return top
    if isinstance(top, Mapping):
        parts = [top.get("by"), top.get("n"), top.get("order", "max")]
    elif isinstance(top, (tuple, list)) and len(top) in (2, 3):
        parts = list(top) + (["max"] if len(top) == 2 else [])
    else:
        parts = None
    if not (parts and isinstance(parts[0], str) and isinstance(parts[1], int)
            and not isinstance(parts[1], bool) and isinstance(parts[2], str)):
        raise ValueError("top: expected 'COLUMN:N[:max|min]', (column, n[, order]) or "
                         f"{{'by': column, 'n': n, 'order': 'max'|'min'}}, found {top!r}")
    return f"{parts[0]}:{parts[1]}:{parts[2]}"


def sweep(study: Study, threads: Optional[int] = None, progress: bool = False,
          out: Optional[Union[str, "_os.PathLike[str]"]] = None, *, certify: bool = False,
          continuation: bool = False, columns: Optional[Union[str, Sequence[str]]] = None,
          filter: Optional[str] = None,
          top: Optional[Union[str, Sequence[Any], Mapping[str, Any]]] = None,
          digits: Optional[int] = None,
          compress: Optional[str] = None, resume: bool = False, force: bool = False):
    """Every row of the study's sweep as a pandas.DataFrame with results.csv's columns and values
    (docs/model.md §9, §14); .attrs holds results.json's metadata (resolved study, conventions,
    counts, best row, times). Nothing is written unless `out` names a folder: then the program's
    engine writes results.csv and results.json there (as `vacts sweep --out`) and they are read
    back. threads: worker threads (None: every core). progress: draw rows done on stderr.

    The keywords are `vacts sweep`'s options (docs/sweep.md): certify (--certify, docs/model.md
    §11), continuation (--continuation, §11b), and over the study's `output:` section key by key
    (§14) columns (names, or one string joined by ','), filter ('capacity_margin > 0 and ...'),
    top ('COLUMN:N[:max|min]', (column, n[, order]) or {'by', 'n', 'order'}), digits (1..17) and
    compress ('none', 'gzip' or 'zstd': the file written with `out`; in memory the table is
    never compressed), and with `out` resume (--resume: continue the unfinished table that an
    interrupted call, or `vacts sweep`, left in `out`); force (--force) runs more than 10^9 rows.
    A bad value raises ValueError with the program's message, located in the keyword
    ('filter:1:COLUMN: output.filter: ...')."""
    if threads is None:
        threads = 0
    elif not (isinstance(threads, int) and threads > 0):
        raise ValueError(f"threads: expected a positive integer or None, found {threads!r}")
    for key, flag in (("certify", certify), ("continuation", continuation), ("resume", resume),
                      ("force", force)):
        if not isinstance(flag, bool):
            raise ValueError(f"{key}: expected True or False, found {flag!r}")
    if columns is not None and not isinstance(columns, str):
        if not (isinstance(columns, Sequence) and all(isinstance(c, str) for c in columns)):
            raise ValueError(f"columns: expected column names, found {columns!r}")
        columns = ",".join(columns)
    if digits is not None:
        if isinstance(digits, bool) or not isinstance(digits, int):
            raise ValueError(f"digits: expected an integer in [1, 17], found {digits!r}")
        digits = str(digits)
    for key, text in (("filter", filter), ("compress", compress)):
        if text is not None and not isinstance(text, str):
            raise ValueError(f"{key}: expected a string, found {text!r}")
    if resume and out is None:
        raise ValueError("resume: expected out= (the folder of the unfinished table)")
    out_dir = "" if out is None else _os.fspath(out)
    csv, meta = _vacts.sweep(*_source(study), threads, bool(progress), out_dir, certify,
                             continuation, columns, filter, _top_text(top), compress, digits,
                             resume, force)
    if out is None:
        df = _read_csv(_io.BytesIO(csv))
        df.attrs.update(_json.loads(meta))
    else:
        with open(_os.path.join(out_dir, "results.json"), encoding="utf-8") as f:
            meta = _json.load(f)
        # The table's file as results.json names it: results.csv.gz with `compress: gzip`,
        # results.csv.zst with `compress: zstd` (pandas reads either by its extension).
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
