"""The bulk DEM and the split-bottom ring shear cell (thesis ch. 2, 4-6; bulk/README.md).

    >>> from mesocontact import bulk
    >>> setup = bulk.preset("ci")             # or "demo", "thesis", "quarter"; print(setup.why)
    >>> summary = bulk.run(setup, "out-ci", quiet=True)
    >>> summary["r"], summary["omega"]       # omega = <v_phi>/(r Omega) across the cell

The engine takes its forces from the contact laws of mesocontact (the same C++
definitions the collision integrators use). Simulation gives numpy copies of the
particle arrays; read_snapshot reads the binary snapshots that run() writes.
"""
import argparse
import os
import sys

import numpy as np

from . import _files

from ._core.bulk import (ContactLaw, Geometry, PlanarWall, RingShear, Simulation, WallState, check, preset,  # noqa: F401
                         preset_names, run, settle_speed_limit)

__all__ = ["ContactLaw", "Geometry", "RingShear", "Simulation", "check", "preset", "preset_names", "run", "settle_speed_limit", "read_snapshot",
           "angular_velocity_profile", "plot_profile", "plot_snapshot", "main"]

_PARTICLE = np.dtype([("position", "<f8", 3), ("velocity", "<f8", 3), ("spin", "<f8", 3), ("radius", "<f8"),
                      ("density", "<f8"), ("kind", "u1"), ("id", "<u4")])
_CONTACT = np.dtype([("first", "<i8"), ("second", "<i8"), ("force", "<f8", 3), ("branch", "<f8", 3),
                     ("overlap", "<f8"), ("normal_force", "<f8")])


MAX_WALLS = 1003  # the geometry's three and at most 1000 planes (bulk::Config::planes)


def read_snapshot(path):
    """A snapshot written by Simulation.write_snapshot / run(): a dict with time, rotation_rate,
    particles (structured array: position, velocity, spin, radius, density, kind, id) and contacts
    (first, second, force on first, branch vector first->second, overlap, normal_force; walls as
    second = -1 - w for wall slot w) and walls (the walls' names by slot, walls[w]: version 3 files
    name them, Simulation.wall_names; versions 1 and 2 had the ring's floor, inner_cylinder and
    outer_cylinder). Layout: bulk/README.md.

    A header whose counts the file cannot hold, or (version 2) a CRC-32 that does not match, is
    refused with ValueError before anything is allocated, and so are values no run writes (a
    non-finite or non-positive radius, an unknown kind, a contact with a particle that is not
    there); a missing file raises FileNotFoundError.
    """
    import zlib

    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 44 or data[:8] != b"MESOSNAP":
        raise ValueError(f"{path} is not a mesocontact snapshot")
    version = int(np.frombuffer(data[8:12], "<u4")[0])
    if version not in (1, 2, 3):
        raise ValueError(f"{path}: snapshot version {version} is not supported")
    t, omega = np.frombuffer(data[12:28], "<f8")
    n, nc = (int(x) for x in np.frombuffer(data[28:44], "<u8"))
    head, walls = 44, ["floor", "inner_cylinder", "outer_cylinder"]
    if version >= 3:  # the walls' names: u32 count, each u16 length + bytes
        if len(data) < 48 or int(np.frombuffer(data[44:48], "<u4")[0]) > MAX_WALLS:
            raise ValueError(f"{path}: its wall table is missing or claims more than {MAX_WALLS} walls")
        walls, head = [], 48
        for _ in range(int(np.frombuffer(data[44:48], "<u4")[0])):
            if head + 2 > len(data) or head + 2 + int(np.frombuffer(data[head:head + 2], "<u2")[0]) > len(data):
                raise ValueError(f"{path}: its wall table runs past the end of the file")
            length = int(np.frombuffer(data[head:head + 2], "<u2")[0])
            walls.append(data[head + 2:head + 2 + length].decode("utf-8", "replace"))
            head += 2 + length
    trailer = 4 if version >= 2 else 0
    need = head + n * _PARTICLE.itemsize + nc * _CONTACT.itemsize + trailer
    if need != len(data):
        raise ValueError(f"{path} claims {n} particles and {nc} contacts ({need} bytes) but holds {len(data)} bytes")
    if version >= 2 and zlib.crc32(data[:-4]) != int(np.frombuffer(data[-4:], "<u4")[0]):
        raise ValueError(f"{path} is corrupt: its CRC-32 checksum does not match")
    particles = np.frombuffer(data, dtype=_PARTICLE, count=n, offset=head).copy()
    contacts = np.frombuffer(data, dtype=_CONTACT, count=nc, offset=head + n * _PARTICLE.itemsize).copy()
    # the values, as the C++ reader checks them
    bad = np.flatnonzero(particles["kind"] > 2)
    if bad.size:
        raise ValueError(f"{path}: particle {bad[0]} has kind {particles['kind'][bad[0]]}, not 0, 1 or 2")
    for f in ("position", "velocity", "spin"):
        bad = np.flatnonzero(~np.isfinite(particles[f]).all(axis=1))
        if bad.size:
            raise ValueError(f"{path}: particle {bad[0]} has a non-finite {f}")
    for f, unit in (("radius", "m"), ("density", "kg/m^3")):
        bad = np.flatnonzero(~(np.isfinite(particles[f]) & (particles[f] > 0)))
        if bad.size:
            raise ValueError(f"{path}: particle {bad[0]} has {f} {particles[f][bad[0]]} {unit} (must be finite and > 0)")
    bad = np.flatnonzero((contacts["first"] < 0) | (contacts["first"] >= n) | (contacts["second"] < -len(walls))
                         | (contacts["second"] >= n))
    if bad.size:
        c = contacts[bad[0]]
        raise ValueError(f"{path}: contact {bad[0]} refers to particles {c['first']}, {c['second']} of {n}")
    finite = np.isfinite(contacts["force"]).all(axis=1) & np.isfinite(contacts["branch"]).all(axis=1)
    finite &= np.isfinite(contacts["overlap"]) & np.isfinite(contacts["normal_force"])
    bad = np.flatnonzero(~finite)
    if bad.size:
        raise ValueError(f"{path}: contact {bad[0]} has a non-finite force, branch or overlap")
    return {"time": float(t), "rotation_rate": float(omega), "particles": particles, "contacts": contacts,
            "walls": walls}


def read_vtu(path):
    """A VTK file written by Simulation.write_vtu: a dict of numpy arrays, ``position`` (N, 3) [m]
    and each point-data array by its name (``radius`` [m], ``velocity`` (N, 3) [m/s], ``kind``, ...).
    ValueError for a file that is not one of these (layout: bulk/README.md)."""
    import re

    with open(path) as f:
        text = f.read()
    m = re.search(r'<Piece NumberOfPoints="(\d+)"', text)
    if not text.startswith("<?xml") or m is None:
        raise ValueError(f"{path} is not a VTK unstructured grid written by mesocontact")
    n = int(m.group(1))
    out = {}
    for head, body in re.findall(r"<DataArray([^>]*)>(.*?)</DataArray>", text, flags=re.S):
        name = re.search(r'Name="([^"]+)"', head)
        comps = re.search(r'NumberOfComponents="(\d+)"', head)
        key = name.group(1) if name else "position"
        if key in ("connectivity", "offsets", "types"):
            continue
        values = np.array(body.split(), dtype=float)
        k = int(comps.group(1)) if comps else 1
        if values.size != n * k:
            raise ValueError(f"{path}: {key} holds {values.size} values, not {n} x {k}")
        out[key] = values.reshape(n, k) if k > 1 else values
    if "position" not in out:
        raise ValueError(f"{path} has no points")
    return out


def read_checkpoint(path):
    """The contents of a checkpoint (Simulation.save, a run's checkpoint.bin), read independently
    of the engine: (keys, sections) with the run by name and coefficients as text keys
    ("law.normal", "law.normal.k1", "geometry.kind", "time", "history", ...) and the named
    sections as numpy arrays (particles.position as (n, 3), pair.history as (pairs, fields), ...).
    Layout: bulk/README.md, "Checkpoints". ValueError for a damaged file.
    """
    import zlib

    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 24 or data[:8] != b"MESOCKPT":
        raise ValueError(f"{path} is not a mesocontact checkpoint")
    version = int(np.frombuffer(data[8:12], "<u4")[0])
    if version != 4:
        raise ValueError(f"{path}: checkpoint format version {version}; this reader reads version 4")
    if zlib.crc32(data[:-4]) != int(np.frombuffer(data[-4:], "<u4")[0]):
        raise ValueError(f"{path} is corrupt: its CRC-32 checksum does not match")
    end = len(data) - 4
    n = int(np.frombuffer(data[12:20], "<u8")[0])
    if n > end - 20:
        raise ValueError(f"{path}: text length {n} beyond the file")
    keys = dict(line.split(" = ", 1) for line in data[20:20 + n].decode().splitlines())
    at, sections = 20 + n, {}
    types = {b"d": "<f8", b"I": "<u4", b"B": "u1", b"b": "i1"}
    while at < end:
        ln = int(np.frombuffer(data[at:at + 4], "<u4")[0])
        name = data[at + 4:at + 4 + ln].decode()
        t = types.get(data[at + 4 + ln:at + 5 + ln])
        if t is None:
            raise ValueError(f"{path}: section {name!r} has an unknown type")
        count = int(np.frombuffer(data[at + 5 + ln:at + 13 + ln], "<u8")[0])
        size = np.dtype(t).itemsize
        if count * size > end - (at + 13 + ln):
            raise ValueError(f"{path}: section {name!r} runs beyond the file")
        a = np.frombuffer(data, t, count, at + 13 + ln).copy()
        fields = len(keys.get("history", "").split(",")) if keys.get("history") else 0
        if name.endswith(("position", "velocity", "spin", "spring", "force", "torque")) and not name.endswith("normal_force"):
            a = a.reshape(-1, 3)
        elif name.endswith("history") and fields:
            a = a.reshape(-1, fields)
        sections[name] = a
        at += 13 + ln + count * size
    return keys, sections


def angular_velocity_profile(snapshots, r_edges, z_range=None):
    """omega(r) = w / Omega of the mobile particles over snapshots, w the mass-weighted angular
    velocity sum m (v_phi / r) / sum m in bins of r (the Heaviside kernel of mesocontact.cg).

    Parameters
    ----------
    snapshots : list of snapshot dicts (read_snapshot) or paths
    r_edges : array_like
        Equally spaced bin edges [m].
    z_range : (z0, z1), optional
        Heights [m] to include (default all).

    Returns
    -------
    (r_centres, omega) : arrays; omega NaN in empty bins.
    """
    from . import cg

    r_edges = np.asarray(r_edges, float)
    if r_edges.ndim != 1 or r_edges.size < 2 or not np.allclose(np.diff(r_edges), r_edges[1] - r_edges[0], rtol=1e-9):
        raise ValueError("r_edges must be at least two equally spaced bin edges")
    snaps = [read_snapshot(s) if isinstance(s, (str, os.PathLike)) else s for s in snapshots]
    if not snaps:
        raise ValueError("angular_velocity_profile needs at least one snapshot")
    if z_range is None:
        z = np.concatenate([s["particles"]["position"][:, 2] for s in snaps])
        z_range = (z.min() - 1.0, z.max() + 1.0)
    omega = snaps[-1]["rotation_rate"] or 1.0
    opts = cg.Options(coordinates="rz", kernel="heaviside", rotation_rate=omega,
                      axes=((r_edges[0], r_edges[-1], r_edges.size - 1), (z_range[0], z_range[1], 1)))
    total = cg.sums(snaps[0], opts)[1]
    for s in snaps[1:]:
        total.add(cg.sums(s, opts)[1])
    return opts.grid()["r"], cg.derive(total, opts)["omega"]


def plot_profile(r, omega, split_radius, path=None, title="", ax=None):
    """omega(r) with the split marked and an erf fit (eq. 2.1).

    Parameters
    ----------
    r, omega : array_like
        Radii [m] and scaled angular velocity [-].
    split_radius : float
        R_s [m].
    path : str, optional
        Also save the figure there (PNG).
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.pyplot as plt

    r, omega = np.asarray(r), np.asarray(omega)
    ok = np.isfinite(omega)
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4))
    ax.plot(r[ok] * 1e3, omega[ok], "ko", ms=4, label="DEM, all heights (mass-weighted)")
    try:
        from .cg import erf_profile, fit_profile

        popt, _ = fit_profile(r[ok], omega[ok], p0=(0.5, 0.5, split_radius, 0.01))
        xx = np.linspace(r[ok].min(), r[ok].max(), 300)
        ax.plot(xx * 1e3, erf_profile(xx, *popt), "b-",
                label=f"erf fit (eq. 2.1): $R_c$ = {popt[2]*1e3:.1f} mm, $W$ = {popt[3]*1e3:.1f} mm")
    except Exception:  # noqa: BLE001 - the fit is decoration; the data are plotted regardless
        pass
    ax.axvline(split_radius * 1e3, color="r", lw=0.8, label=f"split of the bottom, $R_s$ = {split_radius * 1e3:.0f} mm")
    ax.set_xlabel("$r$ [mm]")
    ax.set_ylabel(r"$\omega = \langle v_\phi\rangle/(r\Omega)$")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8)
    if path is not None:
        ax.figure.tight_layout()
        _files.save_figure(ax.figure, path, dpi=110)
    return ax


def main(argv=None):
    from . import config

    ap = argparse.ArgumentParser(prog="mesocontact ringshear",
                                 description="Split-bottom ring shear: settle a preset's filling, then shear it. "
                                             "Any field can be changed from a config file or --set (--keys lists "
                                             "them with units and ranges). The run folder holds one run: setup.json, "
                                             "config.toml (the resolved configuration, every flag included), "
                                             "snapshots/, vtk/ (snapshots.pvd for ParaView), timeseries.csv, "
                                             "run.log, profile.csv and .png, checkpoint.bin.")
    ap.add_argument("config", nargs="?", help="TOML or JSON config: a preset and the fields it changes (default: the "
                                              "preset alone; with --resume, the run folder's config.toml)")
    ap.add_argument("--preset", choices=preset_names(), help="the preset to start from (default: the config's, "
                                                             "else demo)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="change a field, e.g. --set law.mu=0.3 --set fill_height=0.03 --set geometry.wedge_angle=30deg "
                         "(dotted for geometry.*, law.*; --keys lists them)")
    ap.add_argument("--out", help="the run folder (default ringshear-<preset>)")
    ap.add_argument("--time", type=float, metavar="SECONDS",
                    help="seconds of shearing, >= 0: the same as --set run_time=SECONDS (default: the config's)")
    ap.add_argument("--threads", type=int, metavar="N",
                    help="threads, >= 0 (0: all cores): the same as --set threads=N (default: the config's, else 0)")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--resume", nargs="?", const="", default=None, metavar="CHECKPOINT",
                   help="continue the folder's run from its checkpoint (default OUT/checkpoint.bin); the same set-up, "
                        "--time may extend it")
    g.add_argument("--overwrite", action="store_true", help="clear a non-empty run folder first (default: refused)")
    ap.add_argument("--no-vtk", action="store_true", help="no VTK files: the same as --set vtk=false")
    ap.add_argument("--quiet", action="store_true", help="no progress line or log on the terminal (run.log still is "
                                                         "written)")
    ap.add_argument("--list", action="store_true", help="print the presets and their reasons")
    ap.add_argument("--keys", action="store_true", help="print every config key with its unit, meaning and valid "
                                                        "range, and stop")
    ap.add_argument("--print-config", action="store_true", help="print the resolved configuration (TOML, units as "
                                                                "comments) and stop")
    a = ap.parse_args(argv)
    if a.list:
        for n in preset_names():
            print(f"{n}: {preset(n).why}\n")
        return 0
    if a.keys:
        print(config.describe_keys(), end="")
        return 0
    source = a.config
    if a.resume is not None and source is None and not a.preset and a.out:
        recorded = os.path.join(a.out, "config.toml")
        if os.path.exists(recorded):
            source = recorded  # the folder's own run
    # the flags are --set keys: one validation, and the recorded configuration holds them
    sets = list(a.set) + ([f"preset={a.preset}"] if a.preset else [])
    if a.time is not None:
        sets.append(f"run_time={a.time!r}")
    if a.threads is not None:
        sets.append(f"threads={a.threads}")
    if a.no_vtk:
        sets.append("vtk=false")
    rc = config.resolve(source, sets)
    if a.print_config:
        print(rc.to_toml(units=True), end="")
        return 0
    setup = rc.setup
    out = a.out or f"ringshear-{rc.preset}"
    resume = "" if a.resume is None else (a.resume or os.path.join(out, "checkpoint.bin"))
    if resume and not os.path.exists(resume):
        raise FileNotFoundError(f"--resume: no checkpoint {resume} to continue from")
    record = (f"# the resolved configuration of this run (every flag included); rerun with: mesocontact ringshear "
              f"{os.path.join(out, 'config.toml')} --out NEW_FOLDER\n" + rc.to_toml(units=True))
    s = run(setup, out, threads=rc.threads, vtk=rc.vtk, resume=resume, quiet=a.quiet, overwrite=a.overwrite,
            records={"config.toml": record})
    import matplotlib
    matplotlib.use("Agg")  # the command line draws to files
    import matplotlib.pyplot as plt

    ax = plot_profile(s["r"], s["omega"], setup.geometry.split_radius, os.path.join(out, "profile.png"),
                      f"{setup.name}: scaled angular velocity, second half of the shearing")
    plt.close(ax.figure)
    print(f"{'stopped' if s['interrupted'] else 'done'}: t = {s['simulated_time']:.4g} s, {s['steps']} steps, "
          f"{s['particle_steps_per_second']:.3g} particle-steps/s; {out}/profile.png, {out}/profile.csv, "
          f"{out}/timeseries.csv, {out}/config.toml, checkpoint {s['checkpoint']}")
    return 130 if s["interrupted"] else 0


def plot_snapshot(snapshot, path=None, title="", axes=None):
    """Top view (x, y) and the (r, z) cross-section of a snapshot, coloured by the scaled
    angular velocity v_phi/(r Omega) of each particle (glued particles grey).

    Parameters
    ----------
    snapshot : dict
        From read_snapshot.
    path : str, optional
        Also save the figure there (PNG).
    axes : (Axes, Axes), optional
        Where to draw the top view and the section.

    Returns
    -------
    (Axes, Axes)
    """
    import matplotlib.pyplot as plt

    p = snapshot["particles"]
    x, v = p["position"], p["velocity"]
    r = np.hypot(x[:, 0], x[:, 1])
    om = snapshot["rotation_rate"] or 1.0
    w = (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0]) / r ** 2 / om
    mobile = p["kind"] == 0
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1, 1.3]})
    a, b = axes
    fig = a.figure
    s = (p["radius"] / p["radius"].max()) ** 2 * 6
    a.scatter(x[~mobile, 0] * 1e3, x[~mobile, 1] * 1e3, s=s[~mobile], c="0.7")
    sc = a.scatter(x[mobile, 0] * 1e3, x[mobile, 1] * 1e3, s=s[mobile], c=w[mobile], cmap="viridis", vmin=0, vmax=1)
    a.set_aspect("equal")
    a.set_xlabel("$x$ [mm]"), a.set_ylabel("$y$ [mm]")
    a.set_title("top view", fontsize=9)
    b.scatter(r[~mobile] * 1e3, x[~mobile, 2] * 1e3, s=s[~mobile], c="0.7")
    b.scatter(r[mobile] * 1e3, x[mobile, 2] * 1e3, s=s[mobile], c=w[mobile], cmap="viridis", vmin=0, vmax=1)
    b.set_xlabel("$r$ [mm]"), b.set_ylabel("$z$ [mm]")
    b.set_title("all azimuths: r-z section", fontsize=9)
    fig.colorbar(sc, ax=[a, b], label=r"$v_\phi/(r\Omega)$ (glued particles grey)")
    fig.suptitle(title or f"t = {snapshot['time']:.3f} s", fontsize=10)
    if path is not None:
        _files.save_figure(fig, path, dpi=110)
    return a, b
