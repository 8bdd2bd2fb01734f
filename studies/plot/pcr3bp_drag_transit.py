#!/usr/bin/python3
"""Figure: PCR3BP with external drag near the shifted L1 in position space (Zhong & Ross,
section 5.3, left panel of figure "T: dissipative position space").

Caption (paper): the flow in the equilibrium region R projected onto position space (x, y),
the displacement from the now-shifted L1 equilibrium point (gray dot). Shown are a
saddle-type asymptotic orbit (A), two transit orbits (T) and a non-transit orbit (NT). The
larger light grey shaded ellipse and the dark grey shaded region are boundaries of initial
conditions of all possible transit orbits for the linearized system and the nonlinear
system with equal quadratic terms, whose common area is the medium grey region. The
smaller ellipse close to the origin is the periodic orbit and the two strips S1 and S2 are
the boundary of asymptotic orbits in the effective conservative system. Sun-Jupiter,
mu = 9.537e-4, c_h = 0.05.

Reads only the study's output (region.csv, lines.csv, orbits.csv, wedges.csv, meta.json
written by study_pcr3bp_drag_transit) and writes <figure_dir>/pcr3bp_drag_transit.png.

Usage: /usr/bin/python3 studies/plot/pcr3bp_drag_transit.py out/pcr3bp_drag_transit docs/figures
"""

import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import escape_plot as ep  # noqa: E402

plt = ep.plt
LIGHT, MEDIUM, DARK = "0.86", "0.66", "0.42"


def main(argv=None):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Polygon

    args = ep.plot_arguments("pcr3bp_drag_transit", __doc__, argv)
    d = args.data_dir
    meta = ep.load_meta(d)
    region = ep.read_csv(d / "region.csv")
    lines = dict(zip(meta["lines"], ep.split(ep.read_csv(d / "lines.csv"), "curve")))
    orbits = ep.split(ep.read_csv(d / "orbits.csv"), "orbit")
    wedges = ep.split(ep.read_csv(d / "wedges.csv"), "wedge")

    # Positions in units of 1e-4 (the region is a few 1e-4 across).
    u = 1e4
    X, Y = (u * v for v in meta["bounding_lines"]["box"])
    fig, ax = plt.subplots(figsize=(9.6, 5.6))
    fig.subplots_adjust(left=0.08, right=0.66, top=0.92, bottom=0.11)

    ax.add_patch(Polygon(np.c_[u * region["x_linear"], u * region["y_linear"]], fc=LIGHT,
                         ec="none", zorder=0))
    ax.add_patch(Polygon(np.c_[u * region["x"], u * region["y"]], fc=DARK, ec="none",
                         zorder=0.1))
    ax.add_patch(Polygon(np.c_[u * region["x_overlap"], u * region["y_overlap"]], fc=MEDIUM,
                         ec="none", zorder=0.2))
    el = lines["ellipse_of_transition"]
    ax.plot(u * el["x"], u * el["y"], color="0.3", lw=0.8, zorder=1)
    xs = np.r_[region["x"], region["x"][:1]]
    ys = np.r_[region["y"], region["y"][:1]]
    ax.plot(u * xs, u * ys, color="k", lw=1.0, zorder=1)

    # Zero-velocity curve of H2eff = h: no initial positions beyond it.
    for name in ("zero_velocity_upper", "zero_velocity_lower"):
        c = lines[name]
        ax.plot(u * c["x"], u * c["y"], color="0.25", lw=1.0, zorder=2)

    # Effective conservative system: strips S1, S2 and the periodic orbit.
    for name, ls in (("S1", "--"), ("S2", ":")):
        for side in ("plus", "minus"):
            c = lines[f"{name}_{side}"]
            ax.plot(u * c["x"], u * c["y"], color="0.15", lw=1.0, ls=ls, zorder=2)
        c = lines[f"{name}_plus"]
        # Label where the edge leaves the box at the top.
        t = np.linspace(0, 1, 400)
        px = c["x"][0] + t * (c["x"][1] - c["x"][0])
        py = c["y"][0] + t * (c["y"][1] - c["y"][0])
        inside = (np.abs(u * px) < 0.95 * X) & (np.abs(u * py) < 0.92 * Y)
        if inside.any():
            k = np.where(inside)[0][-1]
            ax.annotate(f"$S_{name[1]}$", xy=(u * px[k], u * py[k]), xytext=(3, -10),
                        textcoords="offset points", fontsize=10)
    po = lines["periodic_orbit"]
    ax.plot(u * po["x"], u * po["y"], color="k", lw=1.6, zorder=4)

    for name, text in (("n1", "$n_1$"), ("n2", "$n_2$")):
        c = lines[name]
        ax.plot(u * c["x"], u * c["y"], color="k", lw=1.2, zorder=3)
        ax.text(u * c["x"][1], 0.97 * Y, text, ha="center", va="top", fontsize=10,
                bbox=dict(fc="white", ec="none", pad=1))

    # Wedges of velocity at the T positions: nonlinear (dark), linear (light, on top).
    length = 0.28 * Y
    for w, info in zip(wedges, meta["wedges"]):
        x0, y0 = u * w["x"][0], u * w["y"][0]
        v = np.c_[w["vx"], w["vy"]]
        v = v / np.linalg.norm(v, axis=1)[:, None]
        pts = np.r_[[[x0, y0]], np.c_[x0 + length * v[:, 0], y0 + length * v[:, 1]]]
        linear = info["kind"] == "linear"
        ax.add_patch(Polygon(pts, fc="white" if linear else "0.3", ec="0.1",
                             lw=0.6, alpha=0.75 if linear else 0.9, zorder=6 if linear else 5))

    names = {"T": "transit (T)", "NT": "non-transit (NT)", "A": "asymptotic (A)"}
    seen = set()
    handles = []
    for o, info in zip(orbits, meta["orbits"]):
        label = info["label"]
        color = ep.COLORS[label]
        ax.plot(u * o["x"], u * o["y"], color=color, lw=1.5, zorder=7)
        ax.plot(u * o["x"][0], u * o["y"][0], "o", color=color, ms=4, zorder=8)
        ep.arrow_on(ax, u * o["x"], u * o["y"], 0.25 if label == "A" else 0.45, color)
        ax.annotate(label, xy=(u * o["x"][0], u * o["y"][0]),
                    xytext=(-15 if o["x"][0] < 0 else 5, 4), textcoords="offset points",
                    color=color, fontsize=10, fontweight="bold", zorder=9)
        if label not in seen:
            handles.append(Line2D([], [], color=color, lw=1.5, marker="o", ms=4,
                                  label=names[label]))
            seen.add(label)
    ax.plot([0], [0], "o", color="0.5", ms=7, mec="k", mew=0.6, zorder=9)

    a = meta["areas"]
    handles += [
        Patch(fc=LIGHT, ec="0.3", lw=0.8, label="linear ellipse of transition"),
        Patch(fc=DARK, ec="k", lw=1.0, label="nonlinear region (bisection)"),
        Patch(fc=MEDIUM, label="common to both"),
        Line2D([], [], color="k", lw=1.6, label="periodic orbit (effective\nconservative system)"),
        Line2D([], [], color="0.15", lw=1.0, ls="--", label="strip $S_1$ (stable tube)"),
        Line2D([], [], color="0.15", lw=1.0, ls=":", label="strip $S_2$ (unstable tube)"),
        Patch(fc="0.3", ec="0.1", label="wedge of velocity, nonlinear"),
        Patch(fc="white", ec="0.1", label="wedge of velocity, linear"),
        Line2D([], [], color="0.25", lw=1.0, label="zero-velocity curve of\n"
               "$H_2^{eff} = h$ (initial positions)"),
        Line2D([], [], color="0.5", marker="o", mec="k", lw=0, ms=7,
               label="shifted $L_1$"),
    ]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    ax.set_xlim(-X, X)
    ax.set_ylim(-Y, Y)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$x$ (displacement from the shifted $L_1$) [$10^{-4}$]")
    ax.set_ylabel(r"$y$ [$10^{-4}$]")
    p = meta["model"]["parameters"]
    ax.set_title(rf"PCR3BP with external drag, $\mu = {p['mu']:g}$, $c_h = {p['c_h']:g}$, "
                 rf"$H_2^{{eff}} = {meta['energy']['h']:g}$", fontsize=10)
    fig.text(0.01, 0.015,
             f"areas: linear {a['linear_polygon']:.3g}, nonlinear {a['nonlinear']:.3g}, "
             f"common {a['overlap']:.3g} (common / linear = {a['overlap_over_linear']:.3f}); "
             f"{meta['region']['rays']} rays, tolerance {meta['region']['tolerance']:g}",
             fontsize=8, color="0.3")
    ep.save(fig, args.figure_dir / "pcr3bp_drag_transit.png")


if __name__ == "__main__":
    main()
