"""The chapter-3 figures of the thesis, numerics and closed forms overlaid (figs. 3.5-3.15).

make_all(out) writes one PNG and one CSV per figure and returns, for each figure,
where the numerics and the closed form differ most. Numerics: the exact
event-driven integrator on dense curves (lines of markers) and CVODE on every
fourth point (open circles), so both integrators are on every plot. Closed forms:
eq. 3.28-3.30 (restitution), 3.33 generalised (sticking overlap), 3.41-3.45
(asymptotics), 3.48 (re-tuning), 3.18-3.21 (non-contact adhesion).

Parameters (the thesis's figure captions): fig. 3.7 law k1 = 1e2, kp = 5e2, kc = 1e2 N/m, phi_f = 0.05
(eta = 4, beta = 1), equal spheres a = 1.1 mm, rho = 2000 kg/m^3 (m_r = 5.6e-6 kg).
"""
import csv
import os
from dataclasses import dataclass

import numpy as np

from . import _files
from .progress import Progress
from ._labels import tex

from ._core import Luding, Pair, collide, sweep
from . import analytics
from .tuning import retune_law

K1, KP, KC, PHI_F = 1e2, 5e2, 1e2, 0.05
RADIUS, DENSITY = 1.1e-3, 2000.0


def reference_law(**changes):
    """The fig. 3.7 law (eta = 4, beta = 1) with optional changes."""
    p = dict(k1=K1, kp=KP, kc=KC, phi_f=PHI_F)
    p.update(changes)
    return Luding(**p)


def reference_pair():
    return Pair(radius=RADIUS, density=DENSITY)


def law_for(eta, beta, **changes):
    """A Luding law with k1 = 1e2 N/m and the given eta = (kp-k1)/k1, beta = kc/k1."""
    return reference_law(kp=K1 * (1.0 + eta), kc=K1 * beta, **changes)


@dataclass
class Difference:
    figure: str
    curve: str
    quantity: str
    max_abs: float
    at: str
    method: str


class _Figure:
    """Collects the curves of one figure for the CSV and the differences for the summary."""

    def __init__(self, name, out):
        import matplotlib.pyplot as plt  # the backend is the caller's (the command line sets Agg)

        self.plt = plt
        self.name = name
        self.out = out
        self.rows = []
        self.differences = []
        self.fig, self.ax = plt.subplots(figsize=(6.4, 4.4))

    def curve(self, label, x_name, x, **columns):
        for i in range(len(x)):
            self.rows.append({"curve": label, "x_name": x_name, "x": x[i],
                              **{k: (float(v[i]) if v is not None else "") for k, v in columns.items()}})

    def compare(self, curve, quantity, x, numeric, closed, method, x_name="chi", mask=None):
        numeric, closed, x = np.asarray(numeric), np.asarray(closed), np.asarray(x)
        m = np.ones(x.shape, bool) if mask is None else np.asarray(mask)
        if not np.any(m):
            return
        d = np.abs(numeric - closed)
        d[~m] = -1
        i = int(np.argmax(d))
        self.differences.append(Difference(self.name, curve, quantity, float(d[i]), f"{x_name} = {x[i]:.4g}", method))

    def finish(self, xlabel, ylabel, title, legend_size=8, numerics=False):
        """Labels, legend (with the integrators' markers when `numerics`), PNG and CSV; the
        thesis's symbols in labels and legends typeset (`tex`)."""
        if numerics:
            _legend_numerics(self.ax)
        self.ax.set_xlabel(tex(xlabel))
        self.ax.set_ylabel(tex(ylabel))
        handles, labels = self.ax.get_legend_handles_labels()
        self.ax.legend(handles, [tex(x) for x in labels], fontsize=legend_size)
        self.save(title)
        return self

    def save(self, title):
        self.ax.set_title(tex(title), fontsize=10)
        self.fig.tight_layout()
        png = os.path.join(self.out, f"fig{self.name}.png")
        _files.save_figure(self.fig, png, dpi=110)
        self.plt.close(self.fig)
        keys = []
        for r in self.rows:
            for k in r:
                if k not in keys:
                    keys.append(k)
        with _files.written(os.path.join(self.out, f"fig{self.name}.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys, restval="")
            w.writeheader()
            w.writerows(self.rows)
        return png


def _numerics(law, pair, v, every=4):
    """exact on every point, CVODE on every `every`-th (indices returned)."""
    ex = sweep(law, pair, v, method="exact")
    idx = np.arange(0, len(v), every)
    cv = sweep(law, pair, v[idx], method="cvode")
    return ex, idx, cv


def _restitution_panel(f, law, pair, chi, label, color, interpolation="linear", quantity="e_n", logy=False):
    """e_n(chi): exact (line of dots), CVODE (circles), closed form (line); comparisons recorded."""
    v = chi * law.v_p(pair)
    ex, idx, cv = _numerics(law, pair, v)
    closed = analytics.restitution(law.eta, law.beta, chi, interpolation)
    plot = f.ax.loglog if logy else f.ax.semilogx
    plot(chi, closed, "-", color=color, lw=1.5, label=f"{label} closed form")
    pos = ex.e_n > 0 if logy else np.ones(chi.shape, bool)
    plot(chi[pos], ex.e_n[pos], ".", color=color, ms=3)
    cpos = cv.e_n > 0 if logy else np.ones(idx.shape, bool)
    plot(chi[idx][cpos], cv.e_n[cpos], "o", mfc="none", color=color, ms=5)
    f.curve(label, "chi", chi, v=v, e_n_exact=ex.e_n, e_n_closed=closed,
            e_n_cvode=_scatter(len(chi), idx, cv.e_n), stuck=ex.stuck.astype(float))
    f.compare(label, quantity, chi, ex.e_n, closed, "exact")
    f.compare(label, quantity, chi[idx], cv.e_n, closed[idx], "cvode")
    return ex


def _scatter(n, idx, values):
    out = np.full(n, np.nan)
    out[idx] = values
    return out


def _closed_total_restitution(law, pair, v):
    """(e_n, e) from the closed forms for a jump-in law: e_n from 3.28-3.30 at chi = v/v_p (no pull-in,
    e_i = 1), then the pull-off 3.20b at the separation speed e_n v (0 where the pair sticks)."""
    en = analytics.restitution(law.eta, law.beta, v / law.v_p(pair))
    if law.fa == 0:
        return en, en
    leaves = en > 0
    eo = np.zeros_like(en)
    eo[leaves] = analytics.pull_off_restitution(law.fa, law.kc_adh, pair.reduced_mass, en[leaves] * v[leaves])
    return en, en * eo


def _asymptote(f, chi, e_n, eta, color, curve, interpolation="linear", plot=None, **style):
    """The beta = 0 asymptote (3.42 / 3.45) over chi <= 1, dotted, compared with the exact e_n
    where x = eta chi (linear) or eta sqrt(chi) (square root) exceeds 50."""
    low = chi <= 1
    asym = analytics.restitution_asymptotic(eta, chi[low], interpolation)
    plot(chi[low], asym, ":", color=color, **style)
    x = eta * (chi[low] if interpolation == "linear" else np.sqrt(chi[low]))
    f.compare(curve, "e_n", chi[low], e_n[low], asym, "exact", mask=x > 50)


def _legend_numerics(ax):
    ax.plot([], [], "k.", ms=3, label="exact integrator")
    ax.plot([], [], "ko", mfc="none", ms=5, label="CVODE")


def fig3_5(out):
    """e, e_n, e_i e_o against v with non-contact adhesion f_a = 5e-7 N (sticking below v_a)."""
    f = _Figure("3.5", out)
    pair = reference_pair()
    fa = 5e-7
    law = reference_law(fa=fa)
    v = np.geomspace(1e-6, 3.0, 181)
    ex, idx, cv = _numerics(law, pair, v)
    va = float(analytics.separation_speed_limit(fa, law.kc_adh, pair.reduced_mass))
    # Closed form: e_n from 3.28-3.30 at chi = v/v_p (jump-in: e_i = 1), then the pull-off 3.20b at v_s = e_n v.
    en_closed, e_closed = _closed_total_restitution(law, pair, v)
    ax = f.ax
    ax.semilogx(v, e_closed, "k-", lw=1.5, label="e closed form (3.28, 3.20b)")
    ax.semilogx(v, en_closed, "b--", lw=1.2, label="e_n closed form (3.28)")
    ax.semilogx(v, ex.e, "k.", ms=3, label="e exact integrator")
    ax.semilogx(v[idx], cv.e, "ko", mfc="none", ms=5, label="e CVODE")
    ax.semilogx(v, ex.e_n, "b.", ms=2, label="e_n exact integrator")
    ax.axvline(va, color="r", lw=0.8, label=f"v_a = {va:.2e} m/s (3.21)")
    ax.set_xlabel(tex("impact velocity v [m/s]"))
    ax.set_ylabel("restitution")
    ax.set_ylim(-0.02, 1.02)
    handles, labels = ax.get_legend_handles_labels()
    ax.legend(handles, [tex(x) for x in labels], fontsize=7)
    f.curve("fa=5e-7", "v", v, e_exact=ex.e, e_n_exact=ex.e_n, e_closed=e_closed, e_n_closed=en_closed,
            e_cvode=_scatter(len(v), idx, cv.e))
    f.compare("fa=5e-7 (total e)", "e", v, ex.e, e_closed, "exact", x_name="v")
    f.compare("fa=5e-7 (total e)", "e", v[idx], cv.e, e_closed[idx], "cvode", x_name="v")
    f.save("fig. 3.5: eta = 4, beta = 1, f_a = 5e-7 N (jump-in)")
    return f


def fig3_6(out):
    """e against v for several non-contact forces f_a."""
    f = _Figure("3.6", out)
    pair = reference_pair()
    v = np.geomspace(1e-6, 3.0, 141)
    for fa, color in zip((0.0, 1e-7, 5e-7, 2e-6), ("k", "b", "g", "r")):
        law = reference_law(fa=fa)
        ex, idx, cv = _numerics(law, pair, v)
        _, e_closed = _closed_total_restitution(law, pair, v)
        f.ax.semilogx(v, e_closed, "-", color=color, label=f"f_a = {fa:g} N")
        f.ax.semilogx(v, ex.e, ".", color=color, ms=3)
        f.ax.semilogx(v[idx], cv.e, "o", mfc="none", color=color, ms=5)
        f.curve(f"fa={fa:g}", "v", v, e_exact=ex.e, e_closed=e_closed, e_cvode=_scatter(len(v), idx, cv.e))
        f.compare(f"fa={fa:g}", "e", v, ex.e, e_closed, "exact", x_name="v")
        f.compare(f"fa={fa:g}", "e", v[idx], cv.e, e_closed[idx], "cvode", x_name="v")
    return f.finish("impact velocity v [m/s]", "e", "fig. 3.6: e(v) with non-contact adhesion (lines: 3.28 x 3.20b)", legend_size=8, numerics=True)


def fig3_7(out):
    """e_n(chi) for eta = 4, beta = 1: 3.28 (chi < 1), 3.29-3.30 (chi > 1), sticking window."""
    f = _Figure("3.7", out)
    law, pair = reference_law(), reference_pair()
    chi = np.geomspace(1e-2, 1e2, 241)
    _restitution_panel(f, law, pair, chi, "eta=4 beta=1", "b")
    c1, c2 = analytics.chi_c1(4, 1), analytics.chi_c2(4, 1)
    f.ax.axvspan(c1, c2, color="r", alpha=0.1, label=f"sticking {c1:.3g} < chi < {c2:.4g}")
    f.ax.axvline(1.0, color="0.6", lw=0.8, label="chi = 1: the plastic limit v_p (3.14)")
    return f.finish("chi = v / v_p", "e_n", "fig. 3.7: eta = 4, beta = 1", legend_size=8, numerics=True)


def fig3_8(out):
    """Re-tuned plasticity depth phi_f' = 0.1, 0.5, 1.0 against phi_f = 0.05 (kp' from 3.48)."""
    f = _Figure("3.8", out)
    law, pair = reference_law(kc=0.0), reference_pair()
    chi = np.geomspace(1e-2, 1e2, 161)
    v = chi * law.v_p(pair)
    ref = sweep(law, pair, v, method="exact").e_n
    f.ax.semilogx(chi, ref, "b-", lw=2, label="phi_f = 0.05 (reference)")
    f.curve("reference", "chi", chi, e_n_exact=ref, e_n_closed=analytics.restitution(law.eta, 0.0, chi))
    for phi, color in zip((0.1, 0.5, 1.0), ("m", "g", "r")):
        new = retune_law(law, phi)
        chi_new = v / new.v_p(pair)  # the re-tuned law's own scaled velocity
        ex, idx, cv = _numerics(new, pair, v)
        closed = analytics.restitution(new.eta, new.beta, chi_new)
        f.ax.semilogx(chi, closed, "--", color=color, label=f"phi_f' = {phi:g}, kp' = {new.kp:.4g} N/m")
        f.ax.semilogx(chi, ex.e_n, ".", color=color, ms=3)
        f.ax.semilogx(chi[idx], cv.e_n, "o", mfc="none", color=color, ms=5)
        f.curve(f"phi_f'={phi:g}", "chi", chi, e_n_exact=ex.e_n, e_n_closed=closed,
                e_n_cvode=_scatter(len(chi), idx, cv.e_n))
        f.compare(f"phi_f'={phi:g}", "e_n", chi, ex.e_n, closed, "exact")
        f.compare(f"phi_f'={phi:g} vs reference (chi<1)", "e_n", chi, ex.e_n, ref, "exact", mask=chi < 1)
    f.ax.axvline(1.0, color="0.6", lw=0.8, label="chi = 1: the plastic limit v_p (3.14)")
    return f.finish("chi = v / v_p (reference law)", "e_n", "fig. 3.8: re-tuned plastic range (beta = 0, eta = 4)", legend_size=8, numerics=False)


def fig3_9(out):
    """Force against overlap during one collision, chi = 0.34, 0.69, 1.1, 1.37."""
    f = _Figure("3.9", out)
    law, pair = reference_law(), reference_pair()
    dp = law.delta_max_p(pair)
    d = np.linspace(0, 1.3 * dp, 2)
    f.ax.plot(d / dp, law.k1 * d, "k:", lw=0.8, label="plastic loading $k_1\\delta$ (3.6)")
    f.ax.plot(d / dp, -law.kc * d, "k-.", lw=0.8, label="tensile limit $-k_c\\delta$ (3.9)")
    d0p = (1 - law.k1 / law.kp) * dp
    f.ax.plot(d / dp, law.kp * (d - d0p), "k--", lw=0.8, label="limit branch $k_p(\\delta-\\delta_0^p)$ (3.12)")
    f.ax.plot([], [], "o", color="w", mec="k", ms=6, label="largest overlap of each loop")
    f_lo, f_hi = 0.0, 0.0
    # the loops share their loading and tensile lines: the largest is drawn first and widest, each
    # smaller one on top of it and thinner, so that every loop stays visible; a marker at each
    # loop's largest overlap (the turning point) tells them apart
    loops = list(zip((0.34, 0.69, 1.1, 1.37), ("tab:red", "tab:green", "tab:blue", "tab:purple"), (1.2, 2.2, 3.4, 4.8)))
    for chi, color, width in reversed(loops):
        r = collide(law, pair, chi * law.v_p(pair), method="exact", record=True)
        tr = r.trajectory
        f_lo, f_hi = min(f_lo, tr.force.min()), max(f_hi, tr.force.max())
        inside = tr.delta > 0
        f.ax.plot(tr.delta[inside] / dp, tr.force[inside], "-", color=color, lw=width, alpha=0.85,
                  label=f"$\\chi = {chi}$: loop")
        k = int(np.argmax(tr.delta))
        f.ax.plot(tr.delta[k] / dp, tr.force[k], "o", color=color, mec="k", ms=6, zorder=5)
        f.curve(f"chi={chi}", "delta/delta_max_p", tr.delta / dp, force=tr.force, t=tr.t)
        # Closed form of the peak: d_max = chi d_max^p for chi < 1 (k1 loading); above, the
        # limit branch: m_r v^2/2 = k1 dp^2/2 + kp ((d-d0p)^2 - (dp-d0p)^2)/2.
        if chi < 1:
            closed = chi * dp
        else:
            e = 0.5 * pair.reduced_mass * (chi * law.v_p(pair)) ** 2 - 0.5 * law.k1 * dp ** 2
            closed = d0p + np.sqrt((dp - d0p) ** 2 + 2 * e / law.kp)
        f.compare(f"chi={chi}", "delta_max/delta_max_p", [chi], [r.delta_max / dp], [closed / dp], "exact")
    f.ax.set_xlim(0, 1.3)
    f.ax.set_ylim(1.15 * f_lo, 1.1 * f_hi)
    return f.finish("$\\delta/\\delta_{max}^p$", "force $f$ [N]",
                    "fig. 3.9: force-overlap loops, $\\eta = 4$, $\\beta = 1$", legend_size=7, numerics=False)


def fig3_10(out):
    """Sticking overlap delta_c/delta_max^p against chi (3.33 generalised) for eta = 4, beta = 1."""
    f = _Figure("3.10", out)
    law, pair = reference_law(), reference_pair()
    dp = law.delta_max_p(pair)
    c1, c2 = analytics.chi_c1(4, 1), analytics.chi_c2(4, 1)
    chi = np.linspace(c1, c2, 82)[1:-1]
    v = chi * law.v_p(pair)
    ex, idx, cv = _numerics(law, pair, v)
    closed = analytics.stick_overlap(4.0, 1.0, chi)
    f.ax.plot(chi, closed, "b-", label="closed form (3.33)")
    f.ax.plot(chi, ex.delta_stick / dp, "k.", ms=3)
    f.ax.plot(chi[idx], cv.delta_stick / dp, "ko", mfc="none", ms=5)
    f.ax.axvline(1.0, color="0.6", lw=0.8, label="chi = 1: the plastic limit v_p (3.14)")
    f.ax.axhline(1 / np.sqrt(3), color="r", lw=0.8, label="$1/\\sqrt{3}$, its value at $\\chi = 1$")
    f.curve("eta=4 beta=1", "chi", chi, delta_c_exact=ex.delta_stick / dp, delta_c_closed=closed,
            delta_c_cvode=_scatter(len(chi), idx, cv.delta_stick / dp))
    f.compare("eta=4 beta=1", "delta_c/delta_max_p", chi, ex.delta_stick / dp, closed, "exact")
    f.compare("eta=4 beta=1", "delta_c/delta_max_p", chi[idx], cv.delta_stick / dp, closed[idx], "cvode")
    return f.finish("chi = v / v_p", "delta_c / delta_max^p", "fig. 3.10: kinetic-energy-free (sticking) overlap", legend_size=8, numerics=True)


def fig3_11(out):
    """e_n(chi) for eta = 4 and beta/beta* = 1/3, 1, 3, with and without viscosity gamma0 = 5e-3 kg/s."""
    f = _Figure("3.11", out)
    pair = reference_pair()
    chi = np.geomspace(1e-2, 1e2, 161)
    bstar = analytics.beta_star(4.0)
    for ratio, color in zip((1 / 3, 1.0, 3.0), ("r", "g", "b")):
        beta = ratio * bstar
        law = law_for(4.0, beta)
        _restitution_panel(f, law, pair, chi, f"beta/beta*={ratio:.3g}", color)
        visc = law_for(4.0, beta, gamma=5e-3)
        vs = sweep(visc, pair, chi * law.v_p(pair), method="exact").e_n
        f.ax.semilogx(chi, vs, "s", color=color, ms=3, mfc="none")
        f.curve(f"beta/beta*={ratio:.3g} gamma=5e-3", "chi", chi, e_n_exact=vs)
        f.compare(f"beta/beta*={ratio:.3g}: viscosity effect gamma=5e-3", "e_n", chi, vs,
                  analytics.restitution(4.0, beta, chi), "exact")
    _legend_numerics(f.ax)
    f.ax.plot([], [], "ks", mfc="none", ms=3, label="gamma0 = 5e-3 kg/s (exact)")
    return f.finish("chi = v / v_p", "e_n", "fig. 3.11: eta = 4, beta/beta* = 1/3, 1, 3", legend_size=7)


def fig3_13(out):
    """beta = 0, eta = 5, 50, 500, log-log, with the asymptote (eta chi)^(-1/2)."""
    f = _Figure("3.13", out)
    pair = reference_pair()
    chi = np.geomspace(1e-3, 1e2, 161)
    for eta, color in zip((5.0, 50.0, 500.0), ("r", "g", "b")):
        law = law_for(eta, 0.0)
        ex = _restitution_panel(f, law, pair, chi, f"eta={eta:g}", color, logy=True)
        _asymptote(f, chi, ex.e_n, eta, color, f"eta={eta:g} asymptote (3.42), eta chi > 50", plot=f.ax.loglog, lw=1)
    _legend_numerics(f.ax)
    f.ax.plot([], [], "k:", label="(eta chi)^(-1/2)")
    return f.finish("chi = v / v_p", "e_n", "fig. 3.13: beta = 0", legend_size=7)


def fig3_14(out):
    """eta = 50, beta = 0.01, 0.1, 1, log-log, with the power laws chi^-1/2 and chi^-1/4."""
    f = _Figure("3.14", out)
    pair = reference_pair()
    chi = np.geomspace(1e-3, 1e2, 161)
    for beta, color in zip((0.01, 0.1, 1.0), ("r", "g", "b")):
        _restitution_panel(f, law_for(50.0, beta), pair, chi, f"beta={beta:g}", color, logy=True)
    c = np.geomspace(1e-2, 1, 10)
    f.ax.loglog(c, (50 * c) ** -0.5, "m-", lw=0.8, label="(eta chi)^(-1/2)")
    f.ax.loglog(c, 0.5 * c ** -0.25, "k-", lw=0.8, label="~ chi^(-1/4)")
    return f.finish("chi = v / v_p", "e_n", "fig. 3.14: eta = 50", legend_size=7, numerics=True)


def fig3_15(out):
    """eta = 50, beta = 0: linear (3.10) against square-root (3.44) interpolation of k2."""
    f = _Figure("3.15", out)
    pair = reference_pair()
    chi = np.geomspace(1e-3, 1e2, 161)
    for interp, color in (("linear", "r"), ("sqrt", "b")):
        law = law_for(50.0, 0.0, interpolation=interp)
        ex = _restitution_panel(f, law, pair, chi, f"{interp}", color, interpolation=interp)
        _asymptote(f, chi, ex.e_n, 50.0, color, f"{interp} asymptote, x > 50", interpolation=interp,
                   plot=f.ax.semilogx)
    return f.finish("chi = v / v_p", "e_n", "fig. 3.15: eta = 50, beta = 0, two interpolations", legend_size=8, numerics=True)


FIGURES = {"3.5": fig3_5, "3.6": fig3_6, "3.7": fig3_7, "3.8": fig3_8, "3.9": fig3_9, "3.10": fig3_10,
           "3.11": fig3_11, "3.13": fig3_13, "3.14": fig3_14, "3.15": fig3_15}


def make_all(out="figures", only=None, quiet=True):
    """Writes fig<N>.png and fig<N>.csv into `out` and differences.csv; returns the Differences
    (quiet=False: a progress bar with ETA on stderr)."""
    os.makedirs(out, exist_ok=True)
    names = list(FIGURES) if not only else list(only)
    for n in names:
        if n not in FIGURES:
            raise ValueError(f"no figure {n!r}; available: {', '.join(FIGURES)}")
    diffs = []
    bar = Progress(len(names), "figures", quiet)
    for n in names:
        diffs.extend(FIGURES[n](out).differences)
        bar.step()
    with _files.written(os.path.join(out, "differences.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["figure", "curve", "quantity", "method", "max_abs_difference", "where"])
        for d in diffs:
            w.writerow([d.figure, d.curve, d.quantity, d.method, f"{d.max_abs:.3e}", d.at])
    return diffs


__all__ = ["make_all", "FIGURES", "reference_law", "reference_pair", "law_for"]
