"""Figure: the stable-manifold boundary against the bisection boundary on every model.

One bar per case (model, energy): the relative Hausdorff distance between the two
boundaries on the same rays (units of the linear trace), log scale, with the 1e-6
agreement target; beside it the CPU time of each method. Cases where the
manifold method did not solve every ray are marked.

Reads only the study's output (agreement.csv, meta.json written by
study_boundary_agreement) and writes <figure_dir>/boundary_agreement.png.

Usage: /usr/bin/python3 studies/plot/boundary_agreement.py out/boundary_agreement docs/figures
"""

import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import escape_plot as ep  # noqa: E402

plt = ep.plt


def main(argv=None):
    args = ep.plot_arguments("boundary_agreement", __doc__, argv)
    meta = ep.load_meta(args.data_dir)
    table = ep.read_csv(args.data_dir / "agreement.csv")
    names = [c["name"] for c in meta["cases"]]
    y = np.arange(len(names))[::-1]
    closed = table["closed"] > 0.5

    fig, (ax, axt) = plt.subplots(1, 2, figsize=(10.5, 4.6), sharey=True,
                                  gridspec_kw={"width_ratios": [1.4, 1]})
    d = np.where(closed, table["relative_hausdorff"], np.nan)
    colors = ["tab:green" if v <= 1e-6 else "tab:red" for v in np.nan_to_num(d, nan=1.0)]
    ax.barh(y, d, color=colors, left=1e-13)
    ax.set_xscale("log")
    ax.set_xlim(1e-12, 1e-2)
    ax.axvline(1e-6, color="k", ls="--", lw=1)
    ax.text(1.2e-6, y[0] + 0.45, "target 1e-6", fontsize=8)
    for yi, ok, n in zip(y, closed, table["manifold_points_ok"]):
        if not ok:
            ax.text(2e-12, yi, f"manifold incomplete: {int(n)}/{meta['rays']} rays",
                    va="center", fontsize=8, color="tab:red")
    ax.set_yticks(y)
    ax.set_yticklabels(names, fontsize=8)
    ax.set_xlabel("relative Hausdorff distance, manifold vs bisection")
    ax.set_title(f"{meta['rays']} rays, tolerance {meta['tolerance']:g}", fontsize=10)

    h = 0.38
    axt.barh(y + h / 2, table["bisection_cpu"] * 1e3, height=h, color="tab:gray",
             label="bisection (1 thread)")
    axt.barh(y - h / 2, table["manifold_cpu"] * 1e3, height=h, color="tab:purple",
             label="stable manifold")
    axt.set_xlabel("CPU time [ms]")
    axt.legend(fontsize=8, loc="lower right")
    fig.suptitle("Nonlinear transit boundary: stable-manifold continuation against bisection",
                 fontsize=11)
    fig.tight_layout()
    ep.save(fig, args.figure_dir / "boundary_agreement.png")


if __name__ == "__main__":
    main()
