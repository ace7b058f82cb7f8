"""The README's two ring-shear pictures (notebooks/figures/ringshear_demo_snapshot.png and
ringshear_demo_profile.png) from a demo run's first 3 s of shearing (snapshots every 0.1 s):

    build/mesocontact ringshear --preset demo --no-vtk --out /tmp/demo        # a few minutes on 2 cores
    PYTHONPATH=build/python /usr/bin/python3 notebooks/ringshear_demo_pictures.py /tmp/demo notebooks/figures

The snapshot is the last of the 3 s; the profile averages the second half (1.5-3 s of shearing),
mass-weighted over all heights, as the run's own profile.csv.
"""
import glob
import os
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mesocontact import _files, bulk  # noqa: E402


def main(run, out):
    files = sorted(glob.glob(os.path.join(run, "snapshots", "*.bin")))[:30]  # 3 s of shearing
    snap = bulk.read_snapshot(files[-1])
    a, _ = bulk.plot_snapshot(snap, title=f"demo preset after 3 s of shearing (t = {snap['time']:.1f} s)")
    _files.save_figure(a.figure, os.path.join(out, "ringshear_demo_snapshot.png"), dpi=90)
    plt.close(a.figure)
    g = bulk.preset("demo").geometry
    r, om = bulk.angular_velocity_profile(files[15:], np.linspace(g.inner_radius, g.outer_radius, 41))
    ax = bulk.plot_profile(r, om, g.split_radius, title="demo preset: scaled angular velocity, second half of "
                                                         "3 s of shearing")
    _files.save_figure(ax.figure, os.path.join(out, "ringshear_demo_profile.png"), dpi=90)


if __name__ == "__main__":
    main(*sys.argv[1:3])
