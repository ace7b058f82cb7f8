"""The files a run writes, read without the engine: snapshots (``read_snapshot``), VTK points
(``read_vtu``) and checkpoints (``read_checkpoint``); layouts in bulk/README.md. The package's
leaf: it imports nothing of mesocontact, so every other module may read run files through it.
"""
import re
import zlib

import numpy as np

__all__ = ["read_snapshot", "read_vtu", "read_checkpoint", "between_mobile", "MAX_WALLS", "PARTICLE_DTYPE",
           "CONTACT_DTYPE", "MOBILE"]

# A snapshot's records (read_snapshot's "particles" and "contacts" arrays; bulk/README.md).
PARTICLE_DTYPE = np.dtype([("position", "<f8", 3), ("velocity", "<f8", 3), ("spin", "<f8", 3), ("radius", "<f8"),
                           ("density", "<f8"), ("kind", "u1"), ("id", "<u4")])
CONTACT_DTYPE = np.dtype([("first", "<i8"), ("second", "<i8"), ("force", "<f8", 3), ("branch", "<f8", 3),
                          ("overlap", "<f8"), ("normal_force", "<f8")])


MAX_WALLS = 1003  # the geometry's three and at most 1000 planes (bulk::Config::planes)
MOBILE = 0  # a particle's kind: 0 mobile, 1 glued, 2 glued rotating (bulk/README.md, "Output formats")


def between_mobile(particles, contacts):
    """Which contacts (a boolean mask) join two mobile particles: not a wall (second = -1 - w) and
    neither end glued. ``particles``, ``contacts``: a snapshot's arrays (`read_snapshot`)."""
    first, second = np.asarray(contacts["first"]), np.asarray(contacts["second"])
    kind = np.asarray(particles["kind"])
    to_particle = second >= 0
    return to_particle & (kind[first] == MOBILE) & (kind[np.where(to_particle, second, 0)] == MOBILE)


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
    need = head + n * PARTICLE_DTYPE.itemsize + nc * CONTACT_DTYPE.itemsize + trailer
    if need != len(data):
        raise ValueError(f"{path} claims {n} particles and {nc} contacts ({need} bytes) but holds {len(data)} bytes")
    if version >= 2 and zlib.crc32(data[:-4]) != int(np.frombuffer(data[-4:], "<u4")[0]):
        raise ValueError(f"{path} is corrupt: its CRC-32 checksum does not match")
    particles = np.frombuffer(data, dtype=PARTICLE_DTYPE, count=n, offset=head).copy()
    contacts = np.frombuffer(data, dtype=CONTACT_DTYPE, count=nc, offset=head + n * PARTICLE_DTYPE.itemsize).copy()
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
