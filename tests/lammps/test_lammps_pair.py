"""pair_style mesocontact in LAMMPS (bindings/lammps) against mesocontact itself, on 2 MPI ranks.

- a head-on collision in LAMMPS has collision/'s Verlet restitution, for every normal law;
- a packing steps as the bulk engine steps it (the same kernel: round-off apart), frictionless
  and frictional, with rolling and torsion;
- a restart continues bit for bit, and 1 and 2 ranks agree.
Skipped, with the reason, where the pair style, lmp or mpirun is not here.
"""
import os

import numpy as np
import pytest

import mesocontact as mc
from mesocontact import bulk, cg, lammps

OK, WHY = lammps.available()
if not OK:
    print(f"LAMMPS tests skipped: {WHY}")
    pytest.skip(WHY, allow_module_level=True)

A = 1.1e-3       # radius [m]
RHO = 2000.0     # [kg/m^3]
COULOMB = "tangential coulomb kt 28.571428571428573 gamma_t 5e-4 mu 0.5"

# every normal law of the registry (the thesis's values where it has them)
LAWS = {
    "spring_dashpot": (bulk.ContactLaw(mc.LinearSpringDashpot(k=100.0, gamma=0.002)), 0.1),
    "walton_braun": (bulk.ContactLaw(mc.WaltonBraun(k1=100.0, k2=500.0, gamma=0.002)), 0.1),
    "luding": (bulk.ContactLaw(mc.Luding(k1=100.0, kp=500.0, kc=50.0, phi_f=0.05, gamma=0.002)), 0.5),
    "hertz": (bulk.ContactLaw(mc.Hertz(E_star=1e6, A=2e-5), mc.Mindlin(G_star=4e5, gamma_t=1e-4, mu=0.5)), 0.1),
}
assert set(LAWS) == set(mc.law_names), "a normal law of the registry is missing here"


def collision_deck(law, v, dt, gap, steps):
    # two equal spheres, centres on x, approaching at relative speed v from a surface gap `gap`
    x = A + 0.5 * gap
    return (lammps.header() +
            "region box block -0.02 0.02 -0.01 0.01 -0.01 0.01\ncreate_box 1 box\n"
            f"create_atoms 1 single {-x!r} 0 0\ncreate_atoms 1 single {x!r} 0 0\n"
            f"set atom * diameter {2 * A!r} density {RHO!r}\nvelocity all set 0 0 0\n"
            f"set atom 1 vx {0.5 * v!r}\nset atom 2 vx {-0.5 * v!r}\n"
            f"{lammps.pair_lines(law)}\ntimestep {dt!r}\nfix 1 all nve/sphere\n"
            "variable vrel equal vx[2]-vx[1]\nthermo_style custom step v_vrel\nthermo_modify format float %.17g\n"
            f"thermo {steps}\nrun {steps}\n")


@pytest.mark.parametrize("name", sorted(LAWS))
def test_collision_restitution_is_collisions_verlet(name, tmp_path):
    law, v = LAWS[name]
    pair = mc.Pair(radius=A, density=RHO)
    exact = mc.collide(law.normal, pair, v)
    tc = exact.contact_time
    dt = tc / 50.0
    gap = 0.3 * v * tc  # reached within a few steps
    steps = int((gap / v + 4.0 * tc) / dt)
    out = lammps.run(collision_deck(law, v, dt, gap, steps), ranks=2, folder=str(tmp_path))
    vrel = float([ln for ln in out.log.splitlines() if ln.strip().startswith(str(steps))][-1].split()[1])
    e_lammps = vrel / v
    # the Verlet restitution depends on where in a step the contact starts: every phase
    band = [mc.collide(law.normal, pair, v, method="verlet", dt=dt, phase=p).e for p in np.linspace(0, 1, 41)[:-1]]
    lo, hi = min(band), max(band)
    spread = hi - lo
    print(f"{name}: e exact {exact.e:.10f}, LAMMPS {e_lammps:.10f}, Verlet [{lo:.10f}, {hi:.10f}]")
    assert lo - 0.05 * spread - 1e-12 <= e_lammps <= hi + 0.05 * spread + 1e-12
    # and the Verlet error itself is the one of dt = t_c/50 (the band is not wide open)
    assert abs(e_lammps - exact.e) < 0.05 * exact.e


def packing(seed=7, n_side=5):
    """A jittered cube of polydisperse spheres, overlapping by up to 4% of a radius, moving and spinning."""
    rng = np.random.default_rng(seed)
    g = np.arange(n_side) * 2.0 * A * 0.98
    x = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    x = x + rng.uniform(-0.02 * A, 0.02 * A, x.shape)
    radii = A * rng.uniform(0.95, 1.05, len(x))
    v = rng.normal(0.0, 0.02, x.shape)
    w = rng.normal(0.0, 5.0, x.shape)
    return x, radii, v, w


def step_in_lammps(sim, data, law, dt, steps, folder, ranks=2, forces="", output=""):
    """The spheres of the data file `data`, `steps` steps in LAMMPS (velocity Verlet, the law's
    pair lines, `forces`: more force lines, `output`: lines after the dump), against the bulk
    engine's `sim` stepped alike: (LAMMPS's log, ours, theirs), the positions x, velocities v and
    spins w of both by atom id."""
    deck = (lammps.header() + f"read_data {data}\n{lammps.pair_lines(law)}\ntimestep {dt!r}\n"
            "neighbor 0.0002 bin\nneigh_modify delay 0 every 1 check yes\nfix 1 all nve/sphere\n" + forces +
            f"dump 1 all custom {steps} dump.atoms id x y z vx vy vz omegax omegay omegaz\n"
            "dump_modify 1 sort id format float %.17g\n" + output + f"run {steps}\n")
    out = lammps.run(deck, ranks=ranks, folder=str(folder))
    last = lammps.read_dump(os.path.join(str(folder), "dump.atoms"))[-1]
    order = np.argsort(sim.ids)
    ours = {"x": sim.positions[order], "v": sim.velocities[order], "w": sim.spins[order]}
    theirs = {"x": last.vectors("x", "y", "z"), "v": last.vectors("vx", "vy", "vz"),
              "w": last.vectors("omegax", "omegay", "omegaz")}
    return out.log, ours, theirs


def run_both(law, steps, tmp_path, ranks=2, dt=1e-5):
    x, radii, v, w = packing()
    sim = bulk.Simulation(law, bulk.Geometry("open"), dt, x, radii, density=RHO, velocities=v, spins=w,
                          gravity=(0, 0, 0), max_impact_speed=1.0)
    sim.step(steps)
    os.makedirs(str(tmp_path), exist_ok=True)
    data = os.path.join(str(tmp_path), "in.data")
    lammps.write_data(data, x, radii, RHO, velocities=v, spins=w)
    _, ours, theirs = step_in_lammps(sim, data, law, dt, steps, tmp_path, ranks=ranks)
    return x, ours, theirs


PACKING_LAWS = {
    "frictionless": bulk.ContactLaw(mc.LinearSpringDashpot(k=100.0, gamma=0.002), mc.Coulomb(kt=0.0)),
    "frictional": bulk.ContactLaw(mc.LinearSpringDashpot(k=100.0, gamma=0.002),
                                  mc.Coulomb(kt=200.0 / 7.0, gamma_t=5e-4, mu=0.5)),
    "luding_rolling_torsion": bulk.ContactLaw(
        mc.Luding(k1=100.0, kp=500.0, kc=50.0, phi_f=0.05, gamma=0.002), mc.Coulomb(kt=200.0 / 7.0, gamma_t=5e-4, mu=0.5),
        mc.LudingRolling(kr=10.0, gamma_r=1e-4, mu_r=0.1), mc.LudingTorsion(ko=10.0, gamma_o=1e-4, mu_o=0.1)),
    "hertz_mindlin": bulk.ContactLaw(mc.Hertz(E_star=1e6, A=2e-5), mc.Mindlin(G_star=4e5, gamma_t=1e-4, mu=0.5)),
}


@pytest.mark.parametrize("name", sorted(PACKING_LAWS))
def test_packing_steps_as_the_bulk_engine(name, tmp_path):
    law = PACKING_LAWS[name]
    steps = 300
    x0, ours, theirs = run_both(law, steps, tmp_path)
    moved = np.abs(ours["x"] - x0).max()
    dx = np.abs(ours["x"] - theirs["x"]).max()
    dv = np.abs(ours["v"] - theirs["v"]).max() / np.abs(ours["v"]).max()
    dw = np.abs(ours["w"] - theirs["w"]).max() / np.abs(ours["w"]).max()
    print(f"{name}: moved {moved:.3e} m; |dx| {dx:.3e} m, |dv|/max {dv:.3e}, |dw|/max {dw:.3e}")
    assert moved > 1e-6  # the packing does move (its contacts act)
    # the same kernel, integrator and start: round-off apart (summation order differs), never a law apart
    assert dx < 1e-12 * A * steps
    assert dv < 1e-11 and dw < 1e-11


def test_one_rank_steps_as_two(tmp_path):
    law = PACKING_LAWS["luding_rolling_torsion"]
    _, ours, one = run_both(law, 300, tmp_path / "one", ranks=1)
    _, _, two = run_both(law, 300, tmp_path / "two", ranks=2)
    for k in ("x", "v", "w"):
        scale = np.abs(ours[k]).max()
        assert np.abs(one[k] - two[k]).max() < 1e-11 * scale
        assert np.abs(one[k] - ours[k]).max() < 1e-11 * scale


def test_restart_continues_bit_for_bit(tmp_path):
    """run 150; write_restart; run 150 -- against read_restart; run 150: the same bits."""
    law = PACKING_LAWS["luding_rolling_torsion"]
    x, radii, v, w = packing()
    data = str(tmp_path / "in.data")
    lammps.write_data(data, x, radii, RHO, velocities=v, spins=w)
    dump = ("dump 1 all custom 150 {name} id x y z vx vy vz omegax omegay omegaz\n"
            "dump_modify 1 sort id format float %.17g first no\n")
    first = (lammps.header() + f"read_data {data}\n{lammps.pair_lines(law)}\ntimestep 1e-5\n"
             "neighbor 0.0002 bin\nneigh_modify delay 0 every 1 check yes\nfix 1 all nve/sphere\n"
             "run 150\nwrite_restart state.restart\n" + dump.format(name="dump.continued") + "run 150\n")
    lammps.run(first, ranks=2, folder=str(tmp_path))
    # the restart file holds the law (pair_style and pair_coeff are not given again) and the histories
    inc = lammps.include_file()
    second = (f"include {inc}\nread_restart state.restart\ncomm_modify vel yes\n"
              "neighbor 0.0002 bin\nneigh_modify delay 0 every 1 check yes\nfix 1 all nve/sphere\n"
              + dump.format(name="dump.restarted") + "run 150\n")
    lammps.run(second, ranks=2, folder=str(tmp_path), name="in.restarted")
    a = lammps.read_dump(str(tmp_path / "dump.continued"))[-1]
    b = lammps.read_dump(str(tmp_path / "dump.restarted"))[-1]
    assert a.step == b.step == 300
    moved = np.abs(a.vectors("x", "y", "z") - x).max()
    assert moved > 1e-6
    for k in a.columns:
        assert np.array_equal(a[k], b[k]), k


def walls_in_lammps(sim, data, law, dt, steps, fix_line, thermo_line, tmp_path):
    """The packing of `data` with gravity and the walls of `fix_line`, `steps` steps in LAMMPS on 2
    ranks against the bulk engine's `sim` (stepped alike): (LAMMPS's log, {x, v, w: the largest
    difference over the bulk's largest value}); `thermo_line` prints at the last step."""
    log, ours, theirs = step_in_lammps(sim, data, law, dt, steps, tmp_path,
                                       forces=f"fix g all gravity 9.81 vector 0 0 -1\n{fix_line}\n",
                                       output=f"{thermo_line}\nthermo_modify format float %.17g\nthermo {steps}\n")
    return log, {k: np.abs(ours[k] - theirs[k]).max() / np.abs(ours[k]).max() for k in ours}


@pytest.mark.parametrize("moving", [False, True])
def test_plane_wall_as_the_bulk_engines(moving, tmp_path):
    """fix wall/mesocontact plane: a packing falling on a frictional floor (moving: sliding at
    0.05 m/s, and rising) steps as the bulk engine's PlanarWall, round-off apart."""
    law = PACKING_LAWS["luding_rolling_torsion"]
    x, radii, v, w = packing()
    x = x + np.array([0.0, 0.0, radii.max() * 0.99])  # the lowest layer on the floor, overlapping it
    dt, steps = 1e-5, 300
    velocity = (0.05, 0.0, 0.002) if moving else (0.0, 0.0, 0.0)
    plane = bulk.PlanarWall(name="floor", point=(0, 0, 0), normal=(0, 0, 1), motion="velocity" if moving else "fixed",
                            velocity=velocity)
    sim = bulk.Simulation(law, bulk.Geometry("open"), dt, x, radii, density=RHO, velocities=v, spins=w,
                          gravity=(0, 0, -9.81), planes=[plane])
    sim.step(steps)
    data = str(tmp_path / "in.data")
    lammps.write_data(data, x, radii, RHO, velocities=v, spins=w, box=((-0.01, 0.02), (-0.01, 0.02), (-0.01, 0.03)))
    vel = f" velocity {velocity[0]!r} {velocity[1]!r} {velocity[2]!r}" if moving else ""
    out, errors = walls_in_lammps(sim, data, law, dt, steps, f"fix floor all wall/mesocontact plane 0 0 0 0 0 1{vel} law "
                                  f"{law.words}", "variable fz equal f_floor[3]\nthermo_style custom step v_fz", tmp_path)
    for k, err in errors.items():
        print(f"plane wall (moving={moving}) {k}: {err:.3e}")
        assert err < 1e-11, k
    # the floor carries the packing: its load (f_floor[3]) against the bulk engine's wall force
    fz = float([ln for ln in out.splitlines() if ln.strip().startswith(str(steps) + " ")][-1].split()[1])
    floor = [s for s in sim.walls() if s.name == "floor"][0]
    assert abs(fz - floor.force[2]) < 1e-9 * abs(floor.force[2]) and floor.force[2] < 0


def test_ring_walls_as_the_bulk_engines(tmp_path):
    """fix wall/mesocontact ring: two packings on the split-bottom floor, one against the inner
    cylinder and across the split radius, one against the turning outer cylinder, step as the
    bulk engine's ring walls (its periodic wedge holds both, clear of its edges), round-off apart;
    the walls' loads (force, torque about z) as the bulk engine's."""
    law = PACKING_LAWS["luding_rolling_torsion"]
    ri, rs, ro, omega, theta = 0.02, 0.03, 0.04, 2.0, np.pi / 2
    x, radii, v, w = packing()
    side = x.max(0) - x.min(0)

    def placed(r_inner, phi):  # the cube's inner face's centres at r_inner, its middle on the ray phi, on the floor
        c = x - x.min(0) - np.array([0.0, 0.5 * side[1], 0.0])
        c[:, 0] += r_inner
        c[:, 2] += 0.99 * radii.max()
        return lammps._rotate(c, phi)

    def deepest(r_inner, wall):  # the largest overlap of the cube with a cylinder [m]
        c = placed(r_inner, 0.0)
        r = np.hypot(c[:, 0], c[:, 1])
        return (ri - (r - radii)).max() if wall == "inner" else (r + radii - ro).max()

    # each cube pressed 2% of a radius into its cylinder (its deepest sphere: a few secant steps)
    r_in, r_out = ri + A, ro - A - side[0]
    for _ in range(3):
        r_in += deepest(r_in, "inner") - 0.02 * A
        r_out -= deepest(r_out, "outer") - 0.02 * A
    xs = np.concatenate([placed(r_in, 0.5), placed(r_out, 1.1)])
    rad, vs, ws = np.tile(radii, 2), np.tile(v, (2, 1)), np.tile(w, (2, 1))
    r = np.hypot(xs[:, 0], xs[:, 1])
    assert (r - rad < ri).any() and (r + rad > ro).any() and (r < rs).any() and (r > rs).any()
    dt, steps = 1e-5, 300
    sim = bulk.Simulation(law, bulk.Geometry("ring", inner_radius=ri, outer_radius=ro, split_radius=rs,
                                             wedge_angle=theta, rotation_rate=omega),
                          dt, xs, rad, density=RHO, velocities=vs, spins=ws, gravity=(0, 0, -9.81))
    sim.step(steps)
    data = str(tmp_path / "in.data")
    lammps.write_data(data, xs, rad, RHO, velocities=vs, spins=ws, box=((-0.05, 0.05), (-0.05, 0.05), (-0.01, 0.03)))
    out, errors = walls_in_lammps(sim, data, law, dt, steps, f"fix walls all wall/mesocontact ring {ri!r} {ro!r} {rs!r} "
                                  f"{omega!r} law {law.words}", "thermo_style custom step " +
                                  " ".join(f"f_walls[{k}]" for k in range(1, 13)), tmp_path)
    assert np.abs(sim.positions[np.argsort(sim.ids)] - xs).max() > 1e-6  # the packings move
    for k, err in errors.items():
        print(f"ring walls {k}: {err:.3e}")
        assert err < 1e-11, k
    row = [float(z) for z in [ln for ln in out.splitlines() if ln.strip().startswith(str(steps) + " ")][-1].split()[1:]]
    for k, s in enumerate(sim.walls()):
        assert s.name == lammps.RING_WALL_NAMES[k] and s.contacts > 0, s.name
        f, tz = np.array(row[4 * k:4 * k + 3]), row[4 * k + 3]
        assert np.abs(f - np.array(s.force)).max() < 1e-9 * np.abs(s.force).max(), s.name
        assert abs(tz - s.torque[2]) < 1e-9 * max(abs(s.torque[2]), 1e-300) + 1e-18, s.name


def test_ring_export_runs_and_reads_back(tmp_path):
    """The ci preset, settled by the bulk engine, exported as a full ring (export_ring: 18 copies
    of its 20 deg wedge), sheared 1000 steps in LAMMPS on 2 ranks and read back: every atom, and
    contacts whose virial is LAMMPS's own pair virial (compute pressure NULL pair), so the
    snapshots' contact stress is the pair style's."""
    import subprocess
    import sys

    settled = tmp_path / "settled"
    subprocess.run([sys.executable, "-m", "mesocontact", "ringshear", "--preset", "ci", "--time", "0", "--threads", "1",
                    "--no-vtk", "--quiet", "--out", str(settled)], check=True)
    setup = bulk.preset("ci")
    dt = setup.time_step
    ring = tmp_path / "ring"
    e = lammps.export_ring(str(settled), str(ring), run_time=1000 * dt, output_interval=500 * dt)
    n_wedge = len(bulk.Simulation.load(str(settled / "checkpoint.bin"), threads=1).radii)
    assert e.copies == 18 and e.atoms == 18 * n_wedge
    out = lammps.run(open(e.deck).read(), ranks=2, folder=str(ring))
    snaps = lammps.ring_snapshots(str(ring))
    assert [round(s["time"] / dt) for s in snaps] == [0, 500, 1000]
    thermo = {}
    for line in out.log.splitlines():
        w = line.split()
        try:
            row = [float(z) for z in w]
        except ValueError:
            continue
        if len(row) == 8:
            thermo[int(row[0])] = row[1:]
    for s in snaps[1:]:
        step = round(s["time"] / dt)
        p = s["particles"]
        assert len(p) == e.atoms and set(np.unique(p["kind"])) == {0, 1, 2}
        c = s["contacts"]
        c = c[c["second"] >= 0]  # the pairs (the walls' contacts: below)
        # every touching pair but those of two glued particles (excluded from the list), from the positions
        x, a, glued = p["position"], p["radius"], p["kind"] > 0
        dist = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
        touching = np.triu((a[:, None] + a[None, :] - dist) > 0, 1) & ~(glued[:, None] & glued[None, :])
        assert len(c) == touching.sum() > 1000
        assert np.all(touching[np.minimum(c["first"], c["second"]), np.maximum(c["first"], c["second"])])
        virial = -np.einsum("ki,ki->", c["force"], c["branch"])  # sum over contacts of f_i . (x_i - x_j)
        _, _, _, pxx, pyy, pzz, vol = thermo[step]
        assert abs(virial - (pxx + pyy + pzz) * vol) < 1e-9 * abs(virial)
    # the walls' contacts of the exported state (dump.walls, the wall fix's per-atom array) are the
    # bulk engine's in every copy: the same atoms on the same walls, branch and overlap from the
    # same positions (copy 0 unrotated: the same bits), the normal force but for its damping term
    # (the bulk's last force used the half-step velocities, LAMMPS's set-up the full-step ones)
    sim = bulk.Simulation.load(str(settled / "checkpoint.bin"), threads=1)
    bc = sim.contacts()
    at = {int(v): k for k, v in enumerate(sim.ids)}  # id -> index: the exporter's atom order
    wb = bc["second"] < 0
    c0 = snaps[0]["contacts"]
    wl = c0["second"] < 0
    assert wb.sum() > 0 and wl.sum() == e.copies * wb.sum()
    ids = snaps[0]["particles"]["id"][c0["first"][wl]]
    got = {(int(i // n_wedge), int(i % n_wedge), int(w)): (b, d, f)
           for i, w, b, d, f in zip(ids, c0["second"][wl], c0["branch"][wl], c0["overlap"][wl], c0["normal_force"][wl])}
    for i, w, b, d, f in zip(bc["first"][wb], bc["second"][wb], bc["branch"][wb], bc["overlap"][wb],
                             bc["normal_force"][wb]):
        for k in range(e.copies):
            bl, dl, fl = got[(k, at[int(i)], int(w))]
            turned = lammps._rotate(b[None, :], k * 2 * np.pi / e.copies)[0]
            assert np.abs(bl - turned).max() <= (0.0 if k == 0 else 1e-15), (k, i, w)
            assert abs(dl - d) <= (0.0 if k == 0 else 1e-12 * d)
            assert abs(fl - f) < 1e-3 * f
    # the particles' mass as LAMMPS holds it (the preset's density)
    assert np.allclose(snaps[-1]["particles"]["density"], setup.density, rtol=1e-12)
    # 1 rank steps the ring as 2 do (the same bits but for the order of the force sums)
    one = tmp_path / "one"
    one.mkdir()
    lammps.run(open(e.deck).read().replace("read_data    data.lammps", f"read_data    {ring / 'data.lammps'}"),
               ranks=1, folder=str(one))
    a, b = lammps.read_dump(str(one / "dump.atoms"))[-1], lammps.read_dump(str(ring / "dump.atoms"))[-1]
    assert a.step == b.step and np.array_equal(a["id"], b["id"])
    dx = np.abs(a.vectors("x", "y", "z") - b.vectors("x", "y", "z")).max()
    dv = np.abs(a.vectors("vx", "vy", "vz") - b.vectors("vx", "vy", "vz")).max()
    print(f"ring, 1 rank against 2 after 1000 steps: |dx| {dx:.3e} m, |dv| {dv:.3e} m/s")
    assert dx < 1e-12 and dv < 1e-9
    # the bulk engine on the full ring (wedge_angle 2 pi: the very cell LAMMPS runs), from the state
    # LAMMPS read, steps as LAMMPS: the pairs, the glued particles turning with the bottom and the
    # outer cylinder (fix move rotate), the walls behind them; round-off apart
    from mesocontact import config

    fr = lammps.read_dump(str(ring / "dump.atoms"))[0]
    whole = lammps.bulk_simulation(fr, config.resolve(str(settled / "config.toml")).setup, threads=1)
    assert whole.dt == dt
    whole.step(1000)
    order = np.argsort(whole.ids)
    dx = np.abs(whole.positions[order] - b.vectors("x", "y", "z")).max()
    dv = np.abs(whole.velocities[order] - b.vectors("vx", "vy", "vz")).max()
    moved = np.abs(b.vectors("x", "y", "z") - fr.vectors("x", "y", "z")).max()
    print(f"ring, the bulk engine's full ring against LAMMPS after 1000 steps: |dx| {dx:.3e} m, |dv| {dv:.3e} m/s "
          f"(moved {moved:.3e} m)")
    assert moved > 1e-4
    assert dx < 1e-12 and dv < 1e-9
    # and the command line coarse-grains the LAMMPS folder as it does a bulk run folder
    subprocess.run([sys.executable, "-m", "mesocontact", "cg", str(ring), "--window", "all", "--quiet"], check=True)
    assert (ring / "cg" / "fields.csv").exists() and (ring / "cg" / "band.csv").exists()
    # and a study point's measurement runs on it: the surface where the bulk engine's state has it
    subprocess.run([sys.executable, "-m", "mesocontact", "measure", str(ring)], check=True)
    import json

    m = json.load(open(ring / "measurements.json"))
    sim.write_snapshot(str(tmp_path / "start.bin"))
    h0 = cg.surface_height(cg.coarse_grain([bulk.read_snapshot(str(tmp_path / "start.bin"))],
                                           setup=str(settled / "setup.json"), quiet=True))
    assert m["snapshots_averaged"] >= 1 and abs(m["surface_height"] - h0) < 0.01 * h0


@pytest.mark.parametrize("coeff, rule", [
    ("luding k1 100 kp 500 kc 50", "phi_f"),
    ("spring_dashpot k -1", "k"),
    ("spring_dashpot k 100 tangential coulomb kt 28 mu x", "not a number"),
    ("hooke 100", "not one of"),
])
def test_a_bad_law_stops_lammps_naming_the_rule(coeff, rule, tmp_path):
    deck = (lammps.header() + "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01\ncreate_box 1 box\n"
            "create_atoms 1 single 0 0 0\nset atom * diameter 0.002 density 2000\n"
            f"pair_style mesocontact\npair_coeff * * {coeff}\nrun 0\n")
    with pytest.raises(RuntimeError, match=rule):
        lammps.run(deck, ranks=1, folder=str(tmp_path))


def test_single_without_kept_forces_stops_lammps_saying_why(tmp_path):
    """single() gives the forces compute() kept, kept only where a compute pair/local or
    group/group exists at the run's start: pair_write without one stops LAMMPS naming the rule."""
    deck = (lammps.header() + "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01\ncreate_box 1 box\n"
            "create_atoms 1 single 0 0 0\ncreate_atoms 1 single 0.0021 0 0\nset atom * diameter 0.0022 density 2000\n"
            "pair_style mesocontact\npair_coeff * * spring_dashpot k 100\nrun 0\n"
            "pair_write 1 1 5 r 0.0015 0.0021 table.txt ENTRY\n")
    with pytest.raises(RuntimeError, match="single"):
        lammps.run(deck, ranks=1, folder=str(tmp_path))


# the laws the vector pass takes (no rolling or torsion part): the geometry and the tangential part
# on lanes, the normal law per contact (the Luding law's branches and d_max among them)
VECTOR_LAWS = {
    "frictional": PACKING_LAWS["frictional"],
    "hertz_mindlin": PACKING_LAWS["hertz_mindlin"],
    "luding_coulomb": bulk.ContactLaw(mc.Luding(k1=100.0, kp=500.0, kc=50.0, phi_f=0.05, gamma=0.002),
                                      mc.Coulomb(kt=200.0 / 7.0, gamma_t=5e-4, mu=0.5)),
}


@pytest.mark.parametrize("name", sorted(VECTOR_LAWS))
def test_the_vector_pass_gives_the_scalar_kernels_bits(name, tmp_path, monkeypatch):
    """The pair style's vector pass (the bulk engine's lanes) and its scalar kernel: the same bits
    over 300 steps on 2 ranks (MESOCONTACT_SIMD=off forces the scalar one; the log says which ran)."""
    law = VECTOR_LAWS[name]
    x, radii, v, w = packing()
    data = str(tmp_path / "in.data")
    lammps.write_data(data, x, radii, RHO, velocities=v, spins=w)
    deck = (lammps.header() + f"read_data {data}\n{lammps.pair_lines(law)}\ntimestep 1e-5\n"
            "neighbor 0.0002 bin\nneigh_modify delay 0 every 1 check yes\nfix 1 all nve/sphere\n"
            "dump 1 all custom 300 dump.atoms id x y z vx vy vz omegax omegay omegaz fx fy fz\n"
            "dump_modify 1 sort id format float %.17g\nrun 300\n")
    frames, passes = {}, {}
    for simd in ("off", "auto"):
        monkeypatch.setenv("MESOCONTACT_SIMD", simd)
        out = lammps.run(deck, ranks=2, folder=str(tmp_path / simd))
        passes[simd] = [ln for ln in out.log.splitlines() if ln.startswith("pair mesocontact: the ")]
        frames[simd] = lammps.read_dump(str(tmp_path / simd / "dump.atoms"))[-1]
    assert passes["off"] == ["pair mesocontact: the scalar kernel computes the forces"]
    if passes["auto"] == passes["off"]:
        pytest.skip("this CPU has no vector pass (neither AVX2 nor AVX-512): only the scalar kernel ran")
    assert "vector pair pass" in passes["auto"][0]
    a, b = frames["off"], frames["auto"]
    assert np.abs(a.vectors("x", "y", "z") - x).max() > 1e-6
    for k in a.columns:
        assert np.array_equal(a[k], b[k]), k
