"""Writes the notebooks of this folder from their cell sources and executes them in place.

    PYTHONPATH=build/python /usr/bin/python3 notebooks/make_notebooks.py [--no-execute] [NAME ...]

The sources live here so that a change to a notebook is a readable diff; the
executed .ipynb files (with outputs and figures) are committed beside them.
tests/python/test_notebooks.py runs every notebook top to bottom in the suite.
"""
import os
import sys

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

HERE = os.path.dirname(os.path.abspath(__file__))

RESTITUTION = [
    ("md", """# Restitution of adhesive elasto-plastic particles

The chapter-3 story of the thesis (A. Singh, *Micro-macro and rheology in sheared granular matter*):
a head-on collision of two spheres interacting by the adhesive elasto-plastic (Luding) law,
integrated with SUNDIALS CVODE and with the exact event-driven method, against the closed forms.

Variables (eq. 3.26): plasticity $\\eta = (k_p-k_1)/k_1$, adhesivity $\\beta = k_c/k_1$,
scaled impact velocity $\\chi = v_i/v_p$ with $v_p = \\sqrt{k_1/m_r}\\,\\delta_{max}^p$ (eq. 3.14)
and $\\delta_{max}^p = k_p/(k_p-k_1)\\,\\phi_f\\, r_{12}$ (eq. 3.11)."""),
    ("code", """import numpy as np
import matplotlib.pyplot as plt
import mesocontact as mc
from mesocontact import analytics as an

law = mc.Luding(k1=1e2, kp=5e2, kc=1e2, phi_f=0.05)      # fig. 3.7: eta = 4, beta = 1
pair = mc.Pair(radius=1.1e-3, density=2000.0)
print(law, pair)
print(f"eta = {law.eta}, beta = {law.beta}, d_max^p = {law.delta_max_p(pair):.4e} m, v_p = {law.v_p(pair):.4f} m/s")"""),
    ("md", """## Regimes of $e_n(\\chi)$

Below $\\chi = 1$ the contact stays plastic: $k_2$ grows with $\\delta_{max}$ (eq. 3.10) and the energy
balance gives eq. 3.28. Above it the contact reaches the limit branch (eq. 3.29-3.30).
Between $\\chi_{c1} = (1+\\beta)/(\\beta\\eta)$ and $\\chi_{c2}$ the adhesion keeps the pair together."""),
    ("code", """chi = np.geomspace(1e-2, 1e2, 400)
ex = mc.sweep(law, pair, chi * law.v_p(pair), method="exact")
cv = mc.sweep(law, pair, chi[::8] * law.v_p(pair), method="cvode")
closed = an.restitution(law.eta, law.beta, chi)
c1, c2 = an.chi_c1(law.eta, law.beta), an.chi_c2(law.eta, law.beta)
print(f"chi_c1 = {c1:.4f}, chi_c2 = {c2:.4f} (thesis: 0.5, 1.1547)")
print(f"max |e_n^2 - closed| exact: {np.max(np.abs(ex.e_n**2 - closed**2)):.2e}, "
      f"CVODE: {np.max(np.abs(cv.e_n**2 - closed[::8]**2)):.2e}")
fig, ax = plt.subplots(figsize=(6, 4))
ax.semilogx(chi, closed, "k-", label="eq. 3.28-3.30")
ax.semilogx(chi, ex.e_n, "b.", ms=2, label="exact integrator")
ax.semilogx(chi[::8], cv.e_n, "ro", mfc="none", label="CVODE")
ax.axvspan(c1, c2, color="r", alpha=0.1, label="sticking")
ax.set_xlabel("chi"); ax.set_ylabel("e_n"); ax.legend(); plt.show()"""),
    ("md", "## Force-overlap loops (fig. 3.9)"),
    ("code", """dp = law.delta_max_p(pair)
fig, ax = plt.subplots(figsize=(6, 4))
for chi_i in (0.34, 0.69, 1.1, 1.37):
    r = mc.collide(law, pair, chi_i * law.v_p(pair), method="exact", record=True)
    tr = r.trajectory
    ax.plot(tr.delta / dp, tr.force * 1e3, label=f"chi = {chi_i}: e_n = {r.e_n:.3f}, stuck = {r.stuck}")
ax.set_xlabel("delta / delta_max^p"); ax.set_ylabel("force [mN]"); ax.legend(fontsize=7); plt.show()"""),
    ("md", """## Sticking overlap, and where eq. 3.33 stops being valid

The thesis's sticking overlap $\\delta_c/\\delta_{max}^p = \\chi\\sqrt{-e_n^2/\\beta}$ (3.33) assumes the stuck
pair reaches the tensile branch. Integrating the whole $(\\eta, \\beta, \\chi)$ range shows a second case:
for $\\beta > 1$ and $k_2/k_1 > 2\\beta/(\\beta-1)$ the pair stops on the $k_2$ line at the lower turning
point $\\delta_0 - u$ of its oscillation, above $\\delta_{min}$. `analytics.stick_overlap` covers both;
`analytics.stick_overlap_thesis` is eq. 3.33 alone."""),
    ("code", """for eta, beta in ((4.0, 1.0), (9.0, 3.0), (50.0, 10.0)):
    l = mc.Luding(k1=1e2, kp=1e2 * (1 + eta), kc=1e2 * beta, phi_f=0.05)
    c = np.linspace(an.chi_c1(eta, beta), an.chi_c2(eta, beta), 9)[1:-1]
    s = mc.sweep(l, pair, c * l.v_p(pair), method="exact")
    num = s.delta_stick / l.delta_max_p(pair)
    gen, th = an.stick_overlap(eta, beta, c), an.stick_overlap_thesis(eta, beta, c)
    print(f"eta = {eta:g}, beta = {beta:g}: max |numerics - generalised| = {np.max(np.abs(num - gen)):.1e}, "
          f"max |numerics - eq. 3.33| = {np.max(np.abs(num - th)):.3f}")"""),
    ("md", """## Asymptotics for $\\beta = 0$ (fig. 3.13)

For large $\\eta\\chi$, $e_n \\approx (\\eta\\chi)^{-1/2}$ (eq. 3.42), with relative error about $1/(2\\eta\\chi)$."""),
    ("code", """chi = np.geomspace(1e-3, 1, 60)
fig, ax = plt.subplots(figsize=(6, 4))
for eta in (5.0, 50.0, 500.0):
    l = mc.Luding(k1=1e2, kp=1e2 * (1 + eta), kc=0.0, phi_f=0.05)
    e = mc.sweep(l, pair, chi * l.v_p(pair), method="exact").e_n
    asym = an.restitution_asymptotic(eta, chi)
    rel = np.abs(asym / e - 1)
    x = eta * chi
    big = x > 20
    if np.any(big):
        print(f"eta = {eta:g}: 2 eta chi |asymptote/e_n - 1| = {np.median(2 * x[big] * rel[big]):.3f} "
              "(median over eta chi > 20; 1 means the error is 1/(2 eta chi))")
    else:
        print(f"eta = {eta:g}: eta chi <= {x.max():g} here, the asymptote does not apply "
              f"(largest relative error {rel.max():.2f})")
    ax.loglog(chi, e, ".", label=f"eta = {eta:g}"); ax.loglog(chi, asym, "k:", lw=0.8)
ax.set_xlabel("chi"); ax.set_ylabel("e_n"); ax.legend(); plt.show()"""),
    ("md", """## Validity domain: viscosity and non-contact adhesion

The closed forms are exact for $\\gamma_0 = 0$ and $f_a = 0$. How far do they carry?"""),
    ("code", """chi = np.geomspace(0.05, 20, 60)
v = chi * law.v_p(pair)
closed = an.restitution(4, 1, chi)
for gamma in (5e-4, 5e-3):
    e = mc.sweep(mc.replace(law, gamma=gamma), pair, v, method="exact").e_n
    print(f"gamma0 = {gamma:g} kg/s: e_n lower than 3.28-3.30 by up to {np.max(closed - e):.3f}")
for fa in (1e-7, 5e-7):
    e = mc.sweep(mc.replace(law, fa=fa), pair, v, method="exact").e_n
    print(f"f_a = {fa:g} N: |e_n - closed| up to {np.max(np.abs(closed - e)):.1e} (chi < 1), "
          f"{np.max(np.abs(closed - e)[chi > 1.2]):.1e} (chi > 1.2)")
va = an.separation_speed_limit(5e-7, law.kc, pair.reduced_mass)
print(f"separation speed limit v_a = {va:.2e} m/s (eq. 3.21; fig. 3.5 quotes 2.1e-5)")"""),
]

TUNING = [
    ("md", """# Tuning the plasticity depth and calibrating to data

Two tasks of anyone fitting the elasto-plastic law to experiments:

1. **re-tuning** the plasticity depth $\\phi_f$ (appendix 3.C): a new $\\phi_f'$ with the limit stiffness
   $k_p'$ of eq. 3.48 leaves every slow collision ($\\chi < 1$) unchanged;
2. **calibration**: fitting chosen parameters to measured $(v, e)$ data by nonlinear least squares
   (`scipy.optimize.least_squares` behind `mesocontact.calibrate`), with uncertainties and residuals."""),
    ("code", """import numpy as np
import matplotlib.pyplot as plt
import mesocontact as mc
from mesocontact import analytics as an
from mesocontact.tuning import retune_law, plot_retuning, slow_collisions_unchanged

pair = mc.Pair(radius=1.1e-3, density=2000.0)
law = mc.Luding(k1=1e2, kp=5e2, kc=0.0, phi_f=0.05)
for phi in (0.1, 0.5, 1.0):
    new = retune_law(law, phi)
    print(f"phi_f' = {phi}: kp' = {new.kp:.2f} N/m, eta' = {new.eta:.3f}, "
          f"max |e_n change| for chi < 1: {slow_collisions_unchanged(law, pair, phi):.1e}")
plot_retuning(law, pair); plt.show()"""),
    ("md", """Eq. 3.48 keeps $(k_p-k_1)^2/(k_p\\phi_f)$, which keeps $k_2(\\delta_{max})$ for the linear interpolation only;
`retune_law` refuses the square-root interpolation rather than return a law that changes slow collisions.

## Calibration on synthetic data

A "measured" restitution curve from a known law plus noise; the fit starts far off and must recover
$k_c$ and $\\phi_f$ with honest error bars."""),
    ("code", """truth = mc.Luding(k1=1e2, kp=5e2, kc=30.0, phi_f=0.04)
rng = np.random.default_rng(7)
v = np.geomspace(0.02, 3.0, 50) * truth.v_p(pair)
sigma = 0.01
e_meas = mc.sweep(truth, pair, v, method="exact").e + rng.normal(0, sigma, v.size)

start = mc.Luding(k1=1e2, kp=5e2, kc=5.0, phi_f=0.2)
fit = mc.calibrate(v, e_meas, start, pair, free=("kc", "phi_f"),
                   bounds={"kc": (0.0, 300.0), "phi_f": (1e-3, 1.0)}, sigma=sigma, absolute_sigma=True)
print(fit)
print("truth: kc = 30, phi_f = 0.04")
print("correlation:\\n", np.round(fit.correlation, 3))"""),
    ("code", """vv = np.geomspace(v.min(), v.max(), 400)
fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 5), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
a1.semilogx(v, e_meas, "k.", label="synthetic data")
a1.semilogx(vv, mc.sweep(fit.law, pair, vv, method="exact").e, "b-", label="fit")
a1.semilogx(vv, mc.sweep(start, pair, vv, method="exact").e, "r:", label="start")
a1.set_ylabel("e"); a1.legend()
a2.semilogx(v, fit.residuals, "k.")
a2.axhline(0, color="0.5"); a2.set_xlabel("v [m/s]"); a2.set_ylabel("residual")
plt.show()"""),
    ("md", """## Three parameters, with viscosity

Adding the normal viscosity to the free set: the fit is still well posed because viscosity lowers
$e$ at every velocity while $k_c$ acts through the sticking window and $\\phi_f$ through $v_p$.
But $e(v)$ has kinks and flat zero stretches (sticking), so a single start can end in a local minimum;
`starts=8` adds seven reproducible starting points inside the bounds and keeps the best fit."""),
    ("code", """truth3 = mc.replace(truth, gamma=1e-3)
e3 = mc.sweep(truth3, pair, v, method="exact").e + rng.normal(0, sigma, v.size)
fit3 = mc.calibrate(v, e3, mc.replace(start, gamma=1e-4), pair, free=("kc", "phi_f", "gamma"),
                    bounds={"kc": (0.0, 300.0), "phi_f": (1e-3, 1.0), "gamma": (0.0, 1e-2)},
                    sigma=sigma, absolute_sigma=True, starts=8)
print(fit3)
print("truth: kc = 30, phi_f = 0.04, gamma = 1e-3")"""),
]

TIMESTEP = [
    ("md", """# Explicit DEM time step versus event-located integration

A bulk DEM advances every contact with a fixed time step (velocity Verlet) and updates the law's history
from the overlap alone. The collision integrators locate every branch switch instead. How large is the
error of the explicit stepper at the usual $\\Delta t = t_c/50$, how does it converge, and what does it cost?"""),
    ("code", """import time
import numpy as np
import matplotlib.pyplot as plt
import mesocontact as mc

pair = mc.Pair(radius=1.1e-3, density=2000.0)
law = mc.Luding(k1=1e2, kp=5e2, kc=1e2, phi_f=0.05)
tc = 50 * law.time_step(pair)          # pi sqrt(m_r / kp): the stiffest branch
print(f"t_c (kp branch) = {tc:.3e} s, t_c/50 = {tc/50:.3e} s")"""),
    ("md", """The error depends on where in a time step the contact starts (the *phase*); we average over 32 phases."""),
    ("code", """def verlet_error(law, chi, steps):
    v = chi * law.v_p(pair)
    ref = mc.collide(law, pair, v, method="exact").e
    errs = [abs(mc.collide(law, pair, v, method="verlet", dt=tc / steps, phase=p).e - ref)
            for p in np.linspace(0, 1, 32, endpoint=False)]
    return np.mean(errs)

steps = np.array([25, 50, 100, 200, 400, 800])
fig, ax = plt.subplots(figsize=(6, 4))
for chi, l, label in ((0.3, law, "elasto-plastic chi = 0.3"), (2.0, law, "elasto-plastic chi = 2"),
                      (0.3, mc.replace(law, gamma=5e-3), "with viscosity 5e-3 kg/s")):
    err = np.array([verlet_error(l, chi, n) for n in steps])
    order = -np.polyfit(np.log(steps[1:]), np.log(err[1:]), 1)[0]
    print(f"{label}: |de| at t_c/50 = {err[1]:.1e}, observed order {order:.2f}")
    ax.loglog(steps, err, "o-", label=f"{label} (order {order:.2f})")
ax.set_xlabel("steps per contact t_c/dt"); ax.set_ylabel("mean |e_verlet - e_exact|"); ax.legend(fontsize=8)
plt.show()"""),
    ("md", """Second order for the undamped law (the force is continuous across every switch, so the stepper only
loses accuracy where the slope jumps); first order once viscosity is on, because the force jumps to
$\\gamma_0 v$ at contact start and the stepper sees that jump a fraction of a step late.

## Cost per collision"""),
    ("code", """def per_call(f, n=200):
    f()
    t = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(n):
            f()
        t.append((time.perf_counter() - t0) / n)
    return np.median(t)

v = 0.3 * law.v_p(pair)
rows = [("exact", lambda: mc.collide(law, pair, v, method="exact")),
        ("cvode", lambda: mc.collide(law, pair, v, method="cvode")),
        ("verlet t_c/50", lambda: mc.collide(law, pair, v, method="verlet", dt=tc / 50)),
        ("verlet t_c/800", lambda: mc.collide(law, pair, v, method="verlet", dt=tc / 800))]
for name, f in rows:
    print(f"{name:15s} {per_call(f, 100 if name == 'cvode' else 400) * 1e6:8.1f} us per collision")"""),
    ("md", """**Reading.** For binary collisions the exact event-located method is both the fastest and exact
(to $10^{-15}$); CVODE gives an independent check at about $10^{-11}$. The explicit stepper at $t_c/50$ is
accurate to $10^{-4}$ in $e$, enough for bulk flows where each contact lasts many steps, and it is what
the bulk engine does for every contact, from the same law definition."""),
]


RINGSHEAR = [
    ("md", """# The split-bottom ring shear cell: from contacts to the shear band

The bulk engine (`mesocontact.bulk`) runs the thesis's split-bottom ring shear cell on the same contact
laws as the collision integrators: the outer cylinder and the bottom beyond the split $R_s$ rotate at
$\\Omega$, the rest stands still, and a wide shear band starts at the split (thesis sec. 2.1.1, 4.2.2).
This notebook runs the seconds-long `ci` preset; `demo` (minutes) and `thesis` (about an hour on 2 cores)
take the same calls."""),
    ("code", """import os, glob, tempfile
import numpy as np
import matplotlib.pyplot as plt
from mesocontact import bulk

setup = bulk.preset("ci")
print(setup.why)
out = os.path.join(tempfile.mkdtemp(), "ci")
summary = bulk.run(setup, out, quiet=True)
print(f"{summary['steps']} steps, {summary['particle_steps_per_second']:.3g} particle-steps/s, "
      f"checkpoint {os.path.basename(summary['checkpoint'])}")"""),
    ("md", """## The azimuthal velocity profile

$\\omega(r) = \\langle v_\\phi \\rangle / (r\\Omega)$ over the second half of the shearing, with the erf fit of
eq. 2.1, $\\omega = A_1 + A_2\\,\\mathrm{erf}((r - R_c)/W)$, from the snapshot files."""),
    ("code", """from mesocontact import cg

snaps = [bulk.read_snapshot(f) for f in sorted(glob.glob(os.path.join(out, "snapshots", "*.bin")))]
late = [s for s in snaps if s["time"] >= setup.settle_time + 0.5 * setup.run_time]
r, om = bulk.angular_velocity_profile(late, np.linspace(setup.geometry.inner_radius, setup.geometry.outer_radius, 31))
ok = np.isfinite(om)
p, err = cg.fit_profile(r[ok], om[ok], p0=(0.5, 0.5, setup.geometry.split_radius, 0.01))
print(f"R_c = {p[2]*1e3:.1f} +- {err[2]*1e3:.1f} mm (split at {setup.geometry.split_radius*1e3:.0f} mm), "
      f"W = {p[3]*1e3:.1f} mm = {p[3]/(2*setup.mean_radius):.1f} mean diameters")
plt.plot(r[ok] * 1e3, om[ok], "ko", label="DEM")
xx = np.linspace(r[ok].min(), r[ok].max(), 200)
plt.plot(xx * 1e3, cg.erf_profile(xx, *p), "b-", label="erf fit (eq. 2.1)")
plt.axvline(setup.geometry.split_radius * 1e3, color="r", lw=0.8, label="split")
plt.xlabel("r [mm]"); plt.ylabel("omega"); plt.legend(); plt.show()"""),
    ("md", """## Contacts and stress

Each snapshot carries the contacts (both particles, force, branch vector, overlap), the input of the
micro-macro averaging (eq. 2.7), which `mesocontact.cg` turns into continuum fields (see the notebook
*from particles to continuum fields*). Here the mean pressure and friction of the packing from one bin
over the whole cell (the Heaviside kernel), compression positive:"""),
    ("code", """s = late[-1]
g = setup.geometry
one = cg.options(setup, kernel="heaviside", r=(g.inner_radius, g.outer_radius, 1), z=(0.0, 2 * setup.fill_height, 1))
whole = cg.coarse_grain(s, one, quiet=True)
c = s["contacts"]
between = c[c["second"] >= 0]
print(f"{len(c)} contacts ({len(c) - len(between)} with walls); "
      f"mean overlap {between['overlap'].mean()*1e6:.2f} um = {between['overlap'].mean()/(2*setup.mean_radius):.1e} d")
print(f"whole cell: p = {float(whole.pressure):.3g} Pa, mu = {float(whole.friction):.3f}, nu = {float(whole.volume_fraction):.3f}, "
      f"C = {float(whole.coordination):.2f}")
bulk.plot_snapshot(s, os.path.join(out, "snapshot.png"))
from IPython.display import Image
Image(os.path.join(out, "snapshot.png"))"""),
]

CONTINUUM = [
    ("md", """# From particles to continuum fields

The micro-macro transition of the thesis (sec. 2.3.2): the particles and contacts of a ring-shear run
become fields in $(r, z)$, averaged over the azimuth and over the snapshots of the steady state (or, where
the band still moves, of the second half of the shearing)
(`mesocontact.cg`, C++ underneath). Every field is a kernel sum: density $\\rho = \\sum_i m_i\\phi$,
momentum, volume fraction, the stress $\\sigma = \\sigma^k + \\sigma^c$ with the contact part along each
branch vector (eq. 2.7, compression positive), the fabric (eq. 2.8), and the strain rate from the kernel's
analytic derivative. This notebook runs the `ci` preset (a few seconds) and shows each field with the
band's centre $R_c(z)$ and $R_c \\pm W$ (erf fit, eq. 2.1) drawn on it."""),
    ("code", """import os, tempfile
import numpy as np
import matplotlib.pyplot as plt
from mesocontact import bulk, cg

setup = bulk.preset("ci")
out = os.path.join(tempfile.mkdtemp(), "ci")
bulk.run(setup, out, vtk=False, quiet=True)
window = cg.steady_window(out)          # where the band has stopped moving (chosen from the data)
print(window)
# The ci cell is a few hundred particles sheared fast: by the steady-window test its band still moves
# (steady=False). Then the second half of the shearing is averaged, as the studies do, and said so.
span = window.window if window.steady else (setup.settle_time + setup.run_time / 2, setup.settle_time + setup.run_time)
print("averaged over", span, "s", "(steady window)" if window.steady else "(not steady: the second half)")
ds = cg.coarse_grain(out, kernel="gauss", width="0.5d", window=span, quiet=True)
ds"""),
    ("md", """## The shear band: $\\omega(r, z)$ and the erf fit at each height"""),
    ("code", """band = cg.fit_band(ds)
print(band)
fig, axs = plt.subplots(1, 2, figsize=(11, 3.8))
cg.plot_field(ds, "omega", ax=axs[0], band=band, vmin=0, vmax=1)
ok = band.ok
axs[1].errorbar(band.centre[ok] * 1e3, band.z[ok] * 1e3, xerr=band.centre_err[ok] * 1e3, fmt="o", label="R_c")
axs[1].errorbar(band.width[ok] * 1e3, band.z[ok] * 1e3, xerr=band.width_err[ok] * 1e3, fmt="s", label="W")
axs[1].axvline(setup.geometry.split_radius * 1e3, color="r", lw=0.8, label="R_s")
axs[1].set_xlabel("[mm]"); axs[1].set_ylabel("z [mm]"); axs[1].legend(fontsize=8)
plt.tight_layout(); plt.show()"""),
    ("md", """## Every field in $(r, z)$"""),
    ("code", """names = [("volume_fraction", None), ("density", None), ("pressure", None), ("shear_stress", None),
         ("friction", None), ("stress", ("r", "phi")), ("fabric_volumetric", None), ("fabric_deviatoric", None),
         ("coordination", None), ("shear_rate", None), ("strain_rate", ("r", "phi")), ("inertial_number", None),
         ("p_star", None), ("kinetic_stress", ("phi", "phi")), ("velocity", ("phi",)), ("wall_force", ("z",))]
fig, axs = plt.subplots(4, 4, figsize=(17, 12))
for ax, (nm, comp) in zip(axs.ravel(), names):
    cg.plot_field(ds, nm, comp, ax=ax, band=band)
    ax.set_title(nm + (" " + "".join(comp) if comp else ""), fontsize=9)
plt.tight_layout(); plt.show()"""),
    ("md", """## A check against the weight
In a packing at rest the momentum balance gives $\\partial_z \\sigma_{zz} = -\\rho g$ plus the walls' force
density, so $\\sigma_{zz}(z)$ is the weight above $z$ per area (the test suite checks this to 2e-3 on a settled
box). The sheared `ci` cell is not at rest and its walls carry part of the weight, so here the radial mean of
$\\sigma_{zz}$ away from the cylinders and $g\\int_z^\\infty \\rho\\,dz'$ agree only roughly; below a kernel
width from the floor the floor's contacts are outside the material and $\\sigma_{zz}$ drops."""),
    ("code", """rr = ds.r.values
mid = (rr > setup.geometry.inner_radius + 0.01) & (rr < setup.geometry.outer_radius - 0.01)
szz = np.nanmean(ds.stress.sel(i="z", j="z").values[mid], axis=0)
rho = np.nan_to_num(np.nanmean(ds.density.values[mid], axis=0))
dz = ds.z.values[1] - ds.z.values[0]
weight = setup.gravity * np.cumsum(rho[::-1])[::-1] * dz
plt.figure(figsize=(5, 3.5))
plt.plot(szz, ds.z * 1e3, "o", label="sigma_zz (coarse-grained)")
plt.plot(weight, ds.z * 1e3, "-", label="g * integral of rho above")
plt.xlabel("[Pa]"); plt.ylabel("z [mm]"); plt.legend(); plt.show()"""),
    ("md", """## Rheology inside the band: $\\mu$ against $I$ and the contact network
"Inside the band" is where $\\dot\\gamma$ exceeds the threshold of eq. 6.4 (0.08 1/s at
$\\Omega/2\\pi$ = 0.01 1/s, scaled with $\\Omega$). The contact-force PDF is normalised by the mean force
and split by the strain rate's eigen-directions; eq. 5.8's tail is fitted (maximum likelihood) to
f/<f>(p), each force over the mean of its pressure bin, the PDF at given pressure of figs. 5.12-5.14;
the mean force against pressure is compared with Shaebani's relation (eq. 5.7, fig. 5.8), whose C is
the number of contacts per particle."""),
    ("code", """inside = ds.shear_rate.values > cg.band_threshold(setup.geometry.rotation_rate)  # eq. 6.4
print(f"{inside.sum()} of {inside.size} points inside the band; "
      f"mu = {np.nanmedian(ds.friction.values[inside]):.3f}, I = {np.nanmedian(ds.inertial_number.values[inside]):.2e}, "
      f"p* = {np.nanmedian(ds.p_star.values[inside]):.2e}")
net = cg.contact_network(cg.snapshots_of(out)[-10:], ds)
print(net)
fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 3.5))
x, p = net.pdf_normal
ax.semilogy(x, p, "ko", ms=3, label="all")
for k, (xx, pp) in net.pdf_by_direction.items():
    ax.semilogy(xx, pp, "-", label=k)
xl, pl = net.pdf_normal_local
ax.semilogy(xl, pl, "rs", ms=3, mfc="none", label="f_n / <f_n>(p)")
if net.tail_fit is not None:
    xt = xl[xl > 1]
    ax.semilogy(xt, net.tail_fit(xt), "r--", label=f"exp(-(f/{net.tail_fit.f0:.2f})^{net.tail_fit.alpha:.2f})")
ax.set_xlabel("f_n / <f_n>"); ax.set_ylabel("PDF"); ax.legend(fontsize=7)
pp, measured, shaebani = net.force_against_pressure
bx.plot(pp, measured * 1e3, "ko", label="mean normal force in the band")
bx.plot(pp, shaebani * 1e3, "b-", label="4 pi <a^2> p / (C nu), eq. 5.7")
bx.set_xlabel("p [Pa]"); bx.set_ylabel("<f> [mN]"); bx.legend(fontsize=7); plt.show()"""),
    ("md", """**Reading.** The `ci` preset is a seconds-long test cell (306 particles of 5 mm, 2 s of shearing):
the fields are noisy and the band is only a few particles wide, so its numbers are not the thesis's. The
same calls on the `demo` preset (`build/mesocontact cg RUN_DIR`) give the thesis-scale fields."""),
]

# ---- the thesis's bulk studies, redrawn from their stored tables (results/, studies/) ----

_STUDY_HEAD = """import os
import numpy as np
import matplotlib.pyplot as plt
from mesocontact import study_analysis as sa

ROOT = os.environ.get("MESOCONTACT_ROOT", os.path.abspath(".."))   # the repository (results/ lives there)
r = sa.load(os.path.join(ROOT, "results", "{name}"))
print(r.name, "-", len(r.points), "points;", r.why)
consts = sa.FITS[r.analysis](r)
for c in consts:
    print(f"{{c.quantity:44s}} {{c.measured:10.4g}} +- {{c.error:<8.2g}} thesis {{c.thesis:<8.4g}} {{c.verdict}}")"""

BAND = [
    ("md", """# Velocity profiles and the shear band (thesis ch. 2)

The split-bottom ring shear cell at six filling heights over the thesis's 18-61 mm (study `studies/ch2-filling-height.toml`,
stored in `results/ch2-filling-height/`; rerun with `build/mesocontact study studies/ch2-filling-height.toml`).
Each point's steady state is coarse-grained (Gaussian kernel of one mean diameter, cut off C2 at 3 w) and
the scaled angular velocity omega(r) is fitted at each height with omega = A1 + A2 erf((r - R_c)/W) (eq. 2.1).
This notebook reads the stored tables only; it runs nothing."""),
    ("code", _STUDY_HEAD.format(name="ch2-filling-height")),
    ("md", """## The surface: R_s - R_c against H (eq. 2.2) and the width at the top"""),
    ("code", """fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
sa.plot_surface_shift(r, ax=a); sa.plot_width_top(r, ax=b); plt.show()"""),
    ("md", """## Inside the packing: W(h) (eq. 2.3) and the centre R_c(h) (eq. 5.5)

Eq. 5.5 (Unger et al.'s prediction) is lost in the OCR; the lines use our reading of Unger's narrow-band
argument: the band above height z is the surface band of a layer H - z over a split at r_c(z), so
r_c [1 - ((H - z)/r_c)^beta] = R_s [1 - (H/R_s)^beta], with beta = 2.5 without cohesion
(`mesocontact.study.centre_profile`)."""),
    ("code", """fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
sa.plot_width_profiles(r, ax=a); sa.plot_centre_profiles(r, ax=b); plt.show()"""),
    ("md", """## omega(r), all heights together, per filling height"""),
    ("code", """fig, ax = plt.subplots(figsize=(6, 4))
for k, d in enumerate(r.points):
    rr, om = np.loadtxt(os.path.join(d, "profile.csv"), delimiter=",", skiprows=2, unpack=True)  # r, omega
    ax.plot(rr * 1e3, om, ".-", label=sa._label(r, k))
ax.axvline(r.split_radius * 1e3, color="r", lw=0.6); ax.set_xlabel("r [mm]"); ax.set_ylabel("omega / Omega"); ax.legend(fontsize=7)
plt.show()"""),
    ("md", """## Reading

See the README's results table for the verdicts beside the thesis's constants (by one rule,
`mesocontact.verdicts`, with block errors), and `results/attribution/` for what each scaled choice
of the preset (a 15 deg wedge, Omega five times the thesis's, seconds instead of 50 s) measurably
moves."""),
]

FRICTION = [
    ("md", """# Friction and anisotropy (thesis ch. 4)

The interparticle friction mu_p from 0 to 1 (study `studies/ch4-friction.toml`, stored in
`results/ch4-friction/`). Per point: the macroscopic friction mu (the slope of tau against p over the
band's cells, eq. 6.7, and the band median of tau/p), the structural anisotropy F_dev and the contact
number density F_v (eq. 2.8) in the shear band (gamma_dot above 0.08 1/s scaled with Omega, eq. 6.4),
and the strong sub-network's (f > <f>) share of the deviatoric stress."""),
    ("code", _STUDY_HEAD.format(name="ch4-friction")),
    ("code", """fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
sa.plot_friction(r, ax=a); sa.plot_strong_share(r, ax=b); plt.show()"""),
    ("md", """## The band's shape does not need friction to exist; its width does change"""),
    ("code", """fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
sa.plot_width_profiles(r, ax=a); sa.plot_force_pdfs(r, ax=b); plt.show()
t = r.table
for k in range(len(r.points)):
    print(f"mu_p = {r.swept('law.mu')[k]:5.2f}: R_c(top) = {t['centre_top'][k]*1e3:6.1f} mm, W(top) = "
          f"{t['width_top'][k]*1e3:5.1f} mm, nu = {t['nu_band'][k]:.3f}, C-like F_v = {t['F_v_band'][k]:.3f}")"""),
]

COHESION = [
    ("md", """# Cohesion and the Bond number (thesis ch. 5)

The adhesive elasto-plastic law (Luding; k1 = 100, kp = 500 N/m, phi_f = 0.05) with kc from 0 to
200 N/m (study `studies/ch5-cohesion.toml`, stored in `results/ch5-cohesion/`). The global Bond number
(eq. 5.3) is Bo = f_max/<f>, f_max = kc d_min the largest attraction the law allows (eq. 5.1, from the
law object: `Luding.max_attraction`), <f> the mean normal force in the layer 3-5 mean diameters above
the floor."""),
    ("code", _STUDY_HEAD.format(name="ch5-cohesion")),
    ("code", """t = r.table
for k in range(len(r.points)):
    print(f"kc = {r.swept('law.kc')[k]:5.0f} N/m: Bo = {t['bond_number'][k]:.3f}, R_c(top) = {t['centre_top'][k]*1e3:.1f} mm, "
          f"W(top) = {t['width_top'][k]*1e3:.1f} mm, <f>/eq.5.7 = {t['mean_force_band'][k]/t['mean_force_eq_5_7'][k]:.3f}")
fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
sa.plot_band_against_bond(r, ax=a); sa.plot_centre_profiles(r, ax=b); plt.show()"""),
    ("md", """## Forces in the band: the PDF tail (eq. 5.8) and <f> against Shaebani's eq. 5.7"""),
    ("code", """fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
sa.plot_force_pdfs(r, ax=a, column="pdf_normal_local"); sa.plot_force_against_pressure(r, ax=b); plt.show()"""),
    ("md", """## Local Bond numbers (eq. 5.9-5.11), per pressure bin"""),
    ("code", """fig, ax = plt.subplots(figsize=(6, 4))
for k in range(len(r.points)):
    fp = r.point_csv(k, "force_pressure")
    if fp and "bond_local_analytical" in fp:
        ax.plot(fp["pressure"], fp["bond_local_analytical"], "o-", ms=3, label=f"{sa._label(r, k)} (law)")
        ax.plot(fp["pressure"], fp["bond_local_simulation"], "x--", ms=3, label=f"{sa._label(r, k)} (realised)")
ax.set_xlabel("p [Pa]"); ax.set_ylabel("Bo_local"); ax.legend(fontsize=6); plt.show()"""),
]

SOFTNESS = [
    ("md", """# Softness, gravity and rate (thesis ch. 6)

Three lines through the reference point (kn = 100 N/m, g = 9.81 m/s^2, Omega/2pi = 0.05 1/s): kn from
10 to 1e5 N/m, g from 0.5 to 39.2 m/s^2, and Omega/2pi up to 0.5 1/s (study
`studies/ch6-softness-gravity-rate.toml`, stored in `results/ch6-softness-gravity-rate/`). The local
rheology uses every coarse-grained cell inside the band: the local compressibility p* = p <d>/kn
(eq. 6.11), the inertial number I = gamma_dot <d> sqrt(rho/p) (2.4), mu, nu and F_dev."""),
    ("code", _STUDY_HEAD.format(name="ch6-softness-gravity-rate")),
    ("md", """## The global friction against the global compressibility kappa (eq. 6.8, 6.9)"""),
    ("code", """ax = sa.plot_global_friction(r); plt.show()
t = r.table
for k in range(len(r.points)):
    print(f"point {k}: kappa = {t['kappa'][k]:.2e}, mu_global = {t['mu_global'][k]:.3f}, median I = "
          f"{t['inertial_number_band'][k]:.3g}, steady = {bool(t['steady'][k])}")"""),
    ("md", """## mu(p*) (6.12), F_dev(p*) (6.16), nu(p*) (6.15) and mu against F_dev (6.17)"""),
    ("code", """fig, axes = plt.subplots(2, 2, figsize=(11, 8))
sa.plot_mu_pstar(r, ax=axes[0, 0], field="mu"); sa.plot_mu_pstar(r, ax=axes[0, 1], field="F_dev")
sa.plot_mu_pstar(r, ax=axes[1, 0], field="nu"); sa.plot_mu_fdev(r, ax=axes[1, 1]); plt.tight_layout(); plt.show()"""),
    ("md", """## Into the inertial regime: mu(I), nu(I), F_dev(I) (6.18-6.20)"""),
    ("code", """fig, axes = plt.subplots(1, 3, figsize=(14, 4))
for ax, f in zip(axes, ("mu", "nu", "F_dev")):
    sa.plot_against_inertial_number(r, ax=ax, field=f)
plt.tight_layout(); plt.show()"""),
]

AGGLOMERATE = [
    ("md", """# The mesoscopic contact law of an agglomerate

Appendix 3.D of the thesis (after Luding 2008, *Cohesive, frictional powders*): a cubic
agglomerate of adhesive elasto-plastic primaries (Luding's law, with rolling and torsion
resistance) is **pressure-sintered** between six servo walls at $p_s d_0/k_p = 0.02$, **released**
to $p_r/p_s = 10^{-3}$, and then pulled (tension, $D < 0$) or pushed (compression, $D > 0$) between
two adhesive loading walls in cycles $0 \\to D_0 \\to 0$. Its force-displacement loops are the
contact law of the agglomerate as a whole: the thesis reports one elastic re-loading branch of
positive slope at small amplitudes, incomplete detachment, and plastic compression above
$D_0 \\approx 0.1$ (figs. 3.18, 3.20).

$D = (L_0 - L)/d_0$ with $L$ the distance of the loading walls and $L_0$ its released value;
$F$ is their mean normal force in units of $k_p d_0$ (> 0 compression).

This notebook runs the `small` preset (216 primaries, two amplitudes each way, two cycles: a few
minutes on one core); the thesis's own sample (1728 primaries, four cycles, the rate check, the
monotonic test) is `mesocontact agglomerate --preset thesis`, whose loops are in
`results/agglomerate/`."""),
    ("code", """import os
import numpy as np
import matplotlib.pyplot as plt
import mesocontact.agglomerate as ag

setup = ag.preset("small")
print(setup)
print(setup.why[:400], "...")
print("tests:", setup.tests)
print({k: f"{v:.3g}" for k, v in setup.scales.items()})"""),
    ("md", """## Sintering and release

Each stage servo-controls every wall to its stress until the walls are within 1% of it and the
kinetic energy per primary stays below $10^{-8} k_p d_0^2$ for 100 contact times. The first call
sinters, releases, saves the released state (`released.bin`: every test starts from it) and runs
the first test; later calls resume the same folder."""),
    ("code", """out = "agglomerate-small"
result = ag.run(setup, out, only=setup.tests[:1])
for st in result.stages.values():
    print(f"{st.stage:9s}: nu = {st.solid_fraction:.3f}, C = {st.coordination:.2f}, box "
          f"{' x '.join(f'{x:.2f}' for x in st.length)} d0, wall stress {st.stress.mean():.3g} kp/d0, "
          f"after {st.stage_time:.0f} t_c")"""),
    ("md", """The release lets the sample expand elastically by a few per cent (the primaries' contacts
unload on their stiffer $k_2$ branches) and loses contacts. On 216 primaries most of them touch
a wall, which lowers both the solid fraction and the coordination number: Luding (2008) reports
$\\nu \\approx 0.675$, $C \\approx 7.16$ after sintering and $C \\approx 6.2$ after release for 1728
primaries at $k_c/k_p = 0.5$ (the `luding2008` preset measures that comparison; its result is in
`results/agglomerate/README.md`)."""),
    ("code", """result = ag.run(setup, out, only=setup.tests[1:2])
result = ag.run(setup, out, only=setup.tests[2:3])
result = ag.run(setup, out, only=setup.tests[3:])
print("loops:", [lp.name for lp in result.loops], "pending:", result.pending)"""),
    ("code", """fig, axes = plt.subplots(1, 2, figsize=(10, 4))
result.plot_loops("tension", ax=axes[0]).set_title("unconfined tension (fig. 3.18)")
result.plot_loops("compression", ax=axes[1]).set_title("unconfined compression (fig. 3.20)")
plt.tight_layout(); plt.show()"""),
    ("md", """## Reading the loops

For each test: the re-loading slope of every cycle (a line through the leg $D_0 \\to 0$ of
the cycle), the most tensile force, and the force back at $D = 0$. A positive, repeatable
re-loading slope is the elastic branch the thesis describes; a force back at zero that is
tensile after a tension cycle means the sample is not completely detached."""),
    ("code", """for lp in result.loops:
    print(f"{lp.name}:")
    for c in range(1, lp.cycles + 1):
        back = (lp.cycle == c) & (lp.leg == 2)
        slope = np.polyfit(lp.D[back], lp.F[back], 1)[0]
        print(f"  cycle {c}: slope of D0 -> 0 = {slope:8.4f} kp, min F = {lp.F[lp.cycle == c].min():+.5f}, "
              f"F at the return = {lp.F[back][-1]:+.5f}, wall contacts at the return = {lp.wall_contacts[back][-1]}")"""),
]


def build(name, cells):
    nb = new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = [new_markdown_cell(src) if kind == "md" else new_code_cell(src) for kind, src in cells]
    return nb


NOTEBOOKS = {
    "restitution_adhesive_elasto_plastic.ipynb": RESTITUTION,
    "tuning_and_calibration.ipynb": TUNING,
    "dem_time_step_vs_event_location.ipynb": TIMESTEP,
    "ring_shear_cell.ipynb": RINGSHEAR,
    "from_particles_to_continuum_fields.ipynb": CONTINUUM,
    "velocity_profiles_and_the_shear_band.ipynb": BAND,
    "friction_and_anisotropy.ipynb": FRICTION,
    "cohesion_and_the_bond_number.ipynb": COHESION,
    "softness_gravity_and_rate.ipynb": SOFTNESS,
    "agglomerate_mesoscopic_contact_law.ipynb": AGGLOMERATE,
}


def kernel_environment():
    """The kernel runs in this folder: make PYTHONPATH absolute so it finds the build's package."""
    paths = [os.path.abspath(x) for x in os.environ.get("PYTHONPATH", "").split(os.pathsep) if x]
    os.environ["PYTHONPATH"] = os.pathsep.join(paths)
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")


def main():
    execute = "--no-execute" not in sys.argv
    only = [a for a in sys.argv[1:] if not a.startswith("--")]
    kernel_environment()
    os.environ.setdefault("MESOCONTACT_ROOT", os.path.dirname(HERE))
    for name, cells in NOTEBOOKS.items():
        if only and not any(o in name for o in only):
            continue
        nb = build(name, cells)
        if execute:
            from nbclient import NotebookClient

            NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": HERE}}).execute()
        nbformat.write(nb, os.path.join(HERE, name))
        print("wrote", name)


if __name__ == "__main__":
    main()
