"""Shared figure of the minimum-kick studies (studies/plot/minimum_kick_<system>.py).

Reads the output of studies/drivers/kick_study.hpp (cases.csv, scan.csv, orbits.csv,
grid.csv, meta.json) and draws three panels:
  (a) the threshold curve: the smallest escaping speed against the swept parameter (NLopt's
      minimum, line and dots; the dense scan's smallest threshold, crosses), one curve per
      sweep, and, where a case has several saddles, each saddle's minimum (thin dashed);
  (b) configuration space: the zero-velocity curves (the energy of rest at the saddles'
      energies) of the cases with a grid, the saddles, the start q0, the optimal kick of
      every case as an arrow from q0 (colour: the parameter) and the minimizing orbits of
      the grid cases up to 1.25 x their transit time;
  (c) the threshold speed against the direction of the kick, from the dense scan, for the
      grid cases (no escape up to the scan's bound: gaps), NLopt's optimum marked.
"""

import math
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import escape_plot as ep  # noqa: E402

plt = ep.plt

SWEEP_COLORS = ["tab:blue", "tab:red", "tab:green"]
SADDLE_MARKERS = ["X", "P"]


def split_by(table, key):
    index = table[key].astype(int)
    return {k: {name: col[index == k] for name, col in table.items()} for k in np.unique(index)}


def parameter_format(value):
    return f"{value:g}"


def plot(data_dir, figure_dir, name, title, sweep_labels, parameter_label, coordinate_labels,
         speed_label, log_x=False, sweep_axes=None):
    """Renders <figure_dir>/<name>.png. sweep_axes: per sweep, which x axis of panel (a) it
    uses when the sweeps' parameters differ (0: bottom, 1: top), with parameter_label a list."""
    data_dir = pathlib.Path(data_dir)
    meta = ep.load_meta(data_dir)
    cases = ep.read_csv(data_dir / "cases.csv")
    scan = split_by(ep.read_csv(data_dir / "scan.csv"), "case")
    orbits = split_by(ep.read_csv(data_dir / "orbits.csv"), "case")
    grids = split_by(ep.read_csv(data_dir / "grid.csv"), "grid")
    case_meta = meta["cases"]

    fig, axes = plt.subplots(1, 3, figsize=(13.5, 4.2), gridspec_kw={"width_ratios": [1, 1.1, 1]})
    fig.suptitle(title, fontsize=10)

    # (a) the threshold curves
    ax = axes[0]
    sweeps = np.unique(cases["sweep"].astype(int))
    twin = None
    for sweep in sweeps:
        mask = cases["sweep"].astype(int) == sweep
        target = ax
        if sweep_axes and sweep_axes[sweep] == 1:
            if twin is None:
                twin = ax.twiny()
            target = twin
        x = cases["parameter"][mask]
        color = SWEEP_COLORS[sweep % len(SWEEP_COLORS)]
        target.plot(x, cases["speed"][mask], "-o", color=color, ms=3.5, lw=1.2,
                    label=f"{sweep_labels[sweep]}: NLopt")
        target.plot(x, cases["scan_speed"][mask], "x", color="k", ms=5, lw=0.8,
                    label="scan of %d directions" % meta["scan_directions"] if sweep == sweeps[0]
                    else None)
        saddle_columns = sorted(c for c in cases if c.startswith("speed_saddle_"))
        if len(saddle_columns) > 1:
            spread = max(np.nanmax(np.abs(cases[c][mask] - cases["speed"][mask]))
                         for c in saddle_columns)
            if spread > 1e-6 * np.nanmax(cases["speed"][mask]):
                for s, column in enumerate(saddle_columns):
                    saddle_name = case_meta[int(np.flatnonzero(mask)[0])]["saddles"][s]["name"]
                    target.plot(x, cases[column][mask], "--", color=color, lw=0.7,
                                label=f"{sweep_labels[sweep]}: across {saddle_name} only")
        if log_x and not (sweep_axes and sweep_axes[sweep] == 1):
            target.set_xscale("log")
    if sweep_axes:
        ax.set_xlabel(parameter_label[0], color=SWEEP_COLORS[0])
        if twin is not None:
            twin.set_xlabel(parameter_label[1], color=SWEEP_COLORS[1])
    else:
        ax.set_xlabel(parameter_label)
    ax.set_ylabel(speed_label)
    handles, labels = ax.get_legend_handles_labels()
    if twin is not None:
        h2, l2 = twin.get_legend_handles_labels()
        handles, labels = handles + h2, labels + l2
    ax.legend(handles, labels, loc="upper left", fontsize=7, frameon=False)
    ax.set_title("(a) the smallest kick that escapes", loc="left")
    ax.grid(alpha=0.3)

    # (b) configuration space
    ax = axes[1]
    parameters = cases["parameter"]
    cmap = plt.get_cmap("viridis")
    finite = parameters[np.isfinite(parameters)]
    low, high = float(finite.min()), float(finite.max())

    def shade(value, sweep):
        t = 0.5 if high == low else (value - low) / (high - low)
        if log_x and low > 0:
            t = (math.log(value) - math.log(low)) / (math.log(high) - math.log(low))
        return cmap(0.1 + 0.8 * t) if len(sweeps) == 1 else plt.get_cmap(
            ["Blues", "Reds", "Greens"][sweep % 3])(0.35 + 0.6 * t)

    saddle_energies = []
    for grid_meta in meta["grids"]:
        k = grid_meta["case"]
        g = grids[meta["grids"].index(grid_meta)]
        n = grid_meta["points_per_axis"]
        q1 = g["q1"].reshape(n, n)
        q2 = g["q2"].reshape(n, n)
        energy = g["rest_energy"].reshape(n, n)
        for s, saddle in enumerate(case_meta[k]["saddles"]):
            saddle_energies.append(saddle["energy"])
            ax.contour(q1, q2, energy, levels=[saddle["energy"]],
                       colors=[shade(parameters[k], int(cases["sweep"][k]))],
                       linewidths=0.9, linestyles="-" if s == 0 else "--")
        orbit = orbits.get(k)
        if orbit is not None:
            ax.plot(orbit["q1"], orbit["q2"], ":", color=shade(parameters[k], int(cases["sweep"][k])),
                    lw=1.1)
    start = np.array(case_meta[0]["start"])
    span = []
    grid_cases = [g["case"] for g in meta["grids"]]
    for k, c in enumerate(case_meta):
        for s, saddle in enumerate(c["saddles"]):
            q = saddle["state"][:2]
            span.append(np.linalg.norm(np.array(q) - np.array(c["start"])))
            if k not in grid_cases:
                continue
            ax.plot(q[0], q[1], SADDLE_MARKERS[s % 2], color="k", ms=6, zorder=5)
            if k == grid_cases[0]:
                ax.annotate(saddle["name"], q, textcoords="offset points", xytext=(5, 4),
                            fontsize=8)
    length = 0.35 * max(span)
    for k, c in enumerate(case_meta):
        q0 = np.array(c["start"])
        d = np.array([cases["direction_1"][k], cases["direction_2"][k]])
        color = shade(parameters[k], int(cases["sweep"][k]))
        ax.annotate("", q0 + length * d, q0,
                    arrowprops=dict(arrowstyle="-|>", color=color, lw=1.2, mutation_scale=9))
    ax.plot(start[0], start[1], "o", color="k", ms=4, zorder=6)
    ax.annotate("$q_0$", start, textcoords="offset points", xytext=(-12, -11), fontsize=8)
    ax.plot([], [], "-", color="0.4", lw=0.9, label="zero-velocity curve (rest at the saddle's energy)")
    ax.plot([], [], ":", color="0.4", lw=1.1, label="minimizing orbit")
    ax.plot([], [], marker=r"$\rightarrow$", ls="none", color="0.4", ms=10, label="optimal kick")
    ax.legend(loc="best", fontsize=7, frameon=True, framealpha=0.85)
    ax.set_xlabel(coordinate_labels[0])
    ax.set_ylabel(coordinate_labels[1])
    ax.set_title("(b) optimal kicks, orbits, zero-velocity curves", loc="left")
    ax.ticklabel_format(style="sci", scilimits=(-3, 3))
    if len(sweeps) == 1:
        mappable = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(low, high))
        fig.colorbar(mappable, ax=ax, fraction=0.046, pad=0.02, label=parameter_label)

    # (c) threshold against direction
    ax = axes[2]
    for grid_meta in meta["grids"]:
        k = grid_meta["case"]
        s = scan[k]
        order = np.argsort(s["angle"])
        color = shade(parameters[k], int(cases["sweep"][k]))
        sweep = int(cases["sweep"][k])
        label_parameter = parameter_label[sweep] if isinstance(parameter_label, list) else \
            parameter_label
        ax.plot(np.degrees(s["angle"][order]), s["speed"][order], "-", color=color, lw=1.0,
                label=f"{label_parameter.split(' [')[0]} = {parameter_format(parameters[k])}")
        best = math.degrees(math.atan2(cases["direction_2"][k], cases["direction_1"][k]))
        ax.plot(best, cases["speed"][k], "*", color=color, ms=9, markeredgecolor="k",
                markeredgewidth=0.5)
    ax.set_xlim(-180, 180)
    ax.set_xticks(range(-180, 181, 90))
    ax.set_xlabel("direction of the kick [deg]")
    ax.set_ylabel(speed_label)
    ax.set_title("(c) threshold speed by direction (* NLopt)", loc="left")
    ax.legend(loc="upper right", fontsize=7, frameon=False)
    ax.grid(alpha=0.3)

    fig.tight_layout()
    ep.save(fig, pathlib.Path(figure_dir) / f"{name}.png")
