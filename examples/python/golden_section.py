"""A small optimisation in a loop of one's own: golden-section search (no SciPy) of the winch drum
radius that maximises the case study's capacity margin, each step a vacts.analyze call on a dict.

    PYTHONPATH=build/python python3 examples/python/golden_section.py
"""
import copy
import math
import pathlib

import yaml

import vacts

STUDY = pathlib.Path(__file__).resolve().parents[2] / "studies" / "paper" / "case_study.yaml"
with open(STUDY, encoding="utf-8") as f:
    base = yaml.safe_load(f)


def margin(drum_radius):
    """Capacity margin (N) of the case study with drum radius `drum_radius` (m)."""
    study = copy.deepcopy(base)
    study["system"]["winch"]["drum_radius"] = drum_radius
    report = vacts.analyze(study)
    return report["capacity_margin"] if report["status"] == "ok" else -math.inf


# The margin is unimodal in the drum radius over [5 mm, 4 cm] (docs/model.md §3: a larger drum lowers
# the tension the winch torque allows; a smaller one is capped by the propellers).
lo, hi = 0.005, 0.04
g = (math.sqrt(5) - 1) / 2
a, b = hi - g * (hi - lo), lo + g * (hi - lo)
fa, fb = margin(a), margin(b)
calls = 2
while hi - lo > 1e-5:
    if fa > fb:
        hi, b, fb = b, a, fa
        a = hi - g * (hi - lo)
        fa = margin(a)
    else:
        lo, a, fa = a, b, fb
        b = lo + g * (hi - lo)
        fb = margin(b)
    calls += 1
r = (lo + hi) / 2
print(f"best drum radius {1000 * r:.3f} mm: capacity margin {margin(r):.6f} N "
      f"({calls} analyses; the case study's 20 mm gives {margin(0.02):.6f} N)")
