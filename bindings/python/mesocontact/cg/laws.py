"""The band's power laws: the surface position against the filling height (eq. 2.2), the centre's
profile over the depth (eq. 5.5) and the width's (eq. 2.3)."""
import math
from dataclasses import dataclass

import numpy as np


@dataclass
class PowerLawFit:
    """y = c x^exponent (log-log least squares with errors): ``c``, ``exponent``, their errors."""
    c: float
    exponent: float
    c_err: float
    exponent_err: float

    def __call__(self, x):
        return self.c * np.asarray(x, float) ** self.exponent


def fit_surface_position(H, centre, split_radius, exponent=None, centre_err=None):
    """Fit of the surface band position R_s - R_c = c H^alpha against the filling height
    (eq. 2.2: alpha = 5/2). With ``exponent`` given, only c is fitted.

    Parameters
    ----------
    H, centre : array_like
        Filling heights [m] and surface band centres R_c [m].
    split_radius : float
        R_s [m].
    exponent : float, optional
        alpha held at this value.
    centre_err : array_like, optional
        Standard errors of the centres [m]: a weighted fit whose errors are scaled by the Birge
        ratio sqrt(chi^2/dof) when the points scatter more than their errors allow; without them
        the errors come from the scatter alone.

    Returns
    -------
    PowerLawFit
    """
    from scipy.optimize import curve_fit

    H, y = np.asarray(H, float), split_radius - np.asarray(centre, float)
    if np.any(y <= 0) or np.any(H <= 0):
        raise ValueError("R_s - R_c and H must be positive for a power-law fit")
    if centre_err is not None:
        e = np.asarray(centre_err, float)
        if e.shape != y.shape or not (np.all(np.isfinite(e)) and np.all(e > 0)):
            raise ValueError(f"centre_err must be finite, positive and one per centre, got {e!r}")
    weighted = centre_err is not None
    dof = max(1, y.size - (1 if exponent is not None else 2))

    def birge(model, p, sigma):
        return max(1.0, math.sqrt(float(np.sum(((model - p) / sigma) ** 2)) / dof)) if weighted else 1.0

    if exponent is None:
        sl = e / y if weighted else None  # the error of ln(R_s - R_c)
        p, c = curve_fit(lambda x, a, b: a + b * x, np.log(H), np.log(y), sigma=sl, absolute_sigma=weighted)
        err = np.sqrt(np.diag(c)) * birge(np.log(y), p[0] + p[1] * np.log(H), sl)
        return PowerLawFit(c=math.exp(p[0]), exponent=p[1], c_err=math.exp(p[0]) * err[0], exponent_err=err[1])
    p, c = curve_fit(lambda x, a: a * x ** exponent, H, y, p0=(y.mean() / np.mean(H ** exponent),),
                     sigma=e if weighted else None, absolute_sigma=weighted)
    err = math.sqrt(c[0, 0]) * birge(y, p[0] * H ** exponent, e if weighted else None)
    return PowerLawFit(c=p[0], exponent=exponent, c_err=err, exponent_err=0.0)


def centre_profile(z, H, split_radius, beta):
    """The band centre r_c(z) [m] of Unger et al.'s narrow-band argument with the surface law
    R_s - R_c = R_s (H/R_s)^beta (eq. 2.2): the band above height z is the band of a layer H - z
    over a split at r_c(z), so r_c [1 - ((H - z)/r_c)^beta] = R_s [1 - (H/R_s)^beta] (our reading of
    eq. 5.5, whose form the OCR lost; beta = 2.5 without cohesion). Solved by bisection."""
    z = np.atleast_1d(np.asarray(z, float))
    target = split_radius * (1 - (H / split_radius) ** beta)
    out = np.empty_like(z)
    for k, zz in enumerate(z):
        lo, hi = target, split_radius  # f(r) = r [1 - ((H - z)/r)^beta] - target is increasing in r
        f = lambda r: r * (1 - (max(H - zz, 0.0) / r) ** beta) - target  # noqa: E731
        if f(hi) < 0:
            out[k] = np.nan
            continue
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
        out[k] = 0.5 * (lo + hi)
    return out


def fit_centre_profile(z, centre, H, split_radius, centre_err=None):
    """beta and its error from a least-squares fit of `centre_profile` to measured centres R_c(z)."""
    from scipy.optimize import curve_fit

    z, c = np.asarray(z, float), np.asarray(centre, float)
    ok = np.isfinite(c) & (z < H)
    if ok.sum() < 3:
        raise ValueError(f"the centre profile fit needs 3 heights below H, got {ok.sum()}")
    sg = None if centre_err is None else np.asarray(centre_err, float)[ok]
    p, cov = curve_fit(lambda x, b: centre_profile(x, H, split_radius, b), z[ok], c[ok], p0=(2.5,), sigma=sg,
                       bounds=(0.5, 10.0))
    return float(p[0]), float(math.sqrt(cov[0, 0]))


@dataclass
class WidthProfileFit:
    """W(h) = W_top [1 - (1 - h/H)^2]^gamma (eq. 2.3: gamma = 1/2; eq. 5.6)."""
    w_top: float
    gamma: float
    w_top_err: float
    gamma_err: float
    height: float

    def __call__(self, h):
        return self.w_top * (1 - (1 - np.asarray(h, float) / self.height) ** 2) ** self.gamma


def fit_width_profile(h, width, height, width_err=None):
    """Fit of W(h) = W_top [1 - (1 - h/H)^2]^gamma to band widths at heights h [m] for filling
    height H [m] (eq. 2.3, 5.6). Returns `WidthProfileFit`."""
    from scipy.optimize import curve_fit

    h, W = np.asarray(h, float), np.asarray(width, float)
    ok = np.isfinite(W) & (h > 0) & (h < height)
    sg = np.asarray(width_err, float)[ok] if width_err is not None else None
    if ok.sum() < 3:
        raise ValueError(f"the width profile fit needs 3 heights inside (0, H), got {ok.sum()}")
    f = lambda x, a, g: a * (1 - (1 - x / height) ** 2) ** g  # noqa: E731
    p, c = curve_fit(f, h[ok], W[ok], p0=(np.nanmax(W), 0.5), sigma=sg, absolute_sigma=sg is not None)
    e = np.sqrt(np.diag(c))
    return WidthProfileFit(w_top=p[0], gamma=p[1], w_top_err=e[0], gamma_err=e[1], height=height)
