#!/usr/bin/python3
"""Figure: the transit boundary of every model and damping variant of the catalogue.

One panel per case (model, variant, section, energy), in the section's free coordinates
(displacements from the saddle): the bisection boundary (filled region), the linear trace
on the same rays (dashed) and, for a damped saddle, the stable-manifold boundary (dots).
Each panel is titled with the model, the variant and the normal form's coupling verdict,
and quotes the relative Hausdorff distance of bisection to the linear trace, the area
ratio and the distance of the manifold boundary to bisection. The last panel is the legend.

Reads only the study's output (cases.csv, curves.csv, meta.json written by
study_catalogue_boundaries) and writes <figure_dir>/catalogue_boundaries.png.

Usage: /usr/bin/python3 studies/plot/catalogue_boundaries.py out/catalogue_boundaries docs/figures
"""

import math
import pathlib
import re
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import escape_plot as ep  # noqa: E402

plt = ep.plt

LINEAR, BISECTION, MANIFOLD = 0, 1, 2
COLUMNS = 4
FILL = "#c6dbef"  # light blue, opaque (smaller PNG than a transparent fill)


def coordinate_label(name):
    """'dpy' -> '$\\Delta p_y$', 'dY' -> '$\\Delta Y$' (a displacement from the saddle)."""
    base = name[1:] if name.startswith("d") else name
    if len(base) == 2 and base[0] == "p":
        base = f"p_{base[1]}"
    return rf"$\Delta {base}$" if name.startswith("d") else rf"${base}$"


def variant_text(variant):
    """The meta.json variant with its symbols typeset."""
    text = re.sub(r"\b(c_d|c_h|c_1|c_2|gamma_1|gamma_2)\b",
                  lambda m: "$" + m.group(1).replace("gamma", r"\gamma") + "$", variant)
    return text.replace("omega", r"$\omega$")


def sci(value):
    """1.6e-02 -> 1.6e-2 (short, for the panel notes)."""
    mantissa, exponent = f"{value:.1e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def power_of_ten(values):
    """The exponent e with 10^e <= max |values| < 10^(e+1) (0 for no values or zeros)."""
    largest = float(np.max(np.abs(values))) if len(values) else 0.0
    return int(math.floor(math.log10(largest))) if largest > 0 else 0


def axis_label(name, exponent):
    label = coordinate_label(name)
    return label if exponent == 0 else label + rf" ($\times 10^{{{exponent}}}$)"


def closed(u, v):
    return np.append(u, u[:1]), np.append(v, v[:1])


def main(argv=None):
    args = ep.plot_arguments("catalogue_boundaries", __doc__, argv)
    meta = ep.load_meta(args.data_dir)
    curves = ep.read_csv(args.data_dir / "curves.csv")
    cases = meta["cases"]
    rows = math.ceil((len(cases) + 1) / COLUMNS)

    fig, axes = plt.subplots(rows, COLUMNS, figsize=(10.8, 2.6 * rows))
    axes = axes.ravel()
    for ax, case in zip(axes, cases):
        index = case["index"]
        mine = curves["case"].astype(int) == index

        def curve(method):
            keep = mine & (curves["method"].astype(int) == method)
            order = np.argsort(curves["point"][keep])
            return curves["u"][keep][order], curves["v"][keep][order]

        bu, bv = curve(BISECTION)
        ex, ey = power_of_ten(bu), power_of_ten(bv)
        sx, sy = 10.0 ** -ex, 10.0 ** -ey
        u, v = closed(bu * sx, bv * sy)
        ax.fill(u, v, color=FILL, lw=0)
        ax.plot(u, v, color="tab:blue", lw=1.2)
        lu, lv = curve(LINEAR)
        u, v = closed(lu * sx, lv * sy)
        ax.plot(u, v, "--", color="k", lw=1.0)
        if case["damped"]:
            u, v = curve(MANIFOLD)
            ax.plot(u[::2] * sx, v[::2] * sy, "o", color="tab:red", ms=2.6, lw=0)
        centre = (0.5 * (lu.min() + lu.max()) * sx, 0.5 * (lv.min() + lv.max()) * sy)

        mode = ", $H_2$" if case["energy_mode"] == "quadratic" else ""
        verdict = (f"coupled ({case['coupling_size']:.2g})" if case["coupled"] else "uncoupled")
        ax.set_title(f"{case['model']}: {variant_text(case['variant'])}\n{verdict}, "
                     f"{case['equilibrium']}, {case['section']}", fontsize=8.5)
        names = case["free_coordinates"]
        ax.set_xlabel(axis_label(names[0], ex), labelpad=1)
        ax.set_ylabel(axis_label(names[1], ey), labelpad=1)
        ax.tick_params(labelsize=7)
        ax.locator_params(nbins=4)
        manifold = (f"manifold: {sci(case['hausdorff_manifold_bisection'])}" if case["damped"]
                    else "manifold: n/a (conservative)")
        note = (f"$h$ = {sci(case['h'])}{mode}\n$d_H$ = {sci(case['hausdorff_bisection_linear'])}\n"
                f"$A/A_{{lin}}$ = {case['area_ratio']:.4f}\n{manifold}")
        # Inside the region (every boundary here is convex around the trace's centre).
        ax.text(*centre, note, ha="center", va="center", fontsize=7.5, linespacing=1.3)
        ax.margins(0.08)

    legend_ax = axes[len(cases)]
    legend_ax.axis("off")
    handles = [
        plt.Rectangle((0, 0), 1, 1, fc=FILL, ec="tab:blue"),
        plt.Line2D([], [], ls="--", color="k"),
        plt.Line2D([], [], ls="", marker="o", color="tab:red", ms=4),
    ]
    legend_ax.legend(handles, [f"bisection ({meta['rays']} rays, tol {meta['tolerance']:g})",
                               "linear trace (same rays)",
                               "stable manifold (every 2nd ray)"],
                     loc="upper left", fontsize=8.5, frameon=False)
    legend_ax.text(0.0, 0.45,
                   "$d_H$: relative Hausdorff distance\nbisection vs linear trace\n"
                   "(units of the trace)\n"
                   f"coupled cases: {meta['coupled_cases']} of {meta['case_count']}\n"
                   "manifold: its distance to bisection",
                   transform=legend_ax.transAxes, va="top", fontsize=8.5)
    for ax in axes[len(cases) + 1:]:
        ax.axis("off")
    fig.suptitle("The transit boundary across the catalogue: linear trace, bisection and "
                 "stable manifold", fontsize=11)
    fig.tight_layout(h_pad=0.8, w_pad=0.6)
    ep.save(fig, args.figure_dir / "catalogue_boundaries.png")


if __name__ == "__main__":
    main()
