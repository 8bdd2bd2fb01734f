#!/usr/bin/python3
"""Figure: L1 and L2 of the Sun-Jupiter PCR3BP as the external drag c_h grows.

The right panel of the paper's figure "T: dissipative position space" (section 4.3): the
curves of the equilibrium positions L1 and L2 in the rotating frame as functions of the
drag coefficient c_h, starting at c_h = 0 (black dots on the x-axis). Left: near m2, with
c_h marked every 0.05; L2 ends in a fold (saddle-node) at c_h = 0.1756, where the branch
turns back (dashed). Right: the whole L2 branch, which after the fold runs down to c_h = 0
at L5.

Reads only the study's output (branches.csv, special_points.csv, meta.json written by
study_pcr3bp_drag_equilibria) and writes <figure_dir>/pcr3bp_drag_equilibria.png.

Usage: /usr/bin/python3 studies/plot/pcr3bp_drag_equilibria.py \
           out/pcr3bp_drag_equilibria docs/figures
"""

import pathlib

import numpy as np

import escape_plot as ep
from escape_plot import plt

COLORS = {1: "tab:blue", 2: "tab:red"}
MARKS = (0.05, 0.1, 0.15, 0.2)


def before_fold(branch, specials, which):
    """Mask of the points up to the first fold of the branch (all if none)."""
    folds = [s for s in specials if s["branch"] == which and s["type"] == 0]
    mask = np.ones(branch["c_h"].size, dtype=bool)
    if folds:
        first = int(np.argmax(np.diff(branch["c_h"]) < 0)) + 1  # first point past the fold
        mask[first:] = False
    return mask


def draw_branch(ax, branch, mask, which, label):
    x, y = branch["x"], branch["y"]
    up = np.flatnonzero(mask)
    ax.plot(x[up], y[up], color=COLORS[which], lw=1.6, label=label)
    back = np.flatnonzero(~mask)
    if back.size:
        idx = np.concatenate(([up[-1]], back))
        ax.plot(x[idx], y[idx], color=COLORS[which], lw=1.0, ls="--",
                label=f"{label} past the fold")


def mark_c_h(ax, branch, mask, which):
    c, x, y = branch["c_h"][mask], branch["x"][mask], branch["y"][mask]
    for value in MARKS:
        if value > c.max() + 1e-12:
            continue
        xm, ym = np.interp(value, c, x), np.interp(value, c, y)
        ax.plot(xm, ym, "o", ms=3.5, mfc="white", mec=COLORS[which], mew=1.0)
        ax.annotate(f"{value:g}", (xm, ym), xytext=(4, -2), textcoords="offset points",
                    fontsize=7, color=COLORS[which])


def render(meta, table, specials, output):
    fig, (near, whole) = plt.subplots(1, 2, figsize=(9.0, 4.0), dpi=ep.DPI,
                                      gridspec_kw={"width_ratios": [1.25, 1]})
    m2 = meta["primaries"]["m2"]
    m1 = meta["primaries"]["m1"]
    for ax in (near, whole):
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.plot(*m2, "o", color="0.3", ms=6)
        ax.annotate("$m_2$", m2, xytext=(4, 4), textcoords="offset points")
    whole.plot(*m1, "o", color="0.3", ms=9)
    whole.annotate("$m_1$", m1, xytext=(6, 4), textcoords="offset points")
    for which, name in ((1, "L$_1$"), (2, "L$_2$")):
        rows = table["branch"] == which
        branch = {k: v[rows] for k, v in table.items()}
        mask = before_fold(branch, specials, which)
        for ax in (near, whole):
            draw_branch(ax, branch, mask, which, name)
            ax.plot(branch["x"][0], branch["y"][0], "ko", ms=4)
        mark_c_h(near, branch, mask, which)
    for s in specials:
        if s["type"] == 0:
            for ax in (near, whole):
                ax.plot(s["x"], s["y"], "kx", ms=7, mew=1.5)
            near.annotate(f"fold $c_h = {s['c_h']:.4f}$", (s["x"], s["y"]), xytext=(6, -10),
                          textcoords="offset points", fontsize=8)
    l5 = meta["lagrange_points"]["L5"]
    whole.plot(*l5, "ko", ms=4)
    whole.annotate("L$_5$", l5, xytext=(5, 4), textcoords="offset points")

    near.set_xlim(0.905, 1.1)
    near.set_ylim(-0.095, 0.012)
    near.set_aspect("equal")
    near.set_title("near $m_2$: labels give $c_h$")
    near.legend(loc="lower left", frameon=False)
    whole.set_xlim(-1.2, 1.3)
    whole.set_ylim(-1.05, 0.35)
    whole.set_aspect("equal")
    whole.set_title("the whole L$_2$ branch (fold, then back to L$_5$)")
    for ax in (near, whole):
        ax.set_xlabel(r"$\bar x$")
        ax.set_ylabel(r"$\bar y$")
    p = meta["parameters"]
    fig.suptitle(rf"PCR3BP, external drag, $\mu = {p['mu']:g}$: equilibria vs $c_h$",
                 fontsize=10)
    fig.tight_layout()
    ep.save(fig, output)


def main(argv=None):
    args = ep.plot_arguments("pcr3bp_drag_equilibria", __doc__, argv)
    meta = ep.load_meta(args.data_dir)
    table = ep.read_csv(args.data_dir / "branches.csv")
    raw = ep.read_csv(args.data_dir / "special_points.csv")
    specials = [{k: raw[k][i] for k in raw} for i in range(raw["branch"].size)]
    render(meta, table, specials, args.figure_dir / "pcr3bp_drag_equilibria.png")


if __name__ == "__main__":
    main()
