#!/usr/bin/python3
"""The paper's Fig. "case1": capacity margin against the drum radius for several winch mounts
(offset x_w of the winch frame in F_j, rotation RotZ), coincident point 2 cm along the drum axis
(case-study conclusions (i) and (ii); studies/paper/drum_radius.yaml).

usage: plot_drum_radius.py SWEEP_DIR OUTDIR [--inclination DEG]
Left: the margin at one inclination (default 50 deg, the paper's ACTS optimum; the nearest swept
value is used). Right: the best margin over the swept inclinations, and which inclination gives it.
Writes OUTDIR/drum_radius.{png,svg} and OUTDIR/drum_radius.csv (one row per mount and radius)."""

import os

import numpy as np

import plot_common as pc

THETA = "cables[*].inclination"
RADIUS = "winch.drum_radius"
ROT = "winch.mount.rot_z"
OFF = "winch.mount.offset"


def mounts(table):
    """Distinct (offset tuple, rot_z) pairs in sweep order."""
    off = np.stack([table.col(f"{OFF}[{k}]") for k in range(3)], axis=1) if table.has(
        f"{OFF}[0]") else np.zeros((table.n, 3))
    rot = table.col(ROT) if table.has(ROT) else np.zeros(table.n)
    seen = []
    for k in range(table.n):
        key = (tuple(np.round(off[k], 12)), float(rot[k]))
        if key not in seen:
            seen.append(key)
    return off, rot, seen


def label(key):
    off, rot = key
    cm = ", ".join(f"{100 * x:g}" for x in off)
    return f"offset [{cm}] cm, RotZ {rot:g} deg"


def main():
    args, opt = pc.command_line("plot_drum_radius.py SWEEP_DIR OUTDIR [--inclination DEG]", 2,
                                {"--inclination": (1, 50.0)})
    at = opt["--inclination"]
    table, outdir = pc.Table(args[0]), args[1]
    theta = table.col(THETA)
    radius = table.col(RADIUS)
    gamma = table.margin()
    off, rot, keys = mounts(table)
    thetas = pc.unique(theta)
    at = min(thetas, key=lambda t: abs(t - at))
    radii = pc.unique(radius)

    fig, (ax, bx) = pc.plt.subplots(1, 2, figsize=(12.5, 5.2))
    offsets = []
    for key in keys:
        if key[0] not in offsets:
            offsets.append(key[0])
    summary = []
    allg = [0.0]
    for key in keys:
        color = pc.COLORS[offsets.index(key[0]) % len(pc.COLORS)]
        style = "-" if key[1] == 0 else "--"
        marker = "o" if key[1] == 0 else "s"
        is_mount = np.all(np.isclose(off, np.array(key[0]), atol=1e-12), axis=1) & pc.near(rot, key[1])
        g_at, g_best, t_best = [], [], []
        for r in radii:
            sel = is_mount & pc.near(radius, r)
            g_here = gamma[sel]
            t_here = theta[sel]
            k_at = np.nonzero(pc.near(t_here, at))[0]
            g_at.append(g_here[k_at[0]] if k_at.size else np.nan)
            kb = int(np.argmax(g_here)) if g_here.size else None
            g_best.append(g_here[kb] if kb is not None else np.nan)
            t_best.append(t_here[kb] if kb is not None and np.isfinite(g_here[kb]) else np.nan)
            summary.append([key[0][0], key[0][1], key[0][2], key[1], r, g_at[-1], g_best[-1],
                            t_best[-1]])
        g_at, g_best = np.array(g_at), np.array(g_best)
        allg += list(g_at) + list(g_best)
        rcm = 100 * np.array(radii)
        ax.plot(rcm, np.where(np.isfinite(g_at), g_at, np.nan), style, marker=marker, ms=3,
                color=color, label=label(key))
        bx.plot(rcm, np.where(np.isfinite(g_best), g_best, np.nan), style, marker=marker, ms=3,
                color=color, label=label(key))
        for axis, g in ((ax, g_at), (bx, g_best)):
            bad = ~np.isfinite(g)
            if bad.any():
                axis.plot(rcm[bad], np.zeros(bad.sum()), "x", color=color, ms=6)
    pc.finite_limits(ax, [g for g in allg[:1] + [s[5] for s in summary]])
    pc.finite_limits(bx, [0.0] + [s[6] for s in summary])
    for axis in (ax, bx):
        pc.shade_negative(axis)
        axis.axvline(2.0, color="0.4", ls=":", lw=1)
        axis.text(2.05, axis.get_ylim()[1], " 2 cm (paper's limit)", va="top", fontsize=7,
                  color="0.3")
        axis.set_xlabel("drum radius r_d (cm)")
    ax.set_ylabel("capacity margin gamma (N)")
    ax.set_title(f"at inclination {at:g} deg", fontsize=10)
    bx.set_title("best over inclinations " + f"{min(thetas):g}..{max(thetas):g} deg", fontsize=10)
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=7.5,
               bbox_to_anchor=(0.5, -0.02 - 0.035 * (len(labels) // 4)))
    fig.suptitle("Capacity margin against drum radius for several winch mounts "
                 "(coincident point 2 cm along the drum axis; x = status != ok)", fontsize=11)
    fig.text(0.99, 0.995, pc.provenance(table), fontsize=7, color="0.4", ha="right", va="top")
    pc.save(fig, outdir, "drum_radius")
    pc.write_table(os.path.join(outdir, "drum_radius.csv"),
                   ["offset_x_m", "offset_y_m", "offset_z_m", "rot_z_deg", "drum_radius_m",
                    f"capacity_margin_at_{at:g}deg_N", "best_capacity_margin_N",
                    "best_inclination_deg"], summary)


if __name__ == "__main__":
    main()
