"""The contact network inside the band (ch. 4-5): force PDFs and their tail (eq. 5.8), <f> against
eq. 5.7, the strong network's shares and the local Bond number."""
import math
import os
from dataclasses import dataclass, field

import numpy as np

from .._core import Pair
from ..io import between_mobile, read_snapshot
from .band import band_threshold


@dataclass
class ContactNetwork:
    """Contact-force statistics of the contacts inside the shear band.

    Attributes
    ----------
    mean_normal_force : float
        <f_n> [N] over the selected contacts.
    pdf_normal, pdf_tangential : (centres, density)
        Probability densities of f_n/<f_n> and f_t/<f_t> (<.> over all the band's contacts).
    pdf_normal_local : (centres, density)
        Probability density of f_n/<f_n>(p): each force over the mean normal force of its pressure
        bin (the bins of ``force_against_pressure``), the PDF at given pressure of figs. 5.12-5.13.
    pdf_by_direction : dict
        {"compressive", "tensile", "neutral"}: (centres, density) of f_n/<f_n> for contacts whose
        normal is within |n . e| > 0.9 of the strain rate's compressive (smallest eigenvalue) or
        tensile (largest) eigen-direction, or of the neutral one.
    strong_share_deviatoric, strong_share_fabric : float
        Share of the deviatoric stress and of the deviatoric fabric carried by the strong
        sub-network (f_n > <f_n>).
    counts : dict
        Number of contacts in each class.
    tail_fit : StretchedExponentialFit or None
        exp(-(f*/f0)^alpha) fitted to the tail f* > 1 of f* = f_n/<f_n>(p) (eq. 5.8, at given
        pressure as in fig. 5.14) by maximum likelihood (`stretched_exponential_mle`).
    bond_number : float
        Global Bond number Bo = f_max / <f> (eq. 5.3) when ``f_max`` was given, else NaN.
    mean_force_eq_5_7 : float
        Shaebani's <f> = 4 pi <a^2> p / (C nu) (eq. 5.7) at the contacts' positions, averaged
        over them [N]: compare with ``mean_normal_force``. p and nu are the coarse-grained fields
        at the contact; C is the number of contacts per particle (walls and glued particles
        included), the mean over the mobile particles nearest that grid cell in the snapshots:
        the count the derivation uses (N_c = C N/2), not the volume-weighted tr(F)/nu.
    force_against_pressure : (p, measured, eq_5_7)
        The contacts in pressure bins (equal counts): mean p [Pa], measured mean normal force [N]
        and eq. 5.7 [N] per bin (fig. 5.8).
    local_bond_number : LocalBondNumber or None
        The local Bond numbers of those pressure bins (sec. 5.2, appendix 5.A).
    tangential_by_direction : dict
        As ``pdf_by_direction`` for f_t/<f_t> (figs. 4.10, 4.12).
    sign_against_pressure : (p, mean_positive, mean_negative, fraction_positive, fraction_negative)
        In the same pressure bins: the mean repulsive (f_n > 0) and attractive (f_n < 0) normal
        force [N] and the fractions of the contacts that are so (figs. 5.9, 5.10); NaN where a bin
        has none of a sign.
    """
    mean_normal_force: float
    pdf_normal: tuple
    pdf_tangential: tuple
    pdf_by_direction: dict
    strong_share_deviatoric: float
    strong_share_fabric: float
    counts: dict
    tail_fit: object = None
    bond_number: float = float("nan")
    mean_force_eq_5_7: float = float("nan")
    force_against_pressure: tuple = ()
    local_bond_number: object = None
    tangential_by_direction: dict = field(default_factory=dict)
    sign_against_pressure: tuple = ()
    pdf_normal_local: tuple = ()

    def __repr__(self):
        return (f"ContactNetwork({self.counts.get('all', 0)} contacts, <f_n> = {self.mean_normal_force:.4g} N "
                f"(eq. 5.7: {self.mean_force_eq_5_7:.4g} N), strong share of the deviatoric stress "
                f"{self.strong_share_deviatoric:.3f}, Bo = {self.bond_number:.3g})")


@dataclass
class LocalBondNumber:
    """Local Bond numbers against the local pressure (thesis sec. 5.2 and appendix 5.A).

    Attributes
    ----------
    pressure : ndarray
        Mean local pressure p of each bin of contacts [Pa].
    mean_force : ndarray
        Measured mean normal force <f>(p) of the bin [N].
    max_attraction : ndarray
        The largest attraction reached in the bin [N] (0 when no contact pulls).
    simulation : ndarray
        Bo_l^s(p) = max_attraction / <f>(p): from the realised attractions.
    max_attraction_law : ndarray or None
        f_a(p) = kc d_min(d_max) with d_max = p A / k1 (eq. 5.9-5.11) [N]: the largest attraction
        the law allows after loading under p. A is the area per contact of eq. 5.7,
        4 pi <a^2> / (C nu) (the thesis leaves A "a representative area"; this choice makes p A
        Shaebani's mean force), so d_max = <f>_5.7 / k1. None without a law.
    analytical : ndarray or None
        Bo_l^a(p) = max_attraction_law / <f>(p).
    """
    pressure: np.ndarray
    mean_force: np.ndarray
    max_attraction: np.ndarray
    simulation: np.ndarray
    max_attraction_law: object = None
    analytical: object = None

    def __repr__(self):
        a = "" if self.analytical is None else f", analytical {np.nanmean(self.analytical):.3g}"
        return f"LocalBondNumber({len(self.pressure)} pressure bins, mean simulation {np.nanmean(self.simulation):.3g}{a})"


@dataclass
class StretchedExponentialFit:
    """P(f*) proportional to exp(-(f*/f0)^alpha) on the tail f* = f/<f> > 1 (eq. 5.8)."""
    f0: float
    alpha: float
    f0_err: float
    alpha_err: float
    amplitude: float

    def __call__(self, f):
        return self.amplitude * np.exp(-(np.asarray(f, float) / self.f0) ** self.alpha)


def stretched_exponential_fit(centres, density, f_min=1.0):
    """Fit of the PDF tail (f* > f_min) to A exp(-(f*/f0)^alpha), least squares on log P."""
    from scipy.optimize import curve_fit

    x, y = np.asarray(centres, float), np.asarray(density, float)
    ok = (x > f_min) & (y > 0) & np.isfinite(y)
    if ok.sum() < 4:
        raise ValueError(f"the tail fit needs 4 non-empty bins above f* = {f_min}, got {ok.sum()}")
    f = lambda u, la, f0, al: la - (u / f0) ** al  # noqa: E731
    p, c = curve_fit(f, x[ok], np.log(y[ok]), p0=(0.0, 1.4, 1.5), bounds=([-50, 1e-3, 0.1], [50, 100, 10]))
    e = np.sqrt(np.diag(c))
    return StretchedExponentialFit(f0=p[1], alpha=p[2], f0_err=e[1], alpha_err=e[2], amplitude=math.exp(p[0]))


def stretched_exponential_mle(forces, f_min=1.0):
    """Maximum-likelihood fit of the tail f* > f_min of a sample of normalised forces to
    P(f*) = A exp(-(f*/f0)^alpha) (eq. 5.8).

    Each force above ``f_min`` counts once: the likelihood of the truncated density
    exp(-(f/f0)^alpha) / Z, Z = (f0/alpha) Gamma(1/alpha, (f_min/f0)^alpha) (the upper
    incomplete gamma function), so the sparse far tail weighs what its few contacts weigh,
    not what the logarithm of a near-empty histogram bin would. Errors: the inverse of the
    observed information (the Hessian of the negative log-likelihood) at the optimum; for
    time-correlated samples they are lower bounds (block errors are the honest ones). ``A`` is
    the share of the sample above ``f_min`` over Z, so that ``fit(f)`` is the sample's density.

    Parameters
    ----------
    forces : array_like
        Normalised forces f* (e.g. f/<f>) [1]; non-finite values are ignored.
    f_min : float
        Start of the tail [1].
    """
    from scipy.optimize import minimize
    from scipy.special import gammaincc, gammaln

    v = np.asarray(forces, float).ravel()
    v = v[np.isfinite(v)]
    x = v[v > f_min]
    if x.size < 20:
        raise ValueError(f"the tail fit needs at least 20 forces above f* = {f_min}, got {x.size}")

    def nll(q):  # q = (ln f0, ln alpha)
        f0, al = math.exp(q[0]), math.exp(q[1])
        lz = math.log(f0 / al) + gammaln(1 / al) + math.log(max(gammaincc(1 / al, (f_min / f0) ** al), 1e-300))
        return float(np.sum((x / f0) ** al) + x.size * lz)

    r = minimize(nll, np.log([1.4, 1.5]), method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-10})
    if not r.success:
        raise RuntimeError(f"the tail likelihood did not converge: {r.message}")
    q = r.x
    h = 1e-4  # Hessian in (ln f0, ln alpha) by central differences
    hess = np.empty((2, 2))
    for i in range(2):
        for j in range(2):
            e_i, e_j = np.eye(2)[i] * h, np.eye(2)[j] * h
            hess[i, j] = (nll(q + e_i + e_j) - nll(q + e_i - e_j) - nll(q - e_i + e_j) + nll(q - e_i - e_j)) / (4 * h * h)
    f0, al = math.exp(q[0]), math.exp(q[1])
    try:
        cov = np.linalg.inv(hess)
        f0_err, al_err = f0 * math.sqrt(cov[0, 0]), al * math.sqrt(cov[1, 1])  # d exp(q) = exp(q) dq
    except (np.linalg.LinAlgError, ValueError):
        f0_err = al_err = float("nan")
    z = f0 / al * math.exp(gammaln(1 / al)) * gammaincc(1 / al, (f_min / f0) ** al)
    return StretchedExponentialFit(f0=f0, alpha=al, f0_err=f0_err, alpha_err=al_err, amplitude=x.size / v.size / z)


def _deviatoric(t):
    s = 0.5 * (t + t.T)
    ev = np.linalg.eigvalsh(s)
    return math.sqrt(((ev[0] - ev[1]) ** 2 + (ev[1] - ev[2]) ** 2 + (ev[2] - ev[0]) ** 2) / 6)


def contact_network(snapshots, ds, shear_rate_threshold=None, f_max=None, bins=40, f_range=(0.0, 6.0), law=None,
                    pair=None):
    """Force statistics of the contacts inside the band of a time-averaged (r, z) Dataset.

    Parameters
    ----------
    snapshots : list of snapshot dicts or paths
        The contacts (between mobile particles) of these snapshots are pooled.
    ds : xarray.Dataset
        From `coarse_grain` ("rz", smooth kernel): supplies gamma_dot(r, z) and the strain-rate
        eigen-directions at each contact's position.
    shear_rate_threshold : float, optional
        "Inside the band": gamma_dot above it [1/s]; default eq. 6.4's at the run's Omega
        (`band_threshold`).
    f_max : float, optional
        The law's largest attraction [N] (eq. 5.1, kc d_min) for the Bond number Bo = f_max/<f> (5.3).
    law : mesocontact.Luding, optional
        The contact law, for the analytical local Bond number (eq. 5.9-5.11).
    pair : mesocontact.Pair, optional
        The pair whose reduced radius sets d_max^p (default: two spheres of the mean diameter and
        the particle density of ``ds``).

    Returns
    -------
    ContactNetwork
    """
    om = float(ds.attrs.get("rotation_rate", 0.0))
    thr = shear_rate_threshold if shear_rate_threshold is not None else band_threshold(om)
    r, z = ds["r"].values, ds["z"].values
    gd = ds["shear_rate"].values
    evec = ds["strain_rate_eigenvectors"].values  # (r, z, i, k)
    pressure, nu = ds["pressure"].values, ds["volume_fraction"].values
    # eq. 5.7's C: contacts per particle, the number mean over the mobile particles nearest each grid
    # cell, pooled over the snapshots (Shaebani's derivation counts N_c = C N / 2 contacts; the
    # coarse-grained coordination tr(F)/nu weights particles by volume, 12% higher in a polydisperse
    # band, measured: results/README.md)
    contacts_of_cell, particles_of_cell = np.zeros(gd.shape), np.zeros(gd.shape)

    def nearest(axis, x):  # the grid point of each coordinate (the points are cell centres)
        h = axis[1] - axis[0] if axis.size > 1 else 1.0
        return np.clip(np.rint((x - axis[0]) / h).astype(int), 0, axis.size - 1)

    fn_all, ft_all, cls, branch, normal, force, cells, pc, a2 = [], [], [], [], [], [], [], [], []
    for snap in snapshots:
        s = read_snapshot(snap) if isinstance(snap, (str, os.PathLike)) else snap
        p, c = s["particles"], s["contacts"]
        mobile = p["kind"] == 0
        per_particle = np.bincount(c["first"], minlength=len(p["kind"])).astype(float)  # walls, glued too
        per_particle += np.bincount(c["second"][c["second"] >= 0], minlength=len(p["kind"]))
        xm = p["position"][mobile]
        jr, jz = nearest(r, np.hypot(xm[:, 0], xm[:, 1])), nearest(z, xm[:, 2])
        np.add.at(contacts_of_cell, (jr, jz), per_particle[mobile])
        np.add.at(particles_of_cell, (jr, jz), 1.0)
        c = c[c["second"] >= 0]
        c = c[between_mobile(p, c)]
        x = p["position"][c["first"]] + 0.5 * c["branch"]  # contact point
        rr = np.hypot(x[:, 0], x[:, 1])
        ir, iz = nearest(r, rr), nearest(z, x[:, 2])
        a2.append(p["radius"][p["kind"] == 0] ** 2)
        g = gd[ir, iz]
        inside = np.isfinite(g) & (g > thr)
        if not inside.any():
            continue
        c, x, rr, ir, iz = c[inside], x[inside], rr[inside], ir[inside], iz[inside]
        n = c["branch"] / np.linalg.norm(c["branch"], axis=1)[:, None]
        cph, sph = x[:, 0] / rr, x[:, 1] / rr
        nl = np.stack([cph * n[:, 0] + sph * n[:, 1], -sph * n[:, 0] + cph * n[:, 1], n[:, 2]], axis=1)
        fl = np.stack([cph * c["force"][:, 0] + sph * c["force"][:, 1], -sph * c["force"][:, 0] + cph * c["force"][:, 1],
                       c["force"][:, 2]], axis=1)
        fn = -np.einsum("ij,ij->i", fl, nl)  # repulsive > 0 (force on first points away from second)
        ft = np.linalg.norm(fl + fn[:, None] * nl, axis=1)
        e = evec[ir, iz]  # (m, 3, 3): columns are eigenvectors
        proj = np.abs(np.einsum("mi,mik->mk", nl, e))
        k = np.full(len(c), 2)  # neutral by default
        k[proj[:, 0] > 0.9] = 0  # compressive
        k[proj[:, 2] > 0.9] = 1  # tensile
        k[(proj[:, 0] <= 0.9) & (proj[:, 2] <= 0.9) & (proj[:, 1] <= 0.9)] = 3  # none of the three
        fn_all.append(fn), ft_all.append(ft), cls.append(k), force.append(fl)
        pc.append(pressure[ir, iz]), cells.append((ir, iz))
        normal.append(nl), branch.append(nl * np.linalg.norm(c["branch"], axis=1)[:, None])
    if not fn_all:
        raise ValueError(f"no contact lies where gamma_dot > {thr:.3g} 1/s (the band)")
    fn, ft, k = np.concatenate(fn_all), np.concatenate(ft_all), np.concatenate(cls)
    b, f, nn = np.concatenate(branch), np.concatenate(force), np.concatenate(normal)
    mf, mt = fn.mean(), ft.mean()
    edges = np.linspace(*f_range, bins + 1)
    centres = 0.5 * (edges[1:] + edges[:-1])

    def pdf(v):
        h, _ = np.histogram(v, edges, density=False)
        return centres, h / (len(v) * np.diff(edges)) if len(v) else np.full(bins, np.nan)

    # eq. 5.7 with <a^2> of the mobile particles and C counted per cell (above)
    with np.errstate(invalid="ignore", divide="ignore"):
        coordination = np.where(particles_of_cell > 0, contacts_of_cell / particles_of_cell, np.nan)
    ir, iz = (np.concatenate([c[j] for c in cells]) for j in (0, 1))
    pc = np.concatenate(pc)
    with np.errstate(invalid="ignore", divide="ignore"):
        f57 = 4 * math.pi * np.concatenate(a2).mean() * pc / (coordination[ir, iz] * nu[ir, iz])
    ok57 = np.isfinite(f57) & np.isfinite(pc)
    order = np.argsort(pc[ok57])
    groups = np.array_split(order, min(8, max(1, ok57.sum() // 50)))
    fvp = tuple(np.array([v[ok57][g].mean() for g in groups]) for v in (pc, fn, f57))

    def signed(g, sign):
        x = fn[ok57][g]
        x = x[x * sign > 0]
        return (float(x.mean()) if x.size else float("nan")), x.size / max(1, len(g))

    pos, neg = [signed(g, 1) for g in groups], [signed(g, -1) for g in groups]
    sign_p = (fvp[0], np.array([m for m, _ in pos]), np.array([m for m, _ in neg]), np.array([q for _, q in pos]),
              np.array([q for _, q in neg]))
    # local Bond numbers per pressure bin: realised largest attraction, and the law's (5.9-5.11)
    fa_sim = np.array([max(0.0, float(-fn[ok57][g].min())) if len(g) else float("nan") for g in groups])
    fa_law = bo_a = None
    if law is not None:
        if pair is None:
            d, rho = float(ds.attrs.get("mean_diameter", 0.0)), float(ds.attrs.get("particle_density", 0.0))
            if not (d > 0 and rho > 0):
                raise ValueError("the analytical local Bond number needs pair= or a Dataset with mean_diameter and "
                                 f"particle_density > 0, got {d} m and {rho} kg/m^3")
            pair = Pair(d / 2, rho)
        fa_law = np.asarray(law.max_attraction(pair, fvp[2] / law.k1), float)
        bo_a = fa_law / fvp[1]
    local_bo = LocalBondNumber(pressure=fvp[0], mean_force=fvp[1], max_attraction=fa_sim, simulation=fa_sim / fvp[1],
                               max_attraction_law=fa_law, analytical=bo_a)

    strong = fn > mf
    sig = lambda m: -np.einsum("mi,mj->ij", f[m], b[m])  # noqa: E731  stress sum (compression positive)
    fab = lambda m: np.einsum("mi,mj->ij", nn[m], nn[m])  # noqa: E731  sum of n n (eq. 2.8 without the volumes)
    total_dev = _deviatoric(sig(np.ones_like(strong)))
    total_fab = _deviatoric(fab(np.ones_like(strong)))
    pn = pdf(fn / mf)
    # eq. 5.8's tail at given pressure (figs. 5.12-5.14): f / <f>(p), each force over the mean of its
    # pressure bin (pooling the band's pressures mixes scales and fattens the tail), by likelihood
    local = np.full(len(fn), np.nan)
    for g in groups:
        if len(g):
            local[np.flatnonzero(ok57)[g]] = fn[ok57][g] / fn[ok57][g].mean()
    try:
        tail = stretched_exponential_mle(local)
    except (ValueError, RuntimeError):
        tail = None
    return ContactNetwork(
        mean_normal_force=mf, pdf_normal=pn, pdf_normal_local=pdf(local[np.isfinite(local)]),
        pdf_tangential=pdf(ft / mt if mt > 0 else ft),
        pdf_by_direction={nm: pdf(fn[k == i] / mf) for i, nm in enumerate(("compressive", "tensile", "neutral"))},
        strong_share_deviatoric=_deviatoric(sig(strong)) / total_dev if total_dev > 0 else float("nan"),
        strong_share_fabric=_deviatoric(fab(strong)) / total_fab if total_fab > 0 else float("nan"),
        counts={"all": int(len(fn)), "strong": int(strong.sum()), "compressive": int((k == 0).sum()),
                "tensile": int((k == 1).sum()), "neutral": int((k == 2).sum())},
        tail_fit=tail, bond_number=(f_max / mf) if f_max else float("nan"),
        mean_force_eq_5_7=float(f57[ok57].mean()) if ok57.any() else float("nan"), force_against_pressure=fvp,
        local_bond_number=local_bo, sign_against_pressure=sign_p,
        tangential_by_direction={nm: pdf(ft[k == i] / mt if mt > 0 else ft[k == i])
                                 for i, nm in enumerate(("compressive", "tensile", "neutral"))})
