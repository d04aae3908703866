#!/usr/bin/python3
"""The paper's Figs. "realtracking" and "finalexp_l", simulated: payload position and cable
lengths against their references, from `vacts simulate studies/paper/experiment.yaml --out DIR`.

usage: plot_experiment.py SIM_DIR OUTDIR
Reads SIM_DIR/trajectory.csv (t, x_p, y_p, z_p, xd_p, yd_p, zd_p, l_<i>, ld_<i>, tension_<i>, ...)
and SIM_DIR/summary.json; writes OUTDIR/experiment.{png,svg}."""

import csv
import json
import os

import numpy as np

import plot_common as pc


def tracking(ax, t, series, ylabel, title):
    """Simulated quantities (solid) against their references (dashed), one colour per pair.
    series: [(label, simulated values, reference values)] over the times t (s)."""
    for k, (label, y, yd) in enumerate(series):
        ax.plot(t, y, "-", color=pc.COLORS[k], lw=1.5, label=label)
        ax.plot(t, yd, "--", color=pc.COLORS[k], lw=1.0, label=f"{label} desired")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.legend(ncol=3, fontsize=7, loc="best")


def main():
    (sim, outdir), _ = pc.command_line("plot_experiment.py SIM_DIR OUTDIR", 2)
    path = os.path.join(sim, "trajectory.csv")
    if not os.path.isfile(path):
        pc.fail(f"{path}: missing; expected the output of `vacts simulate STUDY --out {sim}`")
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        data = np.array([[float(x) for x in row] for row in reader])
    # At most ~1500 samples per line: the figure cannot show more, and the SVG stays small.
    data = data[::max(1, len(data) // 1500)]
    col = {name: data[:, k] for k, name in enumerate(header)}
    for need in ("t", "x_p", "xd_p", "l_0", "ld_0"):
        if need not in col:
            pc.fail(f"{path}:1:1: no column `{need}`; expected the trajectory of `vacts simulate`")
    summary = {}
    if os.path.isfile(os.path.join(sim, "summary.json")):
        with open(os.path.join(sim, "summary.json")) as fh:
            summary = json.load(fh)
    t = col["t"]
    m = 0
    while f"l_{m}" in col:
        m += 1
    fig, axes = pc.plt.subplots(3, 1, figsize=(8, 9), sharex=True,
                                gridspec_kw={"height_ratios": [3, 3, 2]})
    ax, bx, cx = axes
    tracking(ax, t, [(f"{a}_p", col[f"{a}_p"], col[f"{a}d_p"]) for a in "xyz"],
             "payload position (m)", "Payload tracking (Fig. realtracking, simulated)")
    tracking(bx, t, [(f"l_{i + 1}", col[f"l_{i}"], col[f"ld_{i}"]) for i in range(m)],
             "cable length (m)", "Cable length tracking (Fig. finalexp_l, simulated)")
    for i in range(m):
        if f"tension_{i}" in col:
            cx.plot(t, col[f"tension_{i}"], "-", color=pc.COLORS[i], lw=1.0, label=f"t_{i + 1}")
    cx.set_ylabel("cable tension (N)")
    cx.set_xlabel("time t (s)")
    cx.legend(ncol=3, fontsize=7, loc="best")
    pe = summary.get("payload_error", {})
    le = summary.get("length_error", {})
    if pe and le:
        mean = ", ".join(f"{100 * pc.num(v):.2f}" for v in pe.get("mean", []))
        lmean = ", ".join(f"{100 * pc.num(v):.2f}" for v in le.get("mean", []))
        fig.text(0.01, 0.005, f"mean errors: payload x, y, z [{mean}] cm; lengths [{lmean}] cm "
                 f"(summary.json)", fontsize=7, color="0.4")
    pc.save(fig, outdir, "experiment")


if __name__ == "__main__":
    main()
