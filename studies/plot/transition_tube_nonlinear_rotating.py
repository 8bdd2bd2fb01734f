#!/usr/bin/python3
"""Figure: the nonlinear transition tube beside the linear one, ball on a rotating surface.

Top: the linear transition tube {q1 = 0, H2 = h} with the linear periodic orbit S^1_h (left)
and the nonlinear one, the stable tube of the Lyapunov orbit of energy h drawn as tube orbits
from the section Sigma onto the orbit (right), in (qbar1, qbar2, pbar2) = (x, y, p_y / I).
Bottom left: the traces on Sigma (linear ellipse, stable tube, bisection check points).
Bottom right: the Lyapunov family, period against energy, with the linear period
2 pi / omega_p and the orbit of the figure marked.

Reads out/transition_tube_nonlinear_rotating (study_transition_tube_nonlinear_rotating) and
writes <figure_dir>/transition_tube_nonlinear_rotating.png.

Usage: /usr/bin/python3 studies/plot/transition_tube_nonlinear_rotating.py \
    out/transition_tube_nonlinear_rotating docs/figures
"""

import pathlib
import sys

import escape_plot as ep
import numpy as np

plt = ep.plt
NONLINEAR = "tab:purple"
LINEAR = "0.25"


def draw_tube_3d(ax, lines_or_surface, orbit, trace, xs, title, box_x, surface=False,
                 color=NONLINEAR, elev=20, azim=-62):
    if surface:
        s = lines_or_surface
        ax.plot_surface(s["x"], s["y"], s["pbar2"], color=ep.LEFT_PART, alpha=0.35, shade=False,
                        rstride=2, cstride=2, linewidth=0, antialiased=False)
    else:
        for line in lines_or_surface:
            ax.plot(line["x"], line["y"], line["pbar2"], color=color, lw=0.6, alpha=0.7)
    ax.plot(orbit["x"], orbit["y"], orbit["pbar2"], color="k", lw=2.0)
    ax.plot(np.full_like(trace["y"], xs), trace["y"], trace["pbar2"], color=color if not surface
            else "k", lw=1.4)
    y_lim = 1.25 * np.abs(trace["y"]).max()
    p_lim = 1.2 * max(np.abs(trace["pbar2"]).max(), np.abs(orbit["pbar2"]).max())
    yy, pp = np.meshgrid([-y_lim, y_lim], [-p_lim, p_lim])
    ax.plot_surface(np.full_like(yy, xs), yy, pp, color="0.6", alpha=0.12, shade=False)
    ax.set_xlim(-box_x, box_x)
    ax.set_ylim(-y_lim, y_lim)
    ax.set_zlim(-p_lim, p_lim)
    ax.set_box_aspect((2.0, 1.0, 1.0))
    ax.view_init(elev=elev, azim=azim)
    ep.style_phase_axes(ax)
    ax.set_title(title, fontsize=10, y=0.98)


def render(data_dir, meta, case=None):
    from matplotlib.lines import Line2D

    data_dir = pathlib.Path(data_dir)
    orbits = dict(zip(meta["curves"], ep.split(ep.read_csv(data_dir / "orbits.csv"), "curve")))
    traces = dict(zip(meta["traces"], ep.split(ep.read_csv(data_dir / "traces.csv"), "curve")))
    lines = ep.split(ep.read_csv(data_dir / "tube_lines.csv"), "line")
    surface = ep.load_grid(data_dir / "linear_surface.csv")
    family = ep.read_csv(data_dir / "family.csv")
    for group in [surface, *orbits.values(), *traces.values(), *lines]:
        for key in ("x", "y"):
            group[key] = 100.0 * group[key]
    xs = 100.0 * meta["section"]["x"]
    box_x = 100.0 * meta["box_x"]
    h = meta["arguments"]["h"]

    fig = plt.figure(figsize=(11.0, 8.0))
    ax_lin = fig.add_axes([0.0, 0.47, 0.5, 0.52], projection="3d")
    ax_non = fig.add_axes([0.5, 0.47, 0.5, 0.52], projection="3d")
    draw_tube_3d(ax_lin, surface, orbits["linear_periodic_orbit"], traces["linear"], xs,
                 f"linear transition tube $q_1 = 0$, $H_2 = {h:g}$", box_x, surface=True)
    draw_tube_3d(ax_non, lines, orbits["lyapunov_orbit"], traces["stable_tube"], xs,
                 f"nonlinear: stable tube of the Lyapunov orbit, $H - H^* = {h:g}$", box_x)

    ax = fig.add_axes([0.07, 0.07, 0.38, 0.36])
    lt, st, bs = traces["linear"], traces["stable_tube"], traces["bisection"]
    ax.fill(st["y"], st["pbar2"], color="#eadcf2", zorder=0)
    ax.plot(lt["y"], lt["pbar2"], color=LINEAR, lw=1.2, ls="--", zorder=2)
    ax.plot(np.append(st["y"], st["y"][0]), np.append(st["pbar2"], st["pbar2"][0]),
            color=NONLINEAR, lw=1.6, zorder=3)
    ax.plot(bs["y"], bs["pbar2"], "o", ms=4.5, mfc="none", mec="k", mew=0.9, zorder=4)
    c = meta["comparison"]
    ax.legend(handles=[
        Line2D([], [], color=LINEAR, ls="--", lw=1.2, label="linear trace (tube $q_1 = 0$)"),
        Line2D([], [], color=NONLINEAR, lw=1.6, label="stable tube of the Lyapunov orbit"),
        Line2D([], [], ls="none", marker="o", mfc="none", mec="k",
               label=f"bisection ({c['rays']} rays, tol $10^{{-10}}$)")],
        loc="upper left", frameon=False, fontsize=7.5)
    # Inset: how far the tube's trace is from the linear ellipse, radially, in units of it.
    dev = ep.read_csv(data_dir / "trace_deviation.csv")
    order = np.argsort(dev["angle"])
    axi = ax.inset_axes([0.62, 0.06, 0.36, 0.3])
    axi.plot(np.degrees(dev["angle"][order]), 100.0 * dev["radius_minus_one"][order],
             color=NONLINEAR, lw=1.2)
    axi.axhline(0.0, color=LINEAR, ls="--", lw=0.8)
    axi.set_xlim(-180, 180)
    axi.set_xticks([-180, 0, 180])
    axi.tick_params(labelsize=7)
    axi.set_title("tube radius / linear - 1 [%]", fontsize=7)
    axi.set_xlabel("angle [deg]", fontsize=7, labelpad=1)
    ax.set_xlabel(r"$\bar q_2 = y$ [cm]")
    ax.set_ylabel(r"$\bar p_2 = p_y / I$ [m/s]")
    ax.set_title(rf"Poincaré section $\Sigma$: $\bar q_1 = {xs:g}$ cm; tube vs bisection: "
                 rf"rel. Hausdorff {c['tube_vs_bisection_relative_hausdorff']:.1e}", fontsize=9)

    ax2 = fig.add_axes([0.57, 0.07, 0.38, 0.36])
    ax2.plot(family["energy"], family["period"], "-", color=NONLINEAR, lw=1.6,
             marker="o", ms=3)
    ax2.axhline(meta["family"]["linear_period"], color=LINEAR, ls="--", lw=1.0)
    ax2.plot([meta["orbit"]["energy"]], [meta["orbit"]["period"]], "*", color="k", ms=11,
             zorder=5)
    ax2.text(0.02, 0.93, r"linear period $2\pi/\omega_p$ (dashed); $\star$: the orbit above",
             transform=ax2.transAxes, fontsize=8, color="0.3")
    ax2.set_xlabel(r"energy $h = H - H^*$")
    ax2.set_ylabel("period $T$ [s]")
    ax2.set_title("Lyapunov family (pseudo-arclength continuation in $h$)", fontsize=9)
    lam = meta["orbit"]["multipliers"][0][0]
    ax2.text(0.02, 0.85, rf"at $h = {h:g}$: $\lambda_u = {lam:.1f}$", transform=ax2.transAxes,
             fontsize=8, color="0.3")
    p = meta["case"]["parameters"]
    fig.text(0.01, 0.005, rf"$\omega = {p['omega']:g}$, $c_d = 0$, $I = {p['I']:.2g}$; "
             rf"Lyapunov orbit $T = {meta['orbit']['period']:.6f}$ s, linear "
             rf"{meta['family']['linear_period']:.6f} s", fontsize=8, color="0.3")
    return fig


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 and argv[1] in ("-h", "--help") else 2
    data_dir, figure_dir = pathlib.Path(argv[1]), pathlib.Path(argv[2])
    meta = ep.load_meta(data_dir)
    fig = render(data_dir, meta)
    ep.save(fig, figure_dir / "transition_tube_nonlinear_rotating.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
