#!/usr/bin/python3
"""The paper's Fig. "invw": reciprocal 1/w_s of the manipulability index (eq:manipulability,
eq:normJ) against the common cable inclination, ACTS and VACTS (comparison (iii)).

usage: plot_manipulability.py VACTS_DIR ACTS_DIR OUTDIR
Reads the `manipulability` column of results.csv (studies/paper/manipulability*.yaml). When the
sweep has a cable-length axis, each length is its own line: w_s is normalised by the lengths
(eq:normJ), so the lines should coincide. Writes OUTDIR/manipulability.{png,svg,csv}."""

import os

import numpy as np

import plot_common as pc

AXIS = "cables[*].inclination"
LENGTH = "cables[*].length"


def curves(table):
    """[(length or None, theta, w_s, gamma)] sorted by theta."""
    theta = table.col(AXIS)
    ws = table.col("manipulability")
    gamma = table.margin()
    lengths = pc.unique(table.col(LENGTH)) if table.has(LENGTH) else [None]
    out = []
    for length in lengths:
        sel = np.ones(table.n, bool) if length is None else pc.near(table.col(LENGTH), length)
        idx = np.nonzero(sel)[0]
        idx = idx[np.argsort(theta[idx], kind="stable")]
        out.append((length, theta[idx], ws[idx], gamma[idx]))
    return out


def main():
    args, _ = pc.command_line("plot_manipulability.py VACTS_DIR ACTS_DIR OUTDIR", 3)
    vacts, acts, outdir = pc.Table(args[0]), pc.Table(args[1]), args[2]
    fig, ax = pc.plt.subplots(figsize=(7.2, 4.6))
    styles = ["-", "--", ":", "-."]
    table_rows = {}
    spread = {}
    for k, (name, table) in enumerate((("ACTS", acts), ("VACTS", vacts))):
        cs = curves(table)
        ref = None
        for s, (length, theta, ws, gamma) in enumerate(cs):
            inv = np.where(ws > 0, 1.0 / np.where(ws > 0, ws, 1.0), np.nan)
            lab = name if length is None else f"{name}, l = {length:g} m"
            ax.plot(theta, inv, styles[s % len(styles)], color=pc.COLORS[k], lw=1.8 - 0.3 * s,
                    label=lab)
            sing = ~(ws > 0)
            if sing.any():
                ax.plot(theta[sing], np.full(sing.sum(), np.nan), "x", color=pc.COLORS[k])
            if ref is None:
                ref = (theta, inv)
                table_rows[name] = (theta, inv, gamma)
            elif ref[1].shape == inv.shape:
                rel = np.nanmax(np.abs(inv - ref[1]) / np.abs(ref[1]))
                spread[name] = max(spread.get(name, 0.0), float(rel))
    # Where the capacity margin is negative, the configuration cannot hold the payload anyway:
    # hatch it lightly for each system so the reader compares only feasible inclinations.
    for k, name in enumerate(("ACTS", "VACTS")):
        if name in table_rows:
            theta, _, gamma = table_rows[name]
            bad = ~(gamma >= 0)
            if bad.any():
                pc.shade_infeasible_x(ax, theta, bad,
                                      label=f"{name}: capacity margin < 0 (cannot hold 1 kg)")
                for patch in ax.patches[-1:]:
                    patch.set_edgecolor(pc.COLORS[k])
                    patch.set_alpha(0.35)
    ax.set_yscale("log")
    ax.set_xlabel("common cable inclination theta (deg)")
    ax.set_ylabel("1 / w_s (lower is better)")
    ax.set_title("Reciprocal of the manipulability index (Fig. invw), 3 quadrotors, point mass",
                 fontsize=10)
    note = "; ".join(f"{n}: lines for all lengths agree within {v:.1e} (relative)"
                     for n, v in spread.items())
    if note:
        ax.text(0.99, 0.45, note.replace("; ", "\n"), transform=ax.transAxes, fontsize=7,
                color="0.3", ha="right")
    ax.legend(loc="lower right", ncol=2)
    fig.text(0.01, 0.005, f"{pc.provenance(vacts)}; {pc.provenance(acts)}", fontsize=7, color="0.4")
    pc.save(fig, outdir, "manipulability")

    if "ACTS" in table_rows and "VACTS" in table_rows:
        ta, ia, _ = table_rows["ACTS"]
        tv, iv, _ = table_rows["VACTS"]
        rows = []
        for th in pc.unique(np.concatenate([ta, tv])):
            a, v = ia[pc.near(ta, th)], iv[pc.near(tv, th)]
            a = float(a[0]) if a.size else float("nan")
            v = float(v[0]) if v.size else float("nan")
            rows.append([th, a, v, v / a if a > 0 else float("nan")])
        pc.write_table(os.path.join(outdir, "manipulability.csv"),
                       ["inclination_deg", "inv_ws_acts", "inv_ws_vacts", "ratio_vacts_over_acts"],
                       rows)


if __name__ == "__main__":
    main()
