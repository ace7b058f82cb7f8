"""Time blocks for compare.py's rings: the LAMMPS full ring's and the bulk half ring's sector-mean
omega(r) in three 1 s blocks of the 3-6 s window, and their difference against its block-to-block
standard error (a check of the sector spread as the error: sectors of one ring are not independent).

    PYTHONPATH=build/python /usr/bin/python3 results/lammps-ring-ci/blocks.py WORKDIR 6 LABEL KEY=VALUE...

with the arguments compare.py ran with (its run folders are read, nothing is run again).
"""
import os
import sys
import json

import numpy as np
here = os.path.dirname(os.path.abspath(__file__))
src = open(os.path.join(here, "compare.py")).read()
# reuse the helpers: run everything up to the plotting (the runs exist; it only reads)
cut = src.index('rows = ["z_m,r_m')
ns = {"__file__": os.path.join(here, "compare.py")}
exec(compile(src[:cut], "compare.py", "exec"), ns)
cg = ns["cg"]
sector, copies, settled = ns["sector"], ns["copies"], ns["settled"]
snaps_l, snaps_f = ns["snaps_l"], ns["snaps_f"]
setup = os.path.join(settled, "setup.json")
def ring_mean(snaps, n):
    return np.mean([cg.coarse_grain([sector(s, k) for s in snaps], setup=setup, quiet=True).omega.values for k in range(n)], axis=0)
nu = ns["db"].volume_fraction.values
z = ns["db"].z.values
res = []
for lo in (3.0, 4.0, 5.0):
    bl = [s for s in snaps_l if lo - 1e-9 < s["time"] <= lo + 1 + 1e-9]
    bf = [s for s in snaps_f if lo - 1e-9 < s["time"] <= lo + 1 + 1e-9]
    res.append((ring_mean(bl, copies), ring_mean(bf, copies // 2)))
L = np.array([r[0] for r in res]); F = np.array([r[1] for r in res])
H = json.load(open(setup))["fill_height"]
for zk in (0.25, 0.5, 0.75):
    iz = int(np.argmin(abs(z - zk * H)))
    ok = nu[:, iz] > 0.3
    d = (L - F)[:, ok, iz]  # per block differences
    print(f"z={z[iz]:.4f}: mean diff {d.mean(0).mean():+.4f}, block sd of the diff (per cell, mean) {d.std(0, ddof=1).mean():.4f}, "
          f"|mean diff|/ (block sd/sqrt3) median {np.median(abs(d.mean(0)) / (d.std(0, ddof=1) / np.sqrt(3))):.2f}")
