#!/usr/bin/python3
"""Figure: convergence of the nonlinear transit boundary to the linear trace as h -> 0.

Left: the relative Hausdorff distance d_rel between the bisection boundary and the linear
trace (in the trace's normalized coordinates) against the trace's size, log-log, for the
ball on the stationary and on the rotating surface and the PCR3BP with external drag,
with the least-squares fits d_rel ~ size^p; the sizes are shown relative to the largest of
each system (they are proportional to sqrt(h)). Dashed: the symmetric difference of the
two regions (relative to the linear area). Right: the radial deviation r(theta) - 1 of the
bisection boundary scaled by (size / size_max)^-p, one curve per energy: the curves
collapse when the leading nonlinear term dominates.

Reads only the study's output (convergence.csv, boundaries.csv, meta.json written by
study_boundary_convergence) and writes <figure_dir>/boundary_convergence.png.

Usage: /usr/bin/python3 studies/plot/boundary_convergence.py out/boundary_convergence docs/figures
"""

import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import escape_plot as ep  # noqa: E402

plt = ep.plt

STYLES = {
    "ball_stationary": ("tab:blue", "o", "ball, stationary surface"),
    "ball_rotating": ("tab:green", "s", "ball, rotating surface"),
    "pcr3bp": ("tab:red", "^", "PCR3BP, external drag"),
}


def main(argv=None):
    args = ep.plot_arguments("boundary_convergence", __doc__, argv)
    meta = ep.load_meta(args.data_dir)
    table = ep.read_csv(args.data_dir / "convergence.csv")
    curves = ep.read_csv(args.data_dir / "boundaries.csv")
    systems = meta["systems"]

    fig = plt.figure(figsize=(11.0, 4.6))
    ax = fig.add_axes([0.07, 0.12, 0.40, 0.78])
    side = [fig.add_axes([0.57, 0.12 + 0.27 * (2 - k), 0.41, 0.22]) for k in range(3)]

    for s, system in enumerate(systems):
        name = system["name"]
        color, marker, label = STYLES.get(name, ("k", "o", name))
        rows = table["system"].astype(int) == s
        size = table["size"][rows]
        rel = size / size.max()
        d = table["relative_hausdorff"][rows]
        sym = table["symmetric_difference"][rows]
        fit = meta["fits"][name]["relative_hausdorff"]
        p = fit["order"]
        ax.loglog(rel, d, marker, color=color, ms=6, mfc="none" if s else color,
                  label=rf"{label}: $p = {p:.3f}$")
        ax.loglog(rel, sym, marker, color=color, ms=4, alpha=0.6)
        ax.loglog(rel, sym, "--", color=color, lw=0.8, alpha=0.6)
        xs = np.geomspace(rel.min() * 0.8, 1.25, 20)
        # The fit in the plotted (relative) size: C (size_max rel)^p.
        ax.loglog(xs, fit["prefactor"] * (size.max() * xs) ** p, "-", color=color, lw=1.0)

        # Radial deviation, scaled by the fitted order.
        axs = side[s]
        sel = curves["system"].astype(int) == s
        energy = curves["energy"][sel].astype(int)
        n = int(energy.max()) + 1
        cmap = plt.get_cmap("viridis")
        for k in range(n):
            m = energy == k
            theta = curves["angle"][sel][m]
            dev = curves["radius"][sel][m] - 1.0
            scale = rel[k] ** (-p)
            axs.plot(theta, dev * scale, color=cmap(k / max(n - 1, 1)), lw=1.0,
                     label=rf"$h = {table['h'][rows][k]:.2g}$")
        axs.axhline(0.0, color="0.6", lw=0.6)
        axs.set_xlim(0, 2 * np.pi)
        axs.set_ylabel(r"$(r - 1)\,s^{-p}$", fontsize=8)
        axs.set_title(f"{label}: radial deviation, scaled by $s^{{-{p:.2f}}}$", fontsize=8,
                      pad=2)
        axs.tick_params(labelsize=7)
        if s < 2:
            axs.set_xticklabels([])
        else:
            axs.set_xlabel(r"ray angle $\theta$ (normalized trace coordinates)", fontsize=8)
        lo, hi = axs.get_ylim()
        axs.set_ylim(lo - 0.45 * (hi - lo), hi)
        axs.legend(fontsize=6, ncol=6, loc="lower center", frameon=False, handlelength=1.0,
                   columnspacing=0.8)

    ax.set_xlabel(r"relative size $s$ of the linear trace ($\propto \sqrt{h}$)")
    ax.set_ylabel(r"$d_{rel}$ = Hausdorff distance / trace size")
    ax.set_title("bisection boundary vs linear trace", fontsize=10)
    ax.grid(True, which="both", color="0.92", lw=0.5)
    ax.legend(loc="lower right", fontsize=7.5, frameon=False)
    b = meta["bisection"]
    ax.text(0.02, 0.98, f"{b['rays']} rays, tolerance {b['tolerance']:g}\n"
            "lines: least-squares fits; dashed: symmetric\ndifference of the regions / "
            "linear area", transform=ax.transAxes, va="top", fontsize=7, color="0.3")
    ep.save(fig, args.figure_dir / "boundary_convergence.png")


if __name__ == "__main__":
    main()
