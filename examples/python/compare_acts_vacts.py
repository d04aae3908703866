"""ACTS against VACTS (the paper's comparison): the same quadrotors, payload and cables with and
without winches. The ACTS has no `winch:` section (its cables are tied at the quadrotor centre and
each quadrotor carries no winch's mass): studies/paper/inclination_acts.yaml built from the VACTS. Sweeps of the common inclination for both, side by side.

    PYTHONPATH=build/python python3 examples/python/compare_acts_vacts.py [OUTPUT.png]
"""
import copy
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

import vacts  # noqa: E402

STUDY = pathlib.Path(__file__).resolve().parents[2] / "studies" / "paper" / "inclination.yaml"
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "acts_vacts.png")
with open(STUDY, encoding="utf-8") as f:
    vacts_study = yaml.safe_load(f)
acts_study = copy.deepcopy(vacts_study)
acts_study["name"] = "inclination_acts"
del acts_study["system"]["winch"]
acts_study["system"]["attach"] = [0, 0, 0]  # cables tied at the centre J of each quadrotor

fig, ax = plt.subplots(figsize=(5, 3.2))
for label, study in (("VACTS", vacts_study), ("ACTS", acts_study)):
    df = vacts.sweep(study)
    ok = df[df["status"] == "ok"]
    best = ok.loc[ok["capacity_margin"].idxmax()]
    print(f"{label}: best inclination {best['cables[*].inclination']:g} deg, "
          f"capacity margin {best['capacity_margin']:.4f} N; at 50 deg "
          f"{df.loc[df['cables[*].inclination'] == 50, 'capacity_margin'].item():.4f} N")
    ax.plot(df["cables[*].inclination"], df["capacity_margin"], label=label)
ax.set_xlabel("cable inclination (deg)")
ax.set_ylabel("capacity margin (N)")
ax.legend()
fig.tight_layout()
fig.savefig(out, dpi=100)
print(f"wrote {out}")
