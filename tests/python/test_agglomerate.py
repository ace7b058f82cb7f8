"""The agglomerate test from Python (mesocontact.agglomerate): configs, a tiny run folder read back,
resumed and refused, the figures, and the command line. The physics of the loops is checked in
C++ (tests/unit/test_agglomerate.cpp: one primary against the contact law, the virial balance,
bit-identical resumption); here: that Python reads what C++ wrote, and refuses what it should."""
import os
import subprocess
import sys
import time

import numpy as np
import pytest

import mesocontact.agglomerate as ag

TINY = {"preset": "small", "per_side": 3, "tension": [0.05], "compression": [0.05], "cycles": 2,
        "samples_per_leg": 10}


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("agg") / "run"
    s = ag.resolve(TINY)
    t0 = time.perf_counter()
    result = ag.run(s, out)
    return s, out, result, time.perf_counter() - t0


def test_config_keys_come_from_the_field_table_and_bad_values_name_the_key():
    names = {f["name"] for f in ag.fields()}
    assert {"per_side", "sinter_stress", "tension", "loading_wall_adhesion"} <= names
    s = ag.resolve({"preset": "thesis", "tension": [0.1], "law": {"rolling": {"mu_r": 0.1}}})
    assert list(s.tension) == [0.1] and s.law.rolling.parameters["mu_r"] == 0.1
    assert s.name == "thesis+" and "Changed from 'thesis'" in s.why
    with pytest.raises(ValueError, match="tensionn.*did you mean tension"):
        ag.resolve({"tensionn": [0.1]})
    with pytest.raises(ValueError, match=r"tension\[1\]"):
        ag.resolve({"tension": [0.1, -0.2]})
    with pytest.raises(ValueError, match="must be a list"):
        ag.resolve({"tension": 0.1})
    with pytest.raises(ValueError, match="mu_r"):
        ag.resolve({"law": {"rolling": {"mu_r": -1.0}}})
    with pytest.raises(ValueError, match="preset must be one of"):
        ag.resolve({"preset": "nope"})
    with pytest.raises(ValueError, match="gas_fraction"):
        ag.resolve({"gas_fraction": 0.6})


def test_a_tiny_agglomerate_runs_and_reads_back(tiny_run):
    s, out, r, _ = tiny_run
    assert set(r.stages) == {"sintered", "released"} and all(st.converged for st in r.stages.values())
    rel = r.stages["released"]
    assert rel.stress == pytest.approx(s.sinter_stress * s.release_ratio, rel=s.stress_tolerance)
    assert r.stages["sintered"].stress == pytest.approx(s.sinter_stress, rel=s.stress_tolerance)
    assert (rel.length > r.stages["sintered"].length).all()  # released: the box grows back on every axis
    assert [lp.name for lp in r.loops] == list(s.tests) and not r.pending
    for lp in r.loops:
        assert len(lp.D) == 2 * 2 * s.samples_per_leg and set(lp.cycle) == {1, 2} and set(lp.leg) == {1, 2}
        assert np.all(np.diff(lp.time) > 0)
        # the cosine path: from 0 to D0 and back, each leg's rows averaged over their intervals
        assert np.sign(lp.D[s.samples_per_leg - 1]) == np.sign(lp.amplitude)
        assert abs(lp.D).max() == pytest.approx(abs(lp.amplitude), rel=0.05)
        assert lp.scales["d0"] == pytest.approx(2 * s.mean_radius) and lp.scales["kp"] == pytest.approx(5e6)
        assert np.isfinite(lp.F).all() and np.isfinite(lp.sigma_xx).all()
        # sigma_xx and F differ by the cross-section alone
        np.testing.assert_allclose(lp.sigma_xx * lp.scales["A0"] / lp.scales["d0"] ** 2, lp.F, rtol=1e-5, atol=1e-12)
    comp = r.loop("compression_0.05_rate0.0003")
    assert comp.F.max() > 0  # pushed, the sample pushes back
    with pytest.raises(ValueError, match="no loop"):
        r.loop("tension_9_rate1")


def test_the_folder_resumes_its_own_set_up_and_refuses_another(tiny_run):
    s, out, r, first = tiny_run
    t0 = time.perf_counter()
    again = ag.run(s, out)  # nothing left to do: read back
    assert time.perf_counter() - t0 < max(1.0, 0.5 * first)
    np.testing.assert_array_equal(again.loops[0].F, r.loops[0].F)
    other = ag.resolve(dict(TINY, sinter_stress=0.01))
    with pytest.raises(ValueError, match="another set-up"):
        ag.run(other, out)
    with pytest.raises(ValueError, match="no test"):
        ag.run(s, out, only=["tension_7_rate1"])
    with pytest.raises(ValueError, match="stages.csv"):
        ag.read(out.parent)


def test_the_loops_are_drawn_on_an_axes_and_into_files(tiny_run, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    _, _, r, _ = tiny_run
    fig, ax = plt.subplots()
    assert r.plot_loops("tension", ax=ax) is ax and len(ax.lines) >= 1
    assert r.loops[0].plot(ax=ax) is ax
    with pytest.raises(ValueError, match="kind"):
        r.plot_loops("shear")
    with pytest.raises(ValueError, match="no monotonic loop"):
        r.plot_loops("monotonic")
    plt.close(fig)
    paths = ag.write_figures(r, str(tmp_path))
    assert sorted(os.path.basename(p) for p in paths) == ["loops_compression.png", "loops_tension.png"]
    assert all(os.path.getsize(p) > 1000 for p in paths)


def test_the_command_line_runs_a_config_and_lists_its_tests(tmp_path):
    cfg = tmp_path / "tiny.toml"
    cfg.write_text('preset = "small"\nper_side = 3\ntension = [0.05]\ncompression = []\ncycles = 1\n'
                   'samples_per_leg = 8\n')
    env = dict(os.environ)
    listed = subprocess.run([sys.executable, "-m", "mesocontact", "agglomerate", "--config", str(cfg), "--tests"],
                            capture_output=True, text=True, env=env)
    assert listed.returncode == 0 and listed.stdout.split() == ["tension_0.05_rate0.0003"]
    out = tmp_path / "run"
    done = subprocess.run([sys.executable, "-m", "mesocontact", "agglomerate", "--config", str(cfg), "--out", str(out),
                           "--no-vtk", "--quiet"], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    assert (out / "loops_tension.png").exists() and (out / "loops" / "tension_0.05_rate0.0003.csv").exists()
    assert "released: nu = " in done.stdout
    bad = subprocess.run([sys.executable, "-m", "mesocontact", "agglomerate", "--set", "cycles=0"],
                         capture_output=True, text=True, env=env)
    assert bad.returncode == 2 and "cycles" in bad.stderr


def _loop(kind, amplitude, cycle, leg, D, F):
    n = len(D)
    return ag.Loop(name="t", kind=kind, amplitude=amplitude, rate=1e-3, cycles=int(max(cycle)), cycle=np.asarray(cycle),
                   leg=np.asarray(leg), time=np.arange(1.0, n + 1), D=np.asarray(D, float), F=np.asarray(F, float),
                   sigma_xx=np.zeros(n), wall_contacts=np.arange(n), coordination=np.zeros(n))


def test_measures_read_a_known_loop():
    # two tension cycles: out along F = -D (to D0 = -0.1), back along F = 2 (D + 0.1) - 0.1
    out = np.linspace(0, -0.1, 11)[1:]
    back = np.linspace(-0.1, 0, 11)[1:]
    D = np.concatenate([out, back, out, back])
    F = np.concatenate([-out, 2 * (back + 0.1) - 0.1, -out, 2 * (back + 0.1) - 0.1])
    F[25] = -0.3  # the most tensile point, in cycle 2's first leg
    cycle = [1] * 20 + [2] * 20
    leg = ([1] * 10 + [2] * 10) * 2
    m = ag.measures(_loop("tension", -0.1, cycle, leg, D, F))
    assert [c.slope for c in m.cycles] == pytest.approx([2.0, 2.0])
    assert m.cycles[0].at_return == pytest.approx(0.1) and m.cycles[1].contacts_at_return == 39
    assert m.cycles[1].peak == -0.3 and m.strength == -0.3 and m.at_strength == pytest.approx(D[25])
    assert np.isnan(m.detached_at)
    # monotonic: the force falls to zero at D = -5 and stays there
    D = np.linspace(0, -9, 91)[1:]
    F = np.where(D > -5, -0.01 * np.sin(np.pi * D / 5) ** 2 - 1e-4, 0.0)
    m = ag.measures(_loop("monotonic", -9, [1] * 90, [1] * 90, D, F))
    assert m.detached_at == pytest.approx(-5.0) and m.strength == pytest.approx(F.min())


def test_measures_of_a_run_are_written(tiny_run, tmp_path):
    _, _, r, _ = tiny_run
    path = ag.write_measures(r, str(tmp_path / "measures.csv"))
    rows = open(path).read().splitlines()
    assert rows[0].startswith("test,kind,amplitude") and len(rows) == 1 + 2 * len(r.loops)


def test_a_vtk_snapshot_reads_back_and_is_drawn(tiny_run):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from mesocontact.bulk import read_vtu

    s, out, r, _ = tiny_run
    v = read_vtu(out / "vtk" / "released.vtu")
    assert v["position"].shape == (27, 3) and v["radius"].shape == (27,)
    assert abs(v["radius"].mean() / s.mean_radius - 1) < 2 * s.radius_spread
    # every centre inside the released box (its lengths in d0, centred near the origin)
    half = 0.5 * r.stages["released"].length * 2 * s.mean_radius
    assert (np.abs(v["position"] - v["position"].mean(axis=0)) < half).all()
    fig, ax = plt.subplots()
    assert ag.plot_sample(str(out / "vtk" / "released.vtu"), ax=ax) is ax and len(ax.collections) == 1
    plt.close(fig)
    with pytest.raises(ValueError, match="not a VTK"):
        read_vtu(out / "stages.csv")
