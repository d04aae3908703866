#!/usr/bin/python3
"""The rigid-payload variant of the experiment figure: six quadrotors carry a platform
(studies/paper/rigid_platform.yaml) through take-off, hover, a yaw turn and a resize; payload
position and attitude against their references, cable lengths and tensions, from
`vacts simulate STUDY --out DIR` (docs/simulation.md).

usage: plot_rigid_platform.py SIM_DIR OUTDIR
Reads SIM_DIR/trajectory.csv (t, x_p.., xd_p.., roll_p, pitch_p, yaw_p, rolld_p.., l_<i>, ld_<i>,
tension_<i>, thrust_<j>) and SIM_DIR/summary.json; writes OUTDIR/rigid_platform.{png,svg}."""

import csv
import json
import os

import numpy as np

import plot_common as pc
from plot_experiment import tracking


def main():
    (sim, outdir), _ = pc.command_line("plot_rigid_platform.py SIM_DIR OUTDIR", 2)
    path = os.path.join(sim, "trajectory.csv")
    if not os.path.isfile(path):
        pc.fail(f"{path}: missing; expected the output of `vacts simulate STUDY --out {sim}`")
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        data = np.array([[float(x) for x in row] for row in reader])
    data = data[::max(1, len(data) // 1500)]  # the figure cannot show more; small SVG
    col = {n: data[:, k] for k, n in enumerate(header)}
    for need in ("t", "x_p", "xd_p", "roll_p", "rolld_p", "l_0", "ld_0", "tension_0"):
        if need not in col:
            pc.fail(f"{path}:1:1: no column `{need}`; expected a rigid payload's trajectory")
    summary = {}
    if os.path.isfile(os.path.join(sim, "summary.json")):
        with open(os.path.join(sim, "summary.json")) as fh:
            summary = json.load(fh)
    t = col["t"]
    m = 0
    while f"l_{m}" in col:
        m += 1
    fig, axes = pc.plt.subplots(5, 1, figsize=(8, 13), sharex=True,
                                gridspec_kw={"height_ratios": [3, 3, 2, 3, 2]})
    ax, bx, ex, cx, dx = axes
    tracking(ax, t, [(f"{a}_p", col[f"{a}_p"], col[f"{a}d_p"]) for a in "xyz"],
             "payload position (m)", "Platform position")
    deg = 180.0 / np.pi
    tracking(bx, t, [(a, deg * col[f"{a}_p"], deg * col[f"{a}d_p"])
                     for a in ("roll", "pitch", "yaw")],
             "platform attitude (deg)", "Platform attitude (R_z R_y R_x)")
    # Tracking errors (actual - desired), too small to see above, at the main loop's instants
    # only: in between, the row's reference is the one held since the last main-loop update.
    rate = pc.num(summary.get("rates", {}).get("main", float("nan")))
    on = np.ones_like(t, dtype=bool)
    if np.isfinite(rate):
        on = np.abs(t * rate - np.round(t * rate)) < 1e-6
    te = t[on]
    for k, a in enumerate("xyz"):
        ex.plot(te, 1000 * (col[f"{a}_p"] - col[f"{a}d_p"])[on], "-", color=pc.COLORS[k],
                lw=1.0, label=f"{a}_p (mm)")
    ex.set_ylabel("position error (mm)")
    fx = ex.twinx()
    for k, a in enumerate(("roll", "pitch", "yaw")):
        fx.plot(te, deg * (col[f"{a}_p"] - col[f"{a}d_p"])[on], ":", color=pc.COLORS[k + 3], lw=1.2,
                label=f"{a} (deg)")
    fx.set_ylabel("attitude error (deg)")
    fx.grid(False)
    h1, l1 = ex.get_legend_handles_labels()
    h2, l2 = fx.get_legend_handles_labels()
    ex.legend(h1 + h2, l1 + l2, ncol=3, fontsize=7, loc="best")
    ex.set_title("Tracking errors (actual - desired)", fontsize=10)
    tracking(cx, t, [(f"l_{i + 1}", col[f"l_{i}"], col[f"ld_{i}"]) for i in range(m)],
             "cable length (m)", "Cable lengths (winches)")
    cx.legend(ncol=4, fontsize=6, loc="best")
    for i in range(m):
        dx.plot(t, col[f"tension_{i}"], "-", color=pc.COLORS[i % len(pc.COLORS)], lw=1.0,
                label=f"t_{i + 1}")
    floor = summary.get("tension_distribution", {}).get("floor")
    if floor is not None:
        dx.axhline(pc.num(floor), color="0.4", ls=":", lw=1.0, label="tension floor")
    dx.set_ylabel("cable tension (N)")
    dx.set_xlabel("time t (s)")
    dx.legend(ncol=4, fontsize=7, loc="best")
    pe = summary.get("payload_error", {})
    ae = summary.get("payload_attitude_error", {})
    if pe and ae:
        pm = ", ".join(f"{100 * pc.num(v):.3f}" for v in pe.get("max_abs", []))
        am = ", ".join(f"{pc.num(v):.3f}" for v in ae.get("max_abs", []))
        fig.text(0.01, 0.005, f"max |errors|: position x, y, z [{pm}] cm; attitude [{am}] deg; "
                 f"minimal tension {pc.num(summary.get('minimal_tension')):.2f} N (summary.json)",
                 fontsize=7, color="0.4")
    pc.save(fig, outdir, "rigid_platform")


if __name__ == "__main__":
    main()
