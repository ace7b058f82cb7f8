"""The fits and plots of a study (mesocontact.study), from its stored table and per-point files.

Each analysis ("filling_height": ch. 2, "friction": ch. 4, "cohesion": ch. 5, "rheology": ch. 6)
fits the thesis's forms to the study's measurements and returns `Constant` rows, each measured
value beside the thesis's with a verdict; `analyse` writes them to ``fits.csv`` and the plots to
``summary.png`` in the study's folder. Every plot function takes and returns a matplotlib Axes
and reads only the stored files, so the notebooks redraw them without running anything:

    >>> from mesocontact import study_analysis as sa
    >>> r = sa.load("results/ch4-friction")          # StudyResults: table, per-point files
    >>> sa.plot_friction(r)                          # mu, F_dev, F_v against mu_p
"""
import csv
import json
import math
import os
from dataclasses import dataclass, field

import numpy as np

from . import _files, cg, config
from ._labels import typeset
from . import verdicts
from .verdicts import Constant, combine, verdict  # noqa: F401  (the one rule; re-exported)

# Table 5.1: the band at the surface for H = 36.5 mm, at Bo = 0 and at Bo = 2.85.
TABLE_5_1 = {"H": 0.0365, "Bo": (0.0, 2.85), "beta_centre": (2.52, 2.26), "w_top": (0.0117, 0.016),
             "gamma": (0.507, 0.713)}
# The thesis's constants (thesis eq. and Table 5.1): value, equation and, where the thesis quotes
# one, its uncertainty (verdicts: combined with the measured error).
THESIS = {
    "surface_exponent": (2.5, "eq. 2.2 (Table 5.1: 2.52 at Bo = 0)"),
    "width_exponent_gamma": (0.5, "eq. 2.3 (Table 5.1: 0.507 at Bo = 0)"),
    "centre_exponent_beta": (2.5, "eq. 5.5 (Table 5.1: 2.52 at Bo = 0, 2.26 at Bo = 2.85)"),
    "w_top_at_H_0.0365": (TABLE_5_1["w_top"][0], "Table 5.1, Bo = 0, H = 0.0365 m [m]"),
    "tail_f0": (1.44, "eq. 5.8, Bo < 1", 0.1),
    "tail_alpha": (1.6, "eq. 5.8, Bo < 1", 0.1),
    "mu0": (0.172, "eq. 6.12"),
    "beta1": (0.54, "eq. 6.12", 0.04),
    "p0_star": (10.08, "eq. 6.12 (as read)", 0.2),
    "beta2": (0.5, "eq. 6.16", 0.03),
    "pF_star": (26.34, "eq. 6.16 (as read)", 0.6),
    "mu_iso": (0.014, "eq. 6.17", 0.01),
    "b_mu_Fdev": (1.38, "eq. 6.17"),
    "nu_c": (0.642, "eq. 6.15"),
    "a_star": (0.48, "eq. 6.15"),
    "b_nu_I": (-0.9, "eq. 6.18"),
    "b_mu_I": (1.084, "eq. 6.19"),
    "b_Fdev_I": (0.9, "eq. 6.20"),
    "kappa_alpha": (0.4, "eq. 6.9", 0.01),
    "kappa0": (3.55, "eq. 6.9 (as read)"),
}


def _th(key):
    return THESIS[key][0]


# The thesis's laws with its constants (`THESIS`), element-wise: what the plots draw and the
# per-point comparisons evaluate at each point's own p*, F_dev or H.
def eq_2_2(H, split_radius):
    """Eq. 2.2: R_s - R_c = R_s (H / R_s)^(5/2) [m] at the filling height H [m]."""
    return split_radius * (np.asarray(H, float) / split_radius) ** 2.5


def eq_5_8(f):
    """Eq. 5.8's tail shape exp(-(f/f0)^alpha) at f = f_n/<f> (f0 = 1.44, alpha = 1.6)."""
    return np.exp(-(np.asarray(f, float) / _th("tail_f0")) ** _th("tail_alpha"))


def eq_6_12(p_star):
    """Eq. 6.12: mu = mu0 - (p*/p0*)^beta1 at the local compressibility p*."""
    return _th("mu0") - (np.asarray(p_star, float) / _th("p0_star")) ** _th("beta1")


def eq_6_15(p_star):
    """Eq. 6.15 as we read it: nu = nu_c + p*/a*."""
    return _th("nu_c") + np.asarray(p_star, float) / _th("a_star")


def eq_6_17(F_dev):
    """Eq. 6.17: mu = mu_iso + b F_dev."""
    return _th("mu_iso") + _th("b_mu_Fdev") * np.asarray(F_dev, float)


def constant(study, key, m, e, note="", kind="fit", headline=False, error_source="fit", quantity=None):
    """A Constant of the thesis's constant ``key`` (`THESIS`: its value, equation and quoted error)."""
    t, eq, *te = THESIS[key]
    return Constant(study, quantity or key, eq, float(m), float(e), t, kind, note, headline, error_source,
                    te[0] if te else 0.0)


def _steady_points(t):
    """The table with the values of the points whose band was not steady (`cg.steady_window`: it
    still drifted at the end of the run) set to NaN: a fit takes steady states only."""
    steady = np.asarray(t.get("steady", np.ones(len(t["point"]))), float) > 0
    if steady.all():
        return t
    return {k: (np.where(steady, v, np.nan) if isinstance(v, np.ndarray) and v.dtype.kind == "f" and k != "point"
                and not k.startswith("swept:") else v) for k, v in t.items()}


def point_errors(t, col):
    """(errors, source) of a table column's values: the larger of their block errors (the spread
    of independent blocks of the averaging window, `mesocontact.study.block_errors`: the time
    noise) and the fit's own errors ``<col>_err`` (the misfit of one fit to the whole window),
    source "blocks" where the points measured blocks, else "fit"; NaN where neither exists."""
    n = len(t["point"])
    be = np.asarray(t.get(col + "_block_err", np.full(n, np.nan)), float)
    fe = np.asarray(t.get(col + "_err", np.full(n, np.nan)), float)
    if np.isfinite(be).any():
        return np.fmax(be, fe), "blocks"
    return fe, "fit" if np.isfinite(fe).any() else "none"


@dataclass
class StudyResults:
    """A study's stored results: ``name``, ``analysis``, ``why``, ``table`` (column -> array),
    ``folder`` and ``points`` (the point folders, in table order)."""
    name: str
    analysis: str
    why: str
    table: dict
    folder: str
    points: list = field(default_factory=list)
    label: list = field(default_factory=list)  # the swept keys that name a point in legends

    def point_csv(self, k, name):
        """A per-point CSV (band, local, force_pdf, force_pressure) as a dict of arrays; empty
        when the point has none."""
        p = os.path.join(self.points[k], f"{name}.csv")
        if not os.path.exists(p):
            return {}
        a = np.genfromtxt(p, delimiter=",", names=True)
        a = np.atleast_1d(a)
        return {n: np.asarray(a[n], float) for n in a.dtype.names}

    def swept(self, key):
        return np.asarray(self.table[f"swept:{key}"], float)

    @property
    def split_radius(self):
        """R_s [m] of the points' set-ups (their setup.json); ValueError when they differ."""
        rs = set()
        for d in self.points:
            with open(os.path.join(d, "setup.json")) as f:
                rs.add(float(json.load(f)["geometry"]["split_radius"]))
        if len(rs) != 1:
            raise ValueError(f"the points of {self.name} have different split radii {sorted(rs)}")
        return rs.pop()


def read_table(path):
    """A study's table.csv as a dict of numpy arrays (numbers; True/False as 1/0) and lists (text), by column."""
    with open(path) as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    rd = list(csv.DictReader(lines))
    out = {}
    flags = {"True": 1.0, "False": 0.0}  # the steady flag
    for k in rd[0] if rd else []:
        vals = [r[k] for r in rd]
        try:
            out[k] = np.array([flags[v] if v in flags else float(v) if v not in ("", "None") else np.nan for v in vals])
        except ValueError:
            out[k] = vals
    return out


def load(folder):
    """The stored results of a study folder (its study.json, table.csv and points/)."""

    with open(os.path.join(folder, "study.json")) as f:
        meta = json.load(f)
    t = read_table(os.path.join(folder, "table.csv"))
    pts = [os.path.join(folder, "points", f"{int(i):02d}") for i in t["point"]]
    return StudyResults(name=meta["name"], analysis=meta["analysis"], why=meta.get("why", ""), table=t, folder=folder,
                        points=pts, label=meta.get("label", []))


def _ax(ax, size=(5, 3.6)):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=size)
    return ax


def _fit(f, x, y, p0, sigma=None, bounds=(-np.inf, np.inf)):
    from scipy.optimize import curve_fit

    p, c = curve_fit(f, x, y, p0=p0, sigma=sigma, bounds=bounds, maxfev=20000)
    return p, np.sqrt(np.diag(c))


# ---- ch. 2: the filling height ----

# Which H a row means: the surface height each point measured (cg.surface_height: where the
# packing's density falls to half its bulk value), not the nominal fill_height of its set-up; the
# thesis's H of Table 5.1 and fig. 2.3 is its filling height, the height of the settled surface.
H_MEANING = "H: each point's measured surface height"


def fit_filling_height(r, former_range=0.040):
    """Surface shift R_s - R_c = c H^alpha (eq. 2.2) over the steady points, weighted by their block
    errors, over all of them and over H <= ``former_range`` [m] (the studies' former reach) side by
    side; the same with alpha held at 5/2 (a constrained fit); W_top against H (linear), and the
    points' own W(h) (eq. 2.3) and centre (eq. 5.5) exponents."""

    t = _steady_points(r.table)
    H, rc, wt = t["surface_height"], t["centre_top"], t["width_top"]
    rc_e, src = point_errors(t, "centre_top")
    rs = r.split_radius
    out = []
    ok = np.isfinite(rc) & (rs - rc > 0) & np.isfinite(rc_e)
    span = f"H = {np.nanmin(H[ok]) * 1e3:.0f}-{np.nanmax(H[ok]) * 1e3:.0f} mm" if ok.any() else ""
    if ok.sum() >= 3:
        f = cg.fit_surface_position(H[ok], rc[ok], rs, centre_err=rc_e[ok])
        out.append(constant(r.name, "surface_exponent", f.exponent, f.exponent_err,
                            f"R_s - R_c = c H^alpha over {ok.sum()} points, {span}, c = {f.c:.3g}; {H_MEANING}",
                            headline=True, error_source=src, quantity=f"surface_exponent ({span})"))
        low = ok & (H <= former_range)
        if 3 <= low.sum() < ok.sum():
            fl = cg.fit_surface_position(H[low], rc[low], rs, centre_err=rc_e[low])
            span_l = f"H = {np.nanmin(H[low]) * 1e3:.0f}-{np.nanmax(H[low]) * 1e3:.0f} mm"
            out.append(constant(r.name, "surface_exponent", fl.exponent, fl.exponent_err,
                                f"the same over the {low.sum()} points up to {former_range * 1e3:.0f} mm, {span_l}",
                                headline=True, error_source=src, quantity=f"surface_exponent ({span_l})"))
        f5 = cg.fit_surface_position(H[ok], rc[ok], rs, exponent=2.5, centre_err=rc_e[ok])
        out.append(Constant(r.name, "surface law amplitude c at alpha = 5/2 [m^-1.5]",
                            "eq. 2.2: R_s - R_c = R_s (H/R_s)^(5/2), c = R_s^(-3/2)", f5.c, f5.c_err, rs ** -1.5,
                            "constrained", f"the exponent held at 5/2; {span}", True, src))
    wt_e, wsrc = point_errors(t, "width_top")
    okw = np.isfinite(wt) & np.isfinite(wt_e) & (wt_e > 0)
    if okw.sum() >= 3:
        a, b, cov = verdicts.weighted_line(H[okw], wt[okw], wt_e[okw])
        w365 = a * 0.0365 + b
        e365 = math.sqrt(max(0.0, cov[0, 0] * 0.0365 ** 2 + 2 * cov[0, 1] * 0.0365 + cov[1, 1]))
        out.append(constant(r.name, "w_top_at_H_0.0365", w365, e365,
                            f"the surface width W(H) = {a:.3g} H + {b * 1e3:.3g} mm over {okw.sum()} points, read at "
                            f"H = 0.0365 m", headline=True, error_source=wsrc))
    for key, col, what in (("width_exponent_gamma", "gamma", "eq. 2.3"),
                           ("centre_exponent_beta", "beta_centre", "our eq. 5.5 reading")):
        e, esrc = point_errors(t, col)
        m, me, k = combine(t[col], e)
        if k:
            vals = ", ".join(f"{x:.2f}" for x in t[col])
            out.append(constant(r.name, key, m, me, f"mean over {k} points of {what} fitted at each H (per H: {vals}; "
                                                    f"error scaled by the scatter)", kind="mean", headline=True,
                                error_source=esrc))
    # the one conversion between the two H's: the measured surface height over the nominal fill_height
    if "swept:fill_height" in t:
        q = H / r.swept("fill_height")
        if np.isfinite(q).sum() >= 2:
            out.append(Constant(r.name, "surface height / nominal fill_height", "the settled packing is denser than "
                                "the nominal solid fraction", float(np.nanmean(q)), float(np.nanstd(q, ddof=1)), float("nan"),
                                "mean", "per point: " + ", ".join(f"{x:.3f}" for x in q), False, "points"))
    # the point nearest Table 5.1's H = 0.0365 m, compared one to one
    if np.isfinite(H).any():
        k = int(np.nanargmin(np.abs(H - 0.0365)))
        for key, col in (("centre_exponent_beta", "beta_centre"), ("w_top_at_H_0.0365", "w_top"),
                         ("width_exponent_gamma", "gamma")):
            e, esrc = point_errors(t, col)
            out.append(constant(r.name, key, t[col][k], e[k], f"the single point at H = {H[k] * 1e3:.1f} mm (Table 5.1: "
                                                             f"H = 36.5 mm)", kind="point", error_source=esrc,
                                quantity=f"{key.replace('_at_H_0.0365', '')} at H = {H[k] * 1e3:.1f} mm"))
    return out


def plot_surface_shift(r, ax=None):
    """R_s - R_c at the surface against H (log-log) with the fitted power law and H^(5/2) (eq. 2.2)."""

    ax = _ax(ax)
    t = r.table
    H, rc, e = t["surface_height"], t["centre_top"], t["centre_top_err"]
    rs = r.split_radius
    ok = np.isfinite(rc) & (rs - rc > 0)
    ax.errorbar(H[ok] * 1e3, (rs - rc[ok]) * 1e3, yerr=e[ok] * 1e3, fmt="ko", label="DEM")
    if ok.sum() >= 3:
        hh = np.linspace(H[ok].min() * 0.9, H[ok].max() * 1.1, 50)
        f = cg.fit_surface_position(H[ok], rc[ok], rs)
        ax.plot(hh * 1e3, f(hh) * 1e3, "b-", label=f"fit: alpha = {f.exponent:.2f} +- {f.exponent_err:.2f}")
        f5 = cg.fit_surface_position(H[ok], rc[ok], rs, exponent=2.5)
        ax.plot(hh * 1e3, f5(hh) * 1e3, "r--", label="H^(5/2) (eq. 2.2)")
    ax.set_xscale("log"), ax.set_yscale("log")
    ax.set_xlabel("H [mm]"), ax.set_ylabel("R_s - R_c at the surface [mm]")
    ax.legend(fontsize=7)
    return ax


def plot_width_top(r, ax=None):
    """The surface width W_top (the widest fitted height below the surface) against H."""
    ax = _ax(ax)
    t = r.table
    ax.errorbar(t["surface_height"] * 1e3, t["width_top"] * 1e3, yerr=t["width_top_err"] * 1e3, fmt="ko", label="W at the top")
    ax.errorbar(t["surface_height"] * 1e3, t["w_top"] * 1e3, yerr=t["w_top_err"] * 1e3, fmt="bs", mfc="none",
                label="W_top of the eq. 2.3 fit")
    ax.plot([TABLE_5_1["H"] * 1e3], [TABLE_5_1["w_top"][0] * 1e3], "r*", ms=10, label="thesis (Table 5.1)")
    ax.set_xlabel("H [mm]"), ax.set_ylabel("W [mm]")
    ax.legend(fontsize=7)
    return ax


def plot_width_profiles(r, ax=None, key="surface_height"):
    """W(h)/W_top against h/H for each point, with eq. 2.3 at gamma = 1/2."""
    ax = _ax(ax)
    for k in range(len(r.points)):
        b = r.point_csv(k, "band")
        if not b:
            continue
        H, wt = r.table["surface_height"][k], r.table["w_top"][k]
        ok = b["ok"] > 0
        if not np.isfinite(wt) or not ok.any():
            continue
        lab = _label(r, k)
        ax.plot(b["z"][ok] / H, b["width"][ok] / wt, "o-", ms=3, label=lab)
    x = np.linspace(0, 1, 100)
    ax.plot(x, np.sqrt(1 - (1 - x) ** 2), "k--", label="eq. 2.3, gamma = 1/2")
    ax.set_xlabel("h / H"), ax.set_ylabel("W / W_top")
    ax.legend(fontsize=6)
    return ax


def plot_centre_profiles(r, ax=None):
    """R_c(h) for each point with our reading of eq. 5.5 at the point's fitted beta."""

    ax = _ax(ax)
    rs = r.split_radius
    for k in range(len(r.points)):
        b = r.point_csv(k, "band")
        if not b:
            continue
        ok = b["ok"] > 0
        if not ok.any():
            continue
        H, beta = r.table["surface_height"][k], r.table["beta_centre"][k]
        line = ax.plot(b["centre"][ok] * 1e3, b["z"][ok] * 1e3, "o", ms=3, label=_label(r, k))[0]
        if np.isfinite(beta):
            zz = np.linspace(0, b["z"][ok].max(), 40)
            ax.plot(cg.centre_profile(zz, H, rs, beta) * 1e3, zz * 1e3, "-", color=line.get_color(), lw=0.8)
    ax.axvline(rs * 1e3, color="r", lw=0.6, label="the split R_s")
    ax.set_xlabel("R_c [mm]"), ax.set_ylabel("h [mm]")
    ax.legend(fontsize=6, title="lines: eq. 5.5 (our reading)", title_fontsize=6)
    return ax


# How a swept key reads in a legend: its symbol (mathtext), the factor to the unit shown, the unit
_LEGEND = {
    "law.mu": (r"$\mu_p$", 1.0, ""), "law.k": (r"$k_n$", 1.0, "N/m"), "law.k1": (r"$k_1$", 1.0, "N/m"),
    "law.kp": (r"$k_p$", 1.0, "N/m"), "law.kc": (r"$k_c$", 1.0, "N/m"), "law.phi_f": (r"$\phi_f$", 1.0, ""),
    "law.gamma": (r"$\gamma_n$", 1.0, "kg/s"), "law.kt": (r"$k_t$", 1.0, "N/m"), "gravity": (r"$g$", 1.0, "m/s$^2$"),
    "fill_height": (r"$H$", 1e3, "mm"), "geometry.rotation_rate": (r"$\Omega/2\pi$", 1 / (2 * np.pi), "1/s"),
    "geometry.wedge_angle": ("wedge", 180 / np.pi, "deg"), "run_time": ("shearing", 1.0, "s"),
    "mean_radius": (r"$a$", 1e3, "mm"), "time_step": (r"$\Delta t$", 1.0, "s"), "seed": ("seed", 1.0, ""),
}


def describe_value(key, value):
    """A swept key's value as a legend says it, in words or symbols and units: "law.mu", 0.3 ->
    "$\\mu_p$ = 0.3"; "geometry.rotation_rate", 0.942 -> "$\\Omega/2\\pi$ = 0.15 1/s"; keys not
    listed by their config key and unit."""
    if key in _LEGEND:
        sym, factor, unit = _LEGEND[key]
        return f"{sym} = {value * factor:.3g}" + (f" {unit}" if unit else "")
    entry = config.SETUP_KEYS.get(key) or config.GEOMETRY_KEYS.get(key.removeprefix("geometry."))
    unit = entry[1] if entry else ""
    return f"{key} = {value:.4g}" + (f" {unit}" if unit else "")


def _label(r, k):
    """A point's legend: its values of the study's label keys (default: the swept keys) that
    differ from the most common value of the key, in words and units (`describe_value`);
    "reference" when none does."""
    keys = [f"swept:{c}" for c in r.label] if r.label else [c for c in r.table if c.startswith("swept:")]
    parts = []
    for c in keys:
        v = np.asarray(r.table[c], float)
        vals, counts = np.unique(v, return_counts=True)
        if len(keys) == 1 or v[k] != vals[np.argmax(counts)]:
            parts.append(describe_value(c[6:], v[k]))
    return ", ".join(parts) or "reference"


# ---- ch. 4: friction ----

def fit_friction(r):
    """mu(mu_p) = mu_inf - (mu_inf - mu_0) exp(-mu_p / m_c) weighted by the block errors: m_c the
    saturation scale (the thesis: saturation above mu_p ~ 0.3, read as m_c <= 0.3: 95% of the rise
    by 3 m_c); mu at mu_p = 0 non-zero; F_v falling and F_dev rising with mu_p (rank
    correlations); the strong sub-network's share of the deviatoric stress ("almost all", read as
    at least 0.9)."""
    t = r.table
    mp, mu = r.swept("law.mu"), t["mu_global"]
    mu_e, src = point_errors(t, "mu_global")
    out = []
    ok = np.isfinite(mu)
    if ok.sum() >= 4:
        sig = mu_e[ok] if np.isfinite(mu_e[ok]).all() and (mu_e[ok] > 0).all() else None
        try:
            p, e = _fit(lambda x, a, b, c: a - (a - b) * np.exp(-x / c), mp[ok], mu[ok], (mu[ok].max(), mu[ok].min(), 0.1),
                        sigma=sig, bounds=([0, 0, 1e-3], [5, 5, 10]))
            out.append(Constant(r.name, "friction saturation scale m_c", "ch. 4: saturation above mu_p ~ 0.3",
                                p[2], e[2], 0.3, "upper",
                                f"mu = {p[0]:.3f} - ({p[0]:.3f} - {p[1]:.3f}) exp(-mu_p/m_c); 3 m_c is 95% of saturation",
                                True, src if sig is not None else "fit"))
        except (RuntimeError, ValueError):
            pass
    if np.any(mp == 0) and np.isfinite(mu[mp == 0]).any():
        k0 = int(np.flatnonzero(mp == 0)[0])
        out.append(Constant(r.name, "mu at mu_p = 0", "ch. 4: non-zero", float(mu[k0]), float(mu_e[k0]), 1.0, "trend",
                            "geometric friction of frictionless spheres", True, src))
    for col, sign, what in (("F_v_band", -1.0, "F_v falls with mu_p"), ("F_dev_band", 1.0, "F_dev rises with mu_p")):
        okv = np.isfinite(t[col])
        if okv.sum() >= 3:
            rho = _spearman(mp[okv], t[col][okv])
            out.append(Constant(r.name, f"{col[:-5]} against mu_p (rank correlation)", f"ch. 4: {what}", rho,
                                float("nan"), sign, "rank", f"{okv.sum()} points", True, "none"))
    ss = t["strong_share_deviatoric"]
    se, ssrc = point_errors(t, "strong_share_deviatoric")
    m, e, k = combine(ss, se) if np.isfinite(se).any() else (float(np.nanmean(ss)), float(np.nanstd(ss)), 0)
    if np.isfinite(m):
        out.append(Constant(r.name, "strong share of the deviatoric stress", "ch. 4: almost all", m, e, 0.9, "lower",
                            "weighted mean over the points; 'almost all' read as at least 0.9", True,
                            ssrc if k else "points"))
    return out


def _spearman(x, y):
    rx, ry = np.argsort(np.argsort(x)), np.argsort(np.argsort(y))
    return float(np.corrcoef(rx, ry)[0, 1])


def plot_friction(r, ax=None):
    """mu (eq. 6.7's global slope and the band median), F_dev and F_v against mu_p."""
    ax = _ax(ax)
    t, mp = r.table, r.swept("law.mu")
    o = np.argsort(mp)
    t, mp = {k: (np.asarray(v)[o] if isinstance(v, np.ndarray) else v) for k, v in t.items()}, mp[o]
    x = np.where(mp > 0, mp, 1e-3)
    ax.semilogx(x, t["mu_global"], "ko-", label="mu (slope of tau against p)")
    ax.semilogx(x, t["mu_band"], "k^--", mfc="none", label="mu (band median)")
    ax.semilogx(x, t["F_dev_band"], "bs-", label="F_dev")
    ax2 = ax.twinx()
    (fv,) = ax2.semilogx(x, t["F_v_band"], "gd-", label="F_v (right axis)")
    ax2.set_ylabel("F_v", color="g")
    ax.axvline(0.3, color="r", lw=0.6, label="mu_p = 0.3: the thesis's saturation")
    ax.set_xlabel("mu_p (0 drawn at 1e-3)"), ax.set_ylabel("mu, F_dev")
    handles, labels = ax.get_legend_handles_labels()  # one legend for both axes
    ax.legend(handles + [fv], labels + [fv.get_label()], fontsize=7, loc="upper left")
    return ax


def plot_strong_share(r, ax=None, key="law.mu"):
    """The strong sub-network's (f > <f>) share of the deviatoric stress and fabric."""
    ax = _ax(ax)
    x = r.swept(key)
    o = np.argsort(x)
    ax.plot(x[o], r.table["strong_share_deviatoric"][o], "ko-", label="deviatoric stress")
    ax.plot(x[o], r.table["strong_share_fabric"][o], "bs-", label="deviatoric fabric")
    ax.axhline(1, color="0.5", lw=0.6, label="all of it (the thesis: almost all)")
    ax.set_xlabel(_LEGEND[key][0] if key in _LEGEND else key), ax.set_ylabel("strong network's share (f > <f>)")
    ax.legend(fontsize=7)
    return ax


# ---- ch. 5: cohesion ----

def _ratio(a, ea, b, eb):
    """a/b and its error (independent errors)."""
    q = a / b
    return q, abs(q) * np.hypot(ea / a, eb / b)


def fit_cohesion(r):
    """Band position and width against the Bond number (eq. 5.3): their slopes over Bo < 1
    (independent of cohesion: 0) and the change for Bo > 1; the force PDF tail (5.8) for Bo < 1;
    <f> against eq. 5.7; the exponents of Table 5.1 at the smallest and largest Bo. Errors: the
    points' block errors."""
    t = r.table
    bo = t["bond_number"]
    out = []
    weak = np.isfinite(bo) & (bo < 1)
    for key, col in (("tail_f0", "tail_f0"), ("tail_alpha", "tail_alpha")):
        e, src = point_errors(t, col)
        m, me, k = combine(t[col][weak], e[weak])
        if k:
            out.append(constant(r.name, key, m, me, f"weighted mean over the {k} points with Bo < 1 (error scaled by the "
                                                    f"scatter)", kind="mean", headline=True, error_source=src))
    fe, src_f = point_errors(t, "mean_force_band")
    ee, _ = point_errors(t, "mean_force_eq_5_7")
    q, qe = _ratio(t["mean_force_band"], fe, t["mean_force_eq_5_7"], ee)
    m, me, k = combine(q, qe)
    if k:
        out.append(Constant(r.name, "<f> / eq. 5.7", "eq. 5.7: <f> = 4 pi <a^2> p/(C nu), independent of cohesion",
                            m, me, 1.0, "mean", f"weighted mean over {k} points (per point: "
                            + ", ".join(f"{x:.3f}" for x in q) + ")", True, src_f))
    for col, name in (("centre_top", "R_c(top)"), ("width_top", "W(top)")):
        e, src = point_errors(t, col)
        ok = weak & np.isfinite(t[col]) & np.isfinite(e) & (e > 0)
        if ok.sum() >= 3 and np.ptp(bo[ok]) > 0:
            slope, _, cov = verdicts.weighted_line(bo[ok], t[col][ok], e[ok])
            err = math.sqrt(cov[0, 0])
            out.append(Constant(r.name, f"d {name}/d Bo over Bo < 1 [m]", "ch. 5: independent of cohesion for Bo < 1",
                                slope, err, 0.0, "fit", f"weighted line over {ok.sum()} points, Bo = {bo[ok].min():.2f}"
                                f"-{bo[ok].max():.2f}", True, src))
    strong = np.isfinite(bo) & (bo > 1)
    for col, name, sign, what in (("centre_top", "R_c(top)", -1.0, "moves in"), ("width_top", "W(top)", 1.0, "widens")):
        e, src = point_errors(t, col)
        ms, es, ks = combine(t[col][strong], e[strong])
        mw, ew, kw = combine(t[col][weak], e[weak])
        if ks and kw:
            out.append(Constant(r.name, f"{name}, Bo > 1 minus Bo < 1 [m]", f"ch. 5: {what} for Bo > 1", ms - mw,
                                math.hypot(es, ew), sign, "trend", f"weighted means over {ks} and {kw} points", True, src))
    # Table 5.1 as ratios: the point nearest the thesis's Bo = 2.85 over Bo = 0 (the strongest point
    # is not the thesis's: at Bo = 3.7 the band's width jumps between neighbouring kc, 4.8 to 18 mm)
    if np.isfinite(bo).sum() >= 2 and np.any(bo == 0) and np.any(bo > 1):
        k0 = int(np.flatnonzero(bo == 0)[0])
        k1 = int(np.nanargmin(np.where(bo > 1, np.abs(bo - TABLE_5_1["Bo"][1]), np.nan)))
        for name, col in (("centre exponent beta", "beta_centre"), ("W_top", "w_top"), ("width exponent gamma", "gamma")):
            thesis = TABLE_5_1[col][1] / TABLE_5_1[col][0]
            e, src = point_errors(t, col)
            ratio, err = _ratio(t[col][k1], e[k1], t[col][k0], e[k0])
            out.append(Constant(r.name, f"{name}: Bo = {bo[k1]:.2f} over Bo = 0", "Table 5.1: Bo = 2.85 over Bo = 0",
                                float(ratio), float(err), thesis, "ratio", f"{t[col][k1]:.4g} against {t[col][k0]:.4g}",
                                True, src))
    out += _cohesive_half(r)
    out += _signed_forces(r, weak)
    for k in range(len(bo)):
        for key, col in (("centre_exponent_beta", "beta_centre"), ("width_exponent_gamma", "gamma")):
            e, src = point_errors(t, col)
            if np.isfinite(t[col][k]) and bo[k] < 1:
                out.append(constant(r.name, key, t[col][k], e[k], kind="point", error_source=src,
                                    quantity=f"{key} at Bo = {bo[k]:.2f}"))
    return out


def plot_band_against_bond(r, ax=None):
    """R_s - R_c and W at the surface against the global Bond number (eq. 5.3)."""
    ax = _ax(ax)
    t = r.table
    bo = t["bond_number"]
    o = np.argsort(bo)
    x = np.where(bo > 0, bo, 1e-2)[o]
    ax.errorbar(x, (r.split_radius - t["centre_top"][o]) * 1e3, yerr=t["centre_top_err"][o] * 1e3, fmt="ko-", label="R_s - R_c (top)")
    ax.errorbar(x, t["width_top"][o] * 1e3, yerr=t["width_top_err"][o] * 1e3, fmt="bs-", label="W (top)")
    ax.plot(x, t["w_top"][o] * 1e3, "c^--", label="W_top (eq. 2.3 fit)")
    ax.set_xscale("log")
    ax.axvline(1, color="r", lw=0.6, label="Bo = 1 (ch. 5: the band moves beyond it)")
    ax.set_xlabel("Bo (0 drawn at 1e-2)"), ax.set_ylabel("[mm]")
    ax.legend(fontsize=7)
    return ax


def plot_force_pdfs(r, ax=None, column="pdf_normal"):
    """P(f/<f>) of the band's contacts for each point (log), with eq. 5.8 at the thesis's f0, alpha.
    ``column``: a force_pdf.csv column, "pdf_normal" (fig. 4.6), "pdf_normal_local" (f/<f>(p), each
    force over its pressure bin's mean: figs. 5.12-5.13, the PDF eq. 5.8's tail is fitted to),
    "pdf_tangential" (4.9), or one direction's, e.g. "pdf_compressive", "pdf_tangential_tensile"
    (figs. 4.7-4.12, 5.17-5.18)."""
    ax = _ax(ax)
    for k in range(len(r.points)):
        p = r.point_csv(k, "force_pdf")
        if p and column in p:
            ok = p[column] > 0
            ax.semilogy(p["f_over_mean"][ok], p[column][ok], ".-", ms=3, label=_label(r, k))
    f = np.linspace(1, 6, 50)
    ax.semilogy(f, 1.2 * eq_5_8(f), "k--",
                label=f"eq. 5.8, f0 = {_th('tail_f0'):g}, alpha = {_th('tail_alpha'):g} (shape)")
    what = column[4:].replace("_local", "").replace("_", ", ")
    x = "f / <f>(p)" if column.endswith("_local") else "f / <f>"
    ax.set_xlabel(x), ax.set_ylabel(f"P({x}), {what} forces in the band")
    ax.legend(fontsize=6)
    return ax


def _plot_signed(r, ax, positive, negative, scale, ylabel):
    """Two force_pressure.csv columns against p for each point: the repulsive contacts' (filled)
    and the attractive ones' (open, the same colour), times ``scale``."""
    ax = _ax(ax)
    for k in range(len(r.points)):
        p = r.point_csv(k, "force_pressure")
        if p and positive in p and negative in p:
            (line,) = ax.plot(p["pressure"], p[positive] * scale, "o-", ms=3, lw=0.8, label=_label(r, k))
            if np.isfinite(p[negative]).any():
                ax.plot(p["pressure"], p[negative] * scale, "o--", ms=3, lw=0.8, mfc="none", color=line.get_color())
    ax.set_xlabel("p [Pa]"), ax.set_ylabel(ylabel)
    ax.legend(fontsize=6)
    return ax


def plot_force_signs(r, ax=None):
    """The mean repulsive (f > 0, filled) and attractive (f < 0, open) normal force in the band
    against p for each point (fig. 5.9; force_pressure.csv)."""
    ax = _plot_signed(r, ax, "mean_positive", "mean_negative", 1e3, "mean f > 0 (filled), f < 0 (open) [mN]")
    ax.axhline(0, color="k", lw=0.5)
    return ax


def plot_force_against_pressure(r, ax=None):
    """Measured <f> against eq. 5.7 in pressure bins, all points (fig. 5.8)."""
    ax = _ax(ax)
    for k in range(len(r.points)):
        p = r.point_csv(k, "force_pressure")
        if p:
            ax.plot(p["pressure"], p["mean_force"] * 1e3, "o", ms=3, label=_label(r, k))
            ax.plot(p["pressure"], p["mean_force_eq_5_7"] * 1e3, "k-", lw=0.6,
                    label="eq. 5.7 at each point's C, nu" if k == 0 else None)
    ax.set_xlabel("p [Pa]"), ax.set_ylabel("<f> [mN]")
    ax.legend(fontsize=6)
    return ax


def _field_at(c, field, p_c):
    """A band field ("tau": mu p, or a local.csv column) of cells, from a straight line against p
    through them, at the pressure p_c [Pa]; NaN with fewer than 5 cells."""
    p = c["pressure"]
    y = c["mu"] * p if field == "tau" else c[field]
    ok = np.isfinite(p) & np.isfinite(y)
    if ok.sum() < 5 or np.ptp(p[ok]) == 0:
        return float("nan")
    b, a = np.polyfit(p[ok], y[ok], 1)
    return float(a + b * p_c)


def _cohesive_half(r):
    """Sec. 4.3.4 (figs. 4.13-4.15) on the cohesion study's band cells: the shear stress's
    intercept tau0 (tau = tau0 + mu p through the cells) rises with cohesion; F_v at the common
    pressure (the median of all cells) does not change with it (the curves collapse); F_dev there
    falls. Each as the weighted slope against Bo (eq. 5.3), errors from the points' blocks."""
    t = r.table
    bo = t["bond_number"]
    cells = local_cells(r)
    if not cells or "pressure" not in cells:
        return []
    p_c = float(np.nanmedian(cells["pressure"]))
    out = []
    for field, at, sign, what in (("tau", 0.0, 1.0, "tau0 (tau = tau0 + mu p) rises with cohesion"),
                                  ("F_v", p_c, 0.0, "F_v against p collapses: independent of cohesion"),
                                  ("F_dev", p_c, -1.0, "F_dev against p falls with cohesion")):
        vals, errs = [], []
        for k in range(len(r.points)):
            c = r.point_csv(k, "local")
            vals.append(_field_at(c, field, at) if c else float("nan"))
            b = r.point_csv(k, "local_blocks")
            errs.append(verdicts.standard_error([_field_at(_block(b, j), field, at) for j in np.unique(b["block"])])
                        if b else float("nan"))
        v, e = np.asarray(vals), np.asarray(errs)
        ok = np.isfinite(v) & np.isfinite(e) & (e > 0) & np.isfinite(bo)
        if ok.sum() < 3 or np.ptp(bo[ok]) == 0:
            continue
        slope, _, cov = verdicts.weighted_line(bo[ok], v[ok], e[ok])
        err = math.sqrt(cov[0, 0])
        where = "at p = 0" if field == "tau" else f"at p = {p_c:.3g} Pa"
        unit = " [Pa]" if field == "tau" else ""
        order = np.argsort(bo[ok])
        per = ", ".join(f"{v[ok][j]:.3g}" for j in order)
        if sign == 0:  # a null test: the weighted slope against Bo
            out.append(Constant(r.name, f"d {field}/d Bo {where}{unit}", f"sec. 4.3.4: {what}", slope, err, 0.0, "fit",
                                f"weighted line over {ok.sum()} points; by rising Bo: {per}", True, "blocks"))
        else:  # a direction: the rank correlation with Bo (the rise need not be linear)
            out.append(Constant(r.name, f"{field} {where}{unit} against Bo (rank correlation)", f"sec. 4.3.4: {what}",
                                _spearman(bo[ok], v[ok]), float("nan"), sign, "rank",
                                f"{ok.sum()} points, by rising Bo: {per}; weighted slope {slope:.3g} +- {err:.2g}", True,
                                "none"))
    return out


def _curvature(p, y):
    """The bend of y(p) over its pressure range: y = c0 + c1 p + c2 p^2 through the bins, as
    c2 (p_max - p_min) / (the slope at the mean pressure): the relative change of the slope across
    the range (0: a straight line). Returns (value, its fit error); NaN with fewer than 5 bins."""
    ok = np.isfinite(p) & np.isfinite(y)
    if ok.sum() < 5 or np.ptp(p[ok]) == 0:
        return float("nan"), float("nan")
    c, cov = np.polyfit(p[ok], y[ok], 2, cov=True)
    span, slope = float(np.ptp(p[ok])), float(c[1] + 2 * c[0] * np.mean(p[ok]))
    return float(c[0] * span / slope), float(math.sqrt(cov[0, 0]) * span / abs(slope))


def _signed_forces(r, weak):
    """Fig. 5.9 and 5.10 on the pressure bins of each point's band (force_pressure.csv). The mean
    repulsive force <f+> grows linearly with p, independently of cohesion below Bo = 1: each
    point's slope d<f+>/dp (a line through its bins, the error from their scatter) and the weighted
    slope of those against Bo over Bo < 1 (a null test); its bend (`_curvature`) is 0 below Bo = 1
    (a weighted mean) and non-zero above (the thesis gives no sign: the magnitude of the weighted
    mean, judged as a value that must be non-zero). Fig. 5.10: the fraction of attractive contacts
    in the band rises with cohesion (rank correlation of each point's mean over its bins with Bo).
    Errors: the fits' own (the bins are not split into blocks)."""
    bo = r.table["bond_number"]
    slopes, errs, bends, bend_errs, attractive = [], [], [], [], []
    for k in range(len(r.points)):
        p = r.point_csv(k, "force_pressure")
        if not p or "mean_positive" not in p or np.sum(np.isfinite(p["mean_positive"])) < 4:
            slopes.append(np.nan), errs.append(np.nan), bends.append(np.nan), bend_errs.append(np.nan)
            attractive.append(np.nan)
            continue
        ok = np.isfinite(p["mean_positive"]) & np.isfinite(p["pressure"])
        (b, a), cov = np.polyfit(p["pressure"][ok], p["mean_positive"][ok], 1, cov=True)
        slopes.append(b), errs.append(math.sqrt(cov[0, 0]))
        bend, bend_err = _curvature(p["pressure"], p["mean_positive"])
        bends.append(bend), bend_errs.append(bend_err)
        attractive.append(float(np.nanmean(p["fraction_negative"])) if "fraction_negative" in p else np.nan)
    v, e = np.asarray(slopes), np.asarray(errs)
    out = []
    ok = weak & np.isfinite(v) & np.isfinite(e) & (e > 0)
    if ok.sum() >= 3 and np.ptp(bo[ok]) > 0:
        slope, _, cov = verdicts.weighted_line(bo[ok], v[ok], e[ok])
        err = math.sqrt(cov[0, 0])
        mean = float(np.average(v[ok], weights=1 / e[ok] ** 2))
        out.append(Constant(r.name, "d(d<f+>/dp)/d Bo over Bo < 1 [N/Pa]", "fig. 5.9: <f+> linear in p, independent of "
                            "cohesion below Bo = 1", slope, err, 0.0, "fit",
                            f"weighted line over {ok.sum()} points of their slopes d<f+>/dp (mean {mean:.3g} N/Pa); per "
                            "point by rising Bo: " + ", ".join(f"{x:.3g}" for x in v[ok][np.argsort(bo[ok])]), True, "fit"))
    bend, bend_err = np.asarray(bends), np.asarray(bend_errs)
    strong = np.isfinite(bo) & (bo > 1)
    for sel, below in ((weak, True), (strong, False)):
        m, me, n = combine(bend[sel], bend_err[sel])
        if not n:
            continue
        order = np.argsort(bo[sel])
        per = ", ".join(f"{x:.2f} +- {y:.2f}" for x, y in zip(bend[sel][order], bend_err[sel][order]))
        note = f"weighted mean over {n} points (error scaled by the scatter); by rising Bo: {per}"
        if below:
            out.append(Constant(r.name, "bend of <f+>(p) over Bo < 1", "fig. 5.9: <f+> linear in p below Bo = 1", m, me,
                                0.0, "mean", "c2 (p_max - p_min)/(d<f+>/dp) of a parabola through the pressure bins; "
                                + note, True, "fit"))
        else:
            out.append(Constant(r.name, "magnitude of the bend of <f+>(p) over Bo > 1", "fig. 5.9: <f+> non-linear in p above Bo = 1",
                                abs(m), me, 1.0, "trend", f"the magnitude of the signed mean {m:.3g} (the thesis gives no "
                                "sign); " + note, True, "fit"))
    f = np.asarray(attractive)
    okf = np.isfinite(f) & np.isfinite(bo)
    if okf.sum() >= 3:
        order = np.argsort(bo[okf])
        out.append(Constant(r.name, "fraction of attractive contacts in the band against Bo (rank correlation)",
                            "fig. 5.10: more attractive contacts with cohesion", _spearman(bo[okf], f[okf]), float("nan"),
                            1.0, "rank", f"{okf.sum()} points, by rising Bo: "
                            + ", ".join(f"{x:.3f}" for x in f[okf][order]) + " (each point's mean over its pressure bins)",
                            True, "none"))
    return out


def plot_contact_fractions(r, ax=None):
    """The fractions of repulsive (f > 0, filled) and attractive (f < 0, open) contacts in the band
    against p for each point (fig. 5.10; force_pressure.csv)."""
    return _plot_signed(r, ax, "fraction_positive", "fraction_negative", 1.0,
                        "fraction of contacts: f > 0 (filled), f < 0 (open)")


def plot_cohesive_half(r, ax=None, field="tau"):
    """tau = mu p, F_v or F_dev against p in the band, one line per point (figs. 4.13-4.15): the
    band cells' medians in pressure bins."""
    ax = _ax(ax)
    cells = local_cells(r)
    if not cells:
        return ax
    edges = np.quantile(cells["pressure"][np.isfinite(cells["pressure"])], np.linspace(0, 1, 11))
    for k in range(len(r.points)):
        c = r.point_csv(k, "local")
        if not c:
            continue
        y = c["mu"] * c["pressure"] if field == "tau" else c[field]
        idx = np.digitize(c["pressure"], edges[1:-1])
        xm = [np.nanmedian(c["pressure"][idx == b]) for b in range(10) if np.any(idx == b)]
        ym = [np.nanmedian(y[idx == b]) for b in range(10) if np.any(idx == b)]
        ax.plot(xm, ym, "o-", ms=3, lw=0.8, label=_label(r, k))
    ax.set_xlabel("p [Pa]"), ax.set_ylabel({"tau": "tau [Pa]"}.get(field, field))
    ax.legend(fontsize=6)
    return ax


# ---- ch. 6: softness, gravity, rate ----

def local_cells(r, points=None, name="local"):
    """The band cells of the points (``local.csv``; ``name="local_blocks"``: each block's, with
    its ``block`` column), pooled: dict of arrays plus ``point``."""
    cols = {}
    for k in (range(len(r.points)) if points is None else points):
        c = r.point_csv(k, name)
        if not c:
            continue
        n = len(next(iter(c.values())))
        for key, v in c.items():
            cols.setdefault(key, []).append(v)
        cols.setdefault("point", []).append(np.full(n, k))
    return {k: np.concatenate(v) for k, v in cols.items()}


def _block(cells, b):
    """The cells of block ``b`` of a ``local_blocks.csv``-like dict of arrays (its ``block`` column)."""
    return {k: v[cells["block"] == b] for k, v in cells.items()}


def _quasi_static(r):
    """The points at the kappa line's rate (the Omega most points share) or slower: the faster
    ones are the rate line of eq. 6.18-6.20."""
    om = r.swept("geometry.rotation_rate") if "swept:geometry.rotation_rate" in r.table else np.zeros(len(r.points))
    om = np.abs(np.asarray(om, float))
    values, counts = np.unique(np.round(om, 12), return_counts=True)
    reference = values[np.argmax(counts)]  # the most common rate (the smallest of equally common ones)
    return [k for k in range(len(r.points)) if om[k] <= reference * 1.0001]


def _cell_fits(c):
    """Eq. 6.12, 6.16, 6.17, 6.15 on band cells (dict of arrays): {constant: (value, fit error)}."""
    out = {}
    sel = np.isfinite(c["p_star"]) & (c["p_star"] > 0) & (c["inertial_number"] < 0.02)
    if sel.sum() < 10:
        sel = np.isfinite(c["p_star"]) & (c["p_star"] > 0)
    ps, mu, fd, nu = c["p_star"][sel], c["mu"][sel], c["F_dev"][sel], c["nu"][sel]
    out["cells"] = (int(sel.sum()), float("nan"))
    try:
        p, e = _fit(lambda x, m0, p0, b: m0 - (x / p0) ** b, ps, mu, (0.17, 10.0, 0.5), bounds=([0, 1e-6, 0.05], [2, 1e6, 3]))
        out.update(mu0=(p[0], e[0]), beta1=(p[2], e[2]), p0_star=(p[1], e[1]))
    except (RuntimeError, ValueError):
        pass
    try:
        p, e = _fit(lambda x, f0, pf, b: f0 - (x / pf) ** b, ps, fd, (0.1, 26.0, 0.5), bounds=([0, 1e-6, 0.05], [2, 1e8, 3]))
        out.update(beta2=(p[2], e[2]), pF_star=(p[1], e[1]), F0=(p[0], e[0]))
    except (RuntimeError, ValueError):
        pass
    okf = np.isfinite(fd) & np.isfinite(mu)
    if okf.sum() >= 3:
        (b, a), cov = np.polyfit(fd[okf], mu[okf], 1, cov=True)
        out.update(mu_iso=(a, math.sqrt(cov[1, 1])), b_mu_Fdev=(b, math.sqrt(cov[0, 0])))
    okn = np.isfinite(nu)
    if okn.sum() >= 3:
        (sl, i0), cov = np.polyfit(ps[okn], nu[okn], 1, cov=True)
        out.update(nu_c=(i0, math.sqrt(cov[1, 1])), a_star=(1 / sl, math.sqrt(cov[0, 0]) / sl ** 2))
    return out


def _rate_fits(a):
    """The I slopes of eq. 6.18-6.20 after the p* dependence (field = c0 + c1 ln p* + b I) on band
    cells: {constant: (value, fit error)}."""
    out = {}
    oka = np.isfinite(a["p_star"]) & (a["p_star"] > 0) & np.isfinite(a["inertial_number"])
    for key, col in (("b_nu_I", "nu"), ("b_mu_I", "mu"), ("b_Fdev_I", "F_dev")):
        y = a[col][oka]
        X = np.c_[np.ones(oka.sum()), np.log(a["p_star"][oka]), a["inertial_number"][oka]]
        ok2 = np.isfinite(y)
        if ok2.sum() < 4:
            continue
        coef, *_ = np.linalg.lstsq(X[ok2], y[ok2], rcond=None)
        dof = max(1, ok2.sum() - 3)
        s2 = float(np.sum((y[ok2] - X[ok2] @ coef) ** 2) / dof)
        cov = s2 * np.linalg.pinv(X[ok2].T @ X[ok2])
        out[key] = (coef[2], math.sqrt(max(0.0, cov[2, 2])))
    return out


def _common_blocks(cells):
    """The block indices every point of pooled ``local_blocks`` cells has: a pooled block must hold
    each point's cells, or the fit on it is another fit (a point with more blocks than the others
    would make its last ones alone)."""
    if not cells or "block" not in cells:
        return np.array([], int)
    per = [set(np.unique(cells["block"][cells["point"] == k]).tolist()) for k in np.unique(cells["point"])]
    return np.array(sorted(set.intersection(*per)), int)


def _block_spread(fits, blocks):
    """{constant: standard error} from the same fit on each block index's cells (pooled over the
    points): std(ddof=1)/sqrt(n) over the blocks where the fit converged (at least 3)."""
    per = {}
    for b in blocks:
        for k, (v, _) in fits(b).items():
            per.setdefault(k, []).append(v)
    return {k: verdicts.standard_error(v) for k, v in per.items() if len(v) >= 3}


def _fdev_line_over_points(r, qs):
    """Eq. 6.17, mu = mu_iso + b F_dev, through the quasi-static points' band medians (those with
    I < 0.02 in the band) with their block errors in both mu and F_dev (`verdicts.errors_in_both_line`):
    a point's median scatters far less than a cell's, and the fit carries what is left. [] with
    fewer than 3 such points."""
    t = r.table
    if "F_dev_band" not in t or "mu_band" not in t:
        return []
    ex, src = point_errors(t, "F_dev_band")
    ey, _ = point_errors(t, "mu_band")
    k = np.asarray([j for j in qs if t["inertial_number_band"][j] < 0.02 and np.isfinite(t["mu_band"][j])
                    and np.isfinite(t["F_dev_band"][j]) and ex[j] > 0 and ey[j] > 0], int)
    if k.size < 3:
        return []
    slope, intercept, cov = verdicts.errors_in_both_line(t["F_dev_band"][k], t["mu_band"][k], ex[k], ey[k])
    note = (f"through {k.size} quasi-static points' band medians (I < 0.02; points {', '.join(str(int(t['point'][j])) for j in k)}), "
            "errors in both (orthogonal distance regression)")
    return [constant(r.name, "mu_iso", intercept, math.sqrt(cov[1, 1]), note, headline=True, error_source=src),
            constant(r.name, "b_mu_Fdev", slope, math.sqrt(cov[0, 0]), "", headline=True, error_source=src)]


# A contact lasts t_c ~ sqrt(<m>/kn), during which the shear moves a neighbour by about
# gamma_dot t_c <d> against an overlap of about p* <d>: their squared ratio over p* is, up to a
# constant, I^2/p*. Above 1 the band's contacts are collisions rather than enduring contacts:
# measured on the ch. 6 study, the band's contact density F_v is ordered by it across the kn, g
# and Omega lines, and kn = 1e4 N/m at I^2/p* = 3.4 (Omega/2pi = 0.05 1/s) has half the F_v and
# 0.027 less F_dev than at 0.12 (the thesis's Omega/2pi = 0.01 1/s), where it lies on eq. 6.17
# (results/ch6-softness-gravity-rate/README.md). The thesis's quasi-static points sat at ~0.1.
ENDURING_CONTACTS = 1.0  # the largest I^2/p* of a quasi-static point's band


def _enduring(r, points):
    """Of `points`, those whose band's I^2/p* is below ENDURING_CONTACTS (all where the table does
    not have the band's I and p*)."""
    t = r.table
    if "inertial_number_band" not in t or "p_star_band" not in t:
        return list(points)
    with np.errstate(all="ignore"):
        ratio = t["inertial_number_band"] ** 2 / t["p_star_band"]
    return [k for k in points if not ratio[k] >= ENDURING_CONTACTS]


def fit_rheology(r):
    """Eq. 6.9 (global friction against kappa), 6.12, 6.15, 6.16, 6.17 on the quasi-static
    points' band cells with I < 0.02, and the I slopes of 6.18-6.20 on all cells. A quasi-static
    point is at the kappa line's rate or slower with enduring contacts (`ENDURING_CONTACTS`); the
    kappa line's points with collisional contacts are fitted too, as rows that are not headlines.
    Errors: the larger of the same fits' spread over the blocks of the points' windows
    (``local_blocks.csv``) and the fit's own error (the misfit, the same in every block); the
    fit's own where there are no blocks."""
    t = r.table
    line = _quasi_static(r)
    qs = _enduring(r, line)
    out = _global_friction_fits(r, qs) + _local_fits(r, qs)
    if len(qs) < len(line):
        dropped = ", ".join(str(int(t["point"][k])) for k in line if k not in qs)
        for c in _local_fits(r, line):
            c.quantity = f"{c.quantity} [with the collisional points {dropped}]"
            c.headline = False
            out.append(c)
    out += _rate_line_fits(r)
    return out


def _global_friction_fits(r, qs):
    """Eq. 6.9 (mu_global against kappa) over the points `qs` (fit_rheology)."""
    out = []
    t = r.table
    kap, mug = t["kappa"][qs], t["mu_global"][qs]
    mue, src = point_errors(t, "mu_global")
    mue = mue[qs]
    ok = np.isfinite(kap) & np.isfinite(mug)
    if ok.sum() >= 3:
        rho = _spearman(kap[ok], mug[ok])
        out.append(Constant(r.name, "mu_global against kappa (rank correlation)", "eq. 6.9: falls with kappa", rho,
                            float("nan"), -1.0, "rank",
                            f"{ok.sum()} quasi-static points: mu_global {mug[ok].max():.3f} to {mug[ok].min():.3f} over "
                            f"kappa {kap[ok].min():.2g} to {kap[ok].max():.2g}", True, "none"))
    if ok.sum() >= 4:
        sig = mue[ok] if np.isfinite(mue[ok]).all() and (mue[ok] > 0).all() else None
        try:
            p, e = _fit(lambda k, mr, k0, a: mr - (k / k0) ** a, kap[ok], mug[ok], (mug[ok].max() + 0.02, 1.0, 0.4),
                        sigma=sig, bounds=([0, 1e-8, 0.05], [2, 1e6, 3]))
            esrc = src if sig is not None else "fit"
            out.append(constant(r.name, "kappa_alpha", p[2], e[2], f"mu_global = {p[0]:.3f} - (kappa/kappa0)^alpha",
                                headline=True, error_source=esrc))
            out.append(constant(r.name, "kappa0", p[1], e[1], "eq. 6.9 over the quasi-static points", headline=True,
                                error_source=esrc))
        except (RuntimeError, ValueError):
            pass
    return out


def _local_fits(r, qs):
    """Eq. 6.12, 6.15, 6.16, 6.17 over the band cells and medians of the points `qs` (fit_rheology)."""
    out = []
    c = local_cells(r, qs)
    if not c:
        return out
    blocks_qs = local_cells(r, qs, name="local_blocks")

    fits = _cell_fits(c)
    spread = _block_spread(lambda b: _cell_fits(_block(blocks_qs, b)), _common_blocks(blocks_qs)) \
        if blocks_qs else {}
    n_cells = fits.pop("cells")[0]
    notes = {"mu0": f"{n_cells} band cells with I < 0.02", "beta2": "F_dev = F0 - (p*/pF*)^beta2",
             "mu_iso": "mu = mu_iso + b F_dev, least squares in mu over the band cells: biased towards a flat line, "
                       "F_dev scattering over the cells about as much as it ranges (regression dilution)",
             "nu_c": "nu = nu_c + p*/a* (our reading of eq. 6.15)"}
    eq_6_17_points = _fdev_line_over_points(r, qs)
    for key in ("mu0", "beta1", "p0_star", "beta2", "pF_star", "mu_iso", "b_mu_Fdev", "nu_c", "a_star"):
        if key in fits:
            v, fe = fits[key]
            e, esrc = (max(spread[key], fe), "blocks") if key in spread else (fe, "fit")
            cells_only = key in ("mu_iso", "b_mu_Fdev") and eq_6_17_points
            out.append(constant(r.name, key, v, e, notes.get(key, ""), headline=not cells_only, error_source=esrc,
                                quantity=f"{key} (band cells, least squares in mu)" if cells_only else None))
    out += eq_6_17_points
    return out


def _rate_line_fits(r):
    """The I slopes of eq. 6.18-6.20 over the band cells of all points."""
    out = []
    blocks_all = local_cells(r, name="local_blocks")
    a = local_cells(r)
    rates = _rate_fits(a)
    rspread = _block_spread(lambda b: _rate_fits(_block(blocks_all, b)), _common_blocks(blocks_all)) \
        if blocks_all else {}
    for key, col in (("b_nu_I", "nu"), ("b_mu_I", "mu"), ("b_Fdev_I", "F_dev")):
        if key in rates:
            v, fe = rates[key]
            e, esrc = (max(rspread[key], fe), "blocks") if key in rspread else (fe, "fit")
            out.append(constant(r.name, key, v, e, f"{col} = c0 + c1 ln p* + b I over the band cells of all points",
                                headline=True, error_source=esrc))
    return out


def _scatter_by_point(ax, r, cells, x, y):
    """Band cells (local_cells) of each point, y against log x, one colour per point (20 distinct
    colours: a study of more than 10 points would repeat the default cycle's)."""
    import matplotlib

    colours = matplotlib.colormaps["tab20"].colors
    for j, k in enumerate(np.unique(cells["point"])):
        s = cells["point"] == k
        ax.semilogx(cells[x][s], cells[y][s], ".", ms=3, color=colours[j % len(colours)], label=_label(r, int(k)))


def plot_mu_pstar(r, ax=None, field="mu"):
    """A band-cell quantity (mu, F_dev, nu) against p*, coloured by point, with the thesis's form."""
    ax = _ax(ax)
    c = local_cells(r)
    if not c:
        return ax
    _scatter_by_point(ax, r, c, "p_star", field)
    x = np.geomspace(np.nanmin(c["p_star"][c["p_star"] > 0]), np.nanmax(c["p_star"]), 50)
    if field == "mu":
        ax.semilogx(x, eq_6_12(x), "k--", label="eq. 6.12 (thesis constants)")
    elif field == "nu":
        ax.semilogx(x, eq_6_15(x), "k--", label="eq. 6.15 (our reading)")
    ax.set_xlabel("p*"), ax.set_ylabel(field)
    ax.legend(fontsize=6)
    return ax


def plot_mu_fdev(r, ax=None):
    """mu against F_dev over the band cells (eq. 6.17)."""
    ax = _ax(ax)
    c = local_cells(r)
    if not c:
        return ax
    ax.plot(c["F_dev"], c["mu"], "k.", ms=3, label="band cells")
    x = np.linspace(np.nanmin(c["F_dev"]), np.nanmax(c["F_dev"]), 20)
    ax.plot(x, eq_6_17(x), "r--", label="eq. 6.17 (thesis)")
    ax.set_xlabel("F_dev"), ax.set_ylabel("mu")
    ax.legend(fontsize=7)
    return ax


def plot_against_inertial_number(r, ax=None, field="mu"):
    """A band-cell quantity against the inertial number I (eq. 6.18-6.20), coloured by point."""
    ax = _ax(ax)
    c = local_cells(r)
    if not c:
        return ax
    _scatter_by_point(ax, r, c, "inertial_number", field)
    ax.axvline(0.01, color="r", lw=0.6, label="I = 0.01: rate independent below (ch. 6)")
    ax.set_xlabel("I"), ax.set_ylabel(field)
    ax.legend(fontsize=6)
    return ax


def plot_global_friction(r, ax=None):
    """The global friction (slope of tau against p, eq. 6.7) against kappa (eq. 6.8)."""
    ax = _ax(ax)
    t = r.table
    qs = _quasi_static(r)
    ax.semilogx(t["kappa"][qs], t["mu_global"][qs], "ko", label="quasi-static points")
    others = [k for k in range(len(r.points)) if k not in qs]
    if others:
        ax.semilogx(t["kappa"][others], t["mu_global"][others], "r^", label="faster Omega")
    ax.set_xlabel("kappa = <m> g / (kn <d>)"), ax.set_ylabel("mu_global")
    ax.legend(fontsize=7)
    return ax


# ---- attribution: one scaled choice at a time ----

def _choices(r):
    """Each point's label: the swept keys where it differs from point 0 (the base), in words."""
    keys = [c[6:] for c in r.table if c.startswith("swept:")]
    out = []
    for k in range(len(r.points)):
        diff = [describe_value(key, r.swept(key)[k]) for key in keys if key != "output_interval"
                and not np.isclose(r.swept(key)[k], r.swept(key)[0], rtol=1e-9, atol=0)]
        out.append(", ".join(diff) or "base")
    return out


def _point_comparisons(t, k, rs):
    """(quantity, equation, measured, error, error source, thesis, kind, thesis error) of every per-point
    constant of point k against the thesis (the eq. 6.12, 6.15, 6.17 values at the point's own p*
    and F_dev)."""
    def v(col):
        e, src = point_errors(t, col)
        return float(t[col][k]), float(e[k]), src

    H = float(t["surface_height"][k])
    ps = float(t["p_star_band"][k])
    rows = []
    for q, eq, col, th, kind in (
            ("W_top [m]", f"Table 5.1 at H = {TABLE_5_1['H'] * 1e3:g} mm", "w_top", TABLE_5_1["w_top"][0], "point"),
            ("width exponent gamma", "eq. 2.3", "gamma", _th("width_exponent_gamma"), "point"),
            ("centre exponent beta", "eq. 5.5, our reading", "beta_centre", _th("centre_exponent_beta"), "point"),
            ("R_s - R_c at the surface [m]", "eq. 2.2 at the point's H: R_s (H/R_s)^(5/2)", "shift_top",
             float(eq_2_2(H, rs)), "point"),
            ("force PDF tail f0", "eq. 5.8", "tail_f0", _th("tail_f0"), "point"),
            ("force PDF tail alpha", "eq. 5.8", "tail_alpha", _th("tail_alpha"), "point"),
            ("strong share of the deviatoric stress", "ch. 4: almost all", "strong_share_deviatoric", 0.9, "lower"),
            ("mu in the band", "eq. 6.12 at the band's p*", "mu_band", float(eq_6_12(ps)), "point"),
            ("nu in the band", "eq. 6.15 (our reading) at the band's p*", "nu_band", float(eq_6_15(ps)), "point"),
            ("mu in the band, against F_dev", "eq. 6.17 at the band's F_dev", "mu_band",
             float(eq_6_17(t["F_dev_band"][k])), "point")):
        if col in t:
            m, e, src = v(col)
            rows.append((q, eq, m, e, src, th, kind, THESIS[col][2] if col in ("tail_f0", "tail_alpha") else 0.0))
    if "mean_force_band" in t and "mean_force_eq_5_7" in t:
        (a, ea, src), (b, eb, _) = v("mean_force_band"), v("mean_force_eq_5_7")
        q, qe = _ratio(a, ea, b, eb)
        rows.append(("<f> / eq. 5.7", "eq. 5.7", float(q), float(qe), src, 1.0, "point", 0.0))
    return rows


def _by_constant(consts):
    """Attribution rows ("<constant> [<choice>]") as {constant: {choice: Constant}}."""
    by = {}
    for c in consts:
        q, choice = c.quantity.rsplit(" [", 1)
        by.setdefault(q, {})[choice[:-1]] = c
    return by


def fit_attribution(r):
    """Every per-point constant at each point (`_point_comparisons`), its label the choice that
    point changed from the base (point 0); `attribution_matrix` sets them side by side."""
    out = []
    rs = r.split_radius
    for k, choice in enumerate(_choices(r)):
        for q, eq, m, e, src, th, kind, te in _point_comparisons(r.table, k, rs):
            out.append(Constant(r.name, f"{q} [{choice}]", eq, m, e, th, kind, f"point {k}", False, src, te))
    return out


def attribution_matrix(r, consts=None):
    """The attribution table as Markdown: one row per constant, one column per choice (value +-
    block error and its verdict against the thesis's value at that point; beside the base's value,
    the shift from it in combined errors, and "->" where the choice moves a disagreeing constant by
    more than two of them into agreement), and the seed-to-seed spread (the sample standard
    deviation over the points that differ from the base only by their seed). The thesis column is
    the base point's value (eq. 6.12, 6.15, 6.17 are evaluated at each point's own p* and F_dev)."""
    consts = consts if consts is not None else fit_attribution(r)
    choices = _choices(r)
    by = _by_constant(consts)
    seeds = [ch for ch in choices if ch.startswith("seed")]
    head = ["constant", "thesis"] + choices + (["seed-to-seed spread"] if seeds else [])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for q, row in by.items():
        base = row.get("base")
        cells = [q, verdicts.thesis_text(base) if base is not None else ""]
        for ch in choices:
            c = row.get(ch)
            if c is None or not np.isfinite(c.measured):
                cells.append("")
                continue
            txt = f"{c.measured:.4g} +- {c.error:.2g}" if np.isfinite(c.error) else f"{c.measured:.4g}"
            txt += f" ({c.verdict})"
            if base is not None and ch != "base" and np.isfinite(base.measured):
                z = (c.measured - base.measured) / math.hypot(c.error, base.error)
                if np.isfinite(z):
                    txt += f", {z:+.1f} sigma"
                if abs(z) > 2 and not base.verdict.startswith("agrees") and c.verdict.startswith("agrees"):
                    txt += " ->"
            cells.append(txt)
        if seeds:
            vals = [row[ch].measured for ch in ["base"] + seeds if ch in row]
            cells.append(f"{np.std(vals, ddof=1):.2g}" if len(vals) >= 2 else "")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def plot_attribution(r, ax=None):
    """Each constant's value over the choices, scaled by the thesis's (1: the thesis)."""
    ax = _ax(ax, (7, 4))
    consts = fit_attribution(r)
    choices = _choices(r)
    by = _by_constant(consts)
    x = np.arange(len(choices))
    for q, row in by.items():
        y = [row[ch].measured / row[ch].thesis if ch in row and row[ch].thesis else np.nan for ch in choices]
        e = [row[ch].error / abs(row[ch].thesis) if ch in row and row[ch].thesis else np.nan for ch in choices]
        ax.errorbar(x, y, yerr=e, marker="o", ms=3, lw=0.8, capsize=2, label=q)
    ax.axhline(1, color="k", lw=0.6)
    ax.set_xticks(x, choices, rotation=30, ha="right", fontsize=7)
    ax.set_ylabel("measured / thesis")
    ax.legend(fontsize=5, ncol=2)
    return ax


# which per-point constant of an attribution study stands for a headline row of the results table
ATTRIBUTED = (("w_top", "W_top [m]"), ("width_exponent_gamma", "width exponent gamma"),
              ("centre_exponent_beta", "centre exponent beta"), ("surface law amplitude", "R_s - R_c at the surface [m]"),
              ("surface_exponent", "R_s - R_c at the surface [m]"), ("tail_f0", "force PDF tail f0"),
              ("tail_alpha", "force PDF tail alpha"), ("<f> / eq. 5.7", "<f> / eq. 5.7"),
              ("strong share", "strong share of the deviatoric stress"), ("mu0", "mu in the band"),
              ("beta1", "mu in the band"), ("p0_star", "mu in the band"), ("nu_c", "nu in the band"),
              ("a_star", "nu in the band"), ("mu_iso", "mu in the band, against F_dev"),
              ("b_mu_Fdev", "mu in the band, against F_dev"))


def attribution_causes(folders):
    """A function of a headline Constant giving what the attribution studies (``folders``: study
    folders of analysis "attribution", with fits.csv) measured of its per-point constant
    (`ATTRIBUTED`): the base point's value and verdict, each choice that moves it by more than two
    combined errors (and whether it then agrees), the seed-to-seed spread; for a one-point study
    (the thesis preset), its value. "not measured" where no attribution point stands for it."""
    tables = []
    for folder in folders:
        p = os.path.join(folder, "fits.csv")
        if not os.path.exists(p):
            continue
        tables.append((os.path.basename(os.path.normpath(folder)), _by_constant(verdicts.read_csv(p))))

    def fmt(c):
        return f"{c.measured:.3g} +- {c.error:.2g}" if np.isfinite(c.error) else f"{c.measured:.3g}"

    def cause(c):
        q = next((a for key, a in ATTRIBUTED if c.quantity.startswith(key)), None)
        if q is None:
            return "not measured"
        parts = []
        for name, by in tables:
            row = by.get(q)
            if not row or "base" not in row:
                continue
            base = row["base"]
            if len(row) == 1:
                parts.append(f"{name}: {fmt(base)} ({base.verdict})")
                continue
            moved = []
            seeds = [x.measured for ch, x in row.items() if ch == "base" or ch.startswith("seed")]
            for ch, x in row.items():
                if ch == "base" or ch.startswith("seed"):
                    continue
                z = (x.measured - base.measured) / math.hypot(x.error, base.error)
                if np.isfinite(z) and abs(z) > 2:
                    moved.append(f"{ch}: {fmt(x)} ({z:+.1f} sigma{', ' + x.verdict if x.verdict != base.verdict else ''})")
            text = f"{name} ({q}): base {fmt(base)} ({base.verdict}); " + ("; ".join(moved) if moved else
                                                                           "no choice run moves it beyond 2 sigma")
            if len(seeds) >= 2:
                text += f"; seed spread {np.std(seeds, ddof=1):.2g}"
            parts.append(text + f" ({len(row)} points)")
        return "; ".join(parts) or "not measured"

    return cause


# ---- the study's output ----

FITS = {"filling_height": fit_filling_height, "friction": fit_friction, "cohesion": fit_cohesion,
        "rheology": fit_rheology, "attribution": fit_attribution}
PANELS = {
    "filling_height": (plot_surface_shift, plot_width_top, plot_width_profiles, plot_centre_profiles),
    "friction": (plot_friction, plot_strong_share, plot_force_pdfs, plot_width_profiles,
                 lambda r, ax=None: plot_force_pdfs(r, ax, "pdf_compressive"),
                 lambda r, ax=None: plot_force_pdfs(r, ax, "pdf_tangential_compressive")),
    "cohesion": (plot_band_against_bond, lambda r, ax=None: plot_force_pdfs(r, ax, "pdf_normal_local"),
                 plot_force_against_pressure, plot_force_signs,
                 plot_contact_fractions, plot_centre_profiles, plot_cohesive_half, lambda r, ax=None: plot_cohesive_half(r, ax, field="F_v"),
                 lambda r, ax=None: plot_cohesive_half(r, ax, field="F_dev")),
    "rheology": (plot_global_friction, plot_mu_pstar, plot_mu_fdev, plot_against_inertial_number),
    "attribution": (plot_attribution, plot_width_profiles, plot_centre_profiles,
                    lambda r, ax=None: plot_force_pdfs(r, ax, "pdf_normal_local")),
}


def analyse(study, quiet=False):
    """The fits (fits.csv) and the summary plot (summary.png) of a study folder or Study."""
    from matplotlib.figure import Figure  # a figure of its own: pyplot's state and backend untouched

    folder = study if isinstance(study, str) else study.output
    r = load(folder)
    consts = FITS[r.analysis](r)
    verdicts.write_csv(os.path.join(folder, "fits.csv"), consts)
    if r.analysis == "attribution":
        with _files.written(os.path.join(folder, "attribution.md"), "w") as f:
            f.write(f"# {r.name}: constant x choice\n\n" + attribution_matrix(r, consts) + "\n")
    panels = PANELS[r.analysis]
    cols = max(2, math.ceil(len(panels) / 2))
    fig = Figure(figsize=(5.5 * cols, 8))
    axes = fig.subplots(2, cols)
    for ax, fn in zip(axes.flat, panels):
        try:
            fn(r, ax=ax)
        except Exception as e:  # noqa: BLE001  one failed panel should not lose the others
            ax.text(0.5, 0.5, f"{fn.__name__}: {e}", ha="center", fontsize=7, transform=ax.transAxes)
    for ax in list(axes.flat)[len(panels):]:  # the grid's spare cells
        ax.set_visible(False)
    fig.suptitle(f"{r.name} ({len(r.points)} points)", fontsize=10)
    typeset(fig)  # the thesis's symbols in every label and legend
    fig.tight_layout()
    _files.save_figure(fig, os.path.join(folder, "summary.png"), dpi=80)
    study_file = None if isinstance(study, str) else getattr(study, "source", None)
    with _files.written(os.path.join(folder, "README.md"), "w") as f:
        f.write(report(r, consts, study_file))
    if not quiet:
        for c in consts:
            print(f"  {c.quantity:42s} {c.measured:10.4g} +- {c.error:<8.2g} thesis {c.thesis:<8.4g} {c.verdict}")
    return consts


def report(r, consts, study_file=None):
    """The study folder's README.md: what ran (each point's command, machine cores, threads and
    wall time, as its run recorded them), why, each point's state and the fits."""
    t = r.table
    keys = [c for c in t if c.startswith("swept:")]
    n = len(r.points)
    wall = np.nansum(t["wall_seconds"]) if "wall_seconds" in t else float("nan")
    recorded = "command" in t
    commands = sorted({c for c in t["command"] if isinstance(c, str) and c}) if recorded else []
    lines = [f"# {r.name}", "", r.why, ""]
    if commands:
        lines += ["Made by (each point's run recorded its command; resumable, `--remeasure` measures the stored "
                  "runs again, `--analyse-only` redraws the table's plots):", "", "```sh"] + commands + ["```", ""]
    else:
        lines += ["The points' runs did not record their command (they ran before runs recorded it); the study "
                  f"file is `{study_file or 'STUDY.toml'}`.", ""]
    presets = []
    for d in r.points:
        try:
            presets.append(str(config.load(os.path.join(d, "config.toml")).get("preset", "none")))
        except (OSError, ValueError):
            presets.append("not recorded")
    if presets:
        lines += ["Preset (each point's `config.toml`): " + ", ".join(f"`{p}`" for p in sorted(set(presets)))
                  + (" (every point)" if len(set(presets)) == 1 else ""), ""]
    cores = sorted({int(c) for c in np.asarray(t.get("cores", []), float) if np.isfinite(c)})
    lines += [f"{n} points, {wall / 60:.0f} min of wall time in all (summed over the points' runs"
              + (f"; the machine had {', '.join(map(str, cores))} cores" if cores else "") + ").", "",
              "| point | " + " | ".join(k[6:] for k in keys) + " | particles | settled (E_kin per particle at the "
              "shear start [<m> g <d>]) | steady (band stopped moving) from [s] | averaged [s] | threads | wall [s] |",
              "|---" * (len(keys) + 7) + "|"]
    for k in range(n):
        vals = " | ".join(f"{t[c][k]:g}" for c in keys)
        th = np.asarray(t.get("threads", np.full(n, np.nan)), float)[k]
        threads = f"{th:.0f}" if np.isfinite(th) else "not recorded"
        ek = np.asarray(t.get("settle_kinetic_energy", np.full(n, np.nan)), float)[k]
        settled = "not logged" if not np.isfinite(ek) else f"{ek:.2g}" + (" (not at rest)" if ek > 1e-3 else "")
        lines.append(f"| {int(t['point'][k])} | {vals} | {t['mobile_particles'][k]:.0f} | {settled} | "
                     f"{('%.2f' % t['steady_from'][k]) if t['steady'][k] and 'steady_from' in t else 'not steady'} | "
                     f"{t['window_start'][k]:.2f}-{t['window_end'][k]:.2f} | {threads} | "
                     f"{t['wall_seconds'][k]:.0f} |")
    fail = os.path.join(r.folder, "failures.csv")
    if os.path.exists(fail):
        with open(fail) as f:
            bad = list(csv.DictReader(f))
        for b in bad:
            lines.append(f"| {b['point']} (failed) | {b['swept']} |" + " |" * (len(keys) + 5))
    blocks = np.asarray(t.get("blocks", np.full(n, np.nan)), float)
    if np.isfinite(blocks).any():
        nb = f"{int(np.nanmin(blocks))}" + ("" if np.nanmin(blocks) == np.nanmax(blocks) else f"-{int(np.nanmax(blocks))}")
        lines += ["", f"Errors: each point's averaging window split into {nb} "
                  "consecutive blocks, each measured alone (`block_err` columns of `table.csv`: the standard error of "
                  "the blocks' mean; `block_lag1`, their lag-1 autocorrelation, "
                  + ", ".join(f"{x:.2f}" for x in t["block_lag1"]) + ")."]
    lines += ["", "Fits (`fits.csv`; the verdicts by one rule, `mesocontact.verdicts`: within two standard errors, "
              "the thesis's quoted uncertainty (\"+-\" in its column) added in quadrature; a constrained fit, a bound "
              "or a trend says so):", "", verdicts.markdown(consts)]
    if r.analysis == "attribution":
        lines += ["", "Attribution (`attribution.md`): each constant at each choice, its verdict, its shift from the base "
                  "in combined errors, and `->` where the choice brings a disagreeing constant into agreement:", "",
                  attribution_matrix(r, consts)]
    lines += ["", "Files: `table.csv` (one row per point), `fits.csv`, `summary.png`; per point in `points/NN/`: "
              "`config.toml` (the point's resolved set-up: `build/mesocontact ringshear points/NN/config.toml` "
              "runs it again), `measured.json`, `band.csv` (eq. 2.1 per height), `local.csv` (the band's cells; "
              "`local_blocks.csv`: each block's), "
              "`force_pdf.csv`, `force_pressure.csv`, `profile.csv`, `fields.png`. The snapshots are not "
              "committed.", "", "![summary](summary.png)", ""]
    return "\n".join(lines)


def markdown_table(folders):
    """The headline fits of several study folders as one Markdown table (the README's results;
    `mesocontact.verdicts.results_table`)."""
    return verdicts.results_table(folders)
