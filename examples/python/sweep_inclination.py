"""Sweep the common cable inclination of the case study (studies/paper/inclination.yaml, 0..80 deg)
into a pandas DataFrame and plot the capacity margin against it.

    PYTHONPATH=build/python python3 examples/python/sweep_inclination.py [OUTPUT.png]
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # to a file: no display needed
import matplotlib.pyplot as plt  # noqa: E402

import vacts  # noqa: E402

STUDY = pathlib.Path(__file__).resolve().parents[2] / "studies" / "paper" / "inclination.yaml"
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "inclination.png")

df = vacts.sweep(STUDY)  # in memory: nothing is written
ok = df[df["status"] == "ok"]
best = ok.loc[ok["capacity_margin"].idxmax()]
print(f"{len(df)} rows in {df.attrs['wall_time_s']:.3f} s with {df.attrs['threads']} threads; "
      f"best inclination {best['cables[*].inclination']:g} deg, "
      f"capacity margin {best['capacity_margin']:.4f} N")

fig, ax = plt.subplots(figsize=(5, 3.2))
ax.plot(df["cables[*].inclination"], df["capacity_margin"], marker=".")
ax.axhline(0, color="grey", lw=0.8)
ax.set_xlabel("cable inclination (deg)")
ax.set_ylabel("capacity margin (N)")
ax.set_title(df.attrs["study"]["name"])
fig.tight_layout()
fig.savefig(out, dpi=100)
print(f"wrote {out}")
