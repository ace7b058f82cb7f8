"""mesocontact.cg: fields of a ring-shear run (Dataset, units, masks, time modes, live vs file),
the erf fit against synthetic profiles, the band's fit forms, the contact network, the CLI."""
import json
import math
import os
import warnings

import numpy as np
import pytest
from scipy import integrate

from mesocontact import bulk, cg
from mesocontact.cli import main
from mesocontact._core import cg as core
from mesocontact.io import CONTACT_DTYPE, PARTICLE_DTYPE, between_mobile


@pytest.fixture(scope="module")
def ci_run(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("ci"))
    bulk.run(bulk.preset("ci"), out, run_time=1.0, vtk=False, quiet=True)
    return out


def test_run_folder_records_its_setup(ci_run):
    s = json.load(open(os.path.join(ci_run, "setup.json")))
    assert s["name"] == "ci" and s["run_time"] == 1.0
    assert s["geometry"]["wedge_angle"] == pytest.approx(bulk.preset("ci").geometry.wedge_angle)


def test_fields_of_a_run(ci_run):
    ds = cg.coarse_grain(ci_run, kernel="gauss", width="0.5d", z=(0.0, 0.05, 20), quiet=True)  # to 2.5 H
    assert ds["stress"].dims == ("r", "z", "i", "j") and list(ds["i"].values) == ["r", "phi", "z"]
    assert ds["pressure"].attrs["units"] == "Pa" and ds["shear_rate"].attrs["units"] == "1/s"
    p = ds["pressure"].values
    inside = np.isfinite(p)
    assert inside.any() and (~inside).any()  # the empty space above the packing is masked, not zero
    assert np.all(p[inside] != 0)
    # compression positive in the bulk; friction and nu in their physical ranges
    nu = ds["volume_fraction"].values[inside]
    assert np.nanmax(nu) < 0.74 and np.nanmedian(p[inside]) > 0
    mu = ds["friction"].values[inside & (np.nan_to_num(ds["pressure"].values) > 0.2 * np.nanmax(p))]
    assert 0.0 < np.min(mu) and np.max(mu) < 1.0  # in the bulk (near the free surface p -> 0 and mu is noise)
    # omega goes from ~0 inside to ~1 outside the split, at mid height
    om = ds["omega"].sel(z=0.006, method="nearest").values
    assert np.nanmin(om) < 0.2 and np.nanmax(om) > 0.8


def test_live_simulation_equals_its_snapshot_file(tmp_path):
    sim = bulk.Simulation.from_preset(bulk.preset("ci"), 1)
    sim.run_until(0.1)
    path = str(tmp_path / "s.bin")
    sim.write_snapshot(path)
    o = cg.options(bulk.preset("ci"), kernel="lucy", width="1d")
    a = cg.coarse_grain(sim, o, quiet=True)
    b = cg.coarse_grain(path, o, quiet=True)
    c = cg.coarse_grain(bulk.read_snapshot(path), o, quiet=True)
    for k in ("density", "stress", "fabric", "strain_rate"):
        np.testing.assert_array_equal(a[k].values, b[k].values)
        np.testing.assert_array_equal(a[k].values, c[k].values)


def test_time_modes(ci_run):
    o = cg.options(os.path.join(ci_run, "setup.json"), kernel="gauss", width="1.5d")
    av = cg.coarse_grain(ci_run, o, quiet=True)
    res = cg.coarse_grain(ci_run, o, time="resolved", quiet=True)
    sm = cg.coarse_grain(ci_run, o, time="smoothed", time_width=0.2, quiet=True)
    assert res["density"].dims[0] == "time" and res.sizes["time"] == av.attrs["snapshots"]
    assert sm.sizes["time"] == res.sizes["time"]
    # the average of the resolved densities is the averaged density (a linear field)
    np.testing.assert_allclose(np.nanmean(res["density"].values, axis=0)[np.isfinite(av["density"].values)],
                               av["density"].values[np.isfinite(av["density"].values)], rtol=1e-10)
    t = res["time"].values
    win = cg.coarse_grain(ci_run, o, window=(t[2], t[5]), quiet=True)
    assert win.attrs["snapshots"] == 4
    with pytest.raises(ValueError, match="time_width"):
        cg.coarse_grain(ci_run, o, time="smoothed", quiet=True)


def test_kernels_agree_on_a_smooth_field(ci_run):
    # the mean pressure and volume fraction of the packing's interior (away from the floor, the
    # walls and the surface by more than the kernels' reach): gauss and lucy of the same width
    # (measured: 6e-4 apart) and one bin over the whole region (2%: a bin averages over its
    # volume, the smooth kernels are sampled at points, and p varies with depth)
    vals = {}
    for k in ("gauss", "lucy", "heaviside"):
        ds = cg.coarse_grain(ci_run, kernel=k, width="0.5d", z=(0.006, 0.014, 1 if k == "heaviside" else 8),
                             r=(0.06, 0.10, 1 if k == "heaviside" else 8), quiet=True)
        vals[k] = (np.nanmean(ds["pressure"].values), np.nanmean(ds["volume_fraction"].values))
    assert vals["lucy"] == pytest.approx(vals["gauss"], rel=5e-3)
    assert vals["heaviside"] == pytest.approx(vals["gauss"], rel=0.05)


def test_heaviside_volume_against_an_independent_integration():
    # a sphere cut by two cylinders and a plane: SciPy integrates the column heights in polar
    # coordinates about the axis (r, then the azimuths inside the sphere's shadow)
    a, rc, zc, r1, r2, z1, z2 = 1.0, 1.3, 0.2, 0.9, 1.8, 0.0, 2.0

    def height(p, r):
        hh = math.sqrt(max(a * a - (r * r + rc * rc - 2 * r * rc * math.cos(p)), 0.0))
        return r * max(0.0, min(zc + hh, z2) - max(zc - hh, z1))

    def shadow(r):
        return math.acos(max(-1.0, min(1.0, (r * r + rc * rc - a * a) / (2 * r * rc))))

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        ref, err = integrate.dblquad(height, max(r1, rc - a), min(r2, rc + a), lambda r: -shadow(r), shadow,
                                     epsabs=1e-12, epsrel=1e-12)
    assert cg.sphere_volume_in_ring_cell(rc, zc, a, r1, r2, z1, z2) == pytest.approx(ref, rel=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_erf_fit_recovers_a_known_band(seed):
    rng = np.random.default_rng(seed)
    r = np.linspace(0.05, 0.11, 40)
    rc, w, noise = 0.0823, 0.0071, 0.02
    om = 0.5 + 0.5 * np.vectorize(math.erf)((r - rc) / w) + noise * rng.standard_normal(r.size)
    p, e = cg.fit_profile(r, om, sigma=np.full(r.size, noise))
    assert abs(p[2] - rc) < 4 * e[2] and abs(p[3] - w) < 4 * e[3]
    assert e[2] < 1e-3 and e[3] < 1e-3


def test_band_shape_fits():
    H = np.array([0.02, 0.03, 0.04, 0.05])
    Rs = 0.085
    fit = cg.fit_surface_position(H, Rs - 30.0 * H ** 2.5, Rs)
    assert fit.exponent == pytest.approx(2.5, abs=1e-9) and fit.c == pytest.approx(30.0, rel=1e-9)
    h = np.linspace(0.002, 0.034, 12)
    W = 0.012 * (1 - (1 - h / 0.036) ** 2) ** 0.5
    wf = cg.fit_width_profile(h, W, 0.036)
    assert wf.w_top == pytest.approx(0.012, rel=1e-6) and wf.gamma == pytest.approx(0.5, rel=1e-6)


def test_stretched_exponential_fit_recovers_its_parameters():
    f = np.linspace(0.05, 5, 60)
    p = 0.8 * np.exp(-(f / 1.44) ** 1.6)
    fit = cg.stretched_exponential_fit(f, p)
    assert fit.f0 == pytest.approx(1.44, rel=1e-6) and fit.alpha == pytest.approx(1.6, rel=1e-6)


def _stretched_sample(rng, n, f0, alpha):
    """n draws of the density exp(-(f/f0)^alpha) on f > 0 (a generalised gamma: (f/f0)^alpha is
    Gamma(1/alpha, 1)), an independent generator of eq. 5.8's law."""
    return f0 * rng.gamma(1.0 / alpha, 1.0, n) ** (1.0 / alpha)


def test_stretched_exponential_mle_recovers_a_sampled_tail():
    rng = np.random.default_rng(11)
    fits = [cg.stretched_exponential_mle(_stretched_sample(rng, 20000, 1.44, 1.6)) for _ in range(12)]
    f0, al = np.array([f.f0 for f in fits]), np.array([f.alpha for f in fits])
    # unbiased within the scatter of 12 repeats, and the reported error is that scatter (within 40%)
    assert abs(f0.mean() - 1.44) < 3 * f0.std(ddof=1) / math.sqrt(12) + 1e-3
    assert abs(al.mean() - 1.6) < 3 * al.std(ddof=1) / math.sqrt(12) + 1e-3
    assert 0.6 < np.mean([f.f0_err for f in fits]) / f0.std(ddof=1) < 1.4
    assert 0.6 < np.mean([f.alpha_err for f in fits]) / al.std(ddof=1) < 1.4
    # the amplitude makes fit(f) the sample's density on the tail
    v = _stretched_sample(rng, 200000, 1.44, 1.6)
    fit = cg.stretched_exponential_mle(v)
    h, e = np.histogram(v, np.linspace(1.0, 3.0, 11), density=False)
    np.testing.assert_allclose(h / (v.size * np.diff(e)), fit(0.5 * (e[1:] + e[:-1])), rtol=0.05)
    with pytest.raises(ValueError, match="at least 20 forces above"):
        cg.stretched_exponential_mle(np.ones(100))


def _lattice_network(fn, zc, neighbours=True):
    """A synthetic band: contact i between mobile particle i and a partner at +2 mm along e_r,
    at height zc[i], pushing with fn[i]; the partner is mobile, or glued without ``neighbours``."""
    from mesocontact.io import CONTACT_DTYPE, PARTICLE_DTYPE

    n = fn.size
    parts = np.zeros(2 * n, PARTICLE_DTYPE)
    cont = np.zeros(n, CONTACT_DTYPE)
    parts["radius"], parts["density"] = 1e-3, 2000.0
    parts["position"][:n] = np.column_stack([np.full(n, 0.014), np.zeros(n), zc])
    parts["position"][n:] = parts["position"][:n] + [2e-3, 0, 0]
    parts["kind"][n:] = 0 if neighbours else 1
    cont["first"], cont["second"] = np.arange(n), np.arange(n, 2 * n)
    cont["branch"] = [2e-3, 0, 0]
    cont["force"] = np.column_stack([-fn, np.zeros(n), np.zeros(n)])
    return {"time": 0.0, "particles": parts, "contacts": cont}


def test_force_pdf_tail_at_given_pressure_recovers_the_law_of_each_bin():
    # two pressure levels whose forces follow one eq. 5.8 law scaled by 1 and 3 (mean 1 and 3): the
    # tail of f/<f>(p) is that law; pooled over both levels, f/<f> is not (a mixture of scales)
    rng = np.random.default_rng(3)
    alpha = 1.6
    f0 = 1.0 / (math.gamma(2 / alpha) / math.gamma(1 / alpha))  # so that <f> = 1
    n = 16000
    zc = np.where(np.arange(n) < n // 2, 0.002, 0.008)
    fn = _stretched_sample(rng, n, f0, alpha) * np.where(zc < 0.005, 1.0, 3.0)
    snap = _lattice_network(fn, zc)
    ds = _uniform_band(lambda z: np.where(z < 0.005, 100.0, 300.0))
    net = cg.contact_network([snap], ds, shear_rate_threshold=0.5)
    t = net.tail_fit
    assert abs(t.alpha - alpha) < 3 * t.alpha_err and abs(t.f0 - f0) < 3 * t.f0_err
    pooled = cg.stretched_exponential_mle(fn / fn.mean())
    assert abs(pooled.alpha - alpha) > 5 * max(t.alpha_err, pooled.alpha_err)  # the test tells the two apart
    c, d = net.pdf_normal_local
    assert np.sum(d * np.diff(np.linspace(0, 6, 41))) == pytest.approx(1.0, abs=0.01)


def test_eq_5_7_counts_the_contacts_per_particle():
    # The stress identity: in a volume V with N equal spheres of radius a and N_c contacts of
    # branch length 2a, p = sum f 2a / (3V) and nu = N (4/3 pi a^3) / V, so 4 pi a^2 p / (C nu)
    # equals sum f / N_c = <f> exactly when C = 2 N_c / N counts the contacts per particle
    # (rattlers, C = 0, included). One grid cell holds everything; the Dataset's own
    # coordination field is set wrong on purpose: eq. 5.7 must count C from the contacts.
    import xarray as xr

    rng = np.random.default_rng(8)
    n = 300
    fn = rng.uniform(0.5, 1.5, n)
    snap = _lattice_network(fn, np.full(n, 0.005))
    parts = snap["particles"]
    rattlers = np.zeros(100, parts.dtype)
    rattlers["radius"], rattlers["density"] = 1e-3, 2000.0
    rattlers["position"] = [0.02, 0.0, 0.005]
    snap["particles"] = np.concatenate([parts, rattlers])
    N, Nc, a = 2 * n + 100, n, 1e-3
    V = 1e-4
    p = np.sum(fn * 2 * a) / (3 * V)
    nu = N * 4 / 3 * math.pi * a ** 3 / V
    ds = xr.Dataset(
        {"shear_rate": (("r", "z"), np.ones((1, 1))), "strain_rate_eigenvectors": (("r", "z", "i", "k"), np.eye(3)[None, None]),
         "pressure": (("r", "z"), np.full((1, 1), p)), "coordination": (("r", "z"), np.full((1, 1), 99.0)),
         "volume_fraction": (("r", "z"), np.full((1, 1), nu))},
        coords={"r": [0.015], "z": [0.005]}, attrs={"rotation_rate": 1.0, "mean_diameter": 2e-3})
    net = cg.contact_network([snap], ds, shear_rate_threshold=0.5)
    assert net.mean_normal_force == pytest.approx(fn.mean(), rel=1e-12)
    assert net.mean_force_eq_5_7 == pytest.approx(fn.sum() / Nc, rel=1e-12)


def test_contact_network(ci_run):
    ds = cg.coarse_grain(ci_run, kernel="gauss", width="1d", quiet=True)
    snaps = cg.snapshots_of(ci_run)[-5:]
    net = cg.contact_network(snaps, ds, shear_rate_threshold=0.5)
    assert net.counts["all"] > 50 and net.mean_normal_force > 0
    c, d = net.pdf_normal
    assert np.sum(d * np.diff(np.linspace(0, 6, 41))) == pytest.approx(1.0, abs=0.05)  # a density (tail beyond 6 cut)
    assert 0.5 < net.strong_share_deviatoric <= 1.5
    assert "ContactNetwork(" in repr(net)
    # Shaebani's eq. 5.7 is an approximate relation (within 10-20% in the thesis's fig. 5.8 and on
    # the demo preset); on the coarse ci cell it must still give the mean force's order of magnitude
    assert 0.5 < net.mean_normal_force / net.mean_force_eq_5_7 < 2.0
    p, measured, predicted = net.force_against_pressure
    assert np.all(np.diff(p) > 0) and len(p) == len(measured) == len(predicted) >= 1


def test_bad_input():
    with pytest.raises(ValueError, match="width"):
        cg.options(bulk.preset("ci"), width=-1.0)
    with pytest.raises(ValueError, match="kernel"):
        cg.options(bulk.preset("ci"), kernel="box")
    with pytest.raises(ValueError, match="axis r"):
        cg.options(None, r=(0, 1), z=(0, 1, 3), width=1e-3)
    with pytest.raises(ValueError, match="area"):  # z without a set-up has no x-y area
        cg.options(None, coordinates="z", z=(0, 0.02, 10), width=1e-3)
    # in the ring, z coordinates take the wedge's floor as their area (cg --coordinates z ran nowhere before)
    ci = bulk.preset("ci")
    g = ci.geometry
    assert cg.options(ci, coordinates="z").area == pytest.approx(0.5 * g.wedge_angle * (g.outer_radius ** 2 - g.inner_radius ** 2))
    with pytest.raises(FileNotFoundError):
        cg.coarse_grain("/nonexistent/run", cg.options(bulk.preset("ci")), quiet=True)
    with pytest.raises(ValueError, match="mean diameter"):
        cg.options(None, r=(0, 1, 3), z=(0, 1, 3), width="2d")


def test_cli(ci_run, tmp_path, capsys):
    out = str(tmp_path / "cg")
    assert main(["cg", ci_run, "--out", out, "--quiet", "--window", "all", "--netcdf"]) == 0
    for f in ("fields.csv", "fields.vtk", "band.csv", "fields.png", "fields.nc"):
        assert os.path.getsize(os.path.join(out, f)) > 0
    import xarray as xr
    with xr.open_dataset(os.path.join(out, "fields.nc")) as nc:
        assert nc["pressure"].attrs["units"] == "Pa" and nc.dims["r"] > 1
    head = open(os.path.join(out, "fields.csv")).readline().strip().split(",")
    assert head[:2] == ["r", "z"] and "stress_rphi" in head and "friction" in head
    assert main(["cg", "--help"]) == 0
    assert main(["cg", str(tmp_path / "missing")]) == 2  # a missing input: nothing was run
    assert main(["cg", ci_run, "--kernel", "box"]) == 2


def test_steady_start_finds_where_the_band_stops_moving():
    # 12 blocks, band centre and width with 0.1 mm noise, over 20 noise realisations
    t = np.linspace(0.5, 12.0, 12)
    err = np.full(t.size, 0.05e-3)
    transient, constant, drifting = [], [], []
    for seed in range(20):
        rng = np.random.default_rng(seed)
        noise = lambda: 0.1e-3 * rng.standard_normal(t.size)  # noqa: E731
        width = 7e-3 + noise()
        # relaxing towards 80 mm on 1.5 s: the transient falls below the noise at t = 5.1 s
        b = cg.steady_start(t, 80e-3 + 3e-3 * np.exp(-t / 1.5) + noise(), err, width, err)
        transient.append(t[b] if b is not None else np.inf)
        constant.append(cg.steady_start(t, 80e-3 + noise(), err, width, err))
        # drifting all the time, 0.2 mm/s
        b = cg.steady_start(t, 80e-3 - 0.2e-3 * t + noise(), err, width, err)
        drifting.append(len(t) if b is None else b)
    assert 3.5 <= np.median(transient) <= 7.0 and min(transient) > 2.5
    assert sum(b == 0 for b in constant) >= 14  # fluctuations about a fixed place are steady from the start
    assert min(drifting) >= len(t) - 3  # a drift is seen in every window longer than three blocks
    # an unresolved band (errors above half the width) is never steady
    assert cg.steady_start(t, 80e-3 + 0 * t, np.full(t.size, 5e-3), 7e-3 + 0 * t, err) is None
    # an unresolved block is unknown, not drift: a steady bottom with an upper height unresolved in
    # some blocks (a failed fit: centre -1.5 m, huge errors) is steady from the start; the same
    # upper height drifting in its resolved blocks is not
    rng = np.random.default_rng(1)
    two = lambda y: np.vstack([80e-3 + 0.1e-3 * rng.standard_normal(t.size), y])  # noqa: E731
    e2, w2 = np.vstack([err, err]), np.full((2, t.size), 7e-3)
    upper = 60e-3 + 0.1e-3 * rng.standard_normal(t.size)
    upper_err = err.copy()
    upper[[2, 5, 9]], upper_err[[2, 5, 9]] = -1.5, 2.6
    assert cg.steady_start(t, two(upper), np.vstack([err, upper_err]), w2, e2) == 0
    drift = 60e-3 - 0.3e-3 * t + 0.1e-3 * rng.standard_normal(t.size)
    drift[[2, 5, 9]] = -1.5
    assert cg.steady_start(t, two(drift), np.vstack([err, upper_err]), w2, e2) is None
    # the window never starts on an unresolved block of a judged height
    upper[0], upper_err[0] = -1.5, 2.6
    assert cg.steady_start(t, two(upper), np.vstack([err, upper_err]), w2, e2) == 1


def test_plots_take_an_ax_and_keep_the_callers_backend(ci_run):
    # library plots never switch the backend (that breaks inline plots in Jupyter)
    import subprocess
    import sys

    code = f"""
import matplotlib
matplotlib.use("svg")
import matplotlib.pyplot as plt
import numpy as np
from mesocontact import bulk, cg, figures
fig, axs = plt.subplots(1, 4)
ds = cg.coarse_grain({ci_run!r}, width="0.5d", quiet=True)
assert cg.plot_field(ds, "pressure", ax=axs[0]) is axs[0]
r, om = bulk.angular_velocity_profile(cg.snapshots_of({ci_run!r})[-3:], np.linspace(0.05, 0.11, 13))
assert bulk.plot_profile(r, om, 0.085, ax=axs[1]) is axs[1]
assert bulk.plot_snapshot(bulk.read_snapshot(cg.snapshots_of({ci_run!r})[-1]), axes=axs[2:]) == tuple(axs[2:])
assert matplotlib.get_backend() == "svg", matplotlib.get_backend()
print("ok")
"""
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr


@pytest.mark.parametrize("interpolation", ["linear", "sqrt"])
def test_max_attraction_is_the_tensile_limit_a_collision_reaches(interpolation):
    # f_a = kc d_min, d_min = (k2 - k1)/(k2 + kc) d_max (eq. 3.9, 5.10), k2 from eq. 3.10 or 3.44
    # (kp beyond d_max^p): the hand formula and the deepest pull of an integrated collision
    import mesocontact as mc

    k1, kp, kc = 1e5, 5e5, 1e5
    law = mc.Luding(k1=k1, kp=kp, kc=kc, phi_f=0.05, interpolation=interpolation)
    pair = mc.Pair(1e-3, 2000.0)
    dp = law.delta_max_p(pair)
    for v in (0.01, 0.3, 3.0, 20.0):  # 20 m/s is beyond v_p = 9.7 m/s (k2 = kp)
        r = mc.collide(law, pair, v, method="cvode", record=True)
        dmax = r.delta_max
        x = min(dmax / dp, 1.0)
        k2 = k1 + (kp - k1) * (x if interpolation == "linear" else math.sqrt(x))
        want = kc * (k2 - k1) / (k2 + kc) * min(dmax, dp)
        assert law.max_attraction(pair, dmax) == pytest.approx(want, rel=1e-12)
        assert -r.trajectory.force.min() == pytest.approx(want, rel=1e-6)
    d = np.array([[0.0, 1e-6], [2e-6, -1.0]])[:, ::-1]  # any layout; negative overlaps give NaN
    out = law.max_attraction(pair, d)
    assert out.shape == (2, 2) and out[0, 1] == 0.0 and np.isnan(out[1, 0])
    assert out[0, 0] == law.max_attraction(pair, 1e-6)
    with pytest.raises(ValueError, match="Luding"):
        mc.LinearSpringDashpot(k=100.0, gamma=0.0).max_attraction(pair, 1e-6)


def _uniform_band(pressure_of_z):
    """An (r, z) Dataset of a uniform band: gamma_dot 1/s, strain-rate eigenvectors the basis,
    C = 6, nu = 0.6, p(z) given."""
    import xarray as xr

    r, z = np.linspace(0.011, 0.019, 5), np.linspace(0.001, 0.009, 5)
    shape = (5, 5)
    eye = np.broadcast_to(np.eye(3), shape + (3, 3))
    return xr.Dataset(
        {"shear_rate": (("r", "z"), np.ones(shape)), "strain_rate_eigenvectors": (("r", "z", "i", "k"), eye.copy()),
         "pressure": (("r", "z"), np.broadcast_to(pressure_of_z(z), shape).copy()),
         "coordination": (("r", "z"), np.full(shape, 6.0)), "volume_fraction": (("r", "z"), np.full(shape, 0.6))},
        coords={"r": r, "z": z}, attrs={"rotation_rate": 1.0, "mean_diameter": 2e-3, "particle_density": 2000.0})


def test_local_bond_numbers_of_a_known_network():
    # 400 contacts along e_r at known forces: low-pressure half (z < 5 mm) and high-pressure half,
    # each with one attractive contact; Bo_l^s = largest pull / <f> per pressure bin, exactly.
    import mesocontact as mc
    from mesocontact.io import CONTACT_DTYPE, PARTICLE_DTYPE

    ds = _uniform_band(lambda z: np.where(z < 0.005, 100.0, 300.0))
    rng = np.random.default_rng(5)
    n = 400
    parts = np.zeros(2 * n, PARTICLE_DTYPE)
    cont = np.zeros(n, CONTACT_DTYPE)
    zc = np.where(np.arange(n) < n // 2, 0.002, 0.008)
    fn = rng.uniform(0.5, 1.5, n) * np.where(zc < 0.005, 1.0, 3.0)
    fn[0], fn[n - 1] = -0.2, -0.9  # one pull in each half
    parts["radius"] = 1e-3
    parts["density"] = 2000.0
    parts["position"][:n] = np.column_stack([np.full(n, 0.014), np.zeros(n), zc])
    parts["position"][n:] = parts["position"][:n] + [2e-3, 0, 0]
    cont["first"], cont["second"] = np.arange(n), np.arange(n, 2 * n)
    cont["branch"] = [2e-3, 0, 0]
    cont["force"] = np.column_stack([-fn, np.zeros(n), np.zeros(n)])  # on first, away from second when fn > 0
    snap = {"time": 0.0, "particles": parts, "contacts": cont}
    law = mc.Luding(k1=500.0, kp=2500.0, kc=100.0, phi_f=0.05)
    net = cg.contact_network([snap], ds, shear_rate_threshold=0.5, law=law)
    bo = net.local_bond_number
    assert "LocalBondNumber(" in repr(bo)
    lo, hi = bo.pressure < 200, bo.pressure > 200
    assert lo.any() and hi.any()
    # every bin of one half holds contacts of that half only (equal-count bins of sorted p)
    for half, pull in ((lo, 0.2), (hi, 0.9)):
        sel = (zc < 0.005) if half is lo else (zc > 0.005)
        assert np.max(bo.max_attraction[half]) == pytest.approx(pull, rel=1e-12)
        assert np.allclose(bo.mean_force[half].mean(), fn[sel].mean(), rtol=0.2)
    np.testing.assert_allclose(bo.simulation, bo.max_attraction / bo.mean_force, rtol=1e-12)
    # analytical: d_max = <f>_5.7 / k1 with <f>_5.7 = 4 pi a^2 p / (C nu), then the law's f_a; C = 1:
    # every particle of this network has one contact (the Dataset's coordination field is not used)
    f57 = 4 * math.pi * 1e-6 * bo.pressure / (1 * 0.6)
    np.testing.assert_allclose(bo.max_attraction_law, law.max_attraction(mc.Pair(1e-3, 2000.0), f57 / 500.0), rtol=1e-12)
    np.testing.assert_allclose(bo.analytical, bo.max_attraction_law / bo.mean_force, rtol=1e-12)
    assert np.all(bo.analytical > 0)
    # without a law only the simulation's
    assert cg.contact_network([snap], ds, shear_rate_threshold=0.5).local_bond_number.analytical is None
    # the signs in the same bins (figs. 5.9, 5.10): every contact pushes or pulls; the one pull of each half
    # is that half's mean attractive force, its bins' repulsive mean the half's
    p, pos, neg, fpos, fneg = net.sign_against_pressure
    np.testing.assert_array_equal(p, bo.pressure)
    np.testing.assert_allclose(fpos + fneg, 1.0, rtol=1e-12)
    for half, pull, sel in ((lo, 0.2, zc < 0.005), (hi, 0.9, zc > 0.005)):
        assert np.nanmin(neg[half]) == pytest.approx(-pull, rel=1e-12) and np.sum(np.isfinite(neg[half])) == 1
        assert np.mean(pos[half]) == pytest.approx(fn[sel & (fn > 0)].mean(), rel=0.02)
        assert np.sum(fneg[half] * (n // 2) / half.sum()) == pytest.approx(1.0, rel=1e-12)  # one pull per half
    assert set(net.tangential_by_direction) == {"compressive", "tensile", "neutral"}


def test_mesh_and_direct_methods_agree_on_a_run(ci_run):
    o = dict(kernel="gauss", width="1d", quiet=True)
    a = cg.coarse_grain(ci_run, method="mesh", **o)
    b = cg.coarse_grain(ci_run, method="direct", **o)
    assert a.attrs["method"] == "mesh" and b.attrs["method"] == "direct"
    for k in ("density", "stress", "fabric", "strain_rate", "omega"):
        x, y = a[k].values, b[k].values
        assert np.array_equal(np.isnan(x), np.isnan(y))
        scale = np.nanmax(np.abs(y))
        assert np.nanmax(np.abs(x - y)) < 1e-3 * scale, k
    with pytest.raises(ValueError, match="mesh"):
        cg.options(bulk.preset("ci"), kernel="lucy", method="mesh")


def test_a_band_fit_round_trips_through_its_csv(tmp_path):
    rng = np.random.default_rng(3)
    n = 7
    band = cg.BandFit(z=np.linspace(1e-3, 2e-2, n), centre=0.08 + 1e-3 * rng.normal(size=n),
                      width=0.005 + 1e-4 * rng.random(n), a1=np.full(n, 0.5), a2=np.full(n, 0.49),
                      centre_err=np.full(n, 2e-5), width_err=np.full(n, 3e-5), a1_err=np.full(n, 1e-3),
                      a2_err=np.full(n, 1e-3), ok=np.arange(n) % 3 != 0)
    band.centre[2] = np.nan  # a height without a fit stays NaN
    path = tmp_path / "band.csv"
    band.to_csv(path)
    assert open(path).readline().strip() == ",".join(cg.BandFit.CSV_COLUMNS)
    back = cg.BandFit.read_csv(path, surface=0.02)
    for k in ("z", "centre", "width", "centre_err", "width_err", "a1", "a2"):
        np.testing.assert_allclose(getattr(back, k), getattr(band, k), rtol=5e-4, equal_nan=True, err_msg=k)
    assert np.array_equal(back.ok, band.ok) and back.surface == 0.02
    (tmp_path / "other.csv").write_text("z,R_c\n0.1,0.08\n")
    with pytest.raises(ValueError, match="not a band fit.*centre"):
        cg.BandFit.read_csv(tmp_path / "other.csv")


def test_the_band_threshold_is_eq_6_4_scaled_with_the_rate():
    omega = 2 * math.pi * 0.01  # the thesis's rate: 0.08 1/s
    assert cg.band_threshold(omega) == pytest.approx(0.08, rel=1e-15)
    np.testing.assert_allclose(cg.band_threshold(np.array([-5 * omega, 0.0, 50 * omega])), [0.4, 0.0, 4.0], rtol=1e-14)


def test_between_mobile_leaves_out_walls_and_glued_particles():
    p = np.zeros(4, PARTICLE_DTYPE)
    p["kind"] = [0, 1, 2, 0]  # the last particle is mobile: a wall's second = -1 must not index it
    c = np.zeros(5, CONTACT_DTYPE)
    c["first"], c["second"] = [0, 0, 0, 3, 3], [3, 1, -1, 2, -3]
    assert between_mobile(p, c).tolist() == [True, False, False, False, False]


def test_the_field_tables_drive_the_sums_the_fields_and_the_dataset(ci_run):
    # every row of the C++ tables is a Sums view of its components, a key of derive() and a
    # Dataset variable with the row's unit and meaning; nothing else is
    opts = cg.options(os.path.join(ci_run, "setup.json"), width="1d")
    t, s = cg.sums(cg.snapshots_of(ci_run)[-1], opts)
    n = s.points
    for row in core.sum_fields():
        assert np.asarray(getattr(s, row["name"])).size == row["components"] * n, row["name"]
    derived = core.derived_fields()
    f = core.derive(s, opts.core())
    assert set(f) == {row["name"] for row in derived}
    ds = cg.coarse_grain(ci_run, opts, window=(t, t), quiet=True)
    for row in derived:
        assert f[row["name"]].size == row["components"] * n, row["name"]
        assert ds[row["name"]].attrs["units"] == row["unit"] and ds[row["name"]].attrs["long_name"] == row["meaning"]
    assert set(ds.data_vars) == {row["name"] for row in derived} | {"samples"}
