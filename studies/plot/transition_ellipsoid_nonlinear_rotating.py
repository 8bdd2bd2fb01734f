#!/usr/bin/python3
"""Figure: the nonlinear transition ellipsoid beside the linear one, ball on a rotating surface.

Left: the Poincaré section Sigma (qbar1 = section x) with the linear trace (dashed), the
bisection boundary of the nonlinear ball (solid) and the points of the nonlinear
ellipsoid's trace (dots). Middle: the linear transition ellipsoid E^s ∩ {H2 = h}; right: the
nonlinear one, W^s ∩ {E = h}, both in (qbar1, qbar2, pbar2) = (x, y, p_y / I) with the same
axes, coloured by the side of the critical surface q1 = p1, each with its trace on Sigma.
The nonlinear surface is drawn from its slices by planes x = const (each one a trace of
the surface computed like the section's, see nonlinear_transition_ellipsoid.hpp).

Reads out/transition_ellipsoid_nonlinear_rotating (study_transition_ellipsoid_nonlinear_rotating)
and writes <figure_dir>/transition_ellipsoid_nonlinear_rotating.png.

Usage: /usr/bin/python3 studies/plot/transition_ellipsoid_nonlinear_rotating.py \
    out/transition_ellipsoid_nonlinear_rotating docs/figures
"""

import pathlib
import sys

import numpy as np
from matplotlib.colors import to_rgba
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

import escape_plot as ep

STUDY = "transition_ellipsoid_nonlinear_rotating"


def slice_grid(table, columns=73):
    """The slices x = const of the nonlinear surface as a grid: each ring ordered by angle
    around its centre in (y, pbar2) and resampled to `columns` angles (periodic linear
    interpolation); the first and last slices are the extreme points (caps)."""
    rings = ep.split(table, "slice")
    keys = ("x", "y", "pbar2", "q1", "p1")
    t = np.linspace(-np.pi, np.pi, columns)
    grid = {k: [] for k in keys}
    for ring in rings:
        if ring["x"].size == 1:
            for k in keys:
                grid[k].append(np.full(columns, ring[k][0]))
            continue
        cy, cp = ring["y"].mean(), ring["pbar2"].mean()
        sy, sp = ring["y"].std(), ring["pbar2"].std()
        ang = np.arctan2((ring["pbar2"] - cp) / sp, (ring["y"] - cy) / sy)
        order = np.argsort(ang)
        a = np.concatenate([ang[order] - 2 * np.pi, ang[order], ang[order] + 2 * np.pi])
        for k in keys:
            v = np.tile(ring[k][order], 3)
            grid[k].append(np.interp(t, a, v))
    out = {k: np.array(v) for k, v in grid.items()}
    out["side"] = out["q1"] - out["p1"]
    return out


def render(data_dir, meta):
    plt = ep.plt
    data_dir = pathlib.Path(data_dir)
    lin = ep.load_grid(data_dir / "linear_surface.csv")
    nl = slice_grid(ep.read_csv(data_dir / "nonlinear_slices.csv"))
    traces = dict(zip(meta["traces"], ep.split(ep.read_csv(data_dir / "traces.csv"), "curve")))
    for group in [lin, nl, *traces.values()]:
        for key in ("x", "y"):
            group[key] = 100.0 * group[key]  # cm
    xs = 100.0 * meta["section"]["x"]
    c = meta["comparison"]

    fig = plt.figure(figsize=(13.0, 4.6))
    ax = fig.add_axes([0.055, 0.14, 0.2, 0.72])
    axl = fig.add_axes([0.25, 0.04, 0.3, 0.9], projection="3d", computed_zorder=False)
    axn = fig.add_axes([0.52, 0.04, 0.3, 0.9], projection="3d", computed_zorder=False)

    # Section.
    lt, nt, bi = traces["linear_trace"], traces["nonlinear_trace"], traces["bisection"]
    ax.fill(bi["y"], bi["pbar2"], color="#e3edf7", zorder=0)
    ax.plot(np.append(bi["y"], bi["y"][0]), np.append(bi["pbar2"], bi["pbar2"][0]), color="k",
            lw=1.5, zorder=2)
    ax.plot(np.append(lt["y"], lt["y"][0]), np.append(lt["pbar2"], lt["pbar2"][0]), color="k",
            lw=1.0, ls="--", zorder=2)
    ax.plot(nt["y"], nt["pbar2"], "o", color="tab:orange", ms=2.6, zorder=3)
    ax.set_xlabel(r"$\bar q_2 = y$ [cm]")
    ax.set_ylabel(r"$\bar p_2 = p_y / I$ [m/s]")
    ax.set_title(rf"section $\Sigma$: $\bar q_1 = {xs:g}$ cm", fontsize=10)
    for lim, key in ((ax.set_xlim, "y"), (ax.set_ylim, "pbar2")):
        lo = min(lt[key].min(), bi[key].min())
        hi = max(lt[key].max(), bi[key].max())
        lim(lo - 0.12 * (hi - lo), hi + 0.12 * (hi - lo))

    # Common 3-D limits.
    allx = np.concatenate([lin["x"].ravel(), nl["x"].ravel()])
    ally = np.concatenate([lin["y"].ravel(), nl["y"].ravel()])
    allp = np.concatenate([lin["pbar2"].ravel(), nl["pbar2"].ravel()])
    lims = [(allx.min(), allx.max()), (ally.min(), ally.max()), (allp.min(), allp.max())]
    lims = [(lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo)) for lo, hi in lims]

    def side_colors(side):
        return np.where(np.asarray(side)[..., None] < 0, np.array(to_rgba(ep.LEFT_PART, 0.42)),
                        np.array(to_rgba(ep.RIGHT_PART, 0.42)))

    def section_plane(ax3):
        yy, pp = np.meshgrid(lims[1], lims[2])
        ax3.plot_surface(np.full_like(yy, xs), yy, pp, color="0.6", alpha=0.12, shade=False,
                         zorder=0.5)

    def decorate(ax3, title):
        ax3.set_xlim(*lims[0])
        ax3.set_ylim(*lims[1])
        ax3.set_zlim(*lims[2])
        ax3.set_box_aspect((1.6, 1.0, 1.0))
        ax3.view_init(elev=20, azim=-62)
        ep.style_phase_axes(ax3)
        ax3.set_title(title, fontsize=10, y=0.97)

    for ax3, grid, trace, title in ((axl, lin, lt, r"linear: $E^s \cap \{H_2 = h\}$"),
                                    (axn, nl, bi, r"nonlinear: $W^s \cap \{E = h\}$")):
        ax3.plot_surface(grid["x"], grid["y"], grid["pbar2"],
                         facecolors=side_colors(grid["side"]), shade=False, rstride=1,
                         cstride=1, linewidth=0, antialiased=False, zorder=1)
        section_plane(ax3)
        ax3.plot(np.full(trace["y"].size + 1, xs), np.append(trace["y"], trace["y"][0]),
                 np.append(trace["pbar2"], trace["pbar2"][0]), color="k", lw=1.2, zorder=5)
        decorate(ax3, title)
    axn.scatter(np.full_like(nt["y"], xs), nt["y"], nt["pbar2"], color="tab:orange", s=3,
                depthshade=False, zorder=6)

    handles = [
        Line2D([], [], color="k", lw=1.0, ls="--", label="linear trace"),
        Line2D([], [], color="k", lw=1.5, label="bisection boundary\n(nonlinear ball)"),
        Line2D([], [], color="tab:orange", marker="o", ls="none", ms=3,
               label="trace of $W^s \\cap \\{E = h\\}$"),
        Patch(color=ep.LEFT_PART, label="left part ($q_1 < p_1$):\ntransits to the right"),
        Patch(color=ep.RIGHT_PART, label="right part"),
    ]
    fig.legend(handles=handles, loc="center left", bbox_to_anchor=(0.83, 0.5), frameon=False)
    m = meta["case"]
    text = ep.parameter_text(m) + (
        rf";  trace area nonlinear / linear = {c['area_ratio_nonlinear_to_linear']:.3f};  "
        rf"trace vs bisection along the rays: {c['nonlinear_vs_bisection_radial']:.1e} "
        rf"(relative), {c['trace_points_bracketed_by_classification']}/"
        rf"{meta['nonlinear_trace']['points']} points bracketed at $\pm${c['bracket_check_relative']:g}")
    fig.text(0.01, 0.015, text, fontsize=8, color="0.3")
    return fig


if __name__ == "__main__":
    data, figures = sys.argv[1:] if len(sys.argv) == 3 else sys.exit(__doc__)
    ep.save(render(data, ep.load_meta(data)), pathlib.Path(figures) / f"{STUDY}.png")
