#!/usr/bin/python3
"""Figure: the smallest kick before the neck of the rotating saddle surface that escapes.

Panels (studies/plot/kick_plot.py): (a) the smallest escaping speed at (x, y) = (-0.1, 0) m
against the rotation rate omega (internal damping c_d = 0.5 1/s); (b) the (x, y) plane with
the zero-velocity curves at the saddle's energy (omega = 0, 2, 4 rad/s), the optimal kicks
and the minimizing orbits; (c) the threshold speed against the kick's direction.

Usage: /usr/bin/python3 studies/plot/minimum_kick_ball.py out/minimum_kick_ball docs/figures
"""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import kick_plot  # noqa: E402

if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    kick_plot.plot(sys.argv[1], sys.argv[2], "minimum_kick_ball",
                   "Ball on the rotating saddle surface: the smallest kick before the neck "
                   "that escapes, against the rotation rate",
                   sweep_labels=[r"$c_d = 0.5$"],
                   parameter_label=r"rotation rate $\omega$ [rad/s]",
                   coordinate_labels=["x [m]", "y [m]"],
                   speed_label=r"speed $|\dot q|$ [m/s]")
