"""Re-tuning the plastic range (appendix 3.C, eq. 3.46-3.48).

A smaller plasticity depth phi_f makes contacts reach the limit branch sooner;
a larger one keeps them plastic to deeper overlaps. retune_law changes phi_f to
phi_f' and the limit stiffness kp to kp' (eq. 3.48), chosen so that
(kp-k1)^2/(kp phi_f) is unchanged. With the linear interpolation (3.10) this keeps
k2(d_max) identical for every d_max below the old d_max^p, so every collision
that stayed plastic under the reference law (chi < 1) is unchanged; only the
fast collisions, which hit the limit branch, differ.
"""
import numpy as np

from ._core import Luding, collide, sweep
from . import analytics


def retune_law(law, phi_f_new):
    """The law with plasticity depth phi_f_new and the re-tuned limit stiffness kp' (eq. 3.48).

    Only the Luding law with the linear interpolation is re-tuned exactly; the
    square-root interpolation is refused (eq. 3.48 does not keep its k2(d_max)).
    """
    if not isinstance(law, Luding):
        raise ValueError(f"retune_law needs a Luding law, got {law!r}")
    if law.interpolation != "linear":
        raise ValueError("eq. 3.48 keeps k2(d_max) only for interpolation='linear'; "
                         f"this law uses {law.interpolation!r}")
    p = dict(law.parameters)
    p["kp"] = float(analytics.retune_kp(law.k1, law.kp, law.phi_f, phi_f_new))
    p["phi_f"] = float(phi_f_new)
    return Luding(**p)


def retuning_curves(law, pair, phi_f_values, chi=None, method="exact"):
    """e_n against chi = v/v_p (v_p of the reference law) for the reference and each
    re-tuned law. Returns {"chi": array, "reference": array, phi_f': array, ...}."""
    if chi is None:
        chi = np.geomspace(1e-2, 1e2, 161)
    chi = np.asarray(chi, dtype=float)
    v = chi * law.v_p(pair)
    out = {"chi": chi, "reference": sweep(law, pair, v, method=method).e_n}
    for phi in phi_f_values:
        out[float(phi)] = sweep(retune_law(law, phi), pair, v, method=method).e_n
    return out


def plot_retuning(law, pair, phi_f_values=(0.1, 0.5, 1.0), ax=None, method="exact"):
    """Fig. 3.8: e_n(chi) of the reference law and of the re-tuned laws; slow collisions
    (chi < 1) coincide, fast ones part at the new limit. Returns the axes."""
    import matplotlib.pyplot as plt

    curves = retuning_curves(law, pair, phi_f_values, method=method)
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4))
    chi = curves["chi"]
    ax.semilogx(chi, curves["reference"], "b-", lw=2, label=f"reference phi_f = {law.phi_f:g}")
    for phi, style in zip(phi_f_values, ("m--", "g--", "r--", "c--", "y--")):
        ax.semilogx(chi, curves[float(phi)], style, label=f"phi_f' = {phi:g}, kp' = {retune_law(law, phi).kp:.4g} N/m")
    ax.axvline(1.0, color="0.6", lw=0.8)
    ax.set_xlabel("chi = v / v_p (reference)")
    ax.set_ylabel("e_n")
    ax.legend(fontsize=8)
    return ax


def slow_collisions_unchanged(law, pair, phi_f_new, chi=None, method="exact"):
    """Largest |e_n(new) - e_n(reference)| over chi < 1 (by default 64 points in [1e-3, 0.999])."""
    if chi is None:
        chi = np.geomspace(1e-3, 0.999, 64)
    v = np.asarray(chi) * law.v_p(pair)
    ref = sweep(law, pair, v, method=method).e_n
    new = sweep(retune_law(law, phi_f_new), pair, v, method=method).e_n
    return float(np.max(np.abs(new - ref)))


__all__ = ["retune_law", "retuning_curves", "plot_retuning", "slow_collisions_unchanged", "collide"]
