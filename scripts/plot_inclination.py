#!/usr/bin/python3
"""Capacity margin against the common cable inclination, ACTS and VACTS side by side
(case-study conclusion (iii), comparison (i) of the paper; studies/paper/inclination*.yaml).

usage: plot_inclination.py VACTS_DIR ACTS_DIR OUTDIR
VACTS_DIR and ACTS_DIR hold results.csv/results.json of `vacts sweep`; the figure goes to
OUTDIR/inclination.{png,svg} and a per-inclination table to OUTDIR/inclination.csv."""

import os

import numpy as np

import plot_common as pc

AXIS = "cables[*].inclination"


def series(table):
    theta = table.col(AXIS)
    order = np.argsort(theta, kind="stable")
    return theta[order], table.margin()[order], order


def mean_tension_max(table, order):
    m = table.cable_count()
    t = np.vstack([table.col(f"tension_max_{i}") for i in range(m)])
    return t.mean(axis=0)[order]


def winch_limited(table, order):
    m = table.cable_count()
    lim = np.array([[table.limits(i)[k] == "winch_torque" for k in range(table.n)] for i in range(m)])
    return lim.any(axis=0)[order]


def main():
    args, _ = pc.command_line("plot_inclination.py VACTS_DIR ACTS_DIR OUTDIR", 3)
    vacts, acts, outdir = pc.Table(args[0]), pc.Table(args[1]), args[2]
    fig, (ax, bx) = pc.plt.subplots(2, 1, figsize=(7.2, 7.0), sharex=True,
                                    gridspec_kw={"height_ratios": [3, 2]})
    rows = {}
    for k, (name, table) in enumerate((("ACTS", acts), ("VACTS", vacts))):
        theta, gamma, order = series(table)
        color = pc.COLORS[k]
        ax.plot(theta, np.where(np.isfinite(gamma), gamma, np.nan), "-", color=color, lw=1.8,
                label=f"{name}")
        bad = ~np.isfinite(gamma)
        if bad.any():
            ax.plot(theta[bad], np.zeros(bad.sum()), "x", color=color, ms=5,
                    label=f"{name}: status != ok (flat W_a or empty T)")
        if np.isfinite(gamma).any():
            b = int(np.argmax(gamma))
            ax.plot(theta[b], gamma[b], "o", color=color, ms=7, mfc="white", mew=2)
            ax.annotate(f"{name} optimum\n{theta[b]:.0f} deg, {gamma[b]:.2f} N", (theta[b], gamma[b]),
                        textcoords="offset points", xytext=(10, -34), color=color,
                        fontsize=9)
            rows[name] = (theta, gamma, order, table)
        tmax = mean_tension_max(table, order)
        bx.plot(theta, tmax, "-", color=color, lw=1.5, label=f"{name}: mean upper tension")
        wl = winch_limited(table, order)
        if wl.any():
            bx.plot(theta[wl], tmax[wl], "s", color=color, ms=3.5, mfc="none",
                    label=f"{name}: t_max set by winch torque")
    allg = np.concatenate([r[1] for r in rows.values()]) if rows else np.array([0.0])
    pc.finite_limits(ax, np.concatenate([allg, [0.0]]))
    pc.shade_negative(ax)
    ax.set_ylabel("capacity margin gamma (N)")
    ax.set_title("Capacity margin against cable inclination\n(3 quadrotors, 1 kg point mass, Table generalparam)", fontsize=10)
    ax.legend(loc="lower left")
    bx.set_xlabel("common cable inclination theta (deg)")
    bx.set_ylabel("upper cable tension t_max (N)")
    bx.legend(loc="best")
    fig.text(0.01, 0.005, f"{pc.provenance(vacts)}; {pc.provenance(acts)}", fontsize=7, color="0.4")
    pc.save(fig, outdir, "inclination")

    # Small table: the two curves side by side, and the optima.
    out = []
    if "ACTS" in rows and "VACTS" in rows:
        ta, ga = rows["ACTS"][0], rows["ACTS"][1]
        tv, gv = rows["VACTS"][0], rows["VACTS"][1]
        for th in pc.unique(np.concatenate([ta, tv])):
            a = ga[pc.near(ta, th)]
            v = gv[pc.near(tv, th)]
            out.append([th, float(a[0]) if a.size else float("nan"),
                        float(v[0]) if v.size else float("nan")])
        pc.write_table(os.path.join(outdir, "inclination.csv"),
                       ["inclination_deg", "capacity_margin_acts_N", "capacity_margin_vacts_N"], out)


if __name__ == "__main__":
    main()
