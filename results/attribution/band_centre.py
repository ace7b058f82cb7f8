"""mu in the band against mu in the band's centre, beside eq. 6.12 at the cells' p*.

The band of a study point is every cell whose shear rate exceeds eq. 6.4's threshold
(`local.csv`, `local_blocks.csv`); its slowly creeping edge has a lower mu than its centre.
This script reads the committed per-block band cells of the thesis preset and of the attribution
points and prints, for cells above 1 and 3 times the threshold, the mean over the blocks of each
block's median mu (+- the standard error over the blocks) and eq. 6.12 at the blocks' median p*.

    PYTHONPATH=build/python /usr/bin/python3 results/attribution/band_centre.py       (from the repository root)
"""
import os

import numpy as np

from mesocontact.study_analysis import eq_6_12  # the thesis's constants

HERE = os.path.dirname(os.path.abspath(__file__))
POINTS = {"thesis preset": os.path.join(HERE, "..", "thesis-base", "points", "00"),
          "base (attribution 0)": os.path.join(HERE, "points", "00"),
          "Omega/2pi = 0.01 1/s (attribution 6)": os.path.join(HERE, "points", "06")}


for name, d in POINTS.items():
    cells = np.genfromtxt(os.path.join(d, "local_blocks.csv"), delimiter=",", names=True)
    threshold = np.nanmin(np.genfromtxt(os.path.join(d, "local.csv"), delimiter=",", names=True)["shear_rate"])
    for factor in (1, 3):
        mu, eq, n = [], [], 0
        for b in np.unique(cells["block"]):
            m = (cells["block"] == b) & (cells["shear_rate"] > factor * threshold)
            mu.append(np.nanmedian(cells["mu"][m]))
            eq.append(eq_6_12(np.nanmedian(cells["p_star"][m])))
            n += int(m.sum())
        mu = np.array(mu)
        print(f"{name:38s} gamma_dot > {factor} x threshold: mu {mu.mean():.4f} +- {mu.std(ddof=1) / np.sqrt(mu.size):.4f} "
              f"over {mu.size} blocks ({n} block cells), eq. 6.12 {np.mean(eq):.4f}")
