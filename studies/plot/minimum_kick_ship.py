#!/usr/bin/python3
"""Figure: the smallest roll-pitch velocity kick at the upright ship that capsizes it.

Panels (studies/plot/kick_plot.py): (a) the smallest escaping speed against the roll damping
c_1, with equal pitch damping (c_2 = c_1) and unequal (c_2 = c_1 / 5); (b) the (X, Y) plane
with the zero-velocity curve at the saddles' energy, the optimal kicks from the upright
position and the minimizing orbit of the least-damped case; (c) the threshold speed against
the kick's direction.

Usage: /usr/bin/python3 studies/plot/minimum_kick_ship.py out/minimum_kick_ship docs/figures
"""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import kick_plot  # noqa: E402

if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    kick_plot.plot(sys.argv[1], sys.argv[2], "minimum_kick_ship",
                   "Ship: the smallest roll-pitch kick at the upright position that capsizes "
                   "it (across saddle+ or saddle-)",
                   sweep_labels=["$c_2 = c_1$", "$c_2 = c_1 / 5$"],
                   parameter_label="roll damping $c_1$",
                   coordinate_labels=["roll X", "pitch Y"],
                   speed_label=r"speed $|\dot q|$", log_x=True)
