"""The coarse-grained fields (thesis sec. 2.3.2): their units and meanings, the grid options, the
sources a field is summed from (run folders, snapshot files and dicts, a live Simulation), the
kernel sums of one snapshot and the fields derived from them, and the xarray Dataset."""
import glob
import json
import math
import os
from dataclasses import dataclass

import numpy as np

from .._core import cg as _cg


sphere_volume_in_ring_cell = np.vectorize(_cg.sphere_volume_in_ring_cell, otypes=[float])
sphere_volume_in_ring_cell.__doc__ = """Exact volume [m^3] of a sphere (centre r_c, z_c; radius a) inside the ring cell
r1 <= r <= r2, z1 <= z <= z2 over all azimuths (element-wise)."""
sphere_volume_in_slab = np.vectorize(_cg.sphere_volume_in_slab, otypes=[float])
sphere_volume_in_slab.__doc__ = "Exact volume [m^3] of a sphere (centre z_c, radius a) inside the slab z1 <= z <= z2."

# Each field's unit and meaning, from the C++ tables (bulk/coarse_graining.hpp: derived_fields,
# sum_fields); "samples" is the sums' count per snapshot (`derive`).
UNITS = {f["name"]: f["unit"] for f in _cg.derived_fields()} | {"samples": "1"}
_MEANING = {f["name"]: f["meaning"] for f in _cg.derived_fields()} | {
    "samples": next(f["meaning"] for f in _cg.sum_fields() if f["name"] == "samples") + ", per snapshot"}


@dataclass(frozen=True)
class Options:
    """What and where to coarse-grain.

    Parameters
    ----------
    coordinates : {"rz", "z", "xyz"}
        "rz": averaged over the azimuth (the ring; cylindrical components), "z": averaged over
        x and y of a box, "xyz": full 3-D.
    kernel : {"gauss", "lucy", "heaviside"}
        Gaussian (cut off smoothly at ``cutoff`` widths: value, slope and curvature vanish there),
        Lucy polynomial, or bins (the grid's cells).
    width : float
        Kernel width w [m]: the Gaussian's w (its standard deviation is 0.87 w at the default
        cut-off 3 w), Lucy's standard deviation along each coordinate.
    axes : tuple of (min, max, n)
        The grid: n points at the cell centres of [min, max] per coordinate [m].
    wedge_angle : float
        Theta [rad] of the periodic wedge (rz).
    area : float
        x-y area [m^2] (z).
    rotation_rate : float
        Omega [rad/s]; omega = V_phi / (r Omega).
    min_samples : int
        Points with fewer mobile particle centres in the kernel's support are masked (NaN).
    normal_stiffness, mean_diameter, particle_density : float
        kn [N/m], <d> [m], rho_p [kg/m^3] for p* and I (0: those fields are NaN).
    threads : int
        OpenMP threads (0: all cores; small snapshots use one). The same count gives the same result.
    method : {"automatic", "direct", "mesh"}
        How the Gaussian's sums are evaluated. "direct" visits every grid point in each
        particle's support; "mesh" deposits particles, branch nodes and wall contacts on a lattice
        of spacing ``width / mesh_resolution`` (cubic Lagrange weights) and convolves it axis by
        axis: the exact coarse-graining with the kernel's cubic interpolant (mass and centre of
        mass conserved), within 2e-5 (values) and 8e-5 (gradients) of each field's largest
        magnitude at resolution 6, some 50 times faster. "automatic": mesh for the Gaussian in
        rz and xyz, direct otherwise.
    mesh_resolution : int
        Lattice nodes per width for the mesh method (2 to 64).
    """
    coordinates: str = "rz"
    kernel: str = "gauss"
    width: float = 0.0
    axes: tuple = ()
    cutoff: float = 3.0
    wedge_angle: float = 2 * math.pi
    area: float = 0.0
    rotation_rate: float = 0.0
    min_samples: int = 1
    normal_stiffness: float = 0.0
    mean_diameter: float = 0.0
    particle_density: float = 0.0
    threads: int = 0
    method: str = "automatic"
    mesh_resolution: int = 6

    def core(self):
        """The compiled options (validated: ValueError naming the value and the rule)."""
        return _cg.Options(self.coordinates, self.kernel, float(self.width), float(self.cutoff),
                           [_cg.Axis(float(a), float(b), int(n)) for a, b, n in self.axes], float(self.wedge_angle),
                           float(self.area), float(self.rotation_rate), int(self.min_samples),
                           float(self.normal_stiffness), float(self.mean_diameter), float(self.particle_density),
                           int(self.threads), str(self.method), int(self.mesh_resolution))

    @property
    def axis_names(self):
        return {"rz": ("r", "z"), "z": ("z",), "xyz": ("x", "y", "z")}[self.coordinates]

    @property
    def components(self):
        return ("r", "phi", "z") if self.coordinates == "rz" else ("x", "y", "z")

    def grid(self):
        """The grid points of each axis, {name: array} [m]."""
        return {nm: (np.arange(n) + 0.5) * (b - a) / n + a for nm, (a, b, n) in zip(self.axis_names, self.axes)}


def _setup_dict(setup):
    """A set-up as setup.json's dict: a bulk.RingShear (its `to_json`), a setup.json dict or a path to it."""
    if setup is None:
        return None
    if isinstance(setup, dict):
        return setup
    if isinstance(setup, (str, os.PathLike)):
        with open(setup) as f:
            return json.load(f)
    return json.loads(setup.to_json())


def _mean_diameter(setup):
    # radii uniform in [a/sqrt 2, sqrt 2 a]: <d> = 2 a (sqrt 2 + 1/sqrt 2)/2
    return setup["mean_radius"] * (math.sqrt(2) + 1 / math.sqrt(2))


def _length(x, d):
    """A length [m], or a string "2d" meaning two mean diameters."""
    if isinstance(x, str):
        if not x.endswith("d"):
            raise ValueError(f"a length is a number [m] or a multiple of the mean diameter like '2d', got {x!r}")
        if d is None:
            raise ValueError(f"{x!r} needs the mean diameter: pass setup= or mean_diameter=")
        return float(x[:-1] or 1) * d
    return float(x)



def _loading_stiffness(law):
    """k or k1 [N/m] of a setup.json's law (null for Hertz: 0, no p* scale); setup.json files
    written before the law's parameter table name it "k"."""
    k = law.get("loading_stiffness", law.get("k"))
    return float(k) if k is not None and k == k else 0.0

def options(setup=None, *, coordinates="rz", kernel="gauss", width="1d", cutoff=3.0, r=None, z=None, x=None, y=None,
            spacing=None, wedge_angle=None, area=None, rotation_rate=None, min_samples=1, normal_stiffness=None,
            mean_diameter=None, particle_density=None, threads=0, method="automatic", mesh_resolution=6):
    """Options for a ring-shear set-up, defaults from the set-up.

    Parameters
    ----------
    setup : bulk.RingShear, dict or path to setup.json, optional
        Supplies the wedge angle, Omega, kn, <d>, rho_p, the x-y area of "z" coordinates (the
        wedge's floor) and the default grid: r over [R_i, R_o], z over [0, 1.3 H], points
        ``spacing`` apart.
    width : float or str
        Kernel width [m], or "2d" for two mean diameters (default one).
    r, z, x, y : (min, max, n), optional
        Axes [m]; override the defaults.
    spacing : float or str, optional
        Default grid spacing [m] (default width / 2; for heaviside the width itself).
    Other parameters as in `Options`; an explicit value overrides the set-up's.

    Returns
    -------
    Options
    """
    s = _setup_dict(setup)
    d = mean_diameter if mean_diameter is not None else (_mean_diameter(s) if s else None)
    w = _length(width, d)
    if kernel != "heaviside" and not (w > 0):
        raise ValueError(f"the kernel width must be > 0 [m], got {w}")
    h = _length(spacing, d) if spacing is not None else (w if kernel == "heaviside" else w / 2)
    if not (h > 0):
        raise ValueError(f"the grid spacing must be > 0 [m], got {h}")

    def axis(given, lo, hi, name):
        if given is not None:
            if len(given) != 3:
                raise ValueError(f"axis {name} is (min, max, n), got {given!r}")
            return (float(given[0]), float(given[1]), int(given[2]))
        if lo is None:
            raise ValueError(f"axis {name} needs (min, max, n) when no set-up gives its range")
        return (lo, hi, max(1, int(round((hi - lo) / h))))

    g = s["geometry"] if s else {}
    top = 1.3 * s["fill_height"] if s else None
    if coordinates == "rz":
        axes = (axis(r, g.get("inner_radius"), g.get("outer_radius"), "r"), axis(z, 0.0 if s else None, top, "z"))
    elif coordinates == "z":
        axes = (axis(z, 0.0 if s else None, top, "z"),)
    elif coordinates == "xyz":
        axes = (axis(x, None, None, "x"), axis(y, None, None, "y"), axis(z, 0.0 if s else None, top, "z"))
    else:
        raise ValueError(f"coordinates must be 'rz', 'z' or 'xyz', got {coordinates!r}")
    o = Options(coordinates=coordinates, kernel=kernel, width=w if kernel != "heaviside" else 0.0, axes=axes,
                cutoff=cutoff,
                wedge_angle=wedge_angle if wedge_angle is not None else (g.get("wedge_angle") or 2 * math.pi),
                # z in the ring: the wedge's annular floor, Theta/2 (R_o^2 - R_i^2), is the x-y area
                area=area if area is not None else (0.5 * g["wedge_angle"] * (g["outer_radius"] ** 2 - g["inner_radius"] ** 2)
                                                    if coordinates == "z" and g.get("wedge_angle") else 0.0),
                rotation_rate=rotation_rate if rotation_rate is not None else g.get("rotation_rate", 0.0),
                min_samples=min_samples,
                normal_stiffness=normal_stiffness if normal_stiffness is not None else (_loading_stiffness(s["law"]) if s else 0.0),
                mean_diameter=d or 0.0,
                particle_density=particle_density if particle_density is not None else (s["density"] if s else 0.0),
                threads=threads, method=method, mesh_resolution=mesh_resolution)
    o.core()  # validate now
    return o


# ---- sources: a live Simulation, snapshot dicts, snapshot files, run folders ----

def snapshots_of(source):
    """The snapshots a source stands for, in time order: a list of items that `sums` takes.

    A run folder gives its ``snapshots/*.bin``, a LAMMPS ring run's folder (``mesocontact
    export-lammps``, after lmp ran it) its dumps as snapshot dicts (`mesocontact.lammps.ring_snapshots`);
    a file, a snapshot dict (bulk.read_snapshot) or a live ``bulk.Simulation`` stands for itself; a
    list is flattened. Missing paths raise FileNotFoundError.
    """
    if isinstance(source, (list, tuple)):
        out = []
        for s in source:
            out += snapshots_of(s)
        return out
    if isinstance(source, (str, os.PathLike)):
        p = os.fspath(source)
        if os.path.isdir(p):
            files = sorted(glob.glob(os.path.join(p, "snapshots", "*.bin"))) or sorted(glob.glob(os.path.join(p, "*.bin")))
            if not files:
                from .. import lammps  # on demand: the cg reads bulk runs without it

                if lammps.is_ring_folder(p):
                    return lammps.ring_snapshots(p)
                raise FileNotFoundError(f"{p} holds no snapshots (snapshots/*.bin)")
            return files
        if not os.path.exists(p):
            raise FileNotFoundError(p)
        return [p]
    return [source]


def snapshot_time(item):
    """The time [s] of a snapshot (a file: read from its header alone), a snapshot dict or a live
    Simulation."""
    if isinstance(item, (str, os.PathLike)):
        with open(item, "rb") as f:
            head = f.read(20)
        if len(head) < 20 or head[:8] != b"MESOSNAP":
            raise ValueError(f"{os.fspath(item)} is not a mesocontact snapshot")
        return float(np.frombuffer(head[12:20], "<f8")[0])
    if isinstance(item, dict):
        return float(item["time"])
    return float(item.time)


def snapshots_in(items, window):
    """The snapshots (items of `snapshots_of`) whose times lie in ``window`` (t0, t1) [s], chosen
    by their header times before any is read whole; ValueError when none does."""
    stamps = [snapshot_time(it) for it in items]
    chosen = [it for it, t in zip(items, stamps) if window[0] <= t <= window[1]]
    if not chosen:
        raise ValueError(f"the window {window[0]:.4g}-{window[1]:.4g} s: no snapshot lies in it; the snapshots span "
                         f"{min(stamps):.4g}-{max(stamps):.4g} s")
    return chosen


def setup_of(source):
    """The path of the ``setup.json`` beside a source (a run folder, or a snapshot file in its
    ``snapshots/``), or None when there is none."""
    src = source[0] if isinstance(source, (list, tuple)) and source else source
    if isinstance(src, (str, os.PathLike)):
        p = os.fspath(src)
        for cand in (os.path.join(p, "setup.json"), os.path.join(os.path.dirname(p), "..", "setup.json")):
            if os.path.isfile(cand):
                return cand
    return None


def sums(item, opts):
    """(time [s], kernel sums) of one snapshot: a file path, a snapshot dict or a live Simulation."""
    core = opts.core() if isinstance(opts, Options) else opts
    if isinstance(item, (str, os.PathLike)):
        if not os.path.exists(item):
            raise FileNotFoundError(item)
        t, s = _cg.coarse_grain_file(os.fspath(item), core)
        return t, s
    if isinstance(item, dict):
        p, c = item["particles"], item["contacts"]
        s = _cg.coarse_grain_arrays(float(item["time"]), p["position"], p["velocity"], p["radius"], p["density"],
                                    p["kind"].astype(np.int64), c["first"], c["second"], c["force"], c["branch"],
                                    c["overlap"], core)
        return float(item["time"]), s
    return float(item.time), _cg.coarse_grain_simulation(item, core)


def derive(s, opts):
    """Derived fields (dict of arrays shaped like the grid) of kernel sums."""
    core = opts.core() if isinstance(opts, Options) else opts
    f = _cg.derive(s, core)
    f["samples"] = np.asarray(s.samples) / s.weight
    return f



def _dataset(fields, opts, times=None, attrs=None):
    import xarray as xr

    names = opts.axis_names
    shape = tuple(n for _, _, n in opts.axes)
    comp = list(opts.components)
    lead = ("time",) if times is not None else ()
    coords = {k: v for k, v in opts.grid().items()}
    coords.update({"i": comp, "j": comp, "k": [1, 2, 3]})
    if times is not None:
        coords["time"] = np.asarray(times)
    data = {}
    for key, v in fields.items():
        v = np.asarray(v)
        nt = (v.shape[0],) if times is not None else ()
        per = v.shape[len(nt) + 1:]
        arr = v.reshape(nt + shape + per)
        if key.endswith("eigenvalues"):
            dims = names + ("k",)
        elif key.endswith("eigenvectors"):
            dims = names + ("i", "k")
        elif per == (3,):
            dims = names + ("i",)
        elif per == (3, 3):
            dims = names + ("i", "j")
        else:
            dims = names
        data[key] = (lead + dims, arr, {"units": UNITS.get(key, "1"), "long_name": _MEANING.get(key, key)})
    ds = xr.Dataset(data, coords=coords)
    for nm in names:
        ds[nm].attrs["units"] = "m"
    if times is not None:
        ds["time"].attrs["units"] = "s"
    ds.attrs.update({"coordinates": opts.coordinates, "kernel": opts.kernel, "width": opts.width,
                     "cutoff": opts.cutoff, "method": opts.core().resolved_method, "wedge_angle": opts.wedge_angle, "rotation_rate": opts.rotation_rate,
                     "mean_diameter": opts.mean_diameter, "normal_stiffness": opts.normal_stiffness,
                     "particle_density": opts.particle_density})
    ds.attrs.update(attrs or {})
    return ds
