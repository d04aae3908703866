#!/usr/bin/python3
"""Independent brute-force reference for `vacts sweep` tables (issue #3).

Written from docs/model.md §2-§6, §8 and §9 (the model, and the choices vacts makes where the
paper is silent), not from the C++ sources. It shares no code with vacts:
it parses the study with PyYAML, expands the sweep itself and recomputes every quantity of a row
by brute force:

- T (docs/model.md §5): a dense scan of the feasibility of docs/model.md §4 on SCAN_POINTS equally
  spaced tensions of [tension_min, min(tension_max, t_thrust)], where t_thrust is the tension at
  which |f_j| = 4 f_max (no feasible tension lies beyond: f_z = sum f_p <= 4 f_max by eq:quad);
  every end of a feasible run is refined by bisection to BISECT_TOL; the longest run is reported.
- W_a (docs/model.md §5): the 3-D zonotope's facet normals by enumerating every pair of generators
  (n = v_a x v_b), offsets from the support function sum_i max(t_min,i n.v_i, t_max,i n.v_i).
- gamma: min over the 2^3 vertices of the required box and over the facets of d - n.w.
- thrust_max_j (eq:optimf): the largest f_z with M^-1 [f_z; m_b] in P at t_max, by linearity of
  M^-1 (numpy solves, no closed form).
- manipulability (eq:manipulability, eq:normJ): numpy's SVD of the full J_norm built from
  A (eq:A, eq:C), its pseudo-inverse and [B, -U].

Supported: point-mass payload, one cable per quadrotor (s_j = 1), tangent and fixed exits, ACTS,
winch mount offset and rotation (RotZ RotY RotX), side, thrust_min > 0, tension_min/tension_max,
required force and force disturbance box, quadrotor COM, per-quadrotor overrides and yaw.
Refused (exit 2, "unsupported by the reference"): rigid payloads, two cables on one quadrotor, and
moment demands (required.moment, disturbance.moment) that a point mass cannot take.

Usage: vacts_ref.py STUDY [--rows a,b,c] [--out CSV]   (writes the results.csv rows it computes)
"""

import argparse
import copy
import csv
import itertools
import math
import re
import sys

import numpy as np
import yaml

SCAN_POINTS = 4001  # dense tension scan: a piece narrower than range/4000 can be missed
BISECT_TOL = 1e-12  # N: width of the final bisection bracket
TANGENT_EPS = 1e-9  # docs/model.md §3: |d_perp| <= 1e-9 -> x_I^w = a x, tau = 0
FLAT_RATIO = 1e-7  # W_a flat when sigma_min / sigma_max of its generators <= 1e-7 (docs/wrench.md)
EXTENT_EPS = 1e-14  # generators of relative extent <= 1e-14 are points, not directions
E3 = np.array([0.0, 0.0, 1.0])


class BadInput(Exception):
    """A study the reference cannot read: one line, FILE:LINE:COL: PATH: message."""


class Unsupported(Exception):
    """A valid study outside what the reference implements."""


class RowError(Exception):
    """A row whose combination of values breaks a system rule (vacts: an `error` row)."""


# ---------------------------------------------------------------- YAML with marks (YAML 1.2 core)
_INT = re.compile(r"^[-+]?[0-9]+$")
_FLOAT = re.compile(r"^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$")
_SPECIAL = re.compile(r"^[-+]?\.(inf|Inf|INF)$|^\.(nan|NaN|NAN)$")


class Doc:
    """A parsed study: plain Python values plus the source mark (line, column) of every path."""

    def __init__(self, filename, text):
        self.filename = filename
        self.marks = {}
        try:
            node = yaml.compose(text, Loader=yaml.SafeLoader)
        except yaml.YAMLError as err:
            mark = getattr(err, "problem_mark", None)
            line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
            raise BadInput(f"{filename}:{line}:{col}: (document): YAML syntax: "
                           f"{getattr(err, 'problem', err)}")
        if node is None:
            raise BadInput(f"{filename}:1:1: (document): expected a map, found an empty file")
        self.root = self._build(node, "")

    def _build(self, node, path):
        self.marks[path] = (node.start_mark.line + 1, node.start_mark.column + 1)
        if isinstance(node, yaml.MappingNode):
            out = {}
            for key_node, value_node in node.value:
                if not isinstance(key_node, yaml.ScalarNode):
                    self.fail(path, "expected scalar keys")
                key = key_node.value
                if key in out:
                    self.fail(path, f"duplicate key '{key}'")
                out[key] = self._build(value_node, f"{path}.{key}" if path else key)
            return out
        if isinstance(node, yaml.SequenceNode):
            return [self._build(v, f"{path}[{k}]") for k, v in enumerate(node.value)]
        text = node.value
        if node.style is not None:  # quoted: a string, never a number
            return text
        if _INT.match(text):
            return int(text)
        if _FLOAT.match(text) or _SPECIAL.match(text):
            return float(text.replace(".", "") if _SPECIAL.match(text) else text)
        if text in ("true", "True", "TRUE"):
            return True
        if text in ("false", "False", "FALSE"):
            return False
        if text in ("", "~", "null", "Null", "NULL"):
            return None
        return text

    def mark(self, path):
        while path and path not in self.marks:
            path = re.sub(r"(\.[^.\[\]]*|\[[^\]]*\])$", "", path)
        return self.marks.get(path, (1, 1))

    def fail(self, path, message):
        line, col = self.mark(path)
        raise BadInput(f"{self.filename}:{line}:{col}: {path or '(document)'}: {message}")


# ---------------------------------------------------------------- schema (docs/model.md §8, study-format.md)
VECTORS = {"com", "inertia", "offset", "point", "attach", "force", "moment", "position"}
KEYS = {
    "top": {"vacts", "name", "system", "sweep", "optimize", "simulate"},
    "system": {"gravity", "quadrotor", "winch", "attach", "payload", "quadrotors", "cables",
               "required"},
    "quadrotor": {"mass", "com", "arm_length", "k_f", "k_m", "thrust_min", "thrust_max",
                  "inertia"},
    "winch": {"mass", "drum_radius", "com", "torque_max", "axial_offset", "exit", "side", "point",
              "drum_inertia", "speed_max", "mount"},
    "mount": {"offset", "rot_z", "rot_y", "rot_x"},
    "payload": {"type", "mass", "position", "com", "inertia", "attachments", "attitude"},
    "quadrotors": {"yaw", "quadrotor", "winch", "attach"},
    "cables": {"quadrotor", "attachment", "azimuth", "inclination", "length", "tension_min",
               "tension_max", "mount"},
    "required": {"force", "moment", "disturbance", "moment_scale"},
    "disturbance": {"force", "moment"},
}


def _is_num(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _check_map(doc, value, path, kind):
    if not isinstance(value, dict):
        doc.fail(path, f"expected a map, found {type(value).__name__}")
    for key in value:
        if key not in KEYS[kind]:
            doc.fail(f"{path}.{key}" if path else key,
                     f"unknown key '{key}'; expected one of: {', '.join(sorted(KEYS[kind]))}")


def _check_numbers(doc, value, path):
    """Every leaf below `path` that should be numeric is a finite number (or a 3-vector of them)."""
    if isinstance(value, dict):
        for key, sub in value.items():
            if key in ("exit", "type"):
                continue
            _check_numbers(doc, sub, f"{path}.{key}")
    elif isinstance(value, list):
        for k, sub in enumerate(value):
            _check_numbers(doc, sub, f"{path}[{k}]")
    elif not (_is_num(value) and math.isfinite(value)):
        doc.fail(path, f"expected a finite number, found {value!r}")


def validate_structure(doc):
    """Key names, shapes and numbers of the whole file (not every range: vacts checks those)."""
    top = doc.root
    _check_map(doc, top, "", "top")
    if top.get("vacts") != 1 or isinstance(top.get("vacts"), bool):
        doc.fail("vacts", f"expected schema version 1, found {top.get('vacts')!r}")
    if "system" not in top:
        doc.fail("", "expected a key 'system'")
    system = top["system"]
    _check_map(doc, system, "system", "system")
    for key in ("quadrotor", "payload", "cables"):
        if key not in system:
            doc.fail("system", f"expected a key '{key}'")
    _check_map(doc, system["quadrotor"], "system.quadrotor", "quadrotor")
    winch = system.get("winch")
    if winch is not None:
        _check_map(doc, winch, "system.winch", "winch")
        if "mount" in winch and winch["mount"] is not None:
            _check_map(doc, winch["mount"], "system.winch.mount", "mount")
    payload = system["payload"]
    _check_map(doc, payload, "system.payload", "payload")
    if payload.get("type", "point") != "point":
        raise Unsupported(f"{doc.filename}: system.payload.type: the reference handles point "
                          f"masses only, found '{payload.get('type')}'")
    for j, quad in enumerate(system.get("quadrotors") or []):
        _check_map(doc, quad, f"system.quadrotors[{j}]", "quadrotors")
        if "quadrotor" in quad:
            _check_map(doc, quad["quadrotor"], f"system.quadrotors[{j}].quadrotor", "quadrotor")
        if "winch" in quad:
            _check_map(doc, quad["winch"], f"system.quadrotors[{j}].winch", "winch")
            if "mount" in quad["winch"]:
                _check_map(doc, quad["winch"]["mount"], f"system.quadrotors[{j}].winch.mount",
                           "mount")
    if not isinstance(system["cables"], list) or not system["cables"]:
        doc.fail("system.cables", "expected a list of at least one cable")
    for i, cable in enumerate(system["cables"]):
        _check_map(doc, cable, f"system.cables[{i}]", "cables")
        for key in ("quadrotor", "azimuth", "inclination"):
            if key not in cable:
                doc.fail(f"system.cables[{i}]", f"expected a key '{key}'")
        if "mount" in cable:
            _check_map(doc, cable["mount"], f"system.cables[{i}].mount", "mount")
    if "required" in system:
        _check_map(doc, system["required"], "system.required", "required")
        if "disturbance" in system["required"]:
            _check_map(doc, system["required"]["disturbance"], "system.required.disturbance",
                       "disturbance")
    for key, sub in system.items():
        if key in ("winch",) and sub is None:
            continue
        _check_numbers(doc, sub, f"system.{key}")


# ---------------------------------------------------------------- sweep axes (docs/model.md §8)
_SEGMENT = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)((\[(\*|[0-9]+)\])*)$")


def parse_path(doc, text, where):
    """'cables[*].inclination' -> [('cables', ['*']), ('inclination', [])]."""
    if not isinstance(text, str) or not text:
        doc.fail(where, "expected a path string")
    if text.startswith("system."):
        text = text[len("system."):]
    out = []
    for part in text.split("."):
        match = _SEGMENT.match(part)
        if not match:
            doc.fail(where, f"expected a path like a.b[k].c, found '{text}'")
        indices = re.findall(r"\[(\*|[0-9]+)\]", match.group(2))
        out.append((match.group(1), [i if i == "*" else int(i) for i in indices]))
    return out


def _axis_values(doc, spec, where):
    if isinstance(spec, list):
        if not spec:
            doc.fail(where, "expected at least one value")
        return spec
    if not isinstance(spec, dict) or "from" not in spec or "to" not in spec:
        doc.fail(where, "expected a list, {from, to, count} or {from, to, step}")
    lo, hi = spec["from"], spec["to"]
    if not (_is_num(lo) and _is_num(hi) and math.isfinite(lo) and math.isfinite(hi)):
        doc.fail(where, "expected finite numbers for from and to")
    if "count" in spec:
        count = spec["count"]
        if not (isinstance(count, int) and not isinstance(count, bool) and count >= 1):
            doc.fail(f"{where}.count", f"expected an integer >= 1, found {count!r}")
        if count == 1:
            if lo != hi:
                doc.fail(f"{where}.count", "count 1 needs from == to")
            return [float(lo)]
        # Evenly spaced, both ends included, the last exactly `to`.
        vals = [lo + (hi - lo) * k / (count - 1) for k in range(count)]
        vals[-1] = float(hi)
        return vals
    if "step" in spec:
        step = spec["step"]
        if not (_is_num(step) and math.isfinite(step) and step != 0 and (hi - lo) * step >= 0):
            doc.fail(f"{where}.step", "expected a non-zero step from `from` towards `to`")
        ratio = (hi - lo) / step
        k_last = round(ratio)
        if abs(ratio - k_last) <= 1e-9:  # drift absorbed: the last value is exactly `to`
            vals = [lo + k * step for k in range(k_last)] + [float(hi)]
        else:
            vals = [lo + k * step for k in range(int(math.floor(ratio)) + 1)]
        return vals
    doc.fail(where, "expected count or step")


class Axis:
    def __init__(self, doc, k, spec):
        where = f"sweep[{k}]"
        if not isinstance(spec, dict) or set(spec) - {"path", "values"} or "path" not in spec:
            doc.fail(where, "expected {path, values}")
        self.text = spec["path"]
        self.name = self.text[len("system."):] if self.text.startswith("system.") else self.text
        self.path = parse_path(doc, self.text, f"{where}.path")
        self._check_leaf(doc, f"{where}.path")
        self.values = _axis_values(doc, spec.get("values"), f"{where}.values")
        leaf, idx = self.path[-1]
        self.vector = leaf in VECTORS and not idx
        for v, val in enumerate(self.values):
            ok = (isinstance(val, list) and len(val) == 3 and all(_is_num(x) for x in val)) \
                if self.vector else _is_num(val)
            if not ok or not all(math.isfinite(x) for x in (val if self.vector else [val])):
                doc.fail(f"{where}.values[{v}]", "expected " +
                         ("[x, y, z]" if self.vector else "a finite number"))

    def columns(self):
        return [f"{self.name}[{c}]" for c in range(3)] if self.vector else [self.name]

    def _check_leaf(self, doc, where):
        """The path names a numeric leaf of the schema (docs/model.md §8), not a map or a structure
        index: an unknown path is refused, never silently added."""
        kind = "system"
        maps = {"quadrotor", "winch", "mount", "payload", "required", "disturbance"}
        lists = {"quadrotors", "cables"}
        for k, (name, idx) in enumerate(self.path):
            last = k == len(self.path) - 1
            if name not in KEYS[kind]:
                doc.fail(where, f"unknown field '{name}' in '{self.text}'; expected one of: "
                         f"{', '.join(sorted(KEYS[kind]))}")
            if last:
                if name in maps or name in lists or name in ("exit", "type", "attachments",
                                                              "attitude") or \
                        (kind == "cables" and name in ("quadrotor", "attachment")):
                    doc.fail(where, f"'{self.text}' does not name a number or a 3-vector the "
                             f"reference can sweep")
                if idx and (name not in VECTORS or len(idx) != 1 or idx[0] not in (0, 1, 2)):
                    doc.fail(where, "expected a component [0], [1] or [2] of a 3-vector")
            else:
                if name in lists:
                    if len(idx) != 1:
                        doc.fail(where, f"expected {name}[k] or {name}[*]")
                    kind = name
                elif name in maps and not idx:
                    kind = name
                else:
                    doc.fail(where, f"'{name}' has no fields")


def set_path(system, path, value):
    """Sets `value` at `path` in a raw system map (creating defaults), like a sweep row does."""
    def walk(node, parts):
        name, idx = parts[0]
        last = len(parts) == 1
        if last and name in VECTORS:
            if node.get(name) is None:
                node[name] = [0.0, 0.0, 0.0]
            if idx:
                node[name] = list(node[name])
                node[name][idx[0]] = value
            else:
                node[name] = list(value)
            return
        if last:
            node[name] = value
            return
        if idx:
            lst = node.get(name)
            if not isinstance(lst, list):
                raise KeyError(f"'{name}' is not a list")
            targets = lst if idx[0] == "*" else [lst[idx[0]]]
            if idx[0] != "*" and not (0 <= idx[0] < len(lst)):
                raise KeyError(f"index {idx[0]} out of range")
            for t in targets:
                walk(t, parts[1:])
        else:
            if node.get(name) is None:
                node[name] = {}
            walk(node[name], parts[1:])

    walk(system, path)


class Study:
    def __init__(self, filename):
        try:
            with open(filename, "rb") as fh:
                raw = fh.read()
        except OSError as err:
            raise BadInput(f"{filename}:1:1: (document): cannot read the file ({err.strerror})")
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise BadInput(f"{filename}:1:1: (document): expected UTF-8 text")
        self.doc = Doc(filename, text)
        validate_structure(self.doc)
        self.system = self.doc.root["system"]
        self.axes = [Axis(self.doc, k, a) for k, a in enumerate(self.doc.root.get("sweep") or [])]
        self.counts = [len(a.values) for a in self.axes]
        self.rows = int(np.prod(self.counts)) if self.axes else 1
        # Structure checks that do not depend on the row: refuse what the reference cannot do.
        resolve(copy.deepcopy(self.system), self.doc, structural=True)
        for a, axis in enumerate(self.axes):
            probe = copy.deepcopy(self.system)
            try:
                set_path(probe, axis.path, axis.values[0])
            except (KeyError, IndexError, TypeError, AttributeError) as err:
                self.doc.fail(f"sweep[{a}].path", f"cannot set '{axis.text}': {err}")

    def columns(self):
        return [c for axis in self.axes for c in axis.columns()]

    def shape(self):
        """(m cables, n quadrotors)."""
        cables, quads = self.system["cables"], self.system.get("quadrotors")
        return len(cables), (len(quads) if quads else max(c["quadrotor"] for c in cables) + 1)

    def digits(self, index):
        out = []
        for count in reversed(self.counts):
            out.append(index % count)
            index //= count
        return list(reversed(out))

    def row_values(self, index):
        return [axis.values[d] for axis, d in zip(self.axes, self.digits(index))]

    def row_system(self, index):
        system = copy.deepcopy(self.system)
        for axis, value in zip(self.axes, self.row_values(index)):
            set_path(system, axis.path, value)
        return system


# ---------------------------------------------------------------- the system of one row
def _v(x, default=(0.0, 0.0, 0.0)):
    return np.array(default if x is None else x, dtype=float)


def rot(axis, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    if axis == "z":
        return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def _merge(base, over):
    out = dict(base or {})
    for key, value in (over or {}).items():
        if key == "mount":
            out["mount"] = _merge(out.get("mount"), value)
        else:
            out[key] = value
    return out


def resolve(system, doc, structural=False):
    """Raw system map -> list of per-cable quasi-static models (docs/model.md §2-4) + payload data."""
    g0 = float(system.get("gravity", 9.81))
    cables = system["cables"]
    quads = system.get("quadrotors")
    n = len(quads) if quads else max(int(c["quadrotor"]) for c in cables) + 1
    per_quad = [[] for _ in range(n)]
    for i, cable in enumerate(cables):
        j = cable["quadrotor"]
        if not (isinstance(j, int) and 0 <= j < n):
            doc.fail(f"system.cables[{i}].quadrotor", f"expected an index in [0, {n - 1}]")
        if cable.get("attachment", 0) != 0:
            doc.fail(f"system.cables[{i}].attachment", "expected 0 for a point payload")
        per_quad[j].append(i)
    for j, members in enumerate(per_quad):
        if len(members) == 2:
            raise Unsupported(f"{doc.filename}: system.quadrotors[{j}]: two cables on one "
                              f"quadrotor (s_j = 2) are not implemented by the reference")
        if len(members) != 1:
            doc.fail("system.cables", f"quadrotor {j} carries {len(members)} cables; expected 1 or 2")
    payload = system["payload"]
    for key in ("com", "inertia", "attachments", "attitude"):
        if key in payload:
            doc.fail(f"system.payload.{key}", "not allowed for a point payload")
    required = system.get("required") or {}
    dist = required.get("disturbance") or {}
    for name, value in (("required.moment", required.get("moment")),
                        ("required.disturbance.moment", dist.get("moment"))):
        if value is not None and any(x != 0 for x in value):
            raise Unsupported(f"{doc.filename}: system.{name}: a moment demand on a point payload "
                              f"is not implemented by the reference")
    if structural:
        return None

    base_q = system["quadrotor"]
    base_w = system.get("winch")
    models = []
    for i, cable in enumerate(cables):
        j = cable["quadrotor"]
        over = quads[j] if quads else {}
        q = _merge(base_q, over.get("quadrotor"))
        if q.get("thrust_min", 0.0) > q["thrust_max"]:
            raise RowError(f"quadrotors[{j}].quadrotor.thrust_min: expected thrust_min <= "
                           f"thrust_max, found {q.get('thrust_min')} > {q['thrust_max']}")
        if cable.get("tension_max") is not None and \
                cable.get("tension_min", 0.0) > cable["tension_max"]:
            raise RowError(f"cables[{i}].tension_min: expected tension_min <= tension_max")
        phi, th = math.radians(cable["azimuth"]), math.radians(cable["inclination"])
        u = np.array([math.cos(phi) * math.sin(th), math.sin(phi) * math.sin(th), math.cos(th)])
        r, kf, km = float(q["arm_length"]), float(q["k_f"]), float(q["k_m"])
        kappa = km / kf
        M = np.array([[1, 1, 1, 1], [0, r, 0, -r], [-r, 0, r, 0], [-kappa, kappa, -kappa, kappa]],
                     dtype=float)
        model = dict(index=i, quad=j, g0=g0, v=u, phi=phi, theta=th,
                     length=float(cable.get("length", 1.0)),
                     tmin=float(cable.get("tension_min", 0.0)),
                     tcap=float(cable["tension_max"]) if cable.get("tension_max") is not None
                     else math.inf,
                     fmin=float(q.get("thrust_min", 0.0)), fmax=float(q["thrust_max"]), M=M,
                     yaw=math.radians(float(over.get("yaw", 0.0))))
        mq, xq = float(q["mass"]), _v(q.get("com"))
        if base_w is None:
            if "winch" in over:
                doc.fail(f"system.quadrotors[{j}].winch", "not allowed in an ACTS")
            model.update(exit="acts", mj=mq, xG=xq,
                         xI=_v(over.get("attach", system.get("attach"))))
        else:
            w = _merge(base_w, over.get("winch"))
            mount = _merge(w.get("mount"), cable.get("mount"))
            Rw = rot("z", mount.get("rot_z", 0.0)) @ rot("y", mount.get("rot_y", 0.0)) @ \
                rot("x", mount.get("rot_x", 0.0))
            xw = _v(mount.get("offset"))
            mw = float(w["mass"])
            mj = mq + mw  # s_j = 1
            exit_model = w.get("exit", "tangent")
            if exit_model not in ("tangent", "fixed"):
                doc.fail("system.winch.exit", f"expected tangent or fixed, found {exit_model!r}")
            if exit_model == "fixed" and w.get("point") is None:
                raise RowError(f"quadrotors[{j}].winch.point: required with exit: fixed")
            model.update(exit=exit_model, mj=mj,
                         xG=(mq * xq + mw * (xw + Rw @ _v(w.get("com")))) / mj,
                         Rw=Rw, xw=xw, a=float(w.get("axial_offset", 0.0)),
                         side=float(w.get("side", 1)), rd=float(w["drum_radius"]),
                         taumax=float(w["torque_max"]), xI=_v(w.get("point")))
        models.append(model)
    fe = _v(required.get("force"))
    df = _v(dist.get("force"))
    mp = float(payload["mass"])
    # docs/model.md §5: w_r = -(m_p g + f_e), g = [0, 0, -g0]; box of half-widths df around it.
    wr = -(mp * np.array([0.0, 0.0, -g0]) + fe)
    return dict(models=models, n=n, wr=wr, df=df, acts=base_w is None)


# ---------------------------------------------------------------- statics of one quadrotor (docs/model.md §4)
_EXIT = {"acts": 0, "fixed": 1, "tangent": 2}


class Cables:
    """The per-cable models of one row packed into arrays (leading dimension m), so that one numpy
    call evaluates the statics of any mix of cables and tensions."""

    def __init__(self, models):
        def arr(key, default):
            return np.array([Q.get(key, default) for Q in models], dtype=float)

        self.m = len(models)
        self.v = np.array([Q["v"] for Q in models])
        self.mg = np.array([Q["mj"] * Q["g0"] for Q in models])
        self.b1d = np.array([[math.cos(Q["yaw"]), math.sin(Q["yaw"]), 0.0] for Q in models])
        self.exit = np.array([_EXIT[Q["exit"]] for Q in models])
        self.Rw = np.array([Q.get("Rw", np.eye(3)) for Q in models])
        self.xw = np.array([Q.get("xw", np.zeros(3)) for Q in models])
        self.xI = np.array([Q["xI"] for Q in models])  # ACTS attach / fixed-exit point, F_j
        self.xG = np.array([Q["xG"] for Q in models])
        self.a, self.side, self.rd = arr("a", 0.0), arr("side", 1.0), arr("rd", 0.0)
        self.taumax = arr("taumax", math.inf)
        self.fmin, self.fmax = arr("fmin", 0.0), arr("fmax", 0.0)
        self.tmin, self.tcap = arr("tmin", 0.0), arr("tcap", math.inf)
        self.Minv = np.array([np.linalg.inv(Q["M"]) for Q in models])
        self.M = np.array([Q["M"] for Q in models])


def _cross3(a, b):
    """a x b for 3-tuples of arrays or scalars (component form: numpy is fastest on 1-D arrays)."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot3(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def statics(C, cid, t):
    """Quasi-static equilibrium (docs/model.md §4) of the quadrotor of cable cid[k] at tension t[k] (N).

    cid is an int array like t, or one int (every point on the same cable: the parameters stay
    scalars). Returns feasible (bool), propeller forces f_p (N, (k, 4)), winch torque tau (N m),
    the moment demand m_b (N m, F_j, (k, 3)) and the violations (propeller, winch) normalised by
    f_max and tau_max.
    """
    t = np.asarray(t, dtype=float)
    one = np.ndim(cid) == 0
    idx = cid if one else np.asarray(cid)

    def g(a):  # parameter per point: a scalar (one cable) or a gathered array
        return a[idx]

    def vec(a):  # (m, 3) parameter -> 3-tuple of components
        x = a[idx]
        return (x[0], x[1], x[2]) if one else (x[:, 0], x[:, 1], x[:, 2])

    def mat(a):  # (m, r, c) parameter -> nested tuples of components
        x = a[idx]
        r, c = a.shape[1], a.shape[2]
        return [[x[i, j] if one else x[:, i, j] for j in range(c)] for i in range(r)]

    v = vec(C.v)
    mg = g(C.mg)
    f = (t * v[0], t * v[1], t * v[2] + mg)  # f_j = t v + m_j g0 e3 (world)
    fz = np.sqrt(_dot3(f, f))
    with np.errstate(invalid="ignore", divide="ignore"):
        b3 = tuple(fk / fz for fk in f)
        c = _cross3(b3, vec(C.b1d))
        cn = np.sqrt(_dot3(c, c))
        b2 = tuple(ck / cn for ck in c)
        b1 = _cross3(b2, b3)
    att_ok = (fz > 1e-12) & (cn > 1e-12)  # docs/model.md §1: no attitude -> infeasible
    if not att_ok.all():
        b1, b2, b3 = (tuple(np.where(att_ok, x, 0.0) for x in b) for b in (b1, b2, b3))
    vb = (_dot3(b1, v), _dot3(b2, v), _dot3(b3, v))  # R_j^T v, R_j = [b1 b2 b3]
    e3b = (b1[2], b2[2], b3[2])  # R_j^T e3
    ex, rd = g(C.exit), g(C.rd)
    # Tangent exit (docs/model.md §3): d = R_w^T (-R_j^T v), from I towards the payload, in F_w;
    # d_perp = d - (d.x) x with x the drum axis: its components 1 and 2.
    Rw = mat(C.Rw)
    d1 = -(Rw[0][1] * vb[0] + Rw[1][1] * vb[1] + Rw[2][1] * vb[2])
    d2 = -(Rw[0][2] * vb[0] + Rw[1][2] * vb[1] + Rw[2][2] * vb[2])
    dpn = np.sqrt(d1 * d1 + d2 * d2)
    big = dpn > TANGENT_EPS
    safe = np.where(big, dpn, 1.0)
    coef = np.where(big, g(C.side) * rd, 0.0)
    xIw = (g(C.a) + 0.0 * t, -coef * d2 / safe, coef * d1 / safe)  # a x + side r_d (x cross e)
    xw = vec(C.xw)
    xI_tan = tuple(xw[i] + Rw[i][0] * xIw[0] + Rw[i][1] * xIw[1] + Rw[i][2] * xIw[2]
                   for i in range(3))
    xI_given = vec(C.xI)
    tangent = ex == 2
    xI = tuple(np.where(tangent, xI_tan[i], xI_given[i]) for i in range(3))
    tau = np.where(tangent, np.where(big, t * rd * dpn, 0.0), np.where(ex == 1, t * rd, 0.0))
    mg_xG_e3 = _cross3(vec(C.xG), e3b)
    xI_vb = _cross3(xI, vb)
    mb = tuple(mg * mg_xG_e3[i] + t * xI_vb[i] for i in range(3))
    rhs = (fz, mb[0], mb[1], mb[2])
    Mi = mat(C.Minv)
    fp = [Mi[k][0] * rhs[0] + Mi[k][1] * rhs[1] + Mi[k][2] * rhs[2] + Mi[k][3] * rhs[3]
          for k in range(4)]
    fmin, fmax = g(C.fmin), g(C.fmax)
    prop_viol = np.maximum.reduce([np.maximum(fmin - p, p - fmax) for p in fp]) / fmax
    with np.errstate(invalid="ignore"):
        winch_viol = np.where(ex == 0, -1.0, (tau - g(C.taumax)) / g(C.taumax))
    feasible = att_ok & (prop_viol <= 0) & (winch_viol <= 0)
    return dict(feasible=feasible, fp=np.stack(fp, axis=1), tau=tau,
                mb=np.stack(np.broadcast_arrays(*mb), axis=1), prop=prop_viol, winch=winch_viol,
                att=att_ok)


def thrust_hi(C, i, mb):
    """fz_hi(m_b) (eq:optimf): largest f_z with M^-1 [f_z; m_b] in P, by linearity of M^-1."""
    c = np.linalg.solve(C.M[i], np.array([1.0, 0, 0, 0]))
    p0 = np.linalg.solve(C.M[i], np.concatenate([[0.0], mb]))
    bounds = [((C.fmax[i] if ck > 0 else C.fmin[i]) - p0k) / ck for ck, p0k in zip(c, p0)
              if abs(ck) > 1e-15]
    return min(bounds)


def bisect(C, cid, good, bad):
    """Feasible / infeasible tensions of cables cid -> feasible ends within BISECT_TOL of the
    boundary, and the infeasible ends of the final brackets (all brackets at once)."""
    good, bad = np.array(good, float), np.array(bad, float)
    while good.size and np.max(np.abs(good - bad)) > BISECT_TOL:
        mid = 0.5 * (good + bad)
        ok = statics(C, cid, mid)["feasible"]
        good = np.where(ok, mid, good)
        bad = np.where(ok, bad, mid)
    return good, bad


def tension_intervals(C):
    """T_i of docs/model.md §5 for every cable (s_j = 1): dicts (t_min, t_max, limit, pieces,
    ambiguous), None for an empty T_i."""
    scans = []
    for i in range(C.m):
        F = 4.0 * C.fmax[i]
        disc = F * F - C.mg[i] ** 2 * (1.0 - C.v[i, 2] ** 2)
        if disc < 0:
            scans.append(None)
            continue
        t_thrust = -C.mg[i] * C.v[i, 2] + math.sqrt(disc)  # |t v + m g0 e3| = 4 f_max
        lo, hi = C.tmin[i], min(C.tcap[i], t_thrust)
        if not hi >= lo:
            scans.append(None)
            continue
        ts = np.linspace(lo, hi, SCAN_POINTS)
        ts[-1] = hi
        scans.append(ts)
    runs = []  # per cable: (ts, starts, ends) or None
    for i, ts in enumerate(scans):
        if ts is None:
            runs.append(None)
            continue
        ok = statics(C, i, ts)["feasible"]
        if not ok.any():
            runs.append(None)
            continue
        edges = np.flatnonzero(np.diff(ok.astype(int)))
        starts = ([0] if ok[0] else []) + [e + 1 for e in edges if not ok[e]]
        ends = [e for e in edges if ok[e]] + ([SCAN_POINTS - 1] if ok[-1] else [])
        runs.append((ts, starts, ends))
    # Refine every interior end of every run of every cable in one bisection.
    good, bad, cid, where = [], [], [], []
    for i, run in enumerate(runs):
        if run is None:
            continue
        ts, starts, ends = run
        for k, s in enumerate(starts):
            if s > 0:
                good.append(ts[s]), bad.append(ts[s - 1]), cid.append(i), where.append((i, "s", k))
        for k, e in enumerate(ends):
            if e < SCAN_POINTS - 1:
                good.append(ts[e]), bad.append(ts[e + 1]), cid.append(i), where.append((i, "e", k))
    g, b = bisect(C, np.array(cid, dtype=int), good, bad)
    lo_ends = [None if r is None else [r[0][s] for s in r[1]] for r in runs]
    hi_ends = [None if r is None else [r[0][e] for e in r[2]] for r in runs]
    hi_bad = [None if r is None else [None] * len(r[2]) for r in runs]
    lo_bad = [None if r is None else [None] * len(r[1]) for r in runs]
    for (i, kind, k), gk, bk in zip(where, g, b):
        if kind == "s":
            lo_ends[i][k], lo_bad[i][k] = gk, bk
        else:
            hi_ends[i][k], hi_bad[i][k] = gk, bk
    out = []
    for i, run in enumerate(runs):
        if run is None:
            out.append(None)
            continue
        lengths = [h - l for l, h in zip(lo_ends[i], hi_ends[i])]
        best = int(np.argmax(lengths))  # the longest piece (the first of equal ones)
        T = dict(tmin=lo_ends[i][best], tmax=hi_ends[i][best], pieces=len(run[1]),
                 ambiguous=False, bad=hi_bad[i][best], bad_lo=lo_bad[i][best])
        if T["bad"] is None:  # the scan ended feasible: the cap, or the thrust bound
            T["limit"] = "cap" if run[0][-1] == C.tcap[i] else "propeller"
        out.append(T)
    # What is violated just beyond each t_max (one evaluation for all cables).
    need = [i for i, T in enumerate(out) if T is not None and T["bad"] is not None]
    if need:
        s = statics(C, np.array(need), np.array([out[i]["bad"] for i in need]))
        for k, i in enumerate(need):
            p, w, T = s["prop"][k], s["winch"][k], out[i]
            if not s["att"][k]:
                T["limit"], T["ambiguous"] = "propeller", True
            elif p > 0 and w > 0:
                T["limit"], T["ambiguous"] = ("propeller" if p >= w else "winch_torque"), True
            else:
                T["limit"] = "propeller" if p > 0 else "winch_torque"
    return out


def capacity_margin(V, tmin, tmax, wr, df):
    """gamma = min_k min_j (d_j - n_j . w_r,k) over the zonotope's facets; -inf when W_a is flat."""
    h = tmax - tmin
    keep = h * np.linalg.norm(V, axis=0) > EXTENT_EPS * max(1.0, float(np.max(h)))
    G = V[:, keep]
    if G.shape[1] < 3:
        return -math.inf, 0.0
    sv = np.linalg.svd(G / np.linalg.norm(G, axis=0), compute_uv=False)
    ratio = sv[-1] / sv[0] if len(sv) == 3 else 0.0
    if ratio <= FLAT_RATIO:
        return -math.inf, ratio
    verts = [wr + np.array(s) * df for s in itertools.product((-1.0, 1.0), repeat=3)]
    gamma = math.inf
    idx = np.flatnonzero(keep)
    for a, b in itertools.combinations(idx, 2):
        n = np.cross(V[:, a], V[:, b])
        nn = np.linalg.norm(n)
        if nn <= 1e-9:  # parallel generators span no plane
            continue
        n /= nn
        for sgn in (1.0, -1.0):
            ns = sgn * n
            proj = ns @ V
            d = float(np.sum(np.maximum(tmin * proj, tmax * proj)))  # support of the zonotope
            for w in verts:
                gamma = min(gamma, d - float(ns @ w))
    return gamma, ratio


# ---------------------------------------------------------------- manipulability (docs/model.md §6)
def manipulability(models, n, acts):
    m = len(models)
    A = np.zeros((3 * m, 3 + 2 * m))
    B = np.zeros((3 * m, 3 * n))
    U = np.zeros((3 * m, m))
    for i, Q in enumerate(models):
        phi, th, l = Q["phi"], Q["theta"], Q["length"]
        C = np.array([[-math.sin(phi) * math.sin(th), math.cos(phi) * math.cos(th)],
                      [math.cos(phi) * math.sin(th), math.sin(phi) * math.cos(th)],
                      [0.0, -math.sin(th)]])  # eq:C
        A[3 * i:3 * i + 3, 0:3] = np.eye(3)
        A[3 * i:3 * i + 3, 3 + 2 * i:5 + 2 * i] = l * C
        B[3 * i:3 * i + 3, 3 * Q["quad"]:3 * Q["quad"] + 3] = np.eye(3)
        U[3 * i:3 * i + 3, i] = Q["v"]
    J = np.linalg.pinv(A) @ (B if acts else np.hstack([B, -U]))
    scale = np.ones(3 + 2 * m)
    for i, Q in enumerate(models):
        scale[3 + 2 * i:5 + 2 * i] = Q["length"]
    s = np.linalg.svd(scale[:, None] * J, compute_uv=False)
    r = min(3 * m, 3 + 2 * m)
    sa = np.linalg.svd(A, compute_uv=False)
    cond = sa[0] / sa[-1] if sa[-1] > 0 else math.inf
    # A of rank < r (an azimuth undefined at inclination 0 or 180 deg): J = A^+ [..] has rank < r,
    # so w_s = 0 exactly; the SVD would return a product of rounding noise (~1e-66) instead.
    if np.sum(sa > sa[0] * max(A.shape) * np.finfo(float).eps) < r:
        return 0.0, cond
    return float(np.prod(s[:r])), cond


# ---------------------------------------------------------------- one row
def analyze_rows(study, indices, batch=64):
    """Every results.csv quantity (docs/model.md §9) of the rows `indices`, as dicts. Rows are analysed
    in batches so that one bisection refines the tension-interval ends of many rows at once."""
    out = []
    indices = list(indices)
    for b in range(0, len(indices), batch):
        rows, models = [], []
        for index in indices[b:b + batch]:
            try:
                sysd = resolve(study.row_system(index), study.doc)
            except RowError as err:
                rows.append(dict(status="error", message=str(err)))
                continue
            rows.append(dict(sysd=sysd, offset=len(models)))
            models += sysd["models"]
        C = Cables(models) if models else None
        intervals = tension_intervals(C) if models else []
        ends = [i for i, T in enumerate(intervals) if T is not None]
        mb = statics(C, np.array(ends), np.array([intervals[i]["tmax"] for i in ends]))["mb"] \
            if ends else None
        fzhi = {i: thrust_hi(C, i, mb[k]) for k, i in enumerate(ends)}
        for row in rows:
            if row.get("status") == "error":
                out.append(row)
                continue
            sysd, off = row.pop("sysd"), row["offset"]
            ms = sysd["models"]
            cables = intervals[off:off + len(ms)]
            thrust = [None] * sysd["n"]
            for i, Q in enumerate(ms):
                if cables[i] is not None:
                    thrust[Q["quad"]] = fzhi[off + i]
            w_s, cond = manipulability(ms, sysd["n"], sysd["acts"])
            row.update(cables=cables, thrust=thrust, manipulability=w_s, cond_A=cond, C=C,
                       models=ms)
            if any(T is None for T in cables):
                row.update(status="infeasible", gamma=-math.inf, flat_ratio=None)
            else:
                V = np.column_stack([Q["v"] for Q in ms])
                tmin = np.array([T["tmin"] for T in cables])
                tmax = np.array([T["tmax"] for T in cables])
                gamma, ratio = capacity_margin(V, tmin, tmax, sysd["wr"], sysd["df"])
                row.update(status="ok" if math.isfinite(gamma) else "infeasible", gamma=gamma,
                           flat_ratio=ratio)
            out.append(row)
    return out


def analyze_row(study, index):
    return analyze_rows(study, [index])[0]


def thrust_at(row, cable, t):
    """fz_hi of cable's quadrotor at tension t (N): lets compare check thrust_max at vacts' t_max."""
    C, i = row["C"], row["offset"] + cable
    return thrust_hi(C, i, statics(C, i, np.array([float(t)]))["mb"][0])


def header(study, m, n):
    cols = ["index"] + study.columns() + ["status", "capacity_margin"]
    for i in range(m):
        cols += [f"tension_min_{i}", f"tension_max_{i}", f"limit_{i}"]
    cols += [f"thrust_max_{j}" for j in range(n)] + ["manipulability"]
    return cols


def fmt(x):
    if x is None:
        return ""
    if isinstance(x, str):
        return x
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return repr(float(x))


def csv_row(study, index, row):
    vals = [str(index)]
    for axis, value in zip(study.axes, study.row_values(index)):
        vals += [fmt(x) for x in value] if axis.vector else [fmt(value)]
    m, n = study.shape()
    if row["status"] == "error":
        return vals + [f"error: {row['message']}"] + [""] * (2 + 3 * m + n)
    vals += [row["status"], fmt(row["gamma"])]
    for T in row["cables"]:  # vacts writes an empty T as 0, 0, no limit (and thrust_max 0)
        vals += ["0", "0", ""] if T is None else [fmt(T["tmin"]), fmt(T["tmax"]), T["limit"]]
    vals += ["0" if t is None else fmt(t) for t in row["thrust"]]
    return vals + [fmt(row["manipulability"])]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study")
    ap.add_argument("--rows", help="comma-separated row indices (default: every row)")
    ap.add_argument("--out", help="CSV file to write (default: stdout)")
    args = ap.parse_args(argv)
    try:
        study = Study(args.study)
        rows = [int(r) for r in args.rows.split(",")] if args.rows else range(study.rows)
        for r in rows:
            if not 0 <= r < study.rows:
                raise BadInput(f"--rows: expected indices in [0, {study.rows - 1}], found {r}")
        out = open(args.out, "w", newline="") if args.out else sys.stdout
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(header(study, *study.shape()))
        for r, row in zip(rows, analyze_rows(study, rows)):
            writer.writerow(csv_row(study, r, row))
    except (BadInput, Unsupported) as err:
        kind = "unsupported by the reference: " if isinstance(err, Unsupported) else ""
        print(f"vacts_ref: {kind}{err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
