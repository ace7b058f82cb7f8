"""The bulk DEM and the split-bottom ring shear cell (thesis ch. 2, 4-6; bulk/README.md).

    >>> from mesocontact import bulk
    >>> setup = bulk.preset("ci")             # or "demo", "thesis", "quarter"; print(setup.why)
    >>> summary = bulk.run(setup, "out-ci", quiet=True)
    >>> summary["r"], summary["omega"]       # omega = <v_phi>/(r Omega) across the cell

The engine takes its forces from the contact laws of mesocontact (the same C++
definitions the collision integrators use). Simulation gives numpy copies of the
particle arrays; read_snapshot reads the binary snapshots that run() writes.
"""
import os

import numpy as np

from . import _files, cg
from .io import MAX_WALLS, read_checkpoint, read_snapshot, read_vtu  # noqa: F401  (the readers, here too)

from ._core.bulk import (ContactLaw, Geometry, PlanarWall, RingShear, Simulation, WallState, check, preset,  # noqa: F401
                         preset_names, run, settle_speed_limit)

__all__ = ["ContactLaw", "Geometry", "RingShear", "Simulation", "check", "preset", "preset_names", "run", "settle_speed_limit", "read_snapshot",
           "angular_velocity_profile", "plot_profile", "plot_snapshot", "read_vtu", "read_checkpoint"]

def angular_velocity_profile(snapshots, r_edges, z_range=None):
    """omega(r) = w / Omega of the mobile particles over snapshots, w the mass-weighted angular
    velocity sum m (v_phi / r) / sum m in bins of r (the Heaviside kernel of mesocontact.cg).

    Parameters
    ----------
    snapshots : list of snapshot dicts (read_snapshot) or paths
    r_edges : array_like
        Equally spaced bin edges [m].
    z_range : (z0, z1), optional
        Heights [m] to include (default all).

    Returns
    -------
    (r_centres, omega) : arrays; omega NaN in empty bins.
    """
    r_edges = np.asarray(r_edges, float)
    if r_edges.ndim != 1 or r_edges.size < 2 or not np.allclose(np.diff(r_edges), r_edges[1] - r_edges[0], rtol=1e-9):
        raise ValueError("r_edges must be at least two equally spaced bin edges")
    snaps = [read_snapshot(s) if isinstance(s, (str, os.PathLike)) else s for s in snapshots]
    if not snaps:
        raise ValueError("angular_velocity_profile needs at least one snapshot")
    if z_range is None:
        z = np.concatenate([s["particles"]["position"][:, 2] for s in snaps])
        z_range = (z.min() - 1.0, z.max() + 1.0)
    omega = snaps[-1]["rotation_rate"] or 1.0
    opts = cg.Options(coordinates="rz", kernel="heaviside", rotation_rate=omega,
                      axes=((r_edges[0], r_edges[-1], r_edges.size - 1), (z_range[0], z_range[1], 1)))
    total = cg.sums(snaps[0], opts)[1]
    for s in snaps[1:]:
        total.add(cg.sums(s, opts)[1])
    return opts.grid()["r"], cg.derive(total, opts)["omega"]


def plot_profile(r, omega, split_radius, path=None, title="", ax=None):
    """omega(r) with the split marked and an erf fit (eq. 2.1).

    Parameters
    ----------
    r, omega : array_like
        Radii [m] and scaled angular velocity [-].
    split_radius : float
        R_s [m].
    path : str, optional
        Also save the figure there (PNG).
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.pyplot as plt

    r, omega = np.asarray(r), np.asarray(omega)
    ok = np.isfinite(omega)
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4))
    ax.plot(r[ok] * 1e3, omega[ok], "ko", ms=4, label="DEM, all heights (mass-weighted)")
    try:
        popt, _ = cg.fit_profile(r[ok], omega[ok], p0=(0.5, 0.5, split_radius, 0.01))
        xx = np.linspace(r[ok].min(), r[ok].max(), 300)
        ax.plot(xx * 1e3, cg.erf_profile(xx, *popt), "b-",
                label=f"erf fit (eq. 2.1): $R_c$ = {popt[2]*1e3:.1f} mm, $W$ = {popt[3]*1e3:.1f} mm")
    except Exception:  # noqa: BLE001 - the fit is decoration; the data are plotted regardless
        pass
    ax.axvline(split_radius * 1e3, color="r", lw=0.8, label=f"split of the bottom, $R_s$ = {split_radius * 1e3:.0f} mm")
    ax.set_xlabel("$r$ [mm]")
    ax.set_ylabel(r"$\omega = \langle v_\phi\rangle/(r\Omega)$")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8)
    if path is not None:
        ax.figure.tight_layout()
        _files.save_figure(ax.figure, path, dpi=110)
    return ax


def plot_snapshot(snapshot, path=None, title="", axes=None):
    """Top view (x, y) and the (r, z) cross-section of a snapshot, coloured by the scaled
    angular velocity v_phi/(r Omega) of each particle (glued particles grey).

    Parameters
    ----------
    snapshot : dict
        From read_snapshot.
    path : str, optional
        Also save the figure there (PNG).
    axes : (Axes, Axes), optional
        Where to draw the top view and the section.

    Returns
    -------
    (Axes, Axes)
    """
    import matplotlib.pyplot as plt

    p = snapshot["particles"]
    x, v = p["position"], p["velocity"]
    r = np.hypot(x[:, 0], x[:, 1])
    om = snapshot["rotation_rate"] or 1.0
    w = (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0]) / r ** 2 / om
    mobile = p["kind"] == 0
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1, 1.3]})
    a, b = axes
    fig = a.figure
    s = (p["radius"] / p["radius"].max()) ** 2 * 6
    a.scatter(x[~mobile, 0] * 1e3, x[~mobile, 1] * 1e3, s=s[~mobile], c="0.7")
    sc = a.scatter(x[mobile, 0] * 1e3, x[mobile, 1] * 1e3, s=s[mobile], c=w[mobile], cmap="viridis", vmin=0, vmax=1)
    a.set_aspect("equal")
    a.set_xlabel("$x$ [mm]"), a.set_ylabel("$y$ [mm]")
    a.set_title("top view", fontsize=9)
    b.scatter(r[~mobile] * 1e3, x[~mobile, 2] * 1e3, s=s[~mobile], c="0.7")
    b.scatter(r[mobile] * 1e3, x[mobile, 2] * 1e3, s=s[mobile], c=w[mobile], cmap="viridis", vmin=0, vmax=1)
    b.set_xlabel("$r$ [mm]"), b.set_ylabel("$z$ [mm]")
    b.set_title("all azimuths: r-z section", fontsize=9)
    fig.colorbar(sc, ax=[a, b], label=r"$v_\phi/(r\Omega)$ (glued particles grey)")
    fig.suptitle(title or f"t = {snapshot['time']:.3f} s", fontsize=10)
    if path is not None:
        _files.save_figure(fig, path, dpi=110)
    return a, b
