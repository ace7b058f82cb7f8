"""LAMMPS runs with mesocontact's contact models: ``pair_style mesocontact`` (bindings/lammps).

The pair style computes its forces with the same one-contact kernel as the bulk engine
(contact/contact_forces.hpp), so that a law checked here against the closed forms is the law
LAMMPS runs on many ranks. This module writes what such a run reads and reads what it writes::

    from mesocontact import bulk, lammps
    law = bulk.ContactLaw(mc.Luding(k1=100, kp=500, kc=50, phi_f=0.05, gamma=0.002))
    lammps.write_data("in.data", x, radii, density=2000.0, velocities=v)
    deck = lammps.header() + f"read_data in.data\\n{lammps.pair_lines(law)}\\n..."
    result = lammps.run(deck, ranks=2, folder="run")      # mpirun -np 2 lmp
    frames = lammps.read_dump("run/dump.atoms")           # one `Frame` per dump step

``available()`` says whether this build has the pair style and a LAMMPS to run it.
Units: SI throughout (``units si``).
"""
import os
import shutil
import subprocess
import time

import numpy as np

from . import _files

__all__ = ["available", "include_file", "header", "pair_lines", "write_data", "run", "LammpsRun", "read_dump", "Frame",
           "export_ring", "RingExport", "ring_snapshots", "is_ring_folder", "bulk_simulation"]

_HERE = os.path.dirname(os.path.abspath(__file__))


def include_file():
    """The LAMMPS include file that registers ``pair_style mesocontact`` (build/lammps/mesocontact.lmp),
    or None where this build has no pair style. ``MESOCONTACT_LAMMPS_DIR`` overrides the folder."""
    folder = os.environ.get("MESOCONTACT_LAMMPS_DIR") or os.path.join(_HERE, os.pardir, os.pardir, "lammps")
    path = os.path.normpath(os.path.join(folder, "mesocontact.lmp"))
    return path if os.path.exists(path) else None


def available():
    """(True, "") where the pair style, ``lmp`` and ``mpirun`` are all here; else (False, why)."""
    if include_file() is None:
        return False, ("this build has no LAMMPS pair style (bindings/lammps/README.md: "
                       "bindings/lammps/get-lammps-source.sh, then cmake again)")
    if shutil.which("lmp") is None:
        return False, "no lmp on PATH (Debian: apt-get install lammps)"
    if shutil.which("mpirun") is None:
        return False, "no mpirun on PATH (Debian: apt-get install openmpi-bin)"
    return True, ""


def header(boundary="f f f", newton="on", include=None):
    """The lines every deck of the pair style starts with: SI units, spheres, ghost velocities
    (the pair style needs them) and the style's registration (`include`, default `include_file`)."""
    inc = include or include_file()
    if inc is None:
        raise RuntimeError(available()[1])
    return (f"units si\natom_style sphere\natom_modify map array\nboundary {boundary}\n"
            f"comm_modify vel yes\nnewton {newton}\ninclude {inc}\n")


def pair_lines(law):
    """``pair_style mesocontact`` and ``pair_coeff * * ...`` for `law` (a `mesocontact.bulk.ContactLaw`):
    every field of every part written out, as ``law.words`` gives them."""
    return f"pair_style mesocontact\npair_coeff * * {law.words}"


def _vectors(a, n, what):
    a = np.asarray(a, dtype=float)
    if a.shape != (n, 3):
        raise ValueError(f"{what}: shape {a.shape}, expected ({n}, 3)")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what}: not finite")
    return a


def write_data(path, positions, radii, density, velocities=None, spins=None, types=None, box=None, ntypes=None):
    """A LAMMPS data file (atom_style sphere) of spheres.

    Parameters
    ----------
    positions : (n, 3) array [m]
    radii : (n,) array [m], > 0
    density : float or (n,) array [kg/m^3], > 0
    velocities, spins : (n, 3) arrays [m/s], [rad/s] (default zero)
    types : (n,) ints >= 1 (default 1)
    box : ((xlo, xhi), (ylo, yhi), (zlo, zhi)) [m]; default: the spheres' bounds widened by 10 radii
    ntypes : atom types the box declares (default: the largest in `types`)
    """
    x = np.asarray(positions, dtype=float)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"positions: shape {x.shape}, expected (n, 3)")
    n = len(x)
    x = _vectors(x, n, "positions")
    a = np.asarray(radii, dtype=float).reshape(-1)
    if a.shape != (n,) or not np.all(a > 0):
        raise ValueError(f"radii: {n} positive radii expected, got shape {a.shape}")
    rho = np.broadcast_to(np.asarray(density, dtype=float), (n,))
    if not np.all(rho > 0):
        raise ValueError("density must be > 0")
    v = np.zeros((n, 3)) if velocities is None else _vectors(velocities, n, "velocities")
    w = np.zeros((n, 3)) if spins is None else _vectors(spins, n, "spins")
    t = np.ones(n, dtype=int) if types is None else np.asarray(types, dtype=int).reshape(-1)
    if t.shape != (n,) or np.any(t < 1):
        raise ValueError("types: one integer >= 1 per sphere")
    nt = int(t.max()) if ntypes is None else int(ntypes)
    if box is None:
        pad = 10.0 * a.max()
        box = [(x[:, k].min() - pad, x[:, k].max() + pad) for k in range(3)]
    g = lambda z: repr(float(z))  # noqa: E731  (every digit: the data file holds the doubles exactly)
    with _files.written(path) as f:
        f.write(f"mesocontact spheres\n\n{n} atoms\n{nt} atom types\n\n")
        for (lo, hi), ax in zip(box, "xyz"):
            f.write(f"{g(lo)} {g(hi)} {ax}lo {ax}hi\n")
        f.write("\nAtoms # sphere\n\n")
        for k in range(n):  # id type diameter density x y z
            f.write(f"{k + 1} {t[k]} {g(2 * a[k])} {g(rho[k])} {g(x[k, 0])} {g(x[k, 1])} {g(x[k, 2])}\n")
        f.write("\nVelocities\n\n")
        for k in range(n):
            f.write(f"{k + 1} {g(v[k, 0])} {g(v[k, 1])} {g(v[k, 2])} {g(w[k, 0])} {g(w[k, 1])} {g(w[k, 2])}\n")


class LammpsRun:
    """A finished LAMMPS run: ``folder``, ``ranks``, ``log`` (the text of log.lammps) and
    ``wall_seconds``; ``loop_seconds`` and ``atom_steps`` are LAMMPS's "Loop time of T on P procs
    for S steps with N atoms" of each run command."""

    def __init__(self, folder, ranks, log, wall_seconds):
        self.folder, self.ranks, self.log, self.wall_seconds = folder, ranks, log, wall_seconds
        self.loops = []
        for line in log.splitlines():
            if line.startswith("Loop time of"):
                w = line.split()
                self.loops.append((float(w[3]), int(w[8]), int(w[11])))  # seconds, steps, atoms

    @property
    def loop_seconds(self):
        return [s for s, _, _ in self.loops]

    def rate(self, k=-1):
        """Particle-steps per second of run command k (atoms x steps / loop time)."""
        s, steps, atoms = self.loops[k]
        return atoms * steps / s

    def __repr__(self):
        return f"LammpsRun(folder={self.folder!r}, ranks={self.ranks}, loops={self.loops})"


def run(deck, ranks=1, folder=".", timeout=600, name="in.lammps"):
    """Runs `deck` (the input's text) in `folder` with ``mpirun -np ranks lmp``.

    Returns a `LammpsRun`; RuntimeError with the end of the log where LAMMPS fails, times out
    (`timeout` [s]) or is not here (`available`)."""
    ok, why = available()
    if not ok:
        raise RuntimeError(why)
    if int(ranks) < 1:
        raise ValueError(f"ranks = {ranks}: at least 1")
    os.makedirs(folder, exist_ok=True)
    with _files.written(os.path.join(folder, name)) as f:
        f.write(deck)
    cmd = ["mpirun", "-np", str(int(ranks))]
    env = dict(os.environ, OMPI_MCA_rmaps_base_oversubscribe="1", OMP_NUM_THREADS="1")
    if hasattr(os, "geteuid") and os.geteuid() == 0:  # OpenMPI refuses root without both
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd += ["lmp", "-in", name, "-log", "log.lammps", "-screen", "none", "-nocite"]
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, cwd=folder, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired as e:
        raise RuntimeError(f"LAMMPS in {folder} ran past {timeout} s") from e
    wall = time.perf_counter() - t0
    log_path = os.path.join(folder, "log.lammps")
    log = open(log_path).read() if os.path.exists(log_path) else ""
    if p.returncode != 0 or "ERROR" in log:
        errors = [ln for ln in (log + p.stdout + p.stderr).splitlines() if "ERROR" in ln]
        tail = "\n".join(log.splitlines()[-15:])
        raise RuntimeError(f"LAMMPS failed in {folder} (exit {p.returncode}): " +
                           ("; ".join(dict.fromkeys(errors)) or "no ERROR line") + f"\nthe log's end:\n{tail}")
    return LammpsRun(folder, int(ranks), log, wall)


class Frame:
    """One step of a LAMMPS text dump: ``step``, ``box`` ((lo, hi) per axis) and ``columns``
    (name -> array, rows sorted by atom id where the dump has ``id``); ``frame["x"]`` reads a column."""

    def __init__(self, step, box, columns):
        self.step, self.box, self.columns = step, box, columns

    def __getitem__(self, name):
        if name not in self.columns:
            raise KeyError(f"dump column {name!r} not in {sorted(self.columns)}")
        return self.columns[name]

    def vectors(self, *names):
        """The columns `names` side by side, an (n, len(names)) array."""
        return np.column_stack([self[k] for k in names])

    def __repr__(self):
        return f"Frame(step={self.step}, atoms={len(next(iter(self.columns.values()), []))}, columns={list(self.columns)})"


def _dump_frames(path):
    """(step, box, column names, (n, k) rows) of each frame of a LAMMPS text dump, ``dump custom``
    (ITEM: ATOMS) or ``dump local`` (ITEM: ENTRIES); ValueError naming the line where it is not one."""
    with open(path) as f:
        lines = f.read().splitlines()
    frames, k = [], 0
    while k < len(lines):
        for off, item in ((0, "ITEM: TIMESTEP"), (2, "ITEM: NUMBER OF"), (4, "ITEM: BOX BOUNDS")):
            if k + off >= len(lines) or not lines[k + off].startswith(item):
                got = lines[k + off][:60] if k + off < len(lines) else "the end of the file"
                raise ValueError(f"{path}:{k + off + 1}: {item!r} expected, got {got!r}")
        if k + 9 > len(lines):
            raise ValueError(f"{path}:{len(lines)}: the frame's header ends early")
        step, n = int(lines[k + 1]), int(lines[k + 3])
        box = tuple(tuple(float(z) for z in lines[k + 5 + d].split()[:2]) for d in range(3))
        head = lines[k + 8] if k + 8 < len(lines) else ""
        if not (head.startswith("ITEM: ATOMS") or head.startswith("ITEM: ENTRIES")):
            raise ValueError(f"{path}:{k + 9}: 'ITEM: ATOMS' or 'ITEM: ENTRIES' expected")
        names = head.split()[2:]
        if k + 9 + n > len(lines):
            raise ValueError(f"{path}:{k + 9}: {n} rows announced, the file ends first")
        words = " ".join(lines[k + 9:k + 9 + n]).split()
        if len(words) != n * len(names):
            raise ValueError(f"{path}:{k + 10}: {n} rows of {len(names)} columns announced, {len(words)} values found")
        try:
            rows = np.array(words, dtype=float).reshape(n, len(names))
        except ValueError as e:
            raise ValueError(f"{path}:{k + 10}: a value of the frame at step {step} is not a number ({e})") from None
        frames.append((step, box, names, rows))
        k += 9 + n
    return frames


def read_dump(path):
    """The frames of a LAMMPS ``dump custom`` text file, in file order (a list of `Frame`).

    ValueError where the file is not such a dump (naming the line)."""
    frames = []
    for step, box, names, rows in _dump_frames(path):
        cols = {name: rows[:, c] for c, name in enumerate(names)}
        if "id" in cols:
            order = np.argsort(cols["id"], kind="stable")
            cols = {name: c[order] for name, c in cols.items()}
        frames.append(Frame(step, box, cols))
    return frames


# ---- ring shear: a run folder's state as a full ring in LAMMPS, and the LAMMPS run back ----

KIND_TYPES = {0: 1, 1: 2, 2: 3}  # the bulk engine's kinds (mobile, glued, glued rotating) as LAMMPS atom types
RING_WALL_NAMES = ("floor", "inner_cylinder", "outer_cylinder")  # fix wall/mesocontact ring's walls, the bulk's order
RING_WALLS = len(RING_WALL_NAMES)


class RingExport:
    """What `export_ring` wrote: ``folder``, ``deck`` and ``data`` (paths), ``copies`` of the
    wedge, ``atoms``, ``steps`` and ``output_steps`` (the dump interval)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return "RingExport(" + ", ".join(f"{k}={v!r}" for k, v in self.__dict__.items()) + ")"


def _rotate(a, angle):
    c, s = np.cos(angle), np.sin(angle)
    out = a.copy()
    out[:, 0] = c * a[:, 0] - s * a[:, 1]
    out[:, 1] = s * a[:, 0] + c * a[:, 1]
    return out


def export_ring(run_folder, out, run_time=None, output_interval=None, include=None):
    """A LAMMPS input deck and data file that continue a ring-shear run as a full ring.

    The state is the run folder's checkpoint (a settled filling: ``mesocontact ringshear ...
    --time 0`` settles and stops), its periodic wedge of angle Theta replicated 2 pi/Theta times
    about the axis: the wedge's periodic images are exactly its rotated copies, so the copies
    close into a seamless ring (LAMMPS has no rotating periodic images; contact histories start
    afresh). Atom types: 1 mobile, 2 glued at rest, 3 glued and turning (``fix move rotate`` at
    Omega); the smooth walls behind the glued particles are ``fix wall/mesocontact ring`` (the
    bulk engine's floor, inner and outer cylinder); the law is the run's, as ``pair_coeff``
    words. Dumps every `output_interval` [s]: ``dump.atoms`` (id type x v omega radius mass),
    ``dump.contacts`` (ids of both atoms, the force on the first, the normal force, the overlap:
    compute pair/local) and ``dump.walls`` (the atoms touching a wall: per wall the force on the
    atom, the branch to the wall surface, the overlap and the normal force: the wall fix's
    per-atom array), read back by `ring_snapshots`.

    Parameters
    ----------
    run_folder : path
        A ring-shear run folder (config.toml, checkpoint.bin).
    out : path
        The folder to write in.lammps, data.lammps, setup.json (the run's, as a full ring) and
        source_config.toml (the run's config.toml) to.
    run_time, output_interval : float, optional
        Seconds of shearing in LAMMPS and between dumps [s] (default: the run's).
    include : path, optional
        The file that registers the pair style (default: this build's, `include_file`).

    Returns
    -------
    RingExport
    """
    import json

    from . import bulk, config

    ckpt = os.path.join(run_folder, "checkpoint.bin")
    cfg_path = os.path.join(run_folder, "config.toml")
    for p in (ckpt, cfg_path):
        if not os.path.exists(p):
            raise ValueError(f"export_ring: {run_folder} is not a ring-shear run folder ({p} missing)")
    setup = config.resolve(cfg_path).setup
    g = setup.geometry
    theta = g.wedge_angle
    copies = int(round(2.0 * np.pi / theta))
    if abs(copies * theta - 2.0 * np.pi) > 1e-9:
        raise ValueError(f"export_ring: 2 pi / wedge_angle = {2 * np.pi / theta:.6g} is not whole: copies of the "
                         f"{np.degrees(theta):.6g} deg wedge do not close a ring")
    inc = include or include_file()
    if inc is None:
        raise RuntimeError(available()[1])
    sim = bulk.Simulation.load(ckpt, threads=1)
    x, v, w, a, kind = sim.positions, sim.velocities, sim.spins, sim.radii, np.asarray(sim.kinds)
    xs = np.concatenate([_rotate(x, k * theta) for k in range(copies)])
    vs = np.concatenate([_rotate(v, k * theta) for k in range(copies)])
    ws = np.concatenate([_rotate(w, k * theta) for k in range(copies)])
    types = np.tile(np.vectorize(KIND_TYPES.get)(kind), copies)
    radii = np.tile(a, copies)
    os.makedirs(out, exist_ok=True)
    height = max(float(xs[:, 2].max()) + 20.0 * a.max(), 2.0 * setup.fill_height)
    box = ((-g.outer_radius - 4 * a.max(), g.outer_radius + 4 * a.max()),) * 2 + ((-4 * a.max(), height),)
    data = os.path.join(out, "data.lammps")
    write_data(data, xs, radii, setup.density, velocities=vs, spins=ws, types=types, box=box, ntypes=3)
    dt = setup.time_step
    run_time = setup.run_time if run_time is None else float(run_time)
    output_interval = setup.output_interval if output_interval is None else float(output_interval)
    if not (run_time > 0 and output_interval > 0):
        raise ValueError(f"export_ring: run_time = {run_time}, output_interval = {output_interval}: both must be > 0")
    steps = int(round(run_time / dt))
    every = min(max(1, int(round(output_interval / dt))), max(1, steps))
    gmag = float(setup.gravity)  # [m/s^2], along -z (the ring's axis)
    words = setup.law.words
    omega = g.rotation_rate
    wall_columns = " ".join(f"f_walls[{k}]" for k in range(1, 8 * RING_WALLS + 1))
    turn = "" if omega == 0 else (f"fix turn turning move rotate 0 0 0 0 0 1 {2 * np.pi / omega!r}\n")
    grav = "" if gmag == 0 else f"fix gravity mobile gravity {gmag!r} vector 0 0 -1\n"
    deck = f"""# {setup.name} as a full ring in LAMMPS: {copies} copies of the {np.degrees(theta):.6g} deg wedge of
# {os.path.abspath(run_folder)} at t = {sim.time:.6g} s (mesocontact.lammps.export_ring).
# mpirun -np N lmp -in in.lammps; then mesocontact.lammps.ring_snapshots(this folder) for cg.
{header(include=inc)}processors   * * 1
read_data    data.lammps
group        mobile type 1
group        fixed type 2
group        turning type 3
{pair_lines(setup.law)}
neighbor     {0.2 * float(a.mean())!r} bin
neigh_modify delay 0 every 1 check yes exclude type 2 2 exclude type 3 3 exclude type 2 3
fix          walls mobile wall/mesocontact ring {g.inner_radius!r} {g.outer_radius!r} {g.split_radius!r} {omega!r} law {words}
fix          integrate mobile nve/sphere
{grav}{turn}timestep     {dt!r}
compute      ids all property/local patom1 patom2
compute      pairs all pair/local dist p1 p2 p3 p4 p8
dump         atoms all custom {every} dump.atoms id type x y z vx vy vz omegax omegay omegaz radius mass
dump_modify  atoms sort id format float %.17g first yes
dump         contacts all local {every} dump.contacts c_ids[1] c_ids[2] c_pairs[2] c_pairs[3] c_pairs[4] c_pairs[5] c_pairs[6]
dump_modify  contacts format float %.17g first yes
dump         walls mobile custom {every} dump.walls id {wall_columns}
dump_modify  walls sort id format float %.17g first yes thresh f_walls[{8 * RING_WALLS + 1}] > 0
variable     torque equal f_walls[12]
compute      ppair all pressure NULL pair
thermo_style custom step time ke v_torque c_ppair[1] c_ppair[2] c_ppair[3] vol
thermo_modify format float %.17g
thermo       {every}
run          {steps}
write_restart end.restart
"""
    with _files.written(os.path.join(out, "in.lammps")) as f:
        f.write(deck)
    # the run's set-up as a full ring: what cg and the study measurement read (setup.json)
    with open(os.path.join(run_folder, "setup.json")) as f:
        sj = json.load(f)
    sj["geometry"]["wedge_angle"] = 2.0 * np.pi
    sj["run_time"], sj["output_interval"] = run_time, output_interval
    sj["why"] = (sj.get("why", "") + f" [LAMMPS: {copies} copies of the wedge as a full ring, "
                 f"from {os.path.abspath(run_folder)} at t = {sim.time:.6g} s]")
    with _files.written(os.path.join(out, "setup.json")) as f:
        json.dump(sj, f, indent=1)
    # the configuration it continues (mesocontact measure reads the law and the set-up from it)
    with open(cfg_path) as f:
        source = f.read()
    with _files.written(os.path.join(out, "source_config.toml")) as f:
        f.write(f"# the configuration of {os.path.abspath(run_folder)}, which this LAMMPS run continues from "
                f"t = {sim.time:.6g} s as a full ring\n" + source)
    return RingExport(folder=out, deck=os.path.join(out, "in.lammps"), data=data, copies=copies, atoms=len(xs),
                      steps=steps, output_steps=every, start_time=sim.time)


def bulk_simulation(frame, setup, wedge_angle=2.0 * np.pi, threads=0):
    """The bulk engine holding a LAMMPS ring's atoms: a `Frame` of ``dump.atoms`` (id type x v omega
    radius), on the ring of `setup` (a `bulk.RingShear`: the law, the geometry, the time step,
    density, gravity) with `wedge_angle` [rad] (2 pi: the full ring, the cell LAMMPS runs; pi or
    less: a periodic wedge, whose atoms the frame must hold). Atom types map back to the engine's
    kinds (KIND_TYPES). Returns a `bulk.Simulation` at t = 0."""
    from . import bulk

    kinds_of = {t: k for k, t in KIND_TYPES.items()}
    g = setup.geometry
    return bulk.Simulation(setup.law, bulk.Geometry("ring", inner_radius=g.inner_radius, outer_radius=g.outer_radius,
                                                    split_radius=g.split_radius, wedge_angle=wedge_angle,
                                                    rotation_rate=g.rotation_rate),
                           setup.time_step, frame.vectors("x", "y", "z"), frame["radius"], density=setup.density,
                           velocities=frame.vectors("vx", "vy", "vz"),
                           spins=frame.vectors("omegax", "omegay", "omegaz"),
                           kinds=[kinds_of[int(t)] for t in frame["type"]], gravity=(0, 0, -setup.gravity),
                           threads=threads)


def _read_local(path):
    """The frames of a ``dump local`` text file: a list of (step, (n, k) array)."""
    return [(step, rows) for step, _, _, rows in _dump_frames(path)]


def is_ring_folder(path):
    """Whether `path` is a LAMMPS ring run's folder (`export_ring`'s, after LAMMPS ran it)."""
    return os.path.isdir(path) and all(os.path.exists(os.path.join(path, f))
                                       for f in ("setup.json", "dump.atoms", "dump.contacts", "in.lammps"))


def ring_snapshots(folder, dt=None):
    """The snapshots of a LAMMPS ring run (`export_ring`'s folder, after LAMMPS ran it) as the
    snapshot dicts `mesocontact.cg.coarse_grain` and the study measurement take, one per dump
    step, the time counted from the start of the LAMMPS run.

    Contacts are the particle pairs with a force (compute pair/local): the force on
    the first, the branch vector first -> second, the overlap and the normal force; and, where the
    folder has ``dump.walls``, each atom's contacts with the smooth walls as the bulk engine lists
    them (second = -1 - wall, the branch from the centre to the wall surface), so that the stress
    near the walls is the bulk engine's. Without it (a deck from before the walls' dump) the walls'
    contacts are missing: the stress within a kernel width of the walls is then incomplete."""
    import json

    with open(os.path.join(folder, "setup.json")) as f:
        sj = json.load(f)
    dt = sj["time_step"] if dt is None else dt
    omega = sj["geometry"]["rotation_rate"]
    atoms = read_dump(os.path.join(folder, "dump.atoms"))
    local = {s: r for s, r in _read_local(os.path.join(folder, "dump.contacts"))}
    wpath = os.path.join(folder, "dump.walls")
    walls = {s: (names, rows) for s, _, names, rows in _dump_frames(wpath)} if os.path.exists(wpath) else None
    first = atoms[0].step
    kinds = {t: k for k, t in KIND_TYPES.items()}
    out = []
    for fr in atoms:
        ids = fr["id"].astype(np.int64)
        n = len(ids)
        index = np.full(int(ids.max()) + 1, -1, dtype=np.int64)
        index[ids] = np.arange(n)
        x = fr.vectors("x", "y", "z")
        part = np.zeros(n, dtype=[("position", "f8", 3), ("velocity", "f8", 3), ("spin", "f8", 3), ("radius", "f8"),
                                  ("density", "f8"), ("kind", "u1"), ("id", "u4")])
        part["position"], part["velocity"] = x, fr.vectors("vx", "vy", "vz")
        part["spin"] = fr.vectors("omegax", "omegay", "omegaz")
        part["radius"] = fr["radius"]
        part["density"] = fr["mass"] / (4.0 / 3.0 * np.pi * fr["radius"] ** 3)
        part["kind"] = np.vectorize(kinds.get)(fr["type"].astype(int))
        part["id"] = ids - 1
        rows = local.get(fr.step, np.zeros((0, 7)))
        if len(rows):  # pair/local lists every pair in the cutoff
            rows = rows[_in_contact(rows[:, 6], rows[:, 5])]
        i, j = index[rows[:, 0].astype(np.int64)], index[rows[:, 1].astype(np.int64)]
        con = np.zeros(len(rows), dtype=[("first", "i8"), ("second", "i8"), ("force", "f8", 3), ("branch", "f8", 3),
                                         ("overlap", "f8"), ("normal_force", "f8")])
        con["first"], con["second"] = i, j
        con["force"] = rows[:, 2:5]
        con["branch"] = x[j] - x[i]
        con["overlap"], con["normal_force"] = rows[:, 6], rows[:, 5]
        if walls is not None:
            con = np.concatenate([con, _wall_contacts(walls.get(fr.step), index, con.dtype, fr.step)])
        out.append({"time": (fr.step - first) * dt, "rotation_rate": omega, "particles": part, "contacts": con,
                    "walls": list(RING_WALL_NAMES)})
    return out


def _in_contact(overlap, normal_force):
    """Which rows are contacts as the bulk engine lists them (its phase not apart): overlapping,
    or in an attractive range with a force."""
    return (overlap > 0.0) | (normal_force != 0.0)


def _wall_contacts(frame, index, dtype, step):
    """The wall contacts of one ``dump.walls`` frame (names, rows) as contact records (second =
    -1 - wall); ValueError where its columns are not the wall fix's per-atom array."""
    out = np.zeros(0, dtype=dtype)
    if frame is None:
        return out
    names, rows = frame
    want = ["id"] + [f"f_walls[{k}]" for k in range(1, 8 * RING_WALLS + 1)]
    if list(names) != want:
        raise ValueError(f"dump.walls at step {step}: columns {list(names)}, expected {want} (export_ring's)")
    if rows.size == 0:
        return out
    ids = rows[:, 0].astype(np.int64)
    parts = []
    for w in range(RING_WALLS):
        q = rows[:, 1 + 8 * w:1 + 8 * (w + 1)]
        on = _in_contact(q[:, 6], q[:, 7])
        c = np.zeros(int(on.sum()), dtype=dtype)
        c["first"], c["second"] = index[ids[on]], -1 - w
        c["force"], c["branch"] = q[on, 0:3], q[on, 3:6]
        c["overlap"], c["normal_force"] = q[on, 6], q[on, 7]
        parts.append(c)
    return np.concatenate(parts)
