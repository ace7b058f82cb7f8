"""Drawing a coarse-grained field on an axes: takes and returns the ``ax``; the backend and pyplot's
state are the caller's."""
import numpy as np

from .band import surface_height


# How a field is named on a plot (mathtext), and the fields whose natural centre is 0 (drawn with a
# diverging map centred there); omega has the natural range [0, 1] (standing to rotating).
FIELD_LABELS = {
    "omega": r"$\omega = \langle v_\phi\rangle/(r\Omega)$", "friction": r"$\mu = \tau/p$",
    "shear_rate": r"$\dot\gamma$", "pressure": r"$p$", "shear_stress": r"$\tau$", "volume_fraction": r"$\nu$",
    "density": r"$\rho$", "fabric_volumetric": r"$F_v$", "fabric_deviatoric": r"$F_{dev}$", "coordination": r"$C$",
    "inertial_number": r"$I$", "p_star": r"$p^*$", "velocity": r"$V$", "stress": r"$\sigma$",
    "contact_stress": r"$\sigma^c$", "kinetic_stress": r"$\sigma^k$", "fabric": r"$F$", "strain_rate": r"$D$",
    "velocity_gradient": r"$L$",
}
CENTRED_AT_ZERO = ("velocity", "stress", "contact_stress", "kinetic_stress", "strain_rate", "velocity_gradient",
                   "wall_force")


def color_limits(values, weights=None, percentiles=(2.0, 98.0)):
    """Robust colour limits of a field: the given percentiles over the finite cells with enough
    samples (``weights``: a cell counts when its weight is at least half the median weight), so
    that a few sparse cells (at the free surface) do not set the scale. (lo, hi), or None."""
    v = np.asarray(values, float)
    ok = np.isfinite(v)
    if weights is not None:
        w = np.asarray(weights, float)
        good = ok & np.isfinite(w)
        if good.any():
            ok = good & (w >= 0.5 * np.median(w[good]))
    if not ok.any():
        return None
    lo, hi = np.percentile(v[ok], percentiles)
    return (float(lo), float(hi)) if hi > lo else (float(lo) - 0.5, float(hi) + 0.5)


def plot_field(ds, name, component=None, ax=None, band=None, surface=None, **kw):
    """A field of an (r, z) Dataset as a colour map, optionally with the band's centre and
    centre +- width drawn on it.

    The colour scale is robust (`color_limits`: the 2nd to 98th percentile over cells with
    enough particles), cells above the free surface are masked, fields centred at zero (velocity
    and tensor components) take a diverging map centred there and omega its natural range [0, 1];
    ``vmin``, ``vmax`` and ``cmap`` in ``kw`` override these.

    Parameters
    ----------
    ds : xarray.Dataset
    name : str
        A field, e.g. "friction", "volume_fraction", "stress".
    component : tuple, optional
        For vectors ("phi",) and tensors ("r", "phi"), by component name.
    ax : matplotlib Axes, optional
    band : BandFit, optional
        Drawn where it is a band (``band.ok``, never above the surface).
    surface : float, optional
        The free surface's height [m] (default: the band's, else `surface_height` of ``ds``);
        cells above it are masked and it is drawn as a line.

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(5, 3.6))
    v = ds[name]
    if component is not None:
        sel = dict(zip(("i", "j"), component))
        v = v.sel(**sel)
    if v.ndim != 2:
        raise ValueError(f"{name} has dims {v.dims}: give component= to pick a scalar")
    coord = ds.attrs.get("coordinates", "rz")[0]
    x, y = ds[coord].values, ds["z"].values
    if surface is None:
        surface = band.surface if band is not None and np.isfinite(band.surface) else (
            surface_height(ds) if "volume_fraction" in ds else np.inf)
    values = np.array(v.values, float)
    values[:, y > surface] = np.nan  # above the free surface: no material
    weights = ds["samples"].values if "samples" in ds else None
    opts = dict(kw)
    if name == "omega":
        opts.setdefault("vmin", 0.0), opts.setdefault("vmax", 1.0)
    else:
        lim = color_limits(values, weights)
        if lim is not None:
            if name in CENTRED_AT_ZERO or (component is not None and name != "fabric"):
                m = max(abs(lim[0]), abs(lim[1]))
                opts.setdefault("vmin", -m), opts.setdefault("vmax", m)
                opts.setdefault("cmap", "RdBu_r")
            else:
                opts.setdefault("vmin", lim[0]), opts.setdefault("vmax", lim[1])
    m = ax.pcolormesh(x * 1e3, y * 1e3, values.T, shading="nearest", **opts)
    label = FIELD_LABELS.get(name, name) + (f"$_{{{''.join(component)}}}$" if component else "")
    unit = v.attrs.get("units", "")
    ax.figure.colorbar(m, ax=ax, label=label + (f" [{unit}]" if unit and unit != "1" else ""))
    if np.isfinite(surface):
        ax.axhline(surface * 1e3, color="0.4", lw=0.8, ls=":", label="free surface")
    if band is not None:
        ok = band.ok & (band.z <= surface)
        ax.plot(band.centre[ok] * 1e3, band.z[ok] * 1e3, "w-", lw=1.2, label=r"band centre $R_c$ (eq. 2.1)")
        ax.plot((band.centre[ok] - band.width[ok]) * 1e3, band.z[ok] * 1e3, "w--", lw=0.8,
                label=r"$R_c \pm W$ (band width)")
        ax.plot((band.centre[ok] + band.width[ok]) * 1e3, band.z[ok] * 1e3, "w--", lw=0.8)
    if np.isfinite(surface) or band is not None:
        ax.legend(fontsize=6, loc="upper left", facecolor="0.85")
    ax.set_xlabel(f"${coord}$ [mm]")
    ax.set_ylabel("$z$ [mm]")
    return ax
