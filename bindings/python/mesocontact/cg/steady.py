"""The steady window: where the band stops drifting, from fits over blocks of snapshots."""
import math
from dataclasses import dataclass

import numpy as np

from .._core import cg as _cg
from .band import _surface_of_profile, fit_profile
from .fields import Options, setup_of, derive, options, snapshots_of, sums


@dataclass
class SteadyWindow:
    """The snapshots over which the band no longer moves: ``window`` (t0, t1) [s], and the band
    centre and width in each height slab and block of snapshots (``centre``, ``width`` and their
    errors, arrays (slab, block) [m]; ``times`` the blocks' mid times [s], ``heights`` the
    slabs' mid heights [m]) from which it was chosen; ``surface`` [m] the packing's height;
    ``threshold`` the drift test's number of standard errors."""
    window: tuple
    times: np.ndarray
    centre: np.ndarray
    width: np.ndarray
    centre_err: np.ndarray
    width_err: np.ndarray
    steady: bool
    heights: np.ndarray = None
    surface: float = float("nan")
    threshold: float = float("nan")

    def __repr__(self):
        return (f"SteadyWindow(window=({self.window[0]:.4g}, {self.window[1]:.4g}) s, steady={self.steady}, "
                f"{self.times.size} blocks, {1 if self.centre.ndim == 1 else self.centre.shape[0]} height slab(s))")


def drift_threshold(series, false_alarm=0.05):
    """The number of standard errors beyond which a slope (or an outlying block) counts, so that
    ``series`` steady series together raise a false alarm with probability ``false_alarm``
    (two-sided normal quantile with Bonferroni's correction: 2.24 for 2 series, 2.64 for 6)."""
    from scipy.stats import norm

    return float(norm.isf(false_alarm / (2 * series)))


def _drifts(t, y, err, threshold):
    """Whether y(t) has a linear trend: the least-squares slope beyond ``threshold`` sigma,
    sigma from the scatter about the line (or the fit errors, when those are larger)."""
    tc = t - t.mean()
    slope = (tc @ (y - y.mean())) / (tc @ tc)
    resid = y - y.mean() - slope * tc
    var = max(resid @ resid / max(len(t) - 2, 1), float(np.mean(np.asarray(err) ** 2)))
    return abs(slope) > threshold * math.sqrt(var / (tc @ tc))


def _outlier(y, err, later, threshold):
    """Whether y lies more than ``threshold`` sigma from the mean of the later blocks, sigma from
    the later blocks' scatter and y's own error: a transient first block, which a trend test over
    many blocks misses."""
    spread = float(np.std(later, ddof=1)) if len(later) > 1 else 0.0
    return abs(y - float(np.mean(later))) > threshold * math.hypot(spread, err)


def steady_start(times, centre, centre_err, width, width_err, min_blocks=3, threshold=None):
    """The earliest block from which on the band no longer drifts: at every height, neither its
    centre nor its width has a linear trend over that block and all later ones (at least
    ``min_blocks`` of them), and the first of them lies within the threshold of the later
    blocks' mean. Only blocks with a resolved band (finite fit, errors below half its width)
    are judged: an unresolved block is unknown, not drift, so each height is judged on its
    resolved blocks of the window, which must be at least ``min_blocks`` and include the start
    block; a height resolved in fewer than ``min_blocks`` blocks of the whole run is not judged
    at all. None when no such window exists (a band resolved at no height is never steady).

    Parameters
    ----------
    times : array_like
        Block mid times [s].
    centre, centre_err, width, width_err : array_like
        Fitted band centre and width per block and their errors [m]: arrays (block,) for one
        height or (height, block).
    threshold : float, optional
        Standard errors of a drift (default `drift_threshold` of the 2 x heights series: a 5%
        false alarm over all of them).
    """
    t = np.asarray(times, float)
    c, ce, w, we = (np.atleast_2d(np.asarray(v, float)) for v in (centre, centre_err, width, width_err))
    if threshold is None:
        threshold = drift_threshold(2 * c.shape[0])
    with np.errstate(invalid="ignore"):
        resolved = (np.isfinite(c) & np.isfinite(w) & np.isfinite(ce) & np.isfinite(we) & (ce < 0.5 * w)
                    & (we < 0.5 * w))
    judged = [h for h in range(c.shape[0]) if resolved[h].sum() >= min_blocks]
    if not judged:
        return None
    for b in range(0, len(t) - min_blocks + 1):  # the earliest start whose window passes
        passes = True
        for h in judged:
            ok = np.flatnonzero(resolved[h, b:]) + b
            if ok.size < min_blocks or ok[0] != b:  # known at the start, and over enough blocks
                passes = False
                break
            if any(_drifts(t[ok], y[h, ok], e[h, ok], threshold) or _outlier(y[h, b], e[h, b], y[h, ok[1:]], threshold)
                   for y, e in ((c, ce), (w, we))):
                passes = False
                break
        if passes:
            return b
    return None


def _surface_of(items, opts):
    """The packing's height [m] over the snapshots ``items`` (`surface_height` of the volume
    fraction in z, exact sphere volumes in slabs half a diameter thick, all radii together)."""
    (r0, r1, _), (z0, z1, _) = opts.axes
    d = opts.mean_diameter or (z1 - z0) / 40
    nz = max(8, int(round((z1 - z0) / (0.5 * d))))
    prof = Options(**{**opts.__dict__, "axes": ((r0, r1, 1), (z0, z1, nz)), "kernel": "heaviside", "width": 0.0})
    core = prof.core()
    total = _cg.Sums(nz)
    for it in items:
        total.add(sums(it, core)[1])
    return _surface_of_profile(prof.grid()["z"], np.asarray(derive(total, core)["volume_fraction"]).reshape(-1))


def steady_window(source, opts=None, blocks=None, slabs=3, quiet=True, **kw):
    """Choose the steady window from the data: the band's centre and width in ``slabs`` height
    slabs between 0.15 and 0.95 of the packing's height (the bulk's band and the surface's are
    told apart: the surface's settles last), fitted in consecutive blocks of snapshots; the
    window starts at the first block from which on none of them drifts (`steady_start`: no
    linear trend and no outlying first block beyond `drift_threshold` over at least three
    blocks). Fluctuations of the band about a fixed place do not count as drift. ``steady`` is
    False, and the window is the last block, when even the last three blocks drift. ``blocks``:
    default one per three snapshots (at least 8), so that a transient of a few output intervals
    is resolved (a demo run's band narrows over its first 0.3 s of shearing).

    Returns
    -------
    SteadyWindow
    """
    items = snapshots_of(source)
    if len(items) < 2:
        raise ValueError(f"a steady window needs at least 2 snapshots, got {len(items)}")
    if opts is None:
        opts = options(setup_of(source), **kw)
    if opts.coordinates != "rz":
        raise ValueError(f"steady_window needs (r, z) options, got coordinates={opts.coordinates!r}")
    surface = _surface_of(items[-max(1, len(items) // 4):], opts)
    (r0, r1, nr), _ = opts.axes
    one = Options(**{**opts.__dict__, "axes": ((r0, r1, nr), (0.15 * surface, 0.95 * surface, slabs)),
                     "kernel": "heaviside", "width": 0.0})
    core = one.core()
    r = one.grid()["r"]
    nb = max(2, min(blocks or max(8, len(items) // 3), len(items)))
    edges = np.linspace(0, len(items), nb + 1).astype(int)
    t = []
    fits = np.full((4, slabs, nb), np.nan)  # centre, width, their errors
    for b in range(nb):
        total, tt = _cg.Sums(int(nr) * slabs), []
        for it in items[edges[b]:edges[b + 1]]:
            ti, s = sums(it, core)
            total.add(s)
            tt.append(ti)
        om = np.asarray(derive(total, core)["omega"]).reshape(int(nr), slabs)
        for h in range(slabs):
            try:
                p, e = fit_profile(r, om[:, h])
            except (RuntimeError, ValueError):
                p, e = [np.nan] * 4, [np.inf] * 4
            fits[:, h, b] = p[2], p[3], e[2], e[3]
        t.append((tt[0], tt[-1]))
    mid = np.asarray([0.5 * (a + b) for a, b in t])
    threshold = drift_threshold(2 * slabs)
    start = steady_start(mid, fits[0], fits[2], fits[1], fits[3], min_blocks=min(3, nb), threshold=threshold)
    steady = start is not None
    start = start if steady else nb - 1
    return SteadyWindow(window=(t[start][0], t[-1][1]), times=mid, centre=fits[0], width=fits[1], centre_err=fits[2],
                        width_err=fits[3], steady=steady, heights=one.grid()["z"], surface=surface, threshold=threshold)
