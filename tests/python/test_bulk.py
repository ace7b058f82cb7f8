"""mesocontact.bulk from Python: arrays, contacts, snapshots, errors, the CLI and resume."""
import os
import pickle

import numpy as np
import pytest

import mesocontact as mc
from mesocontact import bulk
from mesocontact.cli import main


def two_spheres(v=0.1, law=None):
    law = law or bulk.ContactLaw("spring_dashpot", k=100.0, gamma_n=0.0, kt=0.0, mu=0.0)
    a = 1.1e-3
    x = np.array([[-a - 1e-6, 0, 0], [a + 1e-6, 0, 0]])
    vel = np.array([[v / 2, 0, 0], [-v / 2, 0, 0]])
    m_r = 4 / 3 * np.pi * a ** 3 * 2000 / 2
    dt = np.pi * np.sqrt(m_r / 100.0) / 50
    return bulk.Simulation(law, bulk.Geometry("open"), dt, x, np.full(2, a), velocities=vel, gravity=(0, 0, 0))


def test_arrays_and_an_elastic_collision():
    s = two_spheres()
    assert s.positions.shape == (2, 3) and s.velocities.dtype == np.float64
    assert s.radii.shape == (2,) and s.kinds.tolist() == [0, 0] and sorted(s.ids.tolist()) == [0, 1]
    e0 = s.energies()["kinetic"]
    s.step(60)
    c = s.contacts()
    assert set(c) == {"first", "second", "force", "branch", "overlap", "normal_force"}
    s.step(400)
    v = s.velocities[np.argsort(s.ids)]
    assert v[1, 0] - v[0, 0] == pytest.approx(0.1, rel=1e-3)  # undamped: e = 1 up to the Verlet error
    assert s.energies()["kinetic"] == pytest.approx(e0, rel=2e-3)
    np.testing.assert_allclose(s.momentum(), 0.0, atol=1e-18)


def test_snapshot_round_trip(tmp_path):
    s = two_spheres()
    s.step(25)  # in contact (about 50 steps long)
    path = str(tmp_path / "s.bin")
    s.write_snapshot(path)
    snap = bulk.read_snapshot(path)
    assert snap["time"] == pytest.approx(s.time)
    np.testing.assert_array_equal(snap["particles"]["position"], s.positions)
    np.testing.assert_array_equal(snap["particles"]["id"], s.ids)
    np.testing.assert_array_equal(snap["particles"]["radius"], s.radii)
    assert len(snap["contacts"]) == 1
    c = snap["contacts"][0]
    assert c["overlap"] > 0 and c["normal_force"] == pytest.approx(100.0 * c["overlap"], rel=1e-12)
    s.write_vtu(str(tmp_path / "s.vtu"))
    assert "UnstructuredGrid" in (tmp_path / "s.vtu").read_text()[:200]
    with pytest.raises(ValueError, match="not a mesocontact snapshot"):
        (tmp_path / "bad.bin").write_bytes(b"nonsense" * 10)
        bulk.read_snapshot(str(tmp_path / "bad.bin"))


def test_errors_are_value_errors():
    law = bulk.ContactLaw()
    with pytest.raises(ValueError, match="exceeds t_c/10"):
        bulk.Simulation(law, bulk.Geometry("open"), 1e-3, np.zeros((1, 3)), np.array([1e-3]))
    with pytest.raises(ValueError, match="shape"):
        bulk.Simulation(law, bulk.Geometry("open"), 1e-6, np.zeros((2, 2)), np.array([1e-3, 1e-3]))
    with pytest.raises(ValueError, match="radius"):
        bulk.Simulation(law, bulk.Geometry("open"), 1e-6, np.zeros((1, 3)), np.array([-1e-3]))
    with pytest.raises(ValueError, match="normal must be a law"):
        bulk.ContactLaw("jkr")
    with pytest.raises(ValueError, match="give kt"):
        bulk.ContactLaw(mc.Hertz(E_star=1e8))
    with pytest.raises(ValueError, match="max_impact_speed"):
        bulk.Simulation(bulk.ContactLaw(mc.Hertz(E_star=1e8), mu=0.0), bulk.Geometry("open"), 1e-7, np.zeros((1, 3)),
                        np.array([1e-3]))
    with pytest.raises(ValueError, match="belong to the law"):
        bulk.ContactLaw(mc.Luding(k1=100, kp=500, kc=0, phi_f=0.05), k=200.0)
    with pytest.raises(ValueError, match="geometry kind"):
        bulk.Geometry("sphere")
    with pytest.raises(ValueError, match="unknown preset"):
        bulk.preset("big")
    with pytest.raises(ValueError, match="finite"):
        two_spheres().run_until(float("inf"))
    setup = bulk.preset("ci")
    setup.run_time = float("inf")
    with pytest.raises(ValueError, match="finite"):
        bulk.run(setup, "/tmp/never-written", quiet=True)
    with pytest.raises(RuntimeError, match="cannot open"):
        bulk.Simulation.load("/nonexistent/ck.bin")
    # a ring is a periodic wedge up to pi, or the full ring: a wedge between is refused, saying so
    one = np.array([[0.06, 0.01, 0.01]])
    for theta in (3.5, 2 * np.pi + 1e-6):
        with pytest.raises(ValueError, match=r"\(0, pi\] \(a periodic wedge\) or 2 pi \(the full ring\)"):
            bulk.Simulation(law, bulk.Geometry("ring", inner_radius=0.05, outer_radius=0.11, split_radius=0.085,
                                               wedge_angle=theta), 1e-6, one, np.array([1e-3]))
    full = bulk.Simulation(law, bulk.Geometry("ring", inner_radius=0.05, outer_radius=0.11, split_radius=0.085,
                                              wedge_angle=2 * np.pi), 1e-6, one, np.array([1e-3]))
    full.step(10)  # no seam: nothing to wrap


def test_presets_state_their_reasons():
    for name in bulk.preset_names():
        p = bulk.preset(name)
        assert len(p.why) > 80, name
    t = bulk.preset("thesis")
    assert t.time_step == 1.485e-5 and t.run_time == 50.0 and t.law.k == 100.0
    assert t.law.kt == pytest.approx(200 / 7) and t.law.gamma_t == pytest.approx(0.0005) and t.law.mu == 0.01
    assert t.geometry.wedge_angle == pytest.approx(np.pi / 6)
    assert t.geometry.rotation_rate == pytest.approx(2 * np.pi * 0.01)
    assert bulk.preset("quarter").geometry.wedge_angle == pytest.approx(np.pi / 2)


def test_cli_runs_and_resumes(tmp_path):
    out = str(tmp_path / "rs")
    assert main(["ringshear", "--preset", "ci", "--out", out, "--time", "0.1", "--quiet"]) == 0
    for f in ("checkpoint.bin", "profile.csv", "profile.png"):
        assert os.path.exists(os.path.join(out, f)), f
    snaps = sorted(os.listdir(os.path.join(out, "snapshots")))
    vtu = sorted(f for f in os.listdir(os.path.join(out, "vtk")) if f.endswith(".vtu"))
    assert len(snaps) == 2 and len(vtu) == 2
    pvd = open(os.path.join(out, "vtk", "snapshots.pvd")).read()  # ParaView's collection of the series
    assert all(f'file="{f}"' in pvd for f in vtu) and 'timestep="0.35"' in pvd and 'timestep="0.4"' in pvd
    first = bulk.Simulation.load(os.path.join(out, "checkpoint.bin"))
    assert first.time == pytest.approx(0.4, abs=1e-9)  # 0.3 s settling + 0.1 s shearing
    assert main(["ringshear", "--preset", "ci", "--out", out, "--time", "0.2", "--quiet", "--no-vtk",
                 "--resume", os.path.join(out, "checkpoint.bin")]) == 0
    assert bulk.Simulation.load(os.path.join(out, "checkpoint.bin")).time == pytest.approx(0.5, abs=1e-9)
    assert len(os.listdir(os.path.join(out, "snapshots"))) == 4
    assert main(["ringshear", "--preset", "nope"]) == 2


def test_any_array_layout_gives_the_same_particles():
    # a column of a 2-d table (strided), Fortran order, integers and read-only arrays are read as
    # their values, like a contiguous float64 copy (issue: density=A[:, 1] read the wrong memory)
    rng = np.random.default_rng(2)
    n = 12
    table = np.column_stack([rng.uniform(1.0e-3, 1.2e-3, n), rng.uniform(1500, 2500, n), rng.uniform(-0.1, 0.1, n)])
    x = np.asfortranarray(np.column_stack([np.arange(n) * 3e-3, np.zeros(n), np.zeros(n)]))
    v = np.column_stack([table[:, 2], table[:, 2], np.zeros(n)])
    law = bulk.ContactLaw("spring_dashpot", k=100.0, gamma_n=0.0, kt=0.0, mu=0.0)
    geo = bulk.Geometry("open")

    def make(pos, radii, dens, vel):
        return bulk.Simulation(law, geo, 1e-5, pos, radii, density=dens, velocities=vel, gravity=(0, 0, 0))

    ref = make(np.ascontiguousarray(x), table[:, 0].copy(), table[:, 1].copy(), np.ascontiguousarray(v))
    ro = table[:, 1].copy()
    ro.setflags(write=False)
    for pos, radii, dens, vel in [(x, table[:, 0], table[:, 1], v),             # strided columns, Fortran positions
                                  (x, table[:, 0], ro, v[::1]),                 # read-only
                                  ((x * 1e3).astype(np.int64) * 1e-3, table[:, 0], np.rint(table[:, 1]).astype(int), v)]:
        s = make(pos, radii, dens, vel)
        if dens.dtype.kind == "i":  # integer densities: compare with their float values
            ref_i = make(np.ascontiguousarray(pos, dtype=float), table[:, 0].copy(), dens.astype(float), np.ascontiguousarray(v))
            assert s.energies()["kinetic"] == ref_i.energies()["kinetic"]
            continue
        assert s.energies()["kinetic"] == ref.energies()["kinetic"]
        assert s.shortest_contact_time == ref.shortest_contact_time
        np.testing.assert_array_equal(s.radii, ref.radii)


def _flip(path, offset):
    data = bytearray(open(path, "rb").read())
    data[offset] ^= 0x10
    open(path, "wb").write(bytes(data))


def test_corrupt_files_are_refused(tmp_path):
    from mesocontact import cg

    s = two_spheres()
    s.step(25)
    snap, ckpt = str(tmp_path / "s.bin"), str(tmp_path / "c.bin")
    s.write_snapshot(snap)
    s.save(ckpt)
    good_snap, good_ckpt = open(snap, "rb").read(), open(ckpt, "rb").read()
    bulk.read_snapshot(snap)
    bulk.Simulation.load(ckpt)
    # a flipped bit in the middle of the particle data or of the checkpoint's state
    _flip(snap, 60)
    with pytest.raises(ValueError, match="CRC-32"):
        bulk.read_snapshot(snap)
    with pytest.raises(RuntimeError, match="CRC-32"):
        cg.sums(snap, cg.Options(coordinates="xyz", kernel="lucy", width=1e-3, axes=((-0.01, 0.01, 2),) * 3))
    _flip(ckpt, len(good_ckpt) // 2)
    with pytest.raises(RuntimeError, match="CRC-32"):
        bulk.Simulation.load(ckpt)
    # a header that claims more particles than the file holds: refused with both numbers, nothing allocated
    data = bytearray(good_snap)
    data[28:36] = np.array([10 ** 15], "<u8").tobytes()
    open(snap, "wb").write(bytes(data))
    with pytest.raises(ValueError, match=r"claims 1000000000000000 particles .* holds %d bytes" % len(data)):
        bulk.read_snapshot(snap)
    # truncated
    open(snap, "wb").write(good_snap[:-10])
    with pytest.raises(ValueError, match="claims"):
        bulk.read_snapshot(snap)
    with pytest.raises(FileNotFoundError):
        bulk.read_snapshot(str(tmp_path / "missing.bin"))


def test_a_blown_up_run_stops_with_a_clear_message(tmp_path):
    # two spheres pressed to 1.9 radii of overlap on a very soft spring (t_c = 0.07 s, 7400 steps):
    # the check finds the overlap at once, names both particles and says what to change
    law = bulk.ContactLaw("spring_dashpot", k=1e-2, gamma_n=0.0, kt=0.0, mu=0.0)
    a = 1.1e-3
    x = np.array([[0.0, 0, 0], [0.1 * a, 0, 0]])
    s = bulk.Simulation(law, bulk.Geometry("open"), 1e-5, x, np.full(2, a), gravity=(0, 0, 0))
    with pytest.raises(RuntimeError, match=r"blew up at step 100 .* id 0 and id 1 overlap .* reduce the time step"):
        s.step(1000)
    with pytest.raises(RuntimeError, match="blew up"):
        s.write_snapshot(str(tmp_path / "never.bin"))
    assert not os.path.exists(tmp_path / "never.bin")
    # a sound run is not stopped
    two_spheres().step(2000)


def test_time_step_too_long_for_the_damping_is_refused():
    # gamma dt / m_r = 9: the explicit damping would blow the run up (speeds of 400 m/s in 100 steps)
    law = bulk.ContactLaw("spring_dashpot", k=100.0, gamma_n=10.0, kt=0.0, mu=0.0)
    x = np.array([[0.0, 0, 0], [3e-3, 0, 0]])
    with pytest.raises(ValueError, match="gamma dt / m_r"):
        bulk.Simulation(law, bulk.Geometry("open"), 1e-5, x, np.full(2, 1.1e-3), gravity=(0, 0, 0))


def test_a_bulk_run_takes_the_law_object_collide_takes():
    # one value for both: a Luding law with the square-root interpolation and reversible
    # non-contact adhesion; two unequal spheres head-on in the bulk engine against mc.collide
    law = mc.Luding(k1=100.0, kp=500.0, kc=100.0, phi_f=0.05, interpolation="sqrt", fa=5e-5, non_contact="reversible")
    cl = bulk.ContactLaw(law, kt=0.0, gamma_t=0.0, mu=0.0)
    assert isinstance(cl.normal, mc.Luding) and cl.normal.parameters == law.parameters
    assert cl.k == 100.0 and cl.normal_name == "luding"
    a1, a2, rho = 0.9e-3, 1.3e-3, 2000.0
    pair = mc.Pair(radius=(a1, a2), density=(rho, rho))
    v = 2.0 * law.v_p(pair)  # beyond the plastic limit: no sticking
    m1, m2 = 4 / 3 * np.pi * a1 ** 3 * rho, 4 / 3 * np.pi * a2 ** 3 * rho
    dt = np.pi * np.sqrt(pair.reduced_mass / 500.0) / 50
    gap = 5e-5 / 100.0 + 0.37 * v * dt  # the attractive range, then inside a step
    x = np.array([[-a1 - gap / 2, 0, 0], [a2 + gap / 2, 0, 0]])
    vel = np.array([[v * m2 / (m1 + m2), 0, 0], [-v * m1 / (m1 + m2), 0, 0]])
    sim = bulk.Simulation(cl, bulk.Geometry("open"), dt, x, np.array([a1, a2]), density=rho, velocities=vel,
                          gravity=(0.0, 0.0, 0.0))
    sim.step(3000)
    u = sim.velocities[np.argsort(sim.ids)]
    e_bulk = (u[1, 0] - u[0, 0]) / v
    assert e_bulk == pytest.approx(mc.collide(law, pair, v, method="exact").e, abs=2e-3)


def test_a_hertz_law_in_the_bulk_engine():
    # the Hertz law object of mc.collide, on the floor of a box
    pair = mc.Pair.from_reduced(4 / 3 * np.pi * 1e-9 * 2500.0, 2e-3)  # a wall: m_r = m, r12 = 2 a
    law = mc.Hertz.for_restitution(0.8, 0.3, pair, 1e7)
    dt = law.time_step(pair, steps_per_contact=100, v=0.3)
    sim = bulk.Simulation(bulk.ContactLaw(law, mu=0.0), bulk.Geometry("box", length_x=0.02, length_y=0.02), dt,
                          np.array([[0.01, 0.01, 1e-3 + 1e-7]]), np.array([1e-3]), density=2500.0,
                          velocities=np.array([[0.0, 0.0, -0.3]]), gravity=(0.0, 0.0, 0.0), max_impact_speed=0.3)
    sim.step(400)
    assert sim.velocities[0, 2] / 0.3 == pytest.approx(mc.collide(law, pair, 0.3).e, abs=2e-3)


@pytest.mark.parametrize("case", ["floor", "unequal spheres"])
def test_a_mindlin_spring_has_mindlin_s_stiffness_at_the_contact_s_overlap(case):
    # One step of a sliding contact: the spring is xi = v_t dt in both runs, so the tangential
    # forces of a constant kt and of Mindlin's spring stand as kt : 8 G* sqrt(R* d), d the overlap
    # the engine reports and R* the pair's (a wall: infinite radius) - against the closed form.
    law = mc.Hertz(E_star=1e7, A=0.0)
    G, kt, a1, a2, d0, v = 4e6, 300.0, 1e-3, 0.6e-3, 2e-6, 1e-3
    box = bulk.Geometry("box", length_x=0.02, length_y=0.02)
    if case == "floor":
        x, radii, vel, r_star = [[0.01, 0.01, a1 - d0]], [a1], [[v, 0.0, 0.0]], a1
    else:
        x = [[0.005, 0.01, 0.005], [0.005, 0.01, 0.005 + a1 + a2 - d0]]
        radii, vel, r_star = [a1, a2], [[0.0, 0.0, 0.0], [v, 0.0, 0.0]], a1 * a2 / (a1 + a2)
    def tangential(tangential_part):
        sim = bulk.Simulation(mc.Contact(law, tangential_part), box, 1e-8, np.array(x), np.array(radii),
                              velocities=np.array(vel), gravity=(0.0, 0.0, 0.0), max_impact_speed=0.1)
        sim.step(1)
        c = sim.contacts()
        k = int(np.argmax(np.abs(c["overlap"])))
        f = c["force"][k]
        n = c["branch"][k] / np.linalg.norm(c["branch"][k])  # the tilted normal: its force is not f_t
        return np.linalg.norm(f - np.dot(f, n) * n), c["overlap"][k], abs(np.dot(f, n))
    ft_c, d_c, _ = tangential(mc.Coulomb(kt=kt, mu=10.0))
    ft_m, d_m, fn = tangential(mc.Mindlin(G_star=G, mu=10.0))
    assert d_c == d_m and d_m == pytest.approx(d0, rel=1e-2)
    expected = mc.analytics.mindlin_tangential_stiffness(G, r_star, d_m) / kt
    # the reported overlap is the one after the step, which moved it by ~1e-8 of itself
    assert ft_m / ft_c == pytest.approx(expected, rel=1e-7)
    assert ft_m < 10.0 * fn  # no sliding: the spring alone


def test_mindlin_springs_are_stored_and_refused_where_they_do_not_fit(tmp_path):
    law = mc.Contact(mc.Hertz(E_star=1e7, A=1e-5), mc.Mindlin(G_star=4e6, gamma_t=1e-4, mu=0.3))
    assert law.tangential.G_star == 4e6 and "tangential=Mindlin(G_star=4e+06" in repr(law)
    with pytest.raises(AttributeError, match="no kt"):  # one name per quantity: a Mindlin part has G*, no kt
        law.kt
    assert eval(repr(law), vars(mc)) == law  # the repr is the mc.Contact call that rebuilds it
    assert pickle.loads(pickle.dumps(law)) == law
    sim = bulk.Simulation(law, bulk.Geometry("box", length_x=0.02, length_y=0.02), 1e-7,
                          np.array([[0.01, 0.01, 0.99e-3]]), np.array([1e-3]), gravity=(0.0, 0.0, 0.0),
                          max_impact_speed=0.1)
    sim.save(str(tmp_path / "c.bin"))
    keys, _ = bulk.read_checkpoint(str(tmp_path / "c.bin"))
    assert keys["law.tangential"] == "mindlin" and float(keys["law.tangential.mindlin.G_star"]) == 4e6
    assert "law.G_star_t" not in keys and "law.tangential.mindlin.kt" not in keys  # one name per quantity
    assert bulk.Simulation.load(str(tmp_path / "c.bin")) is not None
    with pytest.raises(ValueError, match="not both"):
        bulk.ContactLaw(mc.Hertz(E_star=1e7), mc.Mindlin(G_star=4e6), kt=100.0)
    with pytest.raises(ValueError, match="tangential must be one of mesocontact.Coulomb, mesocontact.Mindlin"):
        bulk.ContactLaw(mc.Hertz(E_star=1e7), mc.LudingRolling(kr=1.0))
    with pytest.raises(ValueError, match="G_star"):
        mc.Mindlin(G_star=0.0)


def test_checkpoints_store_the_run_by_name_and_coefficients(tmp_path):
    # a Luding run with the square-root interpolation: the restart file names the law and its
    # coefficients in text, the histories by the fields the law declares; an independent reader
    # (numpy) finds every particle, and a reload continues the run
    law = mc.Luding(k1=100.0, kp=500.0, kc=50.0, phi_f=0.05, gamma=0.001, interpolation="sqrt")
    s = bulk.preset("ci")
    sim = bulk.Simulation.from_preset(s, 1)
    sim.step(10)
    path = str(tmp_path / "c.bin")
    sim.save(path)
    keys, sec = bulk.read_checkpoint(path)
    assert keys["law.normal"] == "spring_dashpot" and float(keys["law.normal.k"]) == s.law.k
    assert keys["history"] == "phase,touched" and int(keys["steps"]) == sim.steps
    assert sec["particles.position"].shape == (len(sim.ids), 3)
    np.testing.assert_array_equal(np.sort(sec["particles.id"]), np.sort(sim.ids))
    cl = bulk.ContactLaw(law, mu=0.3)
    x = np.array([[0.0, 0.0, 1e-3], [2.1e-3, 0.0, 1e-3]])
    two = bulk.Simulation(cl, bulk.Geometry("open"), 1e-6, x, np.array([1.1e-3, 1.1e-3]), gravity=(0.0, 0.0, 0.0),
                          velocities=np.array([[0.05, 0, 0], [-0.05, 0, 0]]))
    two.step(50)
    two.save(path)
    keys, sec = bulk.read_checkpoint(path)
    assert keys["law.normal"] == "luding" and keys["law.normal.interpolation"] == "sqrt"
    assert float(keys["law.normal.kc"]) == 50.0 and keys["law.tangential"] == "coulomb"
    assert float(keys["law.tangential.coulomb.mu"]) == 0.3 and float(keys["law.tangential.coulomb.kt"]) == cl.kt
    assert keys["history"] == "phase,touched,branch,max_overlap"
    assert sec["pair.history"].shape[1] == 4
    again = bulk.Simulation.load(path)
    assert again.time == two.time
    two.step(20)
    again.step(20)
    np.testing.assert_array_equal(again.positions, two.positions)  # bit-identical
    data = bytearray(open(path, "rb").read())
    data[30] ^= 1
    open(path, "wb").write(bytes(data))
    with pytest.raises(ValueError, match="CRC"):
        bulk.read_checkpoint(path)


def test_set_ups_print_and_pickle_by_value():
    import pickle

    s = bulk.preset("demo")
    t = pickle.loads(pickle.dumps(s))
    assert repr(t) == repr(s) and t.why == s.why and t.law.k == s.law.k and t.geometry.wedge_angle == s.geometry.wedge_angle
    assert "RingShear('demo'" in repr(s) and "Geometry('ring'" in repr(s.geometry)
    c = mc.Contact(normal=mc.Luding(k1=100.0, kp=500.0, kc=1.0, phi_f=0.05, interpolation="sqrt"),
                   tangential=mc.Coulomb(kt=10.0, mu=0.3))
    d = pickle.loads(pickle.dumps(c))
    assert repr(d) == repr(c) and d.normal.parameters == c.normal.parameters


def test_a_ring_shear_set_up_takes_any_law_object(tmp_path):
    # the ci cell with a Hertz contact (the law object collide takes) runs and records it
    s = bulk.preset("ci")
    pair = mc.Pair(radius=s.mean_radius, density=s.density)
    hertz = mc.Hertz.for_restitution(0.8, 0.5, pair, 2e6)
    s.law = mc.Contact(normal=hertz, tangential=mc.Coulomb(kt=100.0, gamma_t=0.0005, mu=0.3))
    with pytest.raises(ValueError, match="max_impact_speed"):
        bulk.Simulation.from_preset(s, 1)
    s.max_impact_speed = 1.0
    s.time_step = float(hertz.time_step(pair, steps_per_contact=50, v=1.0))
    sim = bulk.Simulation.from_preset(s, 1)
    sim.step(200)
    assert np.all(np.isfinite(sim.positions)) and isinstance(s.law.normal, mc.Hertz)


def _rewrite_header(path, edit):
    """The checkpoint at ``path`` with its text header passed through ``edit`` and sealed again
    (format: MESOCKPT, u32 version, u64 text length, text, sections, CRC-32 of all before it)."""
    import zlib

    b = open(path, "rb").read()
    n = int.from_bytes(b[12:20], "little")
    text = edit(b[20:20 + n].decode()).encode()
    out = b[:12] + len(text).to_bytes(8, "little") + text + b[20 + n:-4]
    with open(path, "wb") as f:
        f.write(out + zlib.crc32(out).to_bytes(4, "little"))


def test_checkpoints_name_the_tangential_part_and_still_read_the_flat_keys(tmp_path):
    # law.tangential = coulomb | mindlin and its parameters by their table's names; a checkpoint of
    # an earlier build (law.kt, law.gamma_t, law.mu, law.G_star_t) loads to the same run
    import re

    s = bulk.preset("ci")
    sim = bulk.Simulation.from_preset(s, 1)
    sim.step(20)
    new, old = str(tmp_path / "new.bin"), str(tmp_path / "old.bin")
    sim.save(new)
    sim.save(old)
    keys, _ = bulk.read_checkpoint(new)
    assert keys["law.tangential"] == "coulomb"
    assert [float(keys[f"law.tangential.coulomb.{k}"]) for k in ("kt", "gamma_t", "mu")] == [s.law.kt, s.law.gamma_t, s.law.mu]

    def flat(text):
        lines = [ln for ln in text.splitlines(keepends=True) if not ln.startswith("law.tangential")]
        k = [i for i, ln in enumerate(lines) if ln.startswith("law.normal")][-1] + 1
        return "".join(lines[:k] + [f"law.kt = {keys['law.tangential.coulomb.kt']}\n",
                                    f"law.gamma_t = {keys['law.tangential.coulomb.gamma_t']}\n",
                                    f"law.mu = {keys['law.tangential.coulomb.mu']}\n"] + lines[k:])

    _rewrite_header(old, flat)
    assert "law.tangential" not in bulk.read_checkpoint(old)[0] and "law.kt" in bulk.read_checkpoint(old)[0]
    a, b = bulk.Simulation.load(new), bulk.Simulation.load(old)
    a.step(30), b.step(30)
    np.testing.assert_array_equal(a.positions, b.positions)
    # a part the registry does not know is refused by name
    _rewrite_header(old, lambda t: t.replace("law.kt", "law.tangential = sticky\nlaw.kt", 1))
    with pytest.raises((ValueError, RuntimeError), match=re.escape('tangential part "sticky" is not one of coulomb, mindlin')):
        bulk.Simulation.load(old)


def test_planar_walls_from_python_servo_and_state(tmp_path):
    # a servo lid over a small pile: from Python the walls are objects with names, a state and a
    # checkpoint, and the lid holds its force (the C++ suite checks the force balance)
    a, box = 1e-3, 0.012
    g = (np.arange(4) + 0.5) * box / 4  # a 4 x 4 x 3 lattice, 3 mm apart
    x = np.array([(i, j, a + 2.5 * a * k) for k in range(3) for j in g for i in g]) + [0, 0, 0]
    x[:, 0] += 1e-4 * np.arange(len(x)) % 3  # not a perfect lattice
    n = len(x)
    law = mc.Contact(mc.LinearSpringDashpot(k=1000.0, gamma=0.02), mc.Coulomb(kt=285.0, gamma_t=0.005, mu=0.5))
    weight = n * 4 / 3 * np.pi * a**3 * 2000 * 9.81
    lid = bulk.PlanarWall(name="lid", point=(0, 0, 0.035), normal=(0, 0, -1), motion="servo", target_force=3 * weight)
    assert "motion='servo'" in repr(lid)
    sim = bulk.Simulation(law, bulk.Geometry("box", length_x=box, length_y=box), 2e-6, x, np.full(n, a), planes=[lid])
    assert sim.wall_names == ["floor", "lid"]
    sim.step(int(1.5 / 2e-6))
    lids = []
    for _ in range(50):
        sim.step(100)
        lids.append(sim.walls()[1].normal_force)
    assert np.mean(lids) == pytest.approx(3 * weight, rel=1e-2)
    assert sim.planes[0].point[2] < 0.02 and sim.walls()[1].contacts > 0
    sim.save(str(tmp_path / "c.bin"))
    keys, _ = bulk.read_checkpoint(str(tmp_path / "c.bin"))
    assert keys["plane.0.name"] == "lid" and keys["plane.0.motion"] == "servo"
    again = bulk.Simulation.load(str(tmp_path / "c.bin"))
    assert again.planes[0].point == sim.planes[0].point
    with pytest.raises(ValueError, match="unit vector"):
        bulk.Simulation(law, bulk.Geometry("box", length_x=box, length_y=box), 2e-6, x, np.full(n, a),
                        planes=[bulk.PlanarWall(normal=(0, 0, 2))])
    with pytest.raises(ValueError, match="fixed, velocity or servo"):
        bulk.PlanarWall(motion="wobble")
    # a wall's own law (the 3.D loading walls' kind): kept, written and read back by name
    sticky = mc.Contact(mc.LinearSpringDashpot(k=1000.0, gamma=0.02, fa=1e-4, kc_adh=100.0), mc.Coulomb(kt=285.0, mu=10.0))
    wall = bulk.PlanarWall(name="glue", point=(0, 0, 0.03), normal=(0, 0, -1), law=sticky)
    assert wall.law == sticky and "law=Contact(" in repr(wall)
    s2 = bulk.Simulation(law, bulk.Geometry("box", length_x=box, length_y=box), 2e-6, x, np.full(n, a), planes=[wall])
    s2.save(str(tmp_path / "d.bin"))
    keys, _ = bulk.read_checkpoint(str(tmp_path / "d.bin"))
    assert keys["plane.0.law.tangential.coulomb.mu"] == "10" and bulk.Simulation.load(str(tmp_path / "d.bin")).planes[0].law == sticky
