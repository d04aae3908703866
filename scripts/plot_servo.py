#!/usr/bin/python3
"""Case-study conclusion (iv): how strong must the winch servo be? (studies/paper/servo.yaml)

usage: plot_servo.py SWEEP_DIR OUTDIR [--inclination DEG]
For every drum radius and inclination of the sweep, the smallest swept stall torque tau_max at
which no cable's upper tension is bounded by its winch (every limit_<i> != winch_torque): above it
a stronger servo adds nothing. Left: that torque against the inclination, one line per drum
radius, with the paper's 6 kg.cm servo. Right: the capacity margin against tau_max at one
inclination (default: where the 2 cm drum does best). Writes OUTDIR/servo.{png,svg} and OUTDIR/servo.csv."""

import os

import numpy as np

import plot_common as pc

THETA = "cables[*].inclination"
RADIUS = "winch.drum_radius"
TORQUE = "winch.torque_max"
PAPER_SERVO = 0.5886  # 6 kg.cm in N m


def main():
    args, opt = pc.command_line("plot_servo.py SWEEP_DIR OUTDIR [--inclination DEG]", 2,
                                {"--inclination": (1, None)})
    at = opt["--inclination"]
    table, outdir = pc.Table(args[0]), args[1]
    theta, radius, torque = table.col(THETA), table.col(RADIUS), table.col(TORQUE)
    gamma = table.margin()
    m = table.cable_count()
    winch_limited = np.zeros(table.n, bool)
    for i in range(m):
        winch_limited |= np.array([s == "winch_torque" for s in table.limits(i)])
    thetas, radii, torques = pc.unique(theta), pc.unique(radius), pc.unique(torque)
    if at is None:
        # Default: the inclination where the 2 cm drum (or the nearest) does best with the
        # strongest swept servo, i.e. where the design would be used.
        r0 = min(radii, key=lambda r: abs(r - 0.02))
        sel = np.nonzero(pc.near(radius, r0) & pc.near(torque, torques[-1]))[0]
        at = float(theta[sel[int(np.argmax(gamma[sel]))]]) if sel.size else thetas[0]
    at = min(thetas, key=lambda t: abs(t - at))

    fig, (ax, bx) = pc.plt.subplots(1, 2, figsize=(12.5, 5.0))
    summary = []
    for c, r in enumerate(radii):
        color = pc.COLORS[c % len(pc.COLORS)]
        need, above, below = [], [], []
        for th in thetas:
            sel = np.nonzero(pc.near(radius, r) & pc.near(theta, th))[0]
            sel = sel[np.argsort(torque[sel], kind="stable")]
            free = ~winch_limited[sel]
            # Smallest torque from which on the winch never limits (monotone in practice; take the
            # last winch-limited value + 1 step, so a non-monotone table cannot fool the reading).
            if free.all():
                t_need, flag = torque[sel][0], "<="
            elif not free[-1]:
                t_need, flag = np.nan, ">"
            else:
                last = np.nonzero(~free)[0].max()
                t_need, flag = torque[sel][last + 1], "="
            g_free = gamma[sel][-1]
            need.append(t_need)
            above.append(flag == ">")
            below.append(flag == "<=")
            summary.append([r, th, flag, t_need if np.isfinite(t_need) else torques[-1], g_free])
        need = np.array(need)
        th = np.array(thetas)
        ax.plot(th, need, "-o", ms=3, color=color, label=f"drum radius {100 * r:g} cm")
        above, below = np.array(above), np.array(below)
        if above.any():
            ax.plot(th[above], np.full(above.sum(), torques[-1]), "^", color=color, ms=7,
                    label=f"{100 * r:g} cm: winch limits even at {torques[-1]:g} N m")
        if below.any():
            ax.plot(th[below], np.full(below.sum(), torques[0]), "v", color=color, ms=6, mfc="none")
        sel = np.nonzero(pc.near(radius, r) & pc.near(theta, at))[0]
        sel = sel[np.argsort(torque[sel], kind="stable")]
        g = gamma[sel]
        bx.plot(torque[sel], np.where(np.isfinite(g), g, np.nan), "-", color=color,
                label=f"drum radius {100 * r:g} cm")
        wl = winch_limited[sel]
        bx.plot(torque[sel][wl], np.where(np.isfinite(g[wl]), g[wl], np.nan), ".", color=color,
                ms=5)
        bad = ~np.isfinite(g)
        if bad.any():
            bx.plot(torque[sel][bad], np.zeros(bad.sum()), "x", color=color)
    for axis in (ax, bx):
        axis.axvline(PAPER_SERVO, color="0.3", ls=":", lw=1) if axis is bx else axis.axhline(
            PAPER_SERVO, color="0.3", ls=":", lw=1)
    ax.text(thetas[0], PAPER_SERVO, " 6 kg.cm servo (paper)", va="bottom", fontsize=8)
    ax.set_xlabel("common cable inclination theta (deg)")
    ax.set_ylabel("smallest stall torque with no winch limit (N m)")
    ax.set_title("Servo the winch needs (v: below the smallest swept torque)", fontsize=10)
    ax.legend(loc="lower left", fontsize=7)
    # Log scales: the need (of the order t_max r_d) sits far below the paper's servo.
    ax.set_yscale("log")
    ax.set_ylim(torques[0] * 0.7, max(torques[-1], PAPER_SERVO) * 1.5)
    bx.set_xscale("log")
    gg = gamma[pc.near(theta, at)]
    pc.finite_limits(bx, np.concatenate([gg, [0.0]]))
    pc.shade_negative(bx)
    bx.text(PAPER_SERVO, bx.get_ylim()[1], " 6 kg.cm", va="top", fontsize=8)
    bx.set_xlabel("winch stall torque tau_max (N m)")
    bx.set_ylabel("capacity margin gamma (N)")
    bx.set_title(f"at inclination {at:g} deg (dots: a cable is winch-limited)", fontsize=10)
    bx.legend(loc="lower right", fontsize=7)
    fig.text(0.01, 0.005, pc.provenance(table), fontsize=7, color="0.4")
    pc.save(fig, outdir, "servo")
    pc.write_table(os.path.join(outdir, "servo.csv"),
                   ["drum_radius_m", "inclination_deg", "relation", "stall_torque_needed_Nm",
                    "capacity_margin_at_max_torque_N"], summary)


if __name__ == "__main__":
    main()
