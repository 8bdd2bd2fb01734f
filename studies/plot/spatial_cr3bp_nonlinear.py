#!/usr/bin/python3
"""Figure: the nonlinear transit boundary of the spatial Sun-Jupiter CR3BP at L1 (internal
drag) on the section x = x_L1 + dx, by bisection over S^3, against the linear trace.

Left and middle: slices in (dy, dpy) and (dz, dpz) through the trace's centre. The rays'
directions are the library's quasi-uniform set on S^3; drawn are the rays whose image E u lies
in a band around the plane (its off-plane part at most `band` of |E u|): the nonlinear
boundary points (filled, coloured by r - 1), the stable manifold's points of the same rays
(crosses), the linear trace's points of the same rays (hollow) and the linear trace's slice
through the centre (black). Right: the max relative
radial error |r - 1| and |V_nonlinear / V_linear - 1| against h (the section offset scaled
like sqrt(h)), with the fitted power laws.

Reads only the study's output (points.csv, slices.csv, sweep.csv, meta.json written by
study_spatial_cr3bp_nonlinear) and writes <figure_dir>/spatial_cr3bp_nonlinear.png (and the
PDF beside it).

Usage: /usr/bin/python3 studies/plot/spatial_cr3bp_nonlinear.py out/spatial_cr3bp_nonlinear docs/figures
"""

import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import escape_plot as ep  # noqa: E402

plt = ep.plt
NAMES = ["dy", "dz", "dpy", "dpz"]
LABELS = {"dy": r"$\delta y$", "dz": r"$\delta z$", "dpy": r"$\delta p_y$",
          "dpz": r"$\delta p_z$"}
SCALE = 1e3  # coordinates in units of 1e-3


def main(argv=None):
    args = ep.plot_arguments("spatial_cr3bp_nonlinear", __doc__, argv)
    d = args.data_dir
    meta = ep.load_meta(d)
    points = ep.read_csv(d / "points.csv")
    slices = ep.read_csv(d / "slices.csv")
    sweep = ep.read_csv(d / "sweep.csv")
    p = meta["parameters"]
    band = p["band"]

    fig, axes = plt.subplots(1, 3, figsize=(12.6, 5.0))
    fig.subplots_adjust(left=0.06, right=0.98, top=0.82, bottom=0.19, wspace=0.32)
    ok = points["ok"].astype(int) == 1
    err = points["radius"] - 1.0
    lim = np.nanmax(np.abs(err[ok]))
    sc = None
    for q, info in enumerate(meta["slices"]):
        ax = axes[q]
        u, v = NAMES[info["u"]], NAMES[info["v"]]
        m = ok & (points[f"off_plane_{q}"] <= band)
        s = slices["plane"].astype(int) == q
        ax.plot(SCALE * slices["u"][s], SCALE * slices["v"][s], color="black", lw=1.2,
                label="linear trace: slice through its centre")
        ax.scatter(SCALE * points["l" + u][m], SCALE * points["l" + v][m], s=9, facecolors="none",
                   edgecolors="0.5", lw=0.6, label="linear trace, same rays")
        sc = ax.scatter(SCALE * points[u][m], SCALE * points[v][m], c=err[m], s=10,
                        cmap="coolwarm", vmin=-lim, vmax=lim, lw=0, zorder=3,
                        label="nonlinear boundary (bisection)")
        ax.scatter(SCALE * points["m" + u][m], SCALE * points["m" + v][m], marker="x", s=7,
                   color="black", lw=0.4, zorder=4, label="stable manifold, same rays")
        c = meta["trace"]["center"]
        ax.plot(SCALE * c[info["u"]], SCALE * c[info["v"]], marker="+", color="black", ms=7)
        ax.set_xlabel(LABELS[u] + r" [$10^{-3}$]")
        ax.set_ylabel(LABELS[v] + r" [$10^{-3}$]")
        ax.set_title(f"({LABELS[u]}, {LABELS[v]}): {info['rays_in_band']} of "
                     f"{meta['boundary']['rays']} rays within the band {band:g}", fontsize=9.5)
        ax.set_aspect("equal", adjustable="datalim")
        ax.tick_params(labelsize=8)
        if q == 0:
            fig.legend(*ax.get_legend_handles_labels(), loc="lower left", ncol=4, fontsize=8,
                       frameon=False, bbox_to_anchor=(0.04, 0.0))
    cb = fig.colorbar(sc, ax=axes[:2], shrink=0.8, pad=0.02, aspect=30)
    cb.set_label(r"$r - 1$ (nonlinear radius / linear, along the ray)", fontsize=8)
    cb.ax.tick_params(labelsize=7)

    ax = axes[2]
    h = sweep["h"]
    fits = meta["fits"]
    for key, col, color, label in (
            ("max_relative_error", sweep["max_relative_error"], "tab:blue",
             r"max $|r - 1|$"),
            ("volume_ratio_minus_one", np.abs(sweep["volume_ratio"] - 1.0), "tab:red",
             r"$|V_{nl} / V_{lin} - 1|$")):
        f = fits[key]
        hh = np.geomspace(h.min(), h.max(), 50)
        ax.loglog(h, col, "o", color=color, ms=5, label=label)
        ax.loglog(hh, f["prefactor"] * hh ** f["order"], "-", color=color, lw=1.0,
                  label=f"fit: order {f['order']:.3f}")
    ax.loglog(h, sweep["rms_relative_error"], "s", color="tab:blue", mfc="white", ms=4,
              label=r"rms $|r - 1|$")
    ax.set_xlabel(r"energy above the saddle $h$")
    ax.set_ylabel("relative difference from the linear trace")
    ax.set_title(f"against h ({int(sweep['rays'][0])} rays, offset "
                 r"$\delta x \propto \sqrt{h}$)", fontsize=9.5)
    ax.legend(fontsize=7.5, loc="lower right", frameon=False)
    ax.tick_params(labelsize=8)

    b = meta["boundary"]
    mu = meta["model_parameters"]["mu"]
    fig.suptitle(rf"Spatial CR3BP, Sun-Jupiter ($\mu = {mu:g}$) at $L_1$, internal drag "
                 rf"$c_h = {p['c_h']:g}$: nonlinear transit boundary on $\delta x = {p['dx']:g}$"
                 rf" at $h = {p['h']:g}$ against the linear trace", fontsize=10.5)
    fig.text(0.5, 0.9,
             f"{b['rays']} rays, none failed ({b['rays_failed']}); volume ratio "
             f"{b['volume_ratio']:.5f}, max |r - 1| = {b['max_relative_error']:.4f}, "
             f"rms {b['rms_relative_error']:.4f}, max radial error "
             f"{b['max_radial_error']:.3g}; the stable manifold's radii within "
             f"{meta['manifold']['max_relative_difference']:.1e} of the bisection's "
             f"({meta['manifold']['rays_failed']} rays failed)", ha="center", fontsize=8,
             color="0.3")
    ep.save(fig, args.figure_dir / "spatial_cr3bp_nonlinear.png")


if __name__ == "__main__":
    main()
