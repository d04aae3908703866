#!/usr/bin/python3
"""The paper's Fig. "4space": the four spaces of the wrench analysis of one configuration,
P -> H -> T -> W_a, from `vacts analyze STUDY --json` (studies/paper/four_spaces.yaml).

usage: plot_four_spaces.py ANALYZE_JSON OUTDIR [--fmin N] [--fmax N]
  P  : each quadrotor's four propeller forces at the cables' upper tensions, against [f_min, f_max]
       (taken from the JSON's resolved quadrotor when present, else --fmin/--fmax, default 0/4.5 N);
  H  : each quadrotor's upper thrust fz_hi for its moment demand at t_max, against 4 f_max (the
       constant thrust bound of an ACTS whose cable passes through the centre);
  T  : the box of cable tensions [t_min_i, t_max_i] (3 cables);
  W_a: the available wrench set (facets and vertices of the JSON) with the required wrench and the
       segment that realises the capacity margin.
Writes OUTDIR/four_spaces.{png,svg} (all four) and OUTDIR/wrench_set.{png,svg} (W_a alone)."""

import itertools
import json
import math
import os

import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

import plot_common as pc


def need(doc, key, path):
    if key not in doc:
        pc.fail(f"{path}: no field `{key}`; expected the output of `vacts analyze STUDY --json`")
    return doc[key]


def polytope_vertices(normals, offsets):
    """Vertices of {w : N w <= d} by triple plane intersection (small facet counts only)."""
    verts = []
    scale = max(1.0, float(np.max(np.abs(offsets))))
    for a, b, c in itertools.combinations(range(len(offsets)), 3):
        m = normals[[a, b, c]]
        if abs(np.linalg.det(m)) < 1e-10:
            continue
        w = np.linalg.solve(m, offsets[[a, b, c]])
        if np.all(normals @ w <= offsets + 1e-7 * scale):
            if not any(np.linalg.norm(w - v) < 1e-7 * scale for v in verts):
                verts.append(w)
    return np.array(verts)


def facet_polygons(normals, offsets, verts):
    """For each facet, its vertices ordered counter-clockwise about the facet normal."""
    scale = max(1.0, float(np.max(np.abs(verts))) if verts.size else 1.0)
    polys = []
    for n, d in zip(normals, offsets):
        on = verts[np.abs(verts @ n - d) <= 1e-6 * scale]
        if len(on) < 3:
            continue
        c = on.mean(axis=0)
        e1 = on[0] - c
        e1 -= (e1 @ n) * n
        if np.linalg.norm(e1) < 1e-12:
            e1 = on[1] - c
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n, e1)
        ang = np.arctan2((on - c) @ e2, (on - c) @ e1)
        polys.append(on[np.argsort(ang)])
    return polys


def box_faces(lo, hi):
    corners = np.array(list(itertools.product(*zip(lo, hi))))
    faces = []
    for axis in range(3):
        for side in (0, 1):
            val = (lo, hi)[side][axis]
            f = corners[np.isclose(corners[:, axis], val)]
            c = f.mean(axis=0)
            others = [k for k in range(3) if k != axis]
            ang = np.arctan2(f[:, others[1]] - c[others[1]], f[:, others[0]] - c[others[0]])
            faces.append(f[np.argsort(ang)])
    return faces


def draw_wrench(ax, normals, offsets, verts, req, gamma, limiting):
    polys = facet_polygons(normals, offsets, verts)
    coll = Poly3DCollection(polys, alpha=0.25, facecolor=pc.COLORS[0], edgecolor="0.25",
                            linewidths=0.6)
    ax.add_collection3d(coll)
    ax.scatter(*verts.T, s=6, color=pc.COLORS[0])
    for k, w in enumerate(req):
        ax.scatter(*w, s=40, color=pc.COLORS[1], marker="o", depthshade=False,
                   label="required wrench -m_p g" if k == 0 else None)
    if limiting is not None and math.isfinite(gamma):
        n, d, w = limiting
        foot = w + (d - n @ w) * n
        ax.plot(*np.stack([w, foot]).T, color=pc.COLORS[1], lw=2,
                label=f"capacity margin {gamma:.3g} N")
    pts = np.vstack([verts, np.atleast_2d(req)])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    mid, half = (lo + hi) / 2, max(hi - lo) / 2 * 1.05
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_xlabel("w_x (N)")
    ax.set_ylabel("w_y (N)")
    ax.set_zlabel("w_z (N)")
    ax.set_box_aspect((1, 1, 1), zoom=0.85)  # room for the z label
    ax.legend(loc="upper left", fontsize=7)


def main():
    args, opt = pc.command_line("plot_four_spaces.py ANALYZE_JSON OUTDIR [--fmin N] [--fmax N]", 2,
                                {"--fmin": (1, None), "--fmax": (1, None)})
    fmin, fmax = opt["--fmin"], opt["--fmax"]
    for name, val in opt.items():
        if val is not None and not val >= 0:
            pc.fail(f"{name} {val:g}: expected a finite force >= 0 (N)")
    path, outdir = args
    try:
        with open(path) as fh:
            doc = json.load(fh)
    except (OSError, json.JSONDecodeError) as e:
        pc.fail(f"{path}: {e}; expected the JSON of `vacts analyze STUDY --json`")
    quad_params = pc.find(doc, lambda d: "arm_length" in d and "thrust_max" in d)
    if quad_params is not None:
        fmin = float(quad_params.get("thrust_min", 0.0)) if fmin is None else fmin
        fmax = float(quad_params["thrust_max"]) if fmax is None else fmax
    fmin = 0.0 if fmin is None else fmin
    fmax = 4.5 if fmax is None else fmax

    status = need(doc, "status", path)
    gamma = pc.num(need(doc, "capacity_margin", path))
    cables = need(doc, "cables", path)
    quads = need(doc, "quadrotors", path)
    ws = need(doc, "wrench_set", path)
    req = np.array([pc.nums(v) for v in need(need(doc, "required", path), "vertices", path)])
    dim = int(ws.get("dimension", 3))
    if dim != 3:
        pc.fail(f"{path}: wrench_set.dimension {dim}; this figure draws the 3-D (point-mass) case")
    req = req[:, :3]
    normals = np.array([pc.nums(f["normal"][:3]) for f in ws.get("facets", [])]).reshape(-1, 3)
    offsets = pc.nums([f["offset"] for f in ws.get("facets", [])])
    verts = np.array([pc.nums(v[:3]) for v in ws.get("vertices", [])]).reshape(-1, 3)
    if verts.size == 0 and len(offsets):
        verts = polytope_vertices(normals, offsets)

    fig = pc.plt.figure(figsize=(11, 9.5))
    fig.subplots_adjust(wspace=0.25, hspace=0.25)
    # P: propeller forces at t_max, per quadrotor.
    ax = fig.add_subplot(2, 2, 1)
    width = 0.2
    for j, q in enumerate(quads):
        fp = pc.nums(q.get("propeller_forces_at_tension_max", [None] * 4))
        xs = j + (np.arange(4) - 1.5) * width
        ax.bar(xs, fp, width * 0.9, color=[pc.COLORS[k] for k in range(4)],
               label=None if j else None)
    for k in range(4):
        ax.bar([np.nan], [np.nan], color=pc.COLORS[k], label=f"propeller {k + 1}")
    ax.axhline(fmax, color="k", ls="--", lw=1, label=f"f_max = {fmax:g} N")
    ax.axhspan(fmax, fmax * 1.25, **pc.INFEASIBLE_STYLE)
    if fmin > 0:
        ax.axhline(fmin, color="k", ls=":", lw=1, label=f"f_min = {fmin:g} N")
        ax.axhspan(0, fmin, **pc.INFEASIBLE_STYLE)
    ax.set_ylim(0, fmax * 1.25)
    ax.set_xticks(range(len(quads)))
    ax.set_xticklabels([f"quad {j}" for j in range(len(quads))])
    ax.set_ylabel("propeller force f_p (N)")
    ax.set_title("P: propeller forces at t_max", fontsize=10)
    ax.legend(fontsize=6.5, loc="lower right")

    # H: the upper thrust for the moment demand, against the ACTS's 4 f_max.
    bx = fig.add_subplot(2, 2, 2)
    fz_hi = pc.nums([q.get("thrust_max") for q in quads])
    fz_used = np.array([np.nansum(pc.nums(q.get("propeller_forces_at_tension_max", [None] * 4)))
                        for q in quads], dtype=float)
    xs = np.arange(len(quads))
    bx.bar(xs - 0.2, fz_hi, 0.38, color=pc.COLORS[0], label="fz_hi(m_b): H upper bound")
    bx.bar(xs + 0.2, fz_used, 0.38, color=pc.COLORS[2], label="f_z = sum f_p at t_max")
    bx.axhline(4 * fmax, color="k", ls="--", lw=1, label=f"4 f_max = {4 * fmax:g} N (no moment)")
    bx.set_xticks(xs)
    bx.set_xticklabels([f"quad {j}" for j in range(len(quads))])
    bx.set_ylabel("thrust f_z (N)")
    bx.set_ylim(0, 4 * fmax * 1.15)
    bx.set_title("H: thrust space bound", fontsize=10)
    bx.legend(fontsize=6.5, loc="lower right")

    # T: tension box.
    cx = fig.add_subplot(2, 2, 3, projection="3d")
    lo = pc.nums([c.get("tension_min") for c in cables[:3]])
    hi = pc.nums([c.get("tension_max") for c in cables[:3]])
    if len(cables) >= 3 and np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)):
        cx.add_collection3d(Poly3DCollection(box_faces(lo, hi), alpha=0.25,
                                             facecolor=pc.COLORS[2], edgecolor="0.25"))
        top = max(hi) * 1.1
        cx.set_xlim(0, top)
        cx.set_ylim(0, top)
        cx.set_zlim(0, top)
    cx.set_xlabel("t_0 (N)")
    cx.set_ylabel("t_1 (N)")
    cx.set_zlabel("t_2 (N)")
    cx.set_box_aspect((1, 1, 1), zoom=0.85)
    limits = ", ".join(f"{c.get('limit', '?')}" for c in cables)
    cx.set_title(f"T: tension box (limits: {limits})", fontsize=9)

    # W_a.
    dx = fig.add_subplot(2, 2, 4, projection="3d")
    limiting = None
    if len(offsets) and req.size:
        best = None
        for w in req:
            dist = offsets - normals @ w
            k = int(np.argmin(dist))
            if best is None or dist[k] < best[0]:
                best = (dist[k], normals[k], offsets[k], w)
        limiting = best[1:]
    if verts.size:
        draw_wrench(dx, normals, offsets, verts, req, gamma, limiting)
    dx.set_title(f"W_a and the required wrench (status {status})", fontsize=10)
    fig.suptitle("The four spaces P -> H -> T -> W_a (Fig. 4space)", fontsize=11)
    fig.text(0.01, 0.01, os.path.basename(path), fontsize=7, color="0.4")
    pc.save(fig, outdir, "four_spaces")

    if verts.size:
        fig = pc.plt.figure(figsize=(6.5, 6.0))
        ex = fig.add_subplot(1, 1, 1, projection="3d")
        draw_wrench(ex, normals, offsets, verts, req, gamma, limiting)
        ex.set_title(f"Available wrench set W_a ({len(offsets)} facets), capacity margin "
                     f"{gamma:.3g} N", fontsize=10)
        pc.save(fig, outdir, "wrench_set")


if __name__ == "__main__":
    main()
