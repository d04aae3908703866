#!/usr/bin/python3
"""Comparison (ii) of the paper: ACTS and VACTS in a corridor of limited width w.

usage: plot_corridor.py VACTS_DIR ACTS_DIR OUTDIR [--rotor-radius R] [--widths FROM TO STEP]

The sweeps (studies/paper/corridor*.yaml) give the capacity margin of every (cable length,
inclination) row. This script applies the corridor: a row is allowed in width w when its footprint
fits, and for each w it keeps the best allowed capacity margin.

Footprint (quasi-static hover, point-mass payload, horizontal plane):
  quadrotor j's centre is at horizontal distance rho_i = l_i sin(theta_i) + h_I from the payload,
  in the direction of its cable's azimuth phi_i, where h_I bounds the horizontal part of R_j x_I
  (ACTS: |attach_xy|; VACTS: |mount.offset_xy| + axial_offset + drum_radius, an upper bound since
  the tilt and the exit side move I by at most that much);
  each quadrotor is a disc of radius R_q = arm_length + rotor radius (default 0.0635 m, a 5-inch
  propeller) around its centre;
  the footprint width is the smallest width of a strip that holds every disc:
    W = min over directions n of [max_j (p_j . n) - min_j (p_j . n)] + 2 R_q,
  (three quadrotors at 0, 120, -120 deg: W = 1.5 rho + 2 R_q);
  the quadrotors must also keep apart: every pair of centres at least 2 R_q apart (no overlap).
Writes OUTDIR/corridor.{png,svg} and OUTDIR/corridor.csv (per width: best margin and geometry)."""

import math
import os

import numpy as np

import plot_common as pc

THETA = "cables[*].inclination"
LENGTH = "cables[*].length"


def geometry(table):
    """(azimuths in rad, base lengths, R_q without the rotor, h_I) from the resolved study."""
    meta = table.meta
    system = pc.find(meta, lambda d: isinstance(d.get("cables"), list) and d["cables"]
                  and isinstance(d["cables"][0], dict) and "azimuth" in d["cables"][0])
    if system is None:
        pc.fail(f"{table.directory}/results.json: no resolved study with cables[*].azimuth; "
                "expected the results.json of `vacts sweep`")
    az = np.radians([float(c["azimuth"]) for c in system["cables"]])
    base_len = np.array([float(c.get("length", 1.0)) for c in system["cables"]])
    quad = pc.find(meta, lambda d: "arm_length" in d)
    arm = float(quad["arm_length"]) if quad else 0.0
    winch = system.get("winch")
    if isinstance(winch, dict) and winch:
        # The resolved study holds each cable's own mount (cables[i].mount); fall back to the
        # winch's. The largest horizontal offset over the cables bounds them all.
        mounts = [c.get("mount") for c in system["cables"] if isinstance(c.get("mount"), dict)]
        mounts = mounts or [winch.get("mount") or {}]
        h_off = max(math.hypot(*np.asarray(mt.get("offset", [0, 0, 0]), float)[:2]) for mt in mounts)
        h_i = h_off + float(winch.get("axial_offset", 0.0)) + float(winch.get("drum_radius", 0.0))
    else:
        att = np.asarray(system.get("attach", [0, 0, 0]) or [0, 0, 0], float)
        h_i = math.hypot(att[0], att[1])
    return az, base_len, arm, h_i


DIRECTIONS = np.radians(np.arange(0.0, 180.0, 0.25))
NORMALS = np.stack([np.cos(DIRECTIONS), np.sin(DIRECTIONS)], axis=1)  # (k, 2)


def footprint(rho, az, r_q):
    """Smallest strip width (m) holding discs of radius r_q at rho_j (cos az_j, sin az_j)."""
    p = np.stack([rho * np.cos(az), rho * np.sin(az)], axis=1)  # (m, 2)
    proj = NORMALS @ p.T  # (k, m)
    return float((proj.max(axis=1) - proj.min(axis=1)).min() + 2 * r_q)


def separation_ok(rho, az, r_q):
    p = np.stack([rho * np.cos(az), rho * np.sin(az)], axis=1)
    for a in range(len(az)):
        for b in range(a + 1, len(az)):
            if np.linalg.norm(p[a] - p[b]) < 2 * r_q:
                return False
    return True


def rows_geometry(table, rotor):
    az, base_len, arm, h_i = geometry(table)
    r_q = arm + rotor
    theta = np.radians(table.col(THETA))
    length = table.col(LENGTH) if table.has(LENGTH) else np.full(table.n, base_len[0])
    width = np.empty(table.n)
    sep = np.empty(table.n, bool)
    for k in range(table.n):
        rho = np.full(len(az), length[k] * math.sin(theta[k]) + h_i)
        width[k] = footprint(rho, az, r_q)
        sep[k] = separation_ok(rho, az, r_q)
    return width, sep, length, r_q, h_i


def main():
    usage = ("plot_corridor.py VACTS_DIR ACTS_DIR OUTDIR [--rotor-radius R>=0] "
             "[--widths FROM TO STEP]")
    args, opt = pc.command_line(usage, 3, {"--rotor-radius": (1, 0.0635),
                                           "--widths": (3, (0.6, 5.0, 0.02))})
    rotor, widths = opt["--rotor-radius"], opt["--widths"]
    if not rotor >= 0:
        pc.fail(f"usage: {usage}")
    vacts, acts, outdir = pc.Table(args[0]), pc.Table(args[1]), args[2]
    ws = np.arange(widths[0], widths[1] + 0.5 * widths[2], widths[2])

    results = {}
    series = [("VACTS", vacts, None)]
    # Each cable length of the ACTS table is its own build: a fixed-length ACTS.
    acts_len = acts.col(LENGTH) if acts.has(LENGTH) else None
    for length in (pc.unique(acts_len) if acts_len is not None else [None]):
        name = "ACTS" if length is None else f"ACTS l={length:g} m"
        series.insert(len(series) - 1, (name, acts, length))
    for name, table, only in series:
        width, sep, length, r_q, h_i = rows_geometry(table, rotor)
        gamma = table.margin()
        theta = table.col(THETA)
        build = np.ones(table.n, bool) if only is None else pc.near(length, only)
        best = []
        for w in ws:
            allowed = (width <= w + 1e-12) & sep & np.isfinite(gamma) & build
            if not allowed.any():
                best.append((w, -np.inf, np.nan, np.nan, np.nan))
                continue
            g = np.where(allowed, gamma, -np.inf)
            top = g.max()
            # Ties (the margin of a point mass does not depend on l): the smallest footprint wins.
            tied = np.nonzero(g >= top - 1e-9 * max(1.0, abs(top)))[0]
            k = int(tied[np.argmin(width[tied])])
            best.append((w, gamma[k], theta[k], length[k], width[k]))
        gb = np.where(build, gamma, -np.inf)
        unconstrained = int(np.argmax(gb))
        results[name] = dict(best=np.array(best), r_q=r_q, h_i=h_i,
                             free=(gamma[unconstrained], theta[unconstrained], length[unconstrained],
                                   width[unconstrained]),
                             lengths=pc.unique(length[build]))

    fig, (ax, bx) = pc.plt.subplots(2, 1, figsize=(7.2, 7.0), sharex=True,
                                    gridspec_kw={"height_ratios": [3, 2]})
    names = [s[0] for s in series]
    acts_names = names[:-1]
    for name in names:
        r = results[name]
        b = r["best"]
        color = pc.COLORS[1] if name == "VACTS" else [pc.COLORS[0], pc.COLORS[2], pc.COLORS[3],
                                                      pc.COLORS[4]][acts_names.index(name) % 4]
        lens = r["lengths"]
        desc = (f"fixed l = {lens[0]:g} m" if len(lens) == 1
                else f"l in [{lens[0]:g}, {lens[-1]:g}] m")
        g = np.where(np.isfinite(b[:, 1]), b[:, 1], np.nan)
        ax.plot(b[:, 0], g, "-", color=color, lw=1.8,
                label=f"{name} ({desc})" if name == "VACTS" else f"{name.split(' ')[0]} ({desc})")
        gf, tf, lf, wf = r["free"]
        if name in (acts_names[0], "VACTS"):
            ax.plot([b[0, 0], b[-1, 0]], [gf, gf], ":", color=color, lw=1.0,
                    label=f"{name.split(' ')[0]} unconstrained best: {gf:.2f} N at {tf:.0f} deg")
        bx.plot(b[:, 0], b[:, 2], "-", color=color, lw=1.5, label=f"{name}: inclination")
    nobody = np.all([~(results[n]["best"][:, 1] >= 0) for n in names], axis=0)
    pc.shade_infeasible_x(ax, ws, nobody, label="nothing fits with margin >= 0")
    cx = bx.twinx()
    bv = results["VACTS"]["best"]
    cx.plot(bv[:, 0], bv[:, 3], "--", color=pc.COLORS[1], lw=1.2, label="VACTS: cable length")
    cx.set_ylabel("VACTS cable length l (m)")
    vl = results["VACTS"]["lengths"]
    cx.set_ylim(vl[0] - 0.05 * (vl[-1] - vl[0] + 1), vl[-1] + 0.05 * (vl[-1] - vl[0] + 1))
    cx.grid(False)
    allg = np.concatenate([results[n]["best"][:, 1] for n in results] + [[0.0]])
    pc.finite_limits(ax, allg)
    pc.shade_negative(ax)
    ax.set_ylabel("best capacity margin in the corridor (N)")
    ax.set_title("Corridor of width w: best feasible configuration (comparison (ii))", fontsize=10)
    ax.legend(loc="lower right", fontsize=7)
    bx.set_xlabel("corridor width w (m)")
    bx.set_ylabel("chosen inclination (deg)")
    h1, l1 = bx.get_legend_handles_labels()
    h2, l2 = cx.get_legend_handles_labels()
    bx.legend(h1 + h2, l1 + l2, loc="lower right", fontsize=7)
    ra = results[acts_names[0]]
    fig.text(0.01, 0.005,
             f"footprint W = min strip width of discs R_q = {ra['r_q']:.3f} m at l sin(theta) + h_I "
             f"(h_I: ACTS {ra['h_i']:.3f} m, VACTS {results['VACTS']['h_i']:.3f} m); "
             f"{pc.provenance(vacts)}", fontsize=6.5, color="0.4")
    pc.save(fig, outdir, "corridor")

    rows = []
    bv = results["VACTS"]["best"]
    for k in range(len(ws)):
        row = [float(ws[k])]
        for name in acts_names:
            ba = results[name]["best"]
            row += [float(ba[k, 1]), float(ba[k, 2])]
        rows.append(row + [float(bv[k, 1]), float(bv[k, 2]), float(bv[k, 3])])
    header = ["width_m"]
    for name in acts_names:
        tag = name.replace("ACTS", "acts").replace(" l=", "_l").replace(" m", "m")
        header += [f"{tag}_capacity_margin_N", f"{tag}_inclination_deg"]
    pc.write_table(os.path.join(outdir, "corridor.csv"),
                   header + ["vacts_capacity_margin_N", "vacts_inclination_deg", "vacts_length_m"],
                   rows[::5])


if __name__ == "__main__":
    main()
