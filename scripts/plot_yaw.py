"""Best yaw against yaw 0 across the inclination (docs/results.md "Best yaw").

Usage: plot_yaw.py RUNS OUT, with RUNS holding the sweeps yaw, yaw_acts, yaw_mount,
yaw_mount_fixed, inclination and inclination_acts (each RUNS/<name>/results.csv). Writes
OUT/yaw.png and OUT/data/yaw_gain.csv (inclination, then per system the margin at yaw 0, at the best
yaw, the gain, and the best yaws).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

INC = "cables[*].inclination"


def load(runs, name):
    return pd.read_csv(os.path.join(runs, name, "results.csv"))


def main(runs, out):
    pairs = [
        ("VACTS, winch at J", "inclination", "yaw"),
        ("VACTS, optimised mount", "yaw_mount_fixed", "yaw_mount"),
        ("ACTS (attached at J)", "inclination_acts", "yaw_acts"),
    ]
    table = None
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for label, fixed_name, best_name in pairs:
        fixed = load(runs, fixed_name)[[INC, "capacity_margin"]]
        best = load(runs, best_name)
        best = best[[INC, "capacity_margin", "yaw_0", "yaw_1", "yaw_2"]]
        m = best.merge(fixed, on=INC, suffixes=("_best", "_yaw0"))
        key = best_name
        cols = {
            "capacity_margin_yaw0": f"{key}_margin_yaw0",
            "capacity_margin_best": f"{key}_margin_best",
            "yaw_0": f"{key}_yaw_0",
            "yaw_1": f"{key}_yaw_1",
            "yaw_2": f"{key}_yaw_2",
        }
        m = m.rename(columns=cols)
        m[f"{key}_gain"] = m[f"{key}_margin_best"] - m[f"{key}_margin_yaw0"]
        table = m if table is None else table.merge(m, on=INC)
        (line,) = ax[0].plot(m[INC], m[f"{key}_margin_best"], label=f"{label}: best yaw")
        ax[0].plot(m[INC], m[f"{key}_margin_yaw0"], "--", color=line.get_color(),
                   label=f"{label}: yaw 0")
        ax[1].plot(m[INC], m[f"{key}_gain"], color=line.get_color(), label=label)
    ax[0].axhline(0, color="k", lw=0.5)
    ax[0].set_xlabel("cable inclination (deg)")
    ax[0].set_ylabel("capacity margin gamma (N)")
    ax[0].legend(fontsize=7)
    ax[1].set_xlabel("cable inclination (deg)")
    ax[1].set_ylabel("gain of the best yaw over yaw 0 (N)")
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    os.makedirs(os.path.join(out, "data"), exist_ok=True)
    fig.savefig(os.path.join(out, "yaw.png"), dpi=120)
    table.to_csv(os.path.join(out, "data", "yaw_gain.csv"), index=False)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
