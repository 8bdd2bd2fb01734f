#!/usr/bin/python3
"""Figure: contours of the shallow arch's potential U(X, Y), symmetric and imperfect.

The paper's figure "contours_of_arch" (section 4.2): (a) the symmetric arch,
gamma_1 = gamma_2 = 0; (b) with small imperfections in both modes. The dots are the five
equilibria: the wells W1, W2 (center x center), the saddles S1, S2 (saddle x center) and
the hilltop H (saddle x saddle).

Reads only the study's output (<case>_potential.csv, equilibria.csv, meta.json written by
study_arch_landscape) and writes <figure_dir>/arch_landscape.png.

Usage: /usr/bin/python3 studies/plot/arch_landscape.py out/arch_landscape docs/figures
"""

import pathlib

import numpy as np

import escape_plot as ep
from escape_plot import plt

NAMES = ["W$_1$", "W$_2$", "S$_1$", "S$_2$", "H"]
TYPE_COLORS = {0: "tab:orange", 1: "tab:blue", 2: "tab:red", 3: "0.4"}
MM = 1e3  # axes in mm


def render(meta, data_dir, output):
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.6), dpi=ep.DPI, sharey=True)
    eq = ep.read_csv(data_dir / "equilibria.csv")
    nx, ny = meta["grid"]["nx"], meta["grid"]["ny"]
    for index, (ax, case, title) in enumerate(
            zip(axes, ("symmetric", "imperfect"), ("(a) symmetric", "(b) imperfect"))):
        grid = ep.read_csv(data_dir / f"{case}_potential.csv")
        X, Y, U = (grid[k].reshape(nx, ny) for k in ("X", "Y", "U"))
        rows = eq["case"] == index
        u_saddle = eq["U"][rows][eq["type"][rows] == 0]
        u_well = eq["U"][rows][eq["type"][rows] == 1]
        # Levels resolve the wells and the saddles; the rest of the range is coarser.
        low, high = U.min(), U.max()
        levels = np.unique(np.concatenate((np.linspace(low, high, 18),
                                           np.linspace(u_well.min(), u_saddle.max(), 12)[1:])))
        ax.contourf(X * MM, Y * MM, U, levels=levels, cmap="viridis")
        ax.contour(X * MM, Y * MM, U, levels=levels, colors="k", linewidths=0.3)
        if u_saddle.size:
            ax.contour(X * MM, Y * MM, U, levels=np.unique(u_saddle), colors="w",
                       linewidths=0.9, linestyles="--")
        for point, x, y, kind in zip(eq["point"][rows], eq["X"][rows], eq["Y"][rows],
                                     eq["type"][rows]):
            ax.plot(x * MM, y * MM, "o", ms=5, color=TYPE_COLORS[int(kind)], mec="k", mew=0.6)
            ax.annotate(NAMES[int(point)], (x * MM, y * MM), xytext=(4, 4),
                        textcoords="offset points", color="w", fontsize=9, weight="bold")
        p = meta["cases"][case]["parameters"]
        ax.set_title(rf"{title}: $\gamma_1 = {p['gamma_1'] * MM:g}$, "
                     rf"$\gamma_2 = {p['gamma_2'] * MM:g}$ mm")
        ax.set_xlabel("$X$ [mm]")
        ax.set_aspect("equal")
    axes[0].set_ylabel("$Y$ [mm]")
    p = meta["cases"]["symmetric"]["parameters"]
    fig.text(0.01, 0.01,
             f"clamped steel arch {p['L'] * MM:g} x {p['b'] * MM:g} x {p['d'] * MM:g} mm, "
             f"N_T = {p['N_T']:g} N; dashed: the saddles' level sets; "
             "blue wells, orange saddles, red hilltop", fontsize=7)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    ep.save(fig, output)


def main(argv=None):
    args = ep.plot_arguments("arch_landscape", __doc__, argv)
    meta = ep.load_meta(args.data_dir)
    render(meta, args.data_dir, args.figure_dir / "arch_landscape.png")


if __name__ == "__main__":
    main()
