#!/usr/bin/python3
"""Figure: the transit boundary on a section as a family in the energy h and the damping c_d.

Ball on the rotating surface. Top: the boundaries on the section Sigma (qbar1 = section x)
in (qbar2, pbar2) = (y, p_y / I), bisection (solid), stable manifold continued in the
parameter (dots on it) and linear trace (dashed), for the energies (left, c_d fixed) and the
dampings (right, h fixed). Bottom: their areas, every member of the continued manifold
families, and the thresholds where the transit region on Sigma vanishes (linear: the trace's
emptiness; nonlinear: where W^s ∩ {E = h} stops reaching the section).

Reads out/boundary_family (study_boundary_family) and writes
<figure_dir>/boundary_family.png.

Usage: /usr/bin/python3 studies/plot/boundary_family.py out/boundary_family docs/figures
"""

import pathlib
import sys

import numpy as np
from matplotlib.lines import Line2D

import escape_plot as ep

STUDY = "boundary_family"


def render(data_dir, meta):
    plt = ep.plt
    data_dir = pathlib.Path(data_dir)
    members = ep.read_csv(data_dir / "members.csv")
    curves = ep.split(ep.read_csv(data_dir / "curves.csv"), "curve")
    manifold = ep.read_csv(data_dir / "manifold_members.csv")
    thr = meta["thresholds"]
    fig, axes = plt.subplots(2, 2, figsize=(10.5, 7.6))
    cmap = plt.get_cmap("viridis")
    for family, (ax, key, label) in enumerate(((axes[0, 0], "h", "h"),
                                               (axes[0, 1], "c_d", "c_d"))):
        mask = members["family"] == family
        values = members[key][mask]
        lo, hi = values.min(), values.max()
        for cv in curves:
            if int(cv["family"][0]) != family:
                continue
            k = int(cv["member"][0])
            value = values[k]
            color = cmap(0.9 * (value - lo) / (hi - lo) if hi > lo else 0.5)
            method = int(cv["method"][0])
            y, p = np.append(cv["y"], cv["y"][0]), np.append(cv["pbar2"], cv["pbar2"][0])
            if method == 0:
                ax.plot(100 * y, p, color=color, lw=0.9, ls="--")
            elif method == 1:
                ax.plot(100 * y, p, color=color, lw=1.5, label=f"${label} = {value:.3g}$")
            elif method == 3:
                ax.plot(100 * cv["y"], cv["pbar2"], ".", color="tab:red", ms=2.0)
        ax.set_xlabel(r"$\bar q_2 = y$ [cm]")
        ax.set_ylabel(r"$\bar p_2 = p_y / I$ [m/s]")
        fixed = (rf"$c_d = {meta['arguments']['c_d_fixed']:g}$" if family == 0
                 else rf"$h = {meta['arguments']['h_fixed']:g}$")
        ax.set_title(("energy family" if family == 0 else "damping family") + ", " + fixed,
                     fontsize=10)
        handles, _ = ax.get_legend_handles_labels()
        handles += [Line2D([], [], color="0.3", lw=1.5, label="bisection"),
                    Line2D([], [], color="0.3", lw=0.9, ls="--", label="linear trace"),
                    Line2D([], [], color="tab:red", marker=".", ls="none",
                           label="stable manifold (continued)")]
        ax.legend(handles=handles, fontsize=7, loc="upper right", frameon=False)

    # Areas.
    for family, (ax, key) in enumerate(((axes[1, 0], "h"), (axes[1, 1], "c_d"))):
        mask = members["family"] == family
        x = members[key][mask]
        ax.plot(x, members["bisection_area"][mask] * 100, "o-", color="k", ms=4,
                label="nonlinear (bisection)")
        ax.plot(x, members["linear_area"][mask] * 100, "s--", color="tab:blue", ms=3.5,
                mfc="none", label="linear trace")
        fm = manifold["family"] == family
        ax.plot(manifold["parameter"][fm], manifold["area"][fm] * 100, "+", color="tab:red",
                ms=6, label="stable manifold, continued family")
        if family == 0:
            t = thr["energy"]
            lin, nl = t["linear_h"], t["nonlinear_estimate"]
            ax.set_xlabel("$h$ (model's $H - H(z^*)$)")
            ax.set_xlim(left=0)
        else:
            t = thr["damping"]
            lin, nl = t["linear_c_d"], t["nonlinear_estimate"]
            ax.set_xlabel(r"$c_d$ (internal damping; $c_h = c_d / I$)")
            ax.set_xlim(left=-0.1)
        ax.set_xlim(right=1.04 * max(lin, nl, x.max()))
        ax.axvline(lin, color="tab:blue", lw=0.8, ls=":")
        ax.axvline(nl, color="k", lw=0.8, ls=":")
        ax.plot([lin], [0], "s", color="tab:blue", ms=5, mfc="none",
                label=f"linear trace vanishes: {lin:.5g}")
        ax.plot([nl], [0], "o", color="k", ms=5,
                label=f"nonlinear region vanishes: {nl:.6g}\n(bisection; manifold: {t['manifold_area_root']:.6g})")
        ax.set_ylabel(r"area of the transit region on $\Sigma$ [cm m/s]")
        ax.set_ylim(bottom=-0.05 * ax.get_ylim()[1])
        ax.legend(fontsize=7, frameon=False)
    xs = 100 * meta["section"]["x"]
    p = meta["model"]["parameters"]
    fig.text(0.01, 0.005, rf"ball on a rotating surface, $\omega = {p['omega']:g}$, $I = {p['I']:.2g}$;"
             rf" section $\bar q_1 = {xs:g}$ cm; full energy; dotted lines: thresholds",
             fontsize=8, color="0.3")
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    return fig


if __name__ == "__main__":
    data, figures = sys.argv[1:] if len(sys.argv) == 3 else sys.exit(__doc__)
    ep.save(render(data, ep.load_meta(data)), pathlib.Path(figures) / f"{STUDY}.png")
