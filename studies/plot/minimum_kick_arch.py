#!/usr/bin/python3
"""Figure: the smallest transverse-velocity kick at the arch's well W1 that snaps it through.

Panels (studies/plot/kick_plot.py): (a) the smallest escaping speed against the damping c_d
(symmetric arch) and against the imperfection gamma_2 (c_d = 5 N s/m^2, top axis), with each
saddle's own minimum where they differ; (b) the (X, Y) plane with the zero-velocity curves
at the saddles' energies (symmetric arch and gamma_2 = 5e-5 m), the optimal kicks from W1
and the minimizing orbits; (c) the threshold speed against the kick's direction.

Usage: /usr/bin/python3 studies/plot/minimum_kick_arch.py out/minimum_kick_arch docs/figures
"""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import kick_plot  # noqa: E402

if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    kick_plot.plot(sys.argv[1], sys.argv[2], "minimum_kick_arch",
                   "Shallow arch: the smallest kick at the well W1 that snaps it through "
                   "(across S1 or S2)",
                   sweep_labels=["symmetric, vs $c_d$", r"$c_d = 5$, vs $\gamma_2$"],
                   parameter_label=[r"damping $c_d$ [N s/m$^2$]", r"imperfection $\gamma_2$ [m]"],
                   coordinate_labels=["X [m]", "Y [m]"],
                   speed_label=r"speed $|\dot q|$ [m/s]", log_x=True, sweep_axes=[0, 1])
