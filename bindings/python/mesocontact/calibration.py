"""Calibrating contact-law parameters to measured restitution data.

calibrate() fits chosen constructor parameters of a law to measured (v, e) pairs
by nonlinear least squares (scipy.optimize.least_squares, trust-region
reflective, with bounds). The model values come from the collision integrator
(method="exact" by default: machine-precision e at a few microseconds each), so
every effect the law has (sticking, the plastic limit, viscosity, non-contact
adhesion) is in the fit, not only the closed forms' domain.

Uncertainty: the covariance is (J^T W J)^-1 at the optimum, J the Jacobian of the
model with respect to the free parameters. With measurement errors sigma given
(absolute_sigma=True) it is used as is; otherwise it is scaled by the reduced
chi-square s^2 = sum(r^2)/(n - p), the usual choice when the scatter is unknown.
"""
from dataclasses import dataclass, field

import numpy as np

from ._core import sweep


@dataclass
class CalibrationResult:
    law: object                 # the fitted law
    parameters: dict            # fitted values of the free parameters
    stderr: dict                # one-sigma uncertainties
    covariance: np.ndarray      # in the order of `free`
    correlation: np.ndarray
    residuals: np.ndarray       # e_model - e_measured at the data points
    rms: float                  # root-mean-square residual
    reduced_chi2: float
    success: bool
    message: str
    nfev: int
    free: tuple = field(default_factory=tuple)

    def __str__(self):
        lines = [f"calibrated {type(self.law).__name__}: rms residual {self.rms:.3g}, "
                 f"reduced chi^2 {self.reduced_chi2:.3g}, {self.nfev} evaluations ({self.message})"]
        for name in self.free:
            lines.append(f"  {name:8s} = {self.parameters[name]:.6g} +- {self.stderr[name]:.2g}")
        return "\n".join(lines)


def _build(law, free, x):
    params = dict(law.parameters)
    for name, value in zip(free, x):
        params[name] = float(value)
    return type(law)(**params)


def calibrate(v, e_measured, law, pair, free=("kc", "phi_f"), bounds=None, sigma=None, absolute_sigma=False,
              method="exact", x0=None, threads=0, starts=1, seed=0):
    """Fit the parameters named in `free` of `law` to measured restitution data.

    v [m/s], e_measured: 1-d arrays of impact velocities and total restitution
    coefficients e (eq. 3.17). law: the starting law (its other parameters are
    kept). free: names of constructor parameters (law.parameters). bounds:
    {name: (low, high)}; by default (start/100, start*100) for positive starts and
    (0, 10 * max(k1, 1)) for a parameter starting at 0. sigma: measurement errors
    of e (scalar or array). starts > 1 adds starting points drawn (log-)uniformly
    inside the bounds (reproducibly, from `seed`) and keeps the best fit: e(v) has
    kinks and flat zero stretches (sticking), so one start can end in a local
    minimum when several parameters are free. Returns a CalibrationResult.
    """
    from scipy.optimize import least_squares

    v = np.asarray(v, dtype=float).ravel()
    e_measured = np.asarray(e_measured, dtype=float).ravel()
    if v.size != e_measured.size:
        raise ValueError(f"v and e_measured differ in length ({v.size} and {e_measured.size})")
    if v.size == 0:
        raise ValueError("no data to calibrate against")
    if not (np.all(np.isfinite(v)) and np.all(v > 0)):
        raise ValueError("impact velocities must be finite and > 0")
    if not np.all(np.isfinite(e_measured)):
        raise ValueError("measured restitution coefficients must be finite")
    free = tuple(free)
    if not free:
        raise ValueError("name at least one free parameter")
    params = law.parameters
    for name in free:
        if name not in params or isinstance(params[name], str):
            numeric = sorted(k for k, val in params.items() if not isinstance(val, str))
            raise ValueError(f"{name!r} is not a numeric parameter of {type(law).__name__}; choose from {numeric}")
    if v.size < len(free):
        raise ValueError(f"{v.size} data points cannot determine {len(free)} parameters")
    start = np.array([params[n] if x0 is None else x0[n] for n in free], dtype=float)
    lo, hi = [], []
    for name, s in zip(free, start):
        if bounds is not None and name in bounds:
            a, b = bounds[name]
        elif s > 0:
            a, b = s / 100.0, s * 100.0
        else:
            a, b = 0.0, 10.0 * max(params.get("k1", params.get("k", 1.0)), 1.0)
        if not a < b:
            raise ValueError(f"bounds for {name!r} must satisfy low < high, got ({a}, {b})")
        lo.append(a)
        hi.append(b)
    start = np.clip(start, lo, hi)
    w = np.ones_like(e_measured) if sigma is None else np.broadcast_to(np.asarray(sigma, dtype=float), e_measured.shape)
    if np.any(~(w > 0)):
        raise ValueError("sigma must be > 0")

    def residual(x):
        model = sweep(_build(law, free, x), pair, v, method=method, threads=threads).e
        return (model - e_measured) / w

    if int(starts) < 1:
        raise ValueError(f"starts must be >= 1, got {starts}")
    candidates = [start]
    rng = np.random.default_rng(seed)
    for _ in range(int(starts) - 1):
        x = []
        for a, b in zip(lo, hi):
            u = rng.random()
            x.append(a * (b / a) ** u if a > 0 else a + (b - a) * u ** 2)
        candidates.append(np.array(x))
    fit, nfev = None, 0
    for x in candidates:
        trial = least_squares(residual, x, bounds=(lo, hi), x_scale="jac", method="trf")
        nfev += trial.nfev
        if fit is None or trial.cost < fit.cost:
            fit = trial
    best = _build(law, free, fit.x)
    r = sweep(best, pair, v, method=method, threads=threads).e - e_measured
    dof = max(v.size - len(free), 1)
    chi2 = float(np.sum((r / w) ** 2) / dof)
    jtj = fit.jac.T @ fit.jac
    try:
        cov = np.linalg.inv(jtj)
    except np.linalg.LinAlgError:
        cov = np.linalg.pinv(jtj)
    if not absolute_sigma or sigma is None:
        cov = cov * chi2
    err = np.sqrt(np.clip(np.diag(cov), 0, None))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(err, err)
    return CalibrationResult(
        law=best, parameters=dict(zip(free, map(float, fit.x))), stderr=dict(zip(free, map(float, err))),
        covariance=cov, correlation=corr, residuals=r, rms=float(np.sqrt(np.mean(r ** 2))), reduced_chi2=chi2,
        success=bool(fit.success), message=str(fit.message), nfev=int(nfev), free=free)


__all__ = ["calibrate", "CalibrationResult"]
