"""The runs compare.py and fields.py read: the ci preset settled once by the bulk engine, then
sheared from that state by the bulk engine on its periodic wedge, on a periodic half ring and on
the full ring, and by LAMMPS (pair_style mesocontact, fix wall/mesocontact ring) on the full ring. Each run is
made once per folder and skipped where its output exists (delete the folder to redo it).
"""
import json
import os
import subprocess
import sys

import numpy as np

from mesocontact import bulk, config, lammps

PY = [sys.executable, "-m", "mesocontact"]


def settle(work, sets=()):
    """WORKDIR/settled: the ci preset (changed by the ringshear --set KEY=VALUE words `sets`) settled."""
    settled = os.path.join(work, "settled")
    if not os.path.exists(os.path.join(settled, "checkpoint.bin")):
        os.makedirs(work, exist_ok=True)
        subprocess.run(PY + ["ringshear", "--preset", "ci", "--time", "0", "--threads", "1", "--no-vtk", "--quiet",
                             "--out", settled] + [a for k in sets for a in ("--set", k)], check=True)
    return settled


def bulk_wedge(settled, folder, seconds):
    """The bulk engine on the preset's own periodic wedge, `seconds` of shearing from `settled`."""
    if not os.path.exists(os.path.join(folder, "profile.csv")):
        subprocess.run(["cp", "-r", settled, folder], check=True)
        subprocess.run(PY + ["ringshear", "--resume", "--out", folder, "--time", repr(seconds), "--threads", "1",
                             "--quiet"], check=True)
    return folder


def lammps_ring(settled, folder, seconds, interval, ranks=2, processors=None, newton=None, sort=None):
    """LAMMPS on the full ring (export_ring: the settled wedge's copies), `ranks` MPI ranks.
    `processors` ("1 2 1"), `newton` ("off") and `sort` ("500 0.0": atom_modify sort, how often
    LAMMPS reorders its atoms) replace the deck's: another domain split, force sum or atom order,
    the same physics: another realisation once the rounding has grown."""
    if not os.path.exists(os.path.join(folder, "end.restart")):
        e = lammps.export_ring(settled, folder, run_time=seconds, output_interval=interval)
        deck = open(e.deck).read()
        if sort is not None:
            deck = deck.replace("\natom_modify map array\n", f"\natom_modify map array sort {sort}\n", 1)
            if f"sort {sort}" not in deck:
                raise ValueError("lammps_ring: the deck has no 'atom_modify map array' line to add the sort to")
        for key, value in (("processors", processors), ("newton", newton)):
            if value is None:
                continue
            lines = deck.splitlines()
            at = [k for k, ln in enumerate(lines) if ln.split()[:1] == [key]]
            if len(at) != 1:
                raise ValueError(f"lammps_ring: the deck has {len(at)} '{key}' lines, expected 1")
            lines[at[0]] = f"{key} {value}"
            deck = "\n".join(lines) + "\n"
        with open(e.deck, "w") as f:
            f.write(deck)
        r = lammps.run(deck, ranks=ranks, folder=folder, timeout=6 * 3600)
        print(f"LAMMPS: {e.atoms} atoms, {e.steps} steps on {ranks} rank(s): {r.wall_seconds:.0f} s, "
              f"{r.rate():.3g} particle-steps/s")
        with open(os.path.join(folder, "wall_seconds"), "w") as f:
            f.write(f"{r.wall_seconds:.1f} s on {ranks} rank(s), {r.rate():.4g} particle-steps/s\n")
    return folder


def bulk_ring(settled, ring, folder, seconds, interval, span=np.pi, turn=0, threads=1):
    """The bulk engine on the part turn Theta <= phi < turn Theta + span of the exported state
    LAMMPS read (`ring`'s first dump frame), turned back by -turn Theta: span pi is the periodic
    half ring, span 2 pi the full ring (no images: the very cell LAMMPS runs). turn = 0 gives the
    same bits as LAMMPS's first copies; turn = 1 the same state but for the rounding of the
    rotation, another realisation once the rounding has grown. Its setup.json is the settled
    run's with wedge_angle = span; a finished folder of another span is refused, not reused."""
    if os.path.exists(os.path.join(folder, "done")):
        if not os.path.exists(os.path.join(folder, "setup.json")):
            raise ValueError(f"bulk_ring: {folder} is finished but has no setup.json (an older rings.py's): delete it to "
                             "redo the run")
        with open(os.path.join(folder, "setup.json")) as f:
            had = json.load(f)["geometry"]["wedge_angle"]
        if had != span:
            raise ValueError(f"bulk_ring: {folder} holds a ring of span {had!r} rad, not {span!r}: another run's folder")
    else:
        os.makedirs(os.path.join(folder, "snapshots"), exist_ok=True)
        rc = config.resolve(os.path.join(settled, "config.toml")).setup
        fr = lammps.read_dump(os.path.join(ring, "dump.atoms"))[0]
        start = turn * rc.geometry.wedge_angle
        part = np.mod(np.arctan2(fr["y"], fr["x"]) - start, 2 * np.pi) < span
        cols = {k: v[part] for k, v in fr.columns.items()}
        if turn:
            c, s = np.cos(-start), np.sin(-start)
            for a, b in (("x", "y"), ("vx", "vy"), ("omegax", "omegay")):
                cols[a], cols[b] = c * cols[a] - s * cols[b], s * cols[a] + c * cols[b]
            phi = np.mod(np.arctan2(cols["y"], cols["x"]), 2 * np.pi)
            if span < 2 * np.pi and not np.all(phi < span):  # a centre turned onto the edge by the rounding
                raise ValueError(f"bulk_ring: a centre at phi = {phi.max():.17g} after the turn, outside [0, {span:g})")
        sim = lammps.bulk_simulation(lammps.Frame(fr.step, fr.box, cols), rc, wedge_angle=span, threads=threads)
        every = int(round(interval / rc.time_step))
        for k in range(1, int(round(seconds / interval)) + 1):
            sim.step(every)
            sim.write_snapshot(os.path.join(folder, "snapshots", f"snap_{k:06d}.bin"))
        with open(os.path.join(settled, "setup.json")) as f:
            sj = json.load(f)
        sj["geometry"]["wedge_angle"] = span
        with open(os.path.join(folder, "setup.json"), "w") as f:
            json.dump(sj, f, indent=1)
        with open(os.path.join(folder, "done"), "w") as f:
            f.write(f"{seconds} s\n")
    return folder


def bulk_snapshots(folder, t_min=-np.inf, t0=0.0):
    """A bulk run's snapshots at shearing time (snapshot time - t0) > t_min."""
    d = os.path.join(folder, "snapshots")
    snaps = [bulk.read_snapshot(os.path.join(d, f)) for f in sorted(os.listdir(d))]
    return [s for s in snaps if s["time"] - t0 > t_min - 1e-9]


def ring_snapshots(folder, t_min=-np.inf):
    """A LAMMPS ring run's snapshots at shearing time > t_min."""
    return [s for s in lammps.ring_snapshots(folder) if s["time"] > t_min - 1e-9]
