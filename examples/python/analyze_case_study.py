"""Analyse the paper's case study (docs/model.md §7): the four spaces P -> H -> T -> W_a and the
capacity margin, as `vacts analyze` reports them.

    PYTHONPATH=build/python python3 examples/python/analyze_case_study.py
"""
import pathlib

import vacts

STUDY = pathlib.Path(__file__).resolve().parents[2] / "studies" / "paper" / "case_study.yaml"

report = vacts.analyze(STUDY)
system = report["system"]
print(f"{report['name']}: {system['kind']}, {system['quadrotors']} quadrotors, "
      f"{system['cables']} cables, payload {system['payload']['mass']} kg")
print(f"status {report['status']}, capacity margin {report['capacity_margin']:.6g} N "
      f"(limited by facet {report['wrench_set']['limiting_facet']})")
for i, c in enumerate(report["cables"]):
    print(f"  cable {i}: tension in [{c['tension_min']:.4f}, {c['tension_max']:.4f}] N, "
          f"upper bound set by the {c['limit']}")
print(f"W_a: {len(report['wrench_set']['facets'])} facets, "
      f"{len(report['wrench_set']['vertices'])} vertices")
