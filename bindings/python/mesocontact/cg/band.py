"""The shear band (sec. 2.1.1, 5.3.1): erf fits of omega(r) at each height (eq. 2.1, 5.4) and the
free surface."""
import math
from dataclasses import dataclass

import numpy as np

from .. import _files


@dataclass
class BandFit:
    """omega(r) = A1 + A2 erf((r - R_c)/W) fitted at each height (eq. 2.1, 5.4).

    Attributes (arrays over ``z`` [m]): ``centre`` R_c [m], ``width`` W [m], ``a1``, ``a2`` and
    their one-sigma errors ``centre_err``, ``width_err``, ...; ``ok`` where the fit is a band: it
    converged, lies below the free surface, has its centre inside the data's range, a resolved
    width and plateaus A1 -+ A2 of a scaled angular velocity (`band_is_resolved`). NaN where no
    fit was possible. ``surface`` [m]: the free surface's height (`surface_height`), NaN when
    not known.
    """
    z: np.ndarray
    centre: np.ndarray
    width: np.ndarray
    a1: np.ndarray
    a2: np.ndarray
    centre_err: np.ndarray
    width_err: np.ndarray
    a1_err: np.ndarray
    a2_err: np.ndarray
    ok: np.ndarray
    surface: float = float("nan")

    CSV_COLUMNS = ("z", "centre", "centre_err", "width", "width_err", "a1", "a2", "ok")

    def to_csv(self, path):
        """Write the fit at each height to ``path`` (columns `CSV_COLUMNS`, SI units; ``ok`` 0 or 1),
        atomically (a crash leaves the old file or none)."""
        with _files.written(path, "w") as f:
            f.write(",".join(self.CSV_COLUMNS) + "\n")
            for k in range(self.z.size):
                f.write(f"{self.z[k]:.6g},{self.centre[k]:.6g},{self.centre_err[k]:.3g},{self.width[k]:.6g},"
                        f"{self.width_err[k]:.3g},{self.a1[k]:.4g},{self.a2[k]:.4g},{int(self.ok[k])}\n")

    @classmethod
    def read_csv(cls, path, surface=float("nan")):
        """A BandFit from a `to_csv` file (the errors of A1 and A2 are not stored: NaN)."""
        t = np.genfromtxt(path, delimiter=",", names=True, ndmin=1)
        missing = [c for c in cls.CSV_COLUMNS if c not in (t.dtype.names or ())]
        if missing:
            raise ValueError(f"{path}: not a band fit: the columns {missing} are missing (expected {cls.CSV_COLUMNS})")
        nan = np.full(t.size, np.nan)
        return cls(z=t["z"], centre=t["centre"], width=t["width"], a1=t["a1"], a2=t["a2"], centre_err=t["centre_err"],
                   width_err=t["width_err"], a1_err=nan, a2_err=nan.copy(), ok=t["ok"] > 0, surface=float(surface))

    def __repr__(self):
        k = np.flatnonzero(self.ok)
        top = (f"top fitted height z = {self.z[k[-1]]:.4g} m: R_c = {self.centre[k[-1]]:.4g} m, "
               f"W = {self.width[k[-1]]:.3g} m" if k.size else "no height fitted")
        surf = f"; surface at {self.surface:.4g} m" if np.isfinite(self.surface) else ""
        return f"BandFit({k.size} of {self.z.size} heights; {top}{surf})"


# Eq. 6.4: the shear band is where the local shear rate exceeds 0.08 1/s at the thesis's
# Omega/2pi = 0.01 1/s; at another rate the threshold scales with Omega.
BAND_SHEAR_RATE = 0.08  # [1/s] at Omega = 2 pi 0.01 rad/s
BAND_SHEAR_RATE_OMEGA = 2 * math.pi * 0.01  # [rad/s]


def band_threshold(rotation_rate):
    """Eq. 6.4's shear-rate threshold [1/s] of the band at the outer wall's rotation rate Omega
    [rad/s]: 0.08 1/s (Omega / (2 pi 0.01 1/s)). Element-wise."""
    return BAND_SHEAR_RATE / BAND_SHEAR_RATE_OMEGA * np.abs(rotation_rate)


# The plateaus of a band's erf fit, A1 - A2 inside and A1 + A2 outside, are scaled angular
# velocities: 0 standing, 1 rotating with the outer wall. A fit whose plateau lies beyond
# this margin of [0, 1] extrapolates an erf through noise (a cell above the surface); its step
# 2 A2 must be at least 0.2.
PLATEAU_RANGE = (-0.2, 1.2)
MIN_STEP = 0.2


def band_is_resolved(params, errors, r_min, r_max):
    """Whether an erf fit (A1, A2, R_c, W) and its errors describe a band: finite errors, the
    centre inside [r_min, r_max], a width below that range with errors below the width, and the
    plateaus A1 -+ A2 inside `PLATEAU_RANGE` with a step 2 A2 of at least `MIN_STEP`."""
    a1, a2, rc, w = params
    lo, hi = PLATEAU_RANGE
    return bool(np.all(np.isfinite(errors)) and r_min < rc < r_max and w < r_max - r_min and errors[2] < w
                and errors[3] < w and 2 * a2 >= MIN_STEP and lo <= a1 - a2 <= hi and lo <= a1 + a2 <= hi)


def surface_height(ds):
    """The free surface's height H_s [m] from a coarse-grained volume fraction: the highest z
    where the r-averaged volume fraction is above half its median over the lower half of the
    packing. ``ds``: an (r, z) or z Dataset with ``volume_fraction``, time-averaged."""
    nu = np.asarray(ds["volume_fraction"].values, float)
    if nu.ndim == 2:
        with np.errstate(all="ignore"):
            nu = np.array([np.nanmean(c) if np.isfinite(c).any() else np.nan for c in nu.T])
    elif nu.ndim != 1:
        raise ValueError(f"surface_height needs a time-averaged (r, z) or z field, got dims {ds['volume_fraction'].dims}")
    return _surface_of_profile(ds["z"].values, nu)


def _surface_of_profile(z, nu):
    """`surface_height` of a volume-fraction profile nu(z) [m]."""
    fin = np.flatnonzero(np.isfinite(nu) & (nu > 0))
    if not fin.size:
        raise ValueError("surface_height: the volume fraction is empty everywhere")
    bulk = np.nanmedian(nu[fin[: max(1, fin.size // 2)]])
    return float(z[np.flatnonzero(np.nan_to_num(nu) > 0.5 * bulk).max()])


def erf_profile(r, a1, a2, rc, w):
    """omega(r) = A1 + A2 erf((r - R_c)/W) (eq. 2.1, 5.4); r, R_c, W [m], element-wise."""
    from scipy.special import erf
    return a1 + a2 * erf((np.asarray(r, float) - rc) / w)


def fit_profile(r, omega, sigma=None, p0=None, fix_amplitudes=False):
    """Least-squares erf fit of one profile omega(r) (eq. 2.1).

    Parameters
    ----------
    r, omega : array_like
        Radii [m] and scaled angular velocity [-]; NaN entries are ignored.
    sigma : array_like, optional
        Standard errors of omega (absolute); default: unweighted, errors scaled by the residuals.
    fix_amplitudes : bool
        Fit only R_c and W with A1 = A2 = 1/2 (the non-cohesive form).

    Returns
    -------
    (params, errors) : tuple of arrays (A1, A2, R_c [m], W [m]) and their one-sigma errors.
    """
    import warnings
    from scipy.optimize import OptimizeWarning, curve_fit

    r, omega = np.asarray(r, float), np.asarray(omega, float)
    ok = np.isfinite(omega) & np.isfinite(r)
    if sigma is not None:
        sigma = np.asarray(sigma, float)
        ok &= np.isfinite(sigma) & (sigma > 0)
    r, omega = r[ok], omega[ok]
    sg = sigma[ok] if sigma is not None else None
    if r.size < 5:
        raise ValueError(f"an erf fit needs at least 5 finite points, got {r.size}")
    if p0 is None:
        # the centre where omega crosses its mid value; the width a tenth of the range
        mid = 0.5 * (omega.min() + omega.max())
        rc0 = r[np.argmin(np.abs(omega - mid))]
        p0 = (0.5, 0.5, rc0, 0.1 * (r.max() - r.min()))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OptimizeWarning)
        if fix_amplitudes:
            popt, pcov = curve_fit(lambda x, rc, w: erf_profile(x, 0.5, 0.5, rc, w), r, omega, p0=p0[2:], sigma=sg,
                                   absolute_sigma=sg is not None, maxfev=20000)
            popt = np.r_[0.5, 0.5, popt]
            err = np.r_[0.0, 0.0, np.sqrt(np.diag(pcov))]
        else:
            popt, pcov = curve_fit(erf_profile, r, omega, p0=p0, sigma=sg, absolute_sigma=sg is not None, maxfev=20000)
            err = np.sqrt(np.diag(pcov))
    popt[3] = abs(popt[3])
    return popt, err


def fit_band(ds, fix_amplitudes=False, min_points=6, surface=None):
    """The band's centre R_c(z) and width W(z) from the omega field of an (r, z) Dataset.

    Parameters
    ----------
    ds : xarray.Dataset
        From `coarse_grain` in "rz" coordinates, time-averaged.
    fix_amplitudes : bool
        A1 = A2 = 1/2 (eq. 2.1) instead of free amplitudes (eq. 5.4).
    surface : float, optional
        The free surface's height [m]; heights above it are not fitted. Default: `surface_height`
        of the Dataset's volume fraction.

    Returns
    -------
    BandFit
    """
    om = np.asarray(ds["omega"].values)
    r, z = np.asarray(ds["r"].values), np.asarray(ds["z"].values)
    if om.ndim != 2:
        raise ValueError("fit_band needs a time-averaged (r, z) field")
    if surface is None:
        surface = surface_height(ds) if "volume_fraction" in ds else float("inf")
    n = z.size
    out = {k: np.full(n, np.nan) for k in ("centre", "width", "a1", "a2", "centre_err", "width_err", "a1_err", "a2_err")}
    okm = np.zeros(n, bool)
    for k in range(n):
        prof = om[:, k]
        if np.isfinite(prof).sum() < min_points or not z[k] <= surface:
            continue
        try:
            p, e = fit_profile(r, prof, fix_amplitudes=fix_amplitudes)
        except (RuntimeError, ValueError):
            continue
        out["a1"][k], out["a2"][k], out["centre"][k], out["width"][k] = p
        out["a1_err"][k], out["a2_err"][k], out["centre_err"][k], out["width_err"][k] = e
        rr = r[np.isfinite(prof)]
        okm[k] = band_is_resolved(p, e, rr.min(), rr.max())
    return BandFit(z=z, ok=okm, surface=float(surface) if np.isfinite(surface) else float("nan"), **out)
