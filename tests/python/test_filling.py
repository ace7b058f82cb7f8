"""The ring-shear filling at the thesis's softness (bulk/README.md, "Filling"): the bounded
insertion speed (settle_overlap) settles soft and heavy packings that free fall from the filling
lattice blows up, and its speed is what its definition says it is."""
import os

import numpy as np
import pytest

import mesocontact as mc
from mesocontact import bulk, config

# The softest point on the ci geometry that the linear spring holds up: kappa = <m> g/(kn <d>) =
# 0.034 (kn = 51 N/m, g = 50 m/s^2), p* at the floor = kappa H/<d> = 0.14, above the thesis's
# largest (Table 6.1: kappa 2.5e-3; sec. 6.3.3: p* up to 0.1). dt is t_c/50 of the mean pair.
SOFT = ["gravity=50", "law.k=51", f"law.kt={2 / 7 * 51}", f"time_step={2e-5 * np.sqrt(500 / 51)}",
        "settle_time=1.0", "run_time=0", "vtk=false"]


def soft(overlap):
    return config.resolve({"preset": "ci"}, sets=SOFT + [f"settle_overlap={overlap}"]).setup


def kappa(setup):
    a = setup.mean_radius
    mean_mass = setup.density * 4 / 3 * np.pi * (np.sqrt(2) ** 4 - np.sqrt(2) ** -4) / (4 * (np.sqrt(2) - 1 / np.sqrt(2))) * a ** 3
    return mean_mass * setup.gravity / (setup.law.normal.k * 2 * a)


def test_free_fall_blows_up_a_soft_packing_and_the_error_names_the_bounded_speed(tmp_path):
    s = soft(0.0)
    assert kappa(s) == pytest.approx(0.034, rel=0.01)
    with pytest.raises(RuntimeError, match=r"blew up.*while settling with free fall.*set settle_overlap \(e\.g\. 0\.3"):
        bulk.run(s, str(tmp_path / "free"), threads=1, vtk=False, quiet=True)


def test_a_soft_packing_settles_with_the_bounded_insertion_speed(tmp_path):
    out = str(tmp_path / "soft")
    s = soft(0.3)
    bulk.run(s, out, threads=1, vtk=False, quiet=True)
    d = np.genfromtxt(os.path.join(out, "timeseries.csv"), delimiter=",", names=True)
    sim = bulk.Simulation.load(os.path.join(out, "checkpoint.bin"))
    mobile = sim.kinds == 0
    masses = 4 / 3 * np.pi * sim.radii[mobile] ** 3 * s.density
    weight = float(masses.sum()) * s.gravity
    # at rest (kinetic energy per particle below 1e-6 <m> g <d>; an independent truth: the walls and glued
    # particles carry the packing's weight) ...
    assert d["kinetic_energy"][-1] / mobile.sum() < 1e-6 * masses.mean() * s.gravity * 2 * s.mean_radius
    assert -(d["force_z_standing"][-1] + d["force_z_rotating"][-1]) == pytest.approx(weight, rel=1e-3)
    # ... compressed as kappa says: its centre of mass sank, and every overlap is below a radius
    c = sim.contacts()
    radius = dict(zip(sim.ids.tolist(), sim.radii.tolist()))
    smaller = np.array([min(radius[i], radius[j]) if j >= 0 else radius[i] for i, j in zip(c["first"], c["second"])])
    assert 0.1 < np.max(c["overlap"] / smaller) < 1.0
    assert 4 < d["coordination"][-1] < 9
    log = open(os.path.join(out, "run.log")).read()
    assert f"settling with the speed limit {bulk.settle_speed_limit(s):.3g} m/s" in log and "not at rest" not in log


@pytest.mark.parametrize("law", [bulk.ContactLaw("spring_dashpot", k=51.0, gamma_n=0.0, kt=0.0, mu=0.0),
                                 bulk.ContactLaw("luding", k=51.0, kp=255.0, kc=0.0, phi_f=0.5, gamma_n=0.0, kt=0.0, mu=0.0),
                                 bulk.ContactLaw(mc.Hertz(E_star=2e6), kt=0.0, mu=0.0)])
def test_the_speed_limit_compresses_the_largest_particle_by_settle_overlap(law):
    # the definition, measured: the largest particle hitting the floor head-on at the limit, undamped,
    # is compressed by settle_overlap of its radius at the turning point (Luding: phi_f so large that
    # the loading stays on k1, as settle_speed_limit assumes)
    s = bulk.preset("ci")
    s.law, s.settle_overlap = law, 0.4
    v = bulk.settle_speed_limit(s)
    a = np.sqrt(2) * s.mean_radius
    m = 4 / 3 * np.pi * a ** 3 * s.density
    k_scale = 2 * 2e6 * np.sqrt(a * 0.4 * a) if law.normal.registry_name == "hertz" else 51.0  # dF/d(delta) at the turn
    dt = np.pi * np.sqrt(m / k_scale) / 2000
    sim = bulk.Simulation(law, bulk.Geometry("box", length_x=0.05, length_y=0.05), dt, np.array([[0.025, 0.025, a * 1.0001]]),
                          np.array([a]), density=s.density, velocities=np.array([[0.0, 0.0, -v]]), gravity=(0, 0, 0),
                          max_impact_speed=v)
    deepest = 0.0
    for _ in range(4000):
        sim.step(1)
        deepest = max(deepest, a - sim.positions[0, 2])
        if sim.velocities[0, 2] > 0:
            break
    assert deepest / a == pytest.approx(0.4, rel=2e-3)


def test_the_drift_never_exceeds_the_speed_limit():
    # a sphere in free fall: once g t passes the limit it drifts at the limit exactly, each step
    law = bulk.ContactLaw("spring_dashpot", k=100.0, kt=0.0, mu=0.0)
    sim = bulk.Simulation(law, bulk.Geometry("open"), 1e-5, np.array([[0.0, 0.0, 0.0]]), np.array([1e-3]), gravity=(0, 0, -10.0))
    sim.speed_limit = 0.05
    assert sim.speed_limit == 0.05
    z = [sim.positions[0, 2]]
    for _ in range(1000):
        sim.step(1)
        z.append(sim.positions[0, 2])
    drift = -np.diff(z) / 1e-5
    assert np.all(drift <= 0.05 * (1 + 1e-9))
    assert drift[:400] == pytest.approx(10.0 * 1e-5 * (np.arange(400) + 0.5), rel=1e-9)  # free fall: v = g t at mid-step
    assert drift[600:] == pytest.approx(0.05, rel=1e-9)  # g t = 0.05 m/s after 500 steps
    sim.speed_limit = 0.0  # no limit: free fall again
    sim.step(200)
    assert -sim.velocities[0, 2] == pytest.approx(0.05 + 10.0 * 200 * 1e-5, rel=1e-3)
    with pytest.raises(ValueError, match=r"speed limit \[m/s\] must be finite and >= 0"):
        sim.speed_limit = -1.0


def test_a_settle_time_shorter_than_the_fall_is_refused():
    with pytest.raises(ValueError, match=r"settle_time \[s\] must be at least the filling's fall time, 1.81 s .* at most "
                                         r"0.0656 m/s, the settle_overlap limit\), got 1"):
        soft(0.05)
    with pytest.raises(ValueError, match=r"settle_overlap must be finite and in \[0, 1\)"):
        config.resolve({"preset": "ci"}, sets=["settle_overlap=1.5"])


def test_every_preset_falls_freely_as_before():
    # the presets keep their filling (free fall: settle_overlap = 0), so their runs are the same bits
    for name in bulk.preset_names():
        assert bulk.preset(name).settle_overlap == 0.0
        assert bulk.settle_speed_limit(bulk.preset(name)) == 0.0
