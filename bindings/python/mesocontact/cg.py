"""Coarse-graining: continuum fields of bulk runs (the micro-macro transition, thesis sec. 2.3.2).

    >>> from mesocontact import bulk, cg
    >>> ds = cg.coarse_grain("out-demo", kernel="gauss", width="1d")   # a run folder: its snapshots, time-averaged
    >>> ds.friction.plot(x="r", y="z")                                 # mu = tau / p in (r, z)
    >>> band = cg.fit_band(ds)                                         # R_c(h), W(h) with uncertainties (eq. 2.1)

The fields come from the C++ component (bulk/coarse_graining.hpp): kernel sums over the
particles and contacts of each snapshot (density, momentum, volume fraction, kinetic and
contact stress along the branch vectors (eq. 2.7), fabric (eq. 2.8), analytic kernel gradients),
averaged over snapshots and turned into the derived fields (velocity, strain rate, eigen-
decompositions, p, tau, mu, F_v, F_dev, gamma_dot, I (2.4), p* (6.11)). Every field of the
returned ``xarray.Dataset`` carries its unit in ``attrs["units"]``; masked points (too few
particles) are NaN, never zero.

Conventions: stress counts compression positive (p = tr(sigma)/3 > 0); in (r, z) vectors and
tensors are in the local cylindrical basis (r, phi, z); the strain rate's first eigenvector
(smallest eigenvalue) is the compressive direction. Time modes: "average" (sums averaged over
the snapshots of a window, so that the kinetic stress is the fluctuation about the time-averaged
mean velocity), "resolved" (one field per snapshot) and "smoothed" (a Gaussian of width
``time_width`` in time around each snapshot).
"""
import glob
import json
import math
import os
from dataclasses import dataclass, field

import numpy as np

from . import _files
from ._core import cg as _cg
from .io import read_snapshot

__all__ = ["Options", "options", "coarse_grain", "sums", "derive", "snapshots_of", "BandFit", "fit_band", "fit_profile", "erf_profile",
           "SteadyWindow", "steady_start", "drift_threshold", "StretchedExponentialFit", "stretched_exponential_mle", "band_is_resolved",
           "surface_height", "snapshot_time", "snapshots_in", "PLATEAU_RANGE", "color_limits",
           "steady_window", "fit_surface_position", "fit_width_profile", "centre_profile", "fit_centre_profile", "PowerLawFit", "WidthProfileFit",
           "ContactNetwork", "contact_network", "stretched_exponential_fit", "plot_field", "write_csv", "write_vtk",
           "sphere_volume_in_ring_cell", "sphere_volume_in_slab", "UNITS"]

sphere_volume_in_ring_cell = np.vectorize(_cg.sphere_volume_in_ring_cell, otypes=[float])
sphere_volume_in_ring_cell.__doc__ = """Exact volume [m^3] of a sphere (centre r_c, z_c; radius a) inside the ring cell
r1 <= r <= r2, z1 <= z <= z2 over all azimuths (element-wise)."""
sphere_volume_in_slab = np.vectorize(_cg.sphere_volume_in_slab, otypes=[float])
sphere_volume_in_slab.__doc__ = "Exact volume [m^3] of a sphere (centre z_c, radius a) inside the slab z1 <= z <= z2."

UNITS = {
    "density": "kg/m^3", "volume_fraction": "1", "number_density": "1/m^3", "velocity": "m/s", "omega": "1",
    "kinetic_stress": "Pa", "contact_stress": "Pa", "stress": "Pa", "fabric": "1", "coordination": "1",
    "velocity_gradient": "1/s", "strain_rate": "1/s", "wall_force": "N/m^3", "stress_eigenvalues": "Pa",
    "stress_eigenvectors": "1", "fabric_eigenvalues": "1", "fabric_eigenvectors": "1", "strain_rate_eigenvalues": "1/s",
    "strain_rate_eigenvectors": "1", "pressure": "Pa", "shear_stress": "Pa", "friction": "1", "fabric_volumetric": "1",
    "fabric_deviatoric": "1", "shear_rate": "1/s", "inertial_number": "1", "p_star": "1", "samples": "1",
}
_MEANING = {
    "density": "rho = sum m phi", "volume_fraction": "nu = sum V_p phi", "number_density": "sum phi",
    "velocity": "V = momentum / rho", "omega": "V_phi / (r Omega), scaled angular velocity",
    "kinetic_stress": "sum m v v phi - rho V V", "contact_stress": "sum f (x) l along the branch (eq. 2.7)",
    "stress": "kinetic + contact stress, compression positive", "fabric": "sum V_p phi sum_c n n (eq. 2.8)",
    "coordination": "C = tr(F) / nu", "velocity_gradient": "L_ij = dV_i/dx_j", "strain_rate": "D = (L + L^T)/2",
    "wall_force": "force density of walls and glued particles on the material", "pressure": "p = tr(sigma)/3",
    "shear_stress": "tau = sigma_dev", "friction": "mu = tau / p", "fabric_volumetric": "F_v = tr(F)/3",
    "fabric_deviatoric": "F_dev", "shear_rate": "gamma_dot = sqrt(2 D':D')",
    "inertial_number": "I = gamma_dot <d> sqrt(rho_p / p) (eq. 2.4)", "p_star": "p* = p <d> / kn (eq. 6.11)",
}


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
    """A set-up as a dict: a bulk.RingShear, a setup.json dict or a path to it."""
    if setup is None:
        return None
    if isinstance(setup, dict):
        return setup
    if isinstance(setup, (str, os.PathLike)):
        with open(setup) as f:
            return json.load(f)
    g, law = setup.geometry, setup.law
    return {"name": setup.name, "geometry": {"inner_radius": g.inner_radius, "outer_radius": g.outer_radius,
                                             "split_radius": g.split_radius, "wedge_angle": g.wedge_angle,
                                             "rotation_rate": g.rotation_rate},
            "law": {"normal": law.normal_name, "parameters": dict(law.normal.parameters), "loading_stiffness": law.k,
                    "mu": law.mu}, "mean_radius": setup.mean_radius,
            "density": setup.density, "fill_height": setup.fill_height}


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

    A run folder gives its ``snapshots/*.bin``; a file, a snapshot dict (bulk.read_snapshot) or a
    live ``bulk.Simulation`` stands for itself; a list is flattened. Missing paths raise
    FileNotFoundError.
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


def _setup_of(source):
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


from .progress import Progress as _Progress  # noqa: E402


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


def coarse_grain(source, opts=None, *, time="average", window=None, time_width=None, quiet=False, setup=None, **kw):
    """Continuum fields of a run, a snapshot or a live simulation, as an xarray Dataset.

    Parameters
    ----------
    source : path, snapshot dict, bulk.Simulation, or a list of them
        A run folder (its snapshots/*.bin and setup.json), snapshot files, read_snapshot() dicts,
        or a live Simulation (its current state).
    opts : Options, optional
        Built by `options` from ``setup`` (default: the run folder's setup.json) and ``**kw``
        (``kernel``, ``width``, ``r``, ``z``, ...) when not given.
    time : {"average", "resolved", "smoothed"}
        Average the sums over the snapshots in ``window``; keep one field per snapshot; or
        average with a Gaussian of standard deviation ``time_width`` [s] about each snapshot.
    window : (t0, t1) or "steady", optional
        Snapshot times [s] to use (default all). "steady": the window `steady_window` finds.
    quiet : bool
        No progress bar.

    Returns
    -------
    xarray.Dataset
        Fields on the grid (dims ``r, z`` or ``z`` or ``x, y, z``; ``i, j`` tensor components;
        ``time`` unless averaged), each with ``units``; ``attrs["times"]`` the snapshot times used.
    """
    if time not in ("average", "resolved", "smoothed"):
        raise ValueError(f"time must be 'average', 'resolved' or 'smoothed', got {time!r}")
    if opts is None:
        opts = options(setup if setup is not None else _setup_of(source), **kw)
    elif kw:
        raise ValueError(f"pass either opts or keyword options, not both ({sorted(kw)})")
    core = opts.core()
    items = snapshots_of(source)
    if window == "steady":
        window = steady_window(items, opts, quiet=quiet).window
    if window is not None:
        items = snapshots_in(items, window)
    prog = _Progress(len(items), "coarse-graining", quiet)
    times, per = [], []
    for it in items:
        t, s = sums(it, core)
        prog.step()
        times.append(t)
        per.append(s)
    attrs = {"times": np.asarray(times), "snapshots": len(times)}
    if time == "average":
        total = _cg.Sums(per[0].points)
        for s in per:
            total.add(s)
        return _dataset(derive(total, core), opts, attrs=attrs)
    if time == "resolved":
        fs = [derive(s, core) for s in per]
    else:
        if not (time_width and time_width > 0):
            raise ValueError(f"time='smoothed' needs time_width > 0 [s], got {time_width}")
        tt = np.asarray(times)
        fs = []
        for t in tt:
            w = np.exp(-0.5 * ((tt - t) / time_width) ** 2)
            total = _cg.Sums(per[0].points)
            for wk, s in zip(w, per):
                if wk > 1e-12:
                    total.add(s, float(wk))
            fs.append(derive(total, core))
    stacked = {k: np.stack([f[k] for f in fs]) for k in fs[0]}
    return _dataset(stacked, opts, times=times, attrs=attrs)


# ---- the shear band (sec. 2.1.1, 5.3.1) ----

@dataclass
class BandFit:
    """omega(r) = A1 + A2 erf((r - R_c)/W) fitted at each height (eq. 2.1, 5.4).

    Attributes (arrays over ``z`` [m]): ``centre`` R_c [m], ``width`` W [m], ``a1``, ``a2`` and
    their one-sigma errors ``centre_err``, ``width_err``, ...; ``ok`` where the fit is a band: it
    converged, lies below the free surface, has its centre inside the data's range, a resolved
    width and plateaus A1 -+ A2 of a scaled angular velocity (`band_is_resolved`). NaN where no
    fit was possible. ``surface`` [m]: the free surface's height (`surface_height`), NaN when
    not known.
    """
    z: np.ndarray
    centre: np.ndarray
    width: np.ndarray
    a1: np.ndarray
    a2: np.ndarray
    centre_err: np.ndarray
    width_err: np.ndarray
    a1_err: np.ndarray
    a2_err: np.ndarray
    ok: np.ndarray
    surface: float = float("nan")

    def __repr__(self):
        k = np.flatnonzero(self.ok)
        top = (f"top fitted height z = {self.z[k[-1]]:.4g} m: R_c = {self.centre[k[-1]]:.4g} m, "
               f"W = {self.width[k[-1]]:.3g} m" if k.size else "no height fitted")
        surf = f"; surface at {self.surface:.4g} m" if np.isfinite(self.surface) else ""
        return f"BandFit({k.size} of {self.z.size} heights; {top}{surf})"


# The plateaus of a band's erf fit, A1 - A2 inside and A1 + A2 outside, are scaled angular
# velocities: 0 standing, 1 rotating with the outer wall. A fit whose plateau lies beyond
# this margin of [0, 1] extrapolates an erf through noise (a cell above the surface); its step
# 2 A2 must be at least 0.2.
PLATEAU_RANGE = (-0.2, 1.2)
MIN_STEP = 0.2


def band_is_resolved(params, errors, r_min, r_max):
    """Whether an erf fit (A1, A2, R_c, W) and its errors describe a band: finite errors, the
    centre inside [r_min, r_max], a width below that range with errors below the width, and the
    plateaus A1 -+ A2 inside `PLATEAU_RANGE` with a step 2 A2 of at least `MIN_STEP`."""
    a1, a2, rc, w = params
    lo, hi = PLATEAU_RANGE
    return bool(np.all(np.isfinite(errors)) and r_min < rc < r_max and w < r_max - r_min and errors[2] < w
                and errors[3] < w and 2 * a2 >= MIN_STEP and lo <= a1 - a2 <= hi and lo <= a1 + a2 <= hi)


def surface_height(ds):
    """The free surface's height H_s [m] from a coarse-grained volume fraction: the highest z
    where the r-averaged volume fraction is above half its median over the lower half of the
    packing. ``ds``: an (r, z) or z Dataset with ``volume_fraction``, time-averaged."""
    nu = np.asarray(ds["volume_fraction"].values, float)
    if nu.ndim == 2:
        with np.errstate(all="ignore"):
            nu = np.array([np.nanmean(c) if np.isfinite(c).any() else np.nan for c in nu.T])
    elif nu.ndim != 1:
        raise ValueError(f"surface_height needs a time-averaged (r, z) or z field, got dims {ds['volume_fraction'].dims}")
    return _surface_of_profile(ds["z"].values, nu)


def _surface_of_profile(z, nu):
    """`surface_height` of a volume-fraction profile nu(z) [m]."""
    fin = np.flatnonzero(np.isfinite(nu) & (nu > 0))
    if not fin.size:
        raise ValueError("surface_height: the volume fraction is empty everywhere")
    bulk = np.nanmedian(nu[fin[: max(1, fin.size // 2)]])
    return float(z[np.flatnonzero(np.nan_to_num(nu) > 0.5 * bulk).max()])


def erf_profile(r, a1, a2, rc, w):
    """omega(r) = A1 + A2 erf((r - R_c)/W) (eq. 2.1, 5.4); r, R_c, W [m], element-wise."""
    from scipy.special import erf
    return a1 + a2 * erf((np.asarray(r, float) - rc) / w)


def fit_profile(r, omega, sigma=None, p0=None, fix_amplitudes=False):
    """Least-squares erf fit of one profile omega(r) (eq. 2.1).

    Parameters
    ----------
    r, omega : array_like
        Radii [m] and scaled angular velocity [-]; NaN entries are ignored.
    sigma : array_like, optional
        Standard errors of omega (absolute); default: unweighted, errors scaled by the residuals.
    fix_amplitudes : bool
        Fit only R_c and W with A1 = A2 = 1/2 (the non-cohesive form).

    Returns
    -------
    (params, errors) : tuple of arrays (A1, A2, R_c [m], W [m]) and their one-sigma errors.
    """
    import warnings
    from scipy.optimize import OptimizeWarning, curve_fit

    r, omega = np.asarray(r, float), np.asarray(omega, float)
    ok = np.isfinite(omega) & np.isfinite(r)
    if sigma is not None:
        sigma = np.asarray(sigma, float)
        ok &= np.isfinite(sigma) & (sigma > 0)
    r, omega = r[ok], omega[ok]
    sg = sigma[ok] if sigma is not None else None
    if r.size < 5:
        raise ValueError(f"an erf fit needs at least 5 finite points, got {r.size}")
    if p0 is None:
        # the centre where omega crosses its mid value; the width a tenth of the range
        mid = 0.5 * (omega.min() + omega.max())
        rc0 = r[np.argmin(np.abs(omega - mid))]
        p0 = (0.5, 0.5, rc0, 0.1 * (r.max() - r.min()))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OptimizeWarning)
        if fix_amplitudes:
            popt, pcov = curve_fit(lambda x, rc, w: erf_profile(x, 0.5, 0.5, rc, w), r, omega, p0=p0[2:], sigma=sg,
                                   absolute_sigma=sg is not None, maxfev=20000)
            popt = np.r_[0.5, 0.5, popt]
            err = np.r_[0.0, 0.0, np.sqrt(np.diag(pcov))]
        else:
            popt, pcov = curve_fit(erf_profile, r, omega, p0=p0, sigma=sg, absolute_sigma=sg is not None, maxfev=20000)
            err = np.sqrt(np.diag(pcov))
    popt[3] = abs(popt[3])
    return popt, err


def fit_band(ds, fix_amplitudes=False, min_points=6, surface=None):
    """The band's centre R_c(z) and width W(z) from the omega field of an (r, z) Dataset.

    Parameters
    ----------
    ds : xarray.Dataset
        From `coarse_grain` in "rz" coordinates, time-averaged.
    fix_amplitudes : bool
        A1 = A2 = 1/2 (eq. 2.1) instead of free amplitudes (eq. 5.4).
    surface : float, optional
        The free surface's height [m]; heights above it are not fitted. Default: `surface_height`
        of the Dataset's volume fraction.

    Returns
    -------
    BandFit
    """
    om = np.asarray(ds["omega"].values)
    r, z = np.asarray(ds["r"].values), np.asarray(ds["z"].values)
    if om.ndim != 2:
        raise ValueError("fit_band needs a time-averaged (r, z) field")
    if surface is None:
        surface = surface_height(ds) if "volume_fraction" in ds else float("inf")
    n = z.size
    out = {k: np.full(n, np.nan) for k in ("centre", "width", "a1", "a2", "centre_err", "width_err", "a1_err", "a2_err")}
    okm = np.zeros(n, bool)
    for k in range(n):
        prof = om[:, k]
        if np.isfinite(prof).sum() < min_points or not z[k] <= surface:
            continue
        try:
            p, e = fit_profile(r, prof, fix_amplitudes=fix_amplitudes)
        except (RuntimeError, ValueError):
            continue
        out["a1"][k], out["a2"][k], out["centre"][k], out["width"][k] = p
        out["a1_err"][k], out["a2_err"][k], out["centre_err"][k], out["width_err"][k] = e
        rr = r[np.isfinite(prof)]
        okm[k] = band_is_resolved(p, e, rr.min(), rr.max())
    return BandFit(z=z, ok=okm, surface=float(surface) if np.isfinite(surface) else float("nan"), **out)


@dataclass
class SteadyWindow:
    """The snapshots over which the band no longer moves: ``window`` (t0, t1) [s], and the band
    centre and width in each height slab and block of snapshots (``centre``, ``width`` and their
    errors, arrays (slab, block) [m]; ``times`` the blocks' mid times [s], ``heights`` the
    slabs' mid heights [m]) from which it was chosen; ``surface`` [m] the packing's height;
    ``threshold`` the drift test's number of standard errors."""
    window: tuple
    times: np.ndarray
    centre: np.ndarray
    width: np.ndarray
    centre_err: np.ndarray
    width_err: np.ndarray
    steady: bool
    heights: np.ndarray = None
    surface: float = float("nan")
    threshold: float = float("nan")

    def __repr__(self):
        return (f"SteadyWindow(window=({self.window[0]:.4g}, {self.window[1]:.4g}) s, steady={self.steady}, "
                f"{self.times.size} blocks, {1 if self.centre.ndim == 1 else self.centre.shape[0]} height slab(s))")


def drift_threshold(series, false_alarm=0.05):
    """The number of standard errors beyond which a slope (or an outlying block) counts, so that
    ``series`` steady series together raise a false alarm with probability ``false_alarm``
    (two-sided normal quantile with Bonferroni's correction: 2.24 for 2 series, 2.64 for 6)."""
    from scipy.stats import norm

    return float(norm.isf(false_alarm / (2 * series)))


def _drifts(t, y, err, threshold):
    """Whether y(t) has a linear trend: the least-squares slope beyond ``threshold`` sigma,
    sigma from the scatter about the line (or the fit errors, when those are larger)."""
    tc = t - t.mean()
    slope = (tc @ (y - y.mean())) / (tc @ tc)
    resid = y - y.mean() - slope * tc
    var = max(resid @ resid / max(len(t) - 2, 1), float(np.mean(np.asarray(err) ** 2)))
    return abs(slope) > threshold * math.sqrt(var / (tc @ tc))


def _outlier(y, err, later, threshold):
    """Whether y lies more than ``threshold`` sigma from the mean of the later blocks, sigma from
    the later blocks' scatter and y's own error: a transient first block, which a trend test over
    many blocks misses."""
    spread = float(np.std(later, ddof=1)) if len(later) > 1 else 0.0
    return abs(y - float(np.mean(later))) > threshold * math.hypot(spread, err)


def steady_start(times, centre, centre_err, width, width_err, min_blocks=3, threshold=None):
    """The earliest block from which on the band no longer drifts: at every height, neither its
    centre nor its width has a linear trend over that block and all later ones (at least
    ``min_blocks`` of them), and the first of them lies within the threshold of the later
    blocks' mean. Only blocks with a resolved band (finite fit, errors below half its width)
    are judged: an unresolved block is unknown, not drift, so each height is judged on its
    resolved blocks of the window, which must be at least ``min_blocks`` and include the start
    block; a height resolved in fewer than ``min_blocks`` blocks of the whole run is not judged
    at all. None when no such window exists (a band resolved at no height is never steady).

    Parameters
    ----------
    times : array_like
        Block mid times [s].
    centre, centre_err, width, width_err : array_like
        Fitted band centre and width per block and their errors [m]: arrays (block,) for one
        height or (height, block).
    threshold : float, optional
        Standard errors of a drift (default `drift_threshold` of the 2 x heights series: a 5%
        false alarm over all of them).
    """
    t = np.asarray(times, float)
    c, ce, w, we = (np.atleast_2d(np.asarray(v, float)) for v in (centre, centre_err, width, width_err))
    if threshold is None:
        threshold = drift_threshold(2 * c.shape[0])
    with np.errstate(invalid="ignore"):
        resolved = (np.isfinite(c) & np.isfinite(w) & np.isfinite(ce) & np.isfinite(we) & (ce < 0.5 * w)
                    & (we < 0.5 * w))
    judged = [h for h in range(c.shape[0]) if resolved[h].sum() >= min_blocks]
    if not judged:
        return None
    for b in range(0, len(t) - min_blocks + 1):  # the earliest start whose window passes
        passes = True
        for h in judged:
            ok = np.flatnonzero(resolved[h, b:]) + b
            if ok.size < min_blocks or ok[0] != b:  # known at the start, and over enough blocks
                passes = False
                break
            if any(_drifts(t[ok], y[h, ok], e[h, ok], threshold) or _outlier(y[h, b], e[h, b], y[h, ok[1:]], threshold)
                   for y, e in ((c, ce), (w, we))):
                passes = False
                break
        if passes:
            return b
    return None


def _surface_of(items, opts):
    """The packing's height [m] over the snapshots ``items`` (`surface_height` of the volume
    fraction in z, exact sphere volumes in slabs half a diameter thick, all radii together)."""
    (r0, r1, _), (z0, z1, _) = opts.axes
    d = opts.mean_diameter or (z1 - z0) / 40
    nz = max(8, int(round((z1 - z0) / (0.5 * d))))
    prof = Options(**{**opts.__dict__, "axes": ((r0, r1, 1), (z0, z1, nz)), "kernel": "heaviside", "width": 0.0})
    core = prof.core()
    total = _cg.Sums(nz)
    for it in items:
        total.add(sums(it, core)[1])
    return _surface_of_profile(prof.grid()["z"], np.asarray(derive(total, core)["volume_fraction"]).reshape(-1))


def steady_window(source, opts=None, blocks=None, slabs=3, quiet=True, **kw):
    """Choose the steady window from the data: the band's centre and width in ``slabs`` height
    slabs between 0.15 and 0.95 of the packing's height (the bulk's band and the surface's are
    told apart: the surface's settles last), fitted in consecutive blocks of snapshots; the
    window starts at the first block from which on none of them drifts (`steady_start`: no
    linear trend and no outlying first block beyond `drift_threshold` over at least three
    blocks). Fluctuations of the band about a fixed place do not count as drift. ``steady`` is
    False, and the window is the last block, when even the last three blocks drift. ``blocks``:
    default one per three snapshots (at least 8), so that a transient of a few output intervals
    is resolved (a demo run's band narrows over its first 0.3 s of shearing).

    Returns
    -------
    SteadyWindow
    """
    items = snapshots_of(source)
    if len(items) < 2:
        raise ValueError(f"a steady window needs at least 2 snapshots, got {len(items)}")
    if opts is None:
        opts = options(_setup_of(source), **kw)
    if opts.coordinates != "rz":
        raise ValueError(f"steady_window needs (r, z) options, got coordinates={opts.coordinates!r}")
    surface = _surface_of(items[-max(1, len(items) // 4):], opts)
    (r0, r1, nr), _ = opts.axes
    one = Options(**{**opts.__dict__, "axes": ((r0, r1, nr), (0.15 * surface, 0.95 * surface, slabs)),
                     "kernel": "heaviside", "width": 0.0})
    core = one.core()
    r = one.grid()["r"]
    nb = max(2, min(blocks or max(8, len(items) // 3), len(items)))
    edges = np.linspace(0, len(items), nb + 1).astype(int)
    t = []
    fits = np.full((4, slabs, nb), np.nan)  # centre, width, their errors
    for b in range(nb):
        total, tt = _cg.Sums(int(nr) * slabs), []
        for it in items[edges[b]:edges[b + 1]]:
            ti, s = sums(it, core)
            total.add(s)
            tt.append(ti)
        om = np.asarray(derive(total, core)["omega"]).reshape(int(nr), slabs)
        for h in range(slabs):
            try:
                p, e = fit_profile(r, om[:, h])
            except (RuntimeError, ValueError):
                p, e = [np.nan] * 4, [np.inf] * 4
            fits[:, h, b] = p[2], p[3], e[2], e[3]
        t.append((tt[0], tt[-1]))
    mid = np.asarray([0.5 * (a + b) for a, b in t])
    threshold = drift_threshold(2 * slabs)
    start = steady_start(mid, fits[0], fits[2], fits[1], fits[3], min_blocks=min(3, nb), threshold=threshold)
    steady = start is not None
    start = start if steady else nb - 1
    return SteadyWindow(window=(t[start][0], t[-1][1]), times=mid, centre=fits[0], width=fits[1], centre_err=fits[2],
                        width_err=fits[3], steady=steady, heights=one.grid()["z"], surface=surface, threshold=threshold)


@dataclass
class PowerLawFit:
    """y = c x^exponent (log-log least squares with errors): ``c``, ``exponent``, their errors."""
    c: float
    exponent: float
    c_err: float
    exponent_err: float

    def __call__(self, x):
        return self.c * np.asarray(x, float) ** self.exponent


def fit_surface_position(H, centre, split_radius, exponent=None, centre_err=None):
    """Fit of the surface band position R_s - R_c = c H^alpha against the filling height
    (eq. 2.2: alpha = 5/2). With ``exponent`` given, only c is fitted.

    Parameters
    ----------
    H, centre : array_like
        Filling heights [m] and surface band centres R_c [m].
    split_radius : float
        R_s [m].
    exponent : float, optional
        alpha held at this value.
    centre_err : array_like, optional
        Standard errors of the centres [m]: a weighted fit whose errors are scaled by the Birge
        ratio sqrt(chi^2/dof) when the points scatter more than their errors allow; without them
        the errors come from the scatter alone.

    Returns
    -------
    PowerLawFit
    """
    from scipy.optimize import curve_fit

    H, y = np.asarray(H, float), split_radius - np.asarray(centre, float)
    if np.any(y <= 0) or np.any(H <= 0):
        raise ValueError("R_s - R_c and H must be positive for a power-law fit")
    if centre_err is not None:
        e = np.asarray(centre_err, float)
        if e.shape != y.shape or not (np.all(np.isfinite(e)) and np.all(e > 0)):
            raise ValueError(f"centre_err must be finite, positive and one per centre, got {e!r}")
    weighted = centre_err is not None
    dof = max(1, y.size - (1 if exponent is not None else 2))

    def birge(model, p, sigma):
        return max(1.0, math.sqrt(float(np.sum(((model - p) / sigma) ** 2)) / dof)) if weighted else 1.0

    if exponent is None:
        sl = e / y if weighted else None  # the error of ln(R_s - R_c)
        p, c = curve_fit(lambda x, a, b: a + b * x, np.log(H), np.log(y), sigma=sl, absolute_sigma=weighted)
        err = np.sqrt(np.diag(c)) * birge(np.log(y), p[0] + p[1] * np.log(H), sl)
        return PowerLawFit(c=math.exp(p[0]), exponent=p[1], c_err=math.exp(p[0]) * err[0], exponent_err=err[1])
    p, c = curve_fit(lambda x, a: a * x ** exponent, H, y, p0=(y.mean() / np.mean(H ** exponent),),
                     sigma=e if weighted else None, absolute_sigma=weighted)
    err = math.sqrt(c[0, 0]) * birge(y, p[0] * H ** exponent, e if weighted else None)
    return PowerLawFit(c=p[0], exponent=exponent, c_err=err, exponent_err=0.0)


def centre_profile(z, H, split_radius, beta):
    """The band centre r_c(z) [m] of Unger et al.'s narrow-band argument with the surface law
    R_s - R_c = R_s (H/R_s)^beta (eq. 2.2): the band above height z is the band of a layer H - z
    over a split at r_c(z), so r_c [1 - ((H - z)/r_c)^beta] = R_s [1 - (H/R_s)^beta] (our reading of
    eq. 5.5, whose form the OCR lost; beta = 2.5 without cohesion). Solved by bisection."""
    z = np.atleast_1d(np.asarray(z, float))
    target = split_radius * (1 - (H / split_radius) ** beta)
    out = np.empty_like(z)
    for k, zz in enumerate(z):
        lo, hi = target, split_radius  # f(r) = r [1 - ((H - z)/r)^beta] - target is increasing in r
        f = lambda r: r * (1 - (max(H - zz, 0.0) / r) ** beta) - target  # noqa: E731
        if f(hi) < 0:
            out[k] = np.nan
            continue
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
        out[k] = 0.5 * (lo + hi)
    return out


def fit_centre_profile(z, centre, H, split_radius, centre_err=None):
    """beta and its error from a least-squares fit of `centre_profile` to measured centres R_c(z)."""
    from scipy.optimize import curve_fit

    z, c = np.asarray(z, float), np.asarray(centre, float)
    ok = np.isfinite(c) & (z < H)
    if ok.sum() < 3:
        raise ValueError(f"the centre profile fit needs 3 heights below H, got {ok.sum()}")
    sg = None if centre_err is None else np.asarray(centre_err, float)[ok]
    p, cov = curve_fit(lambda x, b: centre_profile(x, H, split_radius, b), z[ok], c[ok], p0=(2.5,), sigma=sg,
                       bounds=(0.5, 10.0))
    return float(p[0]), float(math.sqrt(cov[0, 0]))


@dataclass
class WidthProfileFit:
    """W(h) = W_top [1 - (1 - h/H)^2]^gamma (eq. 2.3: gamma = 1/2; eq. 5.6)."""
    w_top: float
    gamma: float
    w_top_err: float
    gamma_err: float
    height: float

    def __call__(self, h):
        return self.w_top * (1 - (1 - np.asarray(h, float) / self.height) ** 2) ** self.gamma


def fit_width_profile(h, width, height, width_err=None):
    """Fit of W(h) = W_top [1 - (1 - h/H)^2]^gamma to band widths at heights h [m] for filling
    height H [m] (eq. 2.3, 5.6). Returns `WidthProfileFit`."""
    from scipy.optimize import curve_fit

    h, W = np.asarray(h, float), np.asarray(width, float)
    ok = np.isfinite(W) & (h > 0) & (h < height)
    sg = np.asarray(width_err, float)[ok] if width_err is not None else None
    if ok.sum() < 3:
        raise ValueError(f"the width profile fit needs 3 heights inside (0, H), got {ok.sum()}")
    f = lambda x, a, g: a * (1 - (1 - x / height) ** 2) ** g  # noqa: E731
    p, c = curve_fit(f, h[ok], W[ok], p0=(np.nanmax(W), 0.5), sigma=sg, absolute_sigma=sg is not None)
    e = np.sqrt(np.diag(c))
    return WidthProfileFit(w_top=p[0], gamma=p[1], w_top_err=e[0], gamma_err=e[1], height=height)


# ---- the contact network (ch. 4-5) ----

@dataclass
class ContactNetwork:
    """Contact-force statistics of the contacts inside the shear band.

    Attributes
    ----------
    mean_normal_force : float
        <f_n> [N] over the selected contacts.
    pdf_normal, pdf_tangential : (centres, density)
        Probability densities of f_n/<f_n> and f_t/<f_t> (<.> over all the band's contacts).
    pdf_normal_local : (centres, density)
        Probability density of f_n/<f_n>(p): each force over the mean normal force of its pressure
        bin (the bins of ``force_against_pressure``), the PDF at given pressure of figs. 5.12-5.13.
    pdf_by_direction : dict
        {"compressive", "tensile", "neutral"}: (centres, density) of f_n/<f_n> for contacts whose
        normal is within |n . e| > 0.9 of the strain rate's compressive (smallest eigenvalue) or
        tensile (largest) eigen-direction, or of the neutral one.
    strong_share_deviatoric, strong_share_fabric : float
        Share of the deviatoric stress and of the deviatoric fabric carried by the strong
        sub-network (f_n > <f_n>).
    counts : dict
        Number of contacts in each class.
    tail_fit : StretchedExponentialFit or None
        exp(-(f*/f0)^alpha) fitted to the tail f* > 1 of f* = f_n/<f_n>(p) (eq. 5.8, at given
        pressure as in fig. 5.14) by maximum likelihood (`stretched_exponential_mle`).
    bond_number : float
        Global Bond number Bo = f_max / <f> (eq. 5.3) when ``f_max`` was given, else NaN.
    mean_force_eq_5_7 : float
        Shaebani's <f> = 4 pi <a^2> p / (C nu) (eq. 5.7) at the contacts' positions, averaged
        over them [N]: compare with ``mean_normal_force``. p and nu are the coarse-grained fields
        at the contact; C is the number of contacts per particle (walls and glued particles
        included), the mean over the mobile particles nearest that grid cell in the snapshots:
        the count the derivation uses (N_c = C N/2), not the volume-weighted tr(F)/nu.
    force_against_pressure : (p, measured, eq_5_7)
        The contacts in pressure bins (equal counts): mean p [Pa], measured mean normal force [N]
        and eq. 5.7 [N] per bin (fig. 5.8).
    local_bond_number : LocalBondNumber or None
        The local Bond numbers of those pressure bins (sec. 5.2, appendix 5.A).
    tangential_by_direction : dict
        As ``pdf_by_direction`` for f_t/<f_t> (figs. 4.10, 4.12).
    sign_against_pressure : (p, mean_positive, mean_negative, fraction_positive, fraction_negative)
        In the same pressure bins: the mean repulsive (f_n > 0) and attractive (f_n < 0) normal
        force [N] and the fractions of the contacts that are so (figs. 5.9, 5.10); NaN where a bin
        has none of a sign.
    """
    mean_normal_force: float
    pdf_normal: tuple
    pdf_tangential: tuple
    pdf_by_direction: dict
    strong_share_deviatoric: float
    strong_share_fabric: float
    counts: dict
    tail_fit: object = None
    bond_number: float = float("nan")
    mean_force_eq_5_7: float = float("nan")
    force_against_pressure: tuple = ()
    local_bond_number: object = None
    tangential_by_direction: dict = field(default_factory=dict)
    sign_against_pressure: tuple = ()
    pdf_normal_local: tuple = ()

    def __repr__(self):
        return (f"ContactNetwork({self.counts.get('all', 0)} contacts, <f_n> = {self.mean_normal_force:.4g} N "
                f"(eq. 5.7: {self.mean_force_eq_5_7:.4g} N), strong share of the deviatoric stress "
                f"{self.strong_share_deviatoric:.3f}, Bo = {self.bond_number:.3g})")


@dataclass
class LocalBondNumber:
    """Local Bond numbers against the local pressure (thesis sec. 5.2 and appendix 5.A).

    Attributes
    ----------
    pressure : ndarray
        Mean local pressure p of each bin of contacts [Pa].
    mean_force : ndarray
        Measured mean normal force <f>(p) of the bin [N].
    max_attraction : ndarray
        The largest attraction reached in the bin [N] (0 when no contact pulls).
    simulation : ndarray
        Bo_l^s(p) = max_attraction / <f>(p): from the realised attractions.
    max_attraction_law : ndarray or None
        f_a(p) = kc d_min(d_max) with d_max = p A / k1 (eq. 5.9-5.11) [N]: the largest attraction
        the law allows after loading under p. A is the area per contact of eq. 5.7,
        4 pi <a^2> / (C nu) (the thesis leaves A "a representative area"; this choice makes p A
        Shaebani's mean force), so d_max = <f>_5.7 / k1. None without a law.
    analytical : ndarray or None
        Bo_l^a(p) = max_attraction_law / <f>(p).
    """
    pressure: np.ndarray
    mean_force: np.ndarray
    max_attraction: np.ndarray
    simulation: np.ndarray
    max_attraction_law: object = None
    analytical: object = None

    def __repr__(self):
        a = "" if self.analytical is None else f", analytical {np.nanmean(self.analytical):.3g}"
        return f"LocalBondNumber({len(self.pressure)} pressure bins, mean simulation {np.nanmean(self.simulation):.3g}{a})"


@dataclass
class StretchedExponentialFit:
    """P(f*) proportional to exp(-(f*/f0)^alpha) on the tail f* = f/<f> > 1 (eq. 5.8)."""
    f0: float
    alpha: float
    f0_err: float
    alpha_err: float
    amplitude: float

    def __call__(self, f):
        return self.amplitude * np.exp(-(np.asarray(f, float) / self.f0) ** self.alpha)


def stretched_exponential_fit(centres, density, f_min=1.0):
    """Fit of the PDF tail (f* > f_min) to A exp(-(f*/f0)^alpha), least squares on log P."""
    from scipy.optimize import curve_fit

    x, y = np.asarray(centres, float), np.asarray(density, float)
    ok = (x > f_min) & (y > 0) & np.isfinite(y)
    if ok.sum() < 4:
        raise ValueError(f"the tail fit needs 4 non-empty bins above f* = {f_min}, got {ok.sum()}")
    f = lambda u, la, f0, al: la - (u / f0) ** al  # noqa: E731
    p, c = curve_fit(f, x[ok], np.log(y[ok]), p0=(0.0, 1.4, 1.5), bounds=([-50, 1e-3, 0.1], [50, 100, 10]))
    e = np.sqrt(np.diag(c))
    return StretchedExponentialFit(f0=p[1], alpha=p[2], f0_err=e[1], alpha_err=e[2], amplitude=math.exp(p[0]))


def stretched_exponential_mle(forces, f_min=1.0):
    """Maximum-likelihood fit of the tail f* > f_min of a sample of normalised forces to
    P(f*) = A exp(-(f*/f0)^alpha) (eq. 5.8).

    Each force above ``f_min`` counts once: the likelihood of the truncated density
    exp(-(f/f0)^alpha) / Z, Z = (f0/alpha) Gamma(1/alpha, (f_min/f0)^alpha) (the upper
    incomplete gamma function), so the sparse far tail weighs what its few contacts weigh,
    not what the logarithm of a near-empty histogram bin would. Errors: the inverse of the
    observed information (the Hessian of the negative log-likelihood) at the optimum; for
    time-correlated samples they are lower bounds (block errors are the honest ones). ``A`` is
    the share of the sample above ``f_min`` over Z, so that ``fit(f)`` is the sample's density.

    Parameters
    ----------
    forces : array_like
        Normalised forces f* (e.g. f/<f>) [1]; non-finite values are ignored.
    f_min : float
        Start of the tail [1].
    """
    from scipy.optimize import minimize
    from scipy.special import gammaincc, gammaln

    v = np.asarray(forces, float).ravel()
    v = v[np.isfinite(v)]
    x = v[v > f_min]
    if x.size < 20:
        raise ValueError(f"the tail fit needs at least 20 forces above f* = {f_min}, got {x.size}")

    def nll(q):  # q = (ln f0, ln alpha)
        f0, al = math.exp(q[0]), math.exp(q[1])
        lz = math.log(f0 / al) + gammaln(1 / al) + math.log(max(gammaincc(1 / al, (f_min / f0) ** al), 1e-300))
        return float(np.sum((x / f0) ** al) + x.size * lz)

    r = minimize(nll, np.log([1.4, 1.5]), method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-10})
    if not r.success:
        raise RuntimeError(f"the tail likelihood did not converge: {r.message}")
    q = r.x
    h = 1e-4  # Hessian in (ln f0, ln alpha) by central differences
    hess = np.empty((2, 2))
    for i in range(2):
        for j in range(2):
            e_i, e_j = np.eye(2)[i] * h, np.eye(2)[j] * h
            hess[i, j] = (nll(q + e_i + e_j) - nll(q + e_i - e_j) - nll(q - e_i + e_j) + nll(q - e_i - e_j)) / (4 * h * h)
    f0, al = math.exp(q[0]), math.exp(q[1])
    try:
        cov = np.linalg.inv(hess)
        f0_err, al_err = f0 * math.sqrt(cov[0, 0]), al * math.sqrt(cov[1, 1])  # d exp(q) = exp(q) dq
    except (np.linalg.LinAlgError, ValueError):
        f0_err = al_err = float("nan")
    z = f0 / al * math.exp(gammaln(1 / al)) * gammaincc(1 / al, (f_min / f0) ** al)
    return StretchedExponentialFit(f0=f0, alpha=al, f0_err=f0_err, alpha_err=al_err, amplitude=x.size / v.size / z)


def _deviatoric(t):
    s = 0.5 * (t + t.T)
    ev = np.linalg.eigvalsh(s)
    return math.sqrt(((ev[0] - ev[1]) ** 2 + (ev[1] - ev[2]) ** 2 + (ev[2] - ev[0]) ** 2) / 6)


def contact_network(snapshots, ds, shear_rate_threshold=None, f_max=None, bins=40, f_range=(0.0, 6.0), law=None,
                    pair=None):
    """Force statistics of the contacts inside the band of a time-averaged (r, z) Dataset.

    Parameters
    ----------
    snapshots : list of snapshot dicts or paths
        The contacts (between mobile particles) of these snapshots are pooled.
    ds : xarray.Dataset
        From `coarse_grain` ("rz", smooth kernel): supplies gamma_dot(r, z) and the strain-rate
        eigen-directions at each contact's position.
    shear_rate_threshold : float, optional
        "Inside the band": gamma_dot above it [1/s] (eq. 6.4: 0.08 1/s at Omega/2pi = 0.01 1/s,
        i.e. 0.08 / (2 pi 0.01) Omega); default that value scaled with the run's Omega.
    f_max : float, optional
        The law's largest attraction [N] (eq. 5.1, kc d_min) for the Bond number Bo = f_max/<f> (5.3).
    law : mesocontact.Luding, optional
        The contact law, for the analytical local Bond number (eq. 5.9-5.11).
    pair : mesocontact.Pair, optional
        The pair whose reduced radius sets d_max^p (default: two spheres of the mean diameter and
        the particle density of ``ds``).

    Returns
    -------
    ContactNetwork
    """
    om = float(ds.attrs.get("rotation_rate", 0.0))
    thr = shear_rate_threshold if shear_rate_threshold is not None else 0.08 / (2 * math.pi * 0.01) * abs(om)
    r, z = ds["r"].values, ds["z"].values
    gd = ds["shear_rate"].values
    evec = ds["strain_rate_eigenvectors"].values  # (r, z, i, k)
    pressure, nu = ds["pressure"].values, ds["volume_fraction"].values
    # eq. 5.7's C: contacts per particle, the number mean over the mobile particles nearest each grid
    # cell, pooled over the snapshots (Shaebani's derivation counts N_c = C N / 2 contacts; the
    # coarse-grained coordination tr(F)/nu weights particles by volume, 12% higher in a polydisperse
    # band, measured: results/README.md)
    contacts_of_cell, particles_of_cell = np.zeros(gd.shape), np.zeros(gd.shape)

    def nearest(axis, x):  # the grid point of each coordinate (the points are cell centres)
        h = axis[1] - axis[0] if axis.size > 1 else 1.0
        return np.clip(np.rint((x - axis[0]) / h).astype(int), 0, axis.size - 1)

    fn_all, ft_all, cls, branch, normal, force, cells, pc, a2 = [], [], [], [], [], [], [], [], []
    for snap in snapshots:
        s = read_snapshot(snap) if isinstance(snap, (str, os.PathLike)) else snap
        p, c = s["particles"], s["contacts"]
        mobile = p["kind"] == 0
        per_particle = np.bincount(c["first"], minlength=len(p["kind"])).astype(float)  # walls, glued too
        per_particle += np.bincount(c["second"][c["second"] >= 0], minlength=len(p["kind"]))
        xm = p["position"][mobile]
        jr, jz = nearest(r, np.hypot(xm[:, 0], xm[:, 1])), nearest(z, xm[:, 2])
        np.add.at(contacts_of_cell, (jr, jz), per_particle[mobile])
        np.add.at(particles_of_cell, (jr, jz), 1.0)
        c = c[c["second"] >= 0]
        c = c[(p["kind"][c["first"]] == 0) & (p["kind"][c["second"]] == 0)]
        x = p["position"][c["first"]] + 0.5 * c["branch"]  # contact point
        rr = np.hypot(x[:, 0], x[:, 1])
        ir, iz = nearest(r, rr), nearest(z, x[:, 2])
        a2.append(p["radius"][p["kind"] == 0] ** 2)
        g = gd[ir, iz]
        inside = np.isfinite(g) & (g > thr)
        if not inside.any():
            continue
        c, x, rr, ir, iz = c[inside], x[inside], rr[inside], ir[inside], iz[inside]
        n = c["branch"] / np.linalg.norm(c["branch"], axis=1)[:, None]
        cph, sph = x[:, 0] / rr, x[:, 1] / rr
        nl = np.stack([cph * n[:, 0] + sph * n[:, 1], -sph * n[:, 0] + cph * n[:, 1], n[:, 2]], axis=1)
        fl = np.stack([cph * c["force"][:, 0] + sph * c["force"][:, 1], -sph * c["force"][:, 0] + cph * c["force"][:, 1],
                       c["force"][:, 2]], axis=1)
        fn = -np.einsum("ij,ij->i", fl, nl)  # repulsive > 0 (force on first points away from second)
        ft = np.linalg.norm(fl + fn[:, None] * nl, axis=1)
        e = evec[ir, iz]  # (m, 3, 3): columns are eigenvectors
        proj = np.abs(np.einsum("mi,mik->mk", nl, e))
        k = np.full(len(c), 2)  # neutral by default
        k[proj[:, 0] > 0.9] = 0  # compressive
        k[proj[:, 2] > 0.9] = 1  # tensile
        k[(proj[:, 0] <= 0.9) & (proj[:, 2] <= 0.9) & (proj[:, 1] <= 0.9)] = 3  # none of the three
        fn_all.append(fn), ft_all.append(ft), cls.append(k), force.append(fl)
        pc.append(pressure[ir, iz]), cells.append((ir, iz))
        normal.append(nl), branch.append(nl * np.linalg.norm(c["branch"], axis=1)[:, None])
    if not fn_all:
        raise ValueError(f"no contact lies where gamma_dot > {thr:.3g} 1/s (the band)")
    fn, ft, k = np.concatenate(fn_all), np.concatenate(ft_all), np.concatenate(cls)
    b, f, nn = np.concatenate(branch), np.concatenate(force), np.concatenate(normal)
    mf, mt = fn.mean(), ft.mean()
    edges = np.linspace(*f_range, bins + 1)
    centres = 0.5 * (edges[1:] + edges[:-1])

    def pdf(v):
        h, _ = np.histogram(v, edges, density=False)
        return centres, h / (len(v) * np.diff(edges)) if len(v) else np.full(bins, np.nan)

    # eq. 5.7 with <a^2> of the mobile particles and C counted per cell (above)
    with np.errstate(invalid="ignore", divide="ignore"):
        coordination = np.where(particles_of_cell > 0, contacts_of_cell / particles_of_cell, np.nan)
    ir, iz = (np.concatenate([c[j] for c in cells]) for j in (0, 1))
    pc = np.concatenate(pc)
    with np.errstate(invalid="ignore", divide="ignore"):
        f57 = 4 * math.pi * np.concatenate(a2).mean() * pc / (coordination[ir, iz] * nu[ir, iz])
    ok57 = np.isfinite(f57) & np.isfinite(pc)
    order = np.argsort(pc[ok57])
    groups = np.array_split(order, min(8, max(1, ok57.sum() // 50)))
    fvp = tuple(np.array([v[ok57][g].mean() for g in groups]) for v in (pc, fn, f57))

    def signed(g, sign):
        x = fn[ok57][g]
        x = x[x * sign > 0]
        return (float(x.mean()) if x.size else float("nan")), x.size / max(1, len(g))

    pos, neg = [signed(g, 1) for g in groups], [signed(g, -1) for g in groups]
    sign_p = (fvp[0], np.array([m for m, _ in pos]), np.array([m for m, _ in neg]), np.array([q for _, q in pos]),
              np.array([q for _, q in neg]))
    # local Bond numbers per pressure bin: realised largest attraction, and the law's (5.9-5.11)
    fa_sim = np.array([max(0.0, float(-fn[ok57][g].min())) if len(g) else float("nan") for g in groups])
    fa_law = bo_a = None
    if law is not None:
        if pair is None:
            from . import Pair
            d, rho = float(ds.attrs.get("mean_diameter", 0.0)), float(ds.attrs.get("particle_density", 0.0))
            if not (d > 0 and rho > 0):
                raise ValueError("the analytical local Bond number needs pair= or a Dataset with mean_diameter and "
                                 f"particle_density > 0, got {d} m and {rho} kg/m^3")
            pair = Pair(d / 2, rho)
        fa_law = np.asarray(law.max_attraction(pair, fvp[2] / law.k1), float)
        bo_a = fa_law / fvp[1]
    local_bo = LocalBondNumber(pressure=fvp[0], mean_force=fvp[1], max_attraction=fa_sim, simulation=fa_sim / fvp[1],
                               max_attraction_law=fa_law, analytical=bo_a)

    strong = fn > mf
    sig = lambda m: -np.einsum("mi,mj->ij", f[m], b[m])  # noqa: E731  stress sum (compression positive)
    fab = lambda m: np.einsum("mi,mj->ij", nn[m], nn[m])  # noqa: E731  sum of n n (eq. 2.8 without the volumes)
    total_dev = _deviatoric(sig(np.ones_like(strong)))
    total_fab = _deviatoric(fab(np.ones_like(strong)))
    pn = pdf(fn / mf)
    # eq. 5.8's tail at given pressure (figs. 5.12-5.14): f / <f>(p), each force over the mean of its
    # pressure bin (pooling the band's pressures mixes scales and fattens the tail), by likelihood
    local = np.full(len(fn), np.nan)
    for g in groups:
        if len(g):
            local[np.flatnonzero(ok57)[g]] = fn[ok57][g] / fn[ok57][g].mean()
    try:
        tail = stretched_exponential_mle(local)
    except (ValueError, RuntimeError):
        tail = None
    return ContactNetwork(
        mean_normal_force=mf, pdf_normal=pn, pdf_normal_local=pdf(local[np.isfinite(local)]),
        pdf_tangential=pdf(ft / mt if mt > 0 else ft),
        pdf_by_direction={nm: pdf(fn[k == i] / mf) for i, nm in enumerate(("compressive", "tensile", "neutral"))},
        strong_share_deviatoric=_deviatoric(sig(strong)) / total_dev if total_dev > 0 else float("nan"),
        strong_share_fabric=_deviatoric(fab(strong)) / total_fab if total_fab > 0 else float("nan"),
        counts={"all": int(len(fn)), "strong": int(strong.sum()), "compressive": int((k == 0).sum()),
                "tensile": int((k == 1).sum()), "neutral": int((k == 2).sum())},
        tail_fit=tail, bond_number=(f_max / mf) if f_max else float("nan"),
        mean_force_eq_5_7=float(f57[ok57].mean()) if ok57.any() else float("nan"), force_against_pressure=fvp,
        local_bond_number=local_bo, sign_against_pressure=sign_p,
        tangential_by_direction={nm: pdf(ft[k == i] / mt if mt > 0 else ft[k == i])
                                 for i, nm in enumerate(("compressive", "tensile", "neutral"))})


# ---- output: plots, CSV, VTK ----

# How a field is named on a plot (mathtext), and the fields whose natural centre is 0 (drawn with a
# diverging map centred there); omega has the natural range [0, 1] (standing to rotating).
FIELD_LABELS = {
    "omega": r"$\omega = \langle v_\phi\rangle/(r\Omega)$", "friction": r"$\mu = \tau/p$",
    "shear_rate": r"$\dot\gamma$", "pressure": r"$p$", "shear_stress": r"$\tau$", "volume_fraction": r"$\nu$",
    "density": r"$\rho$", "fabric_volumetric": r"$F_v$", "fabric_deviatoric": r"$F_{dev}$", "coordination": r"$C$",
    "inertial_number": r"$I$", "p_star": r"$p^*$", "velocity": r"$V$", "stress": r"$\sigma$",
    "contact_stress": r"$\sigma^c$", "kinetic_stress": r"$\sigma^k$", "fabric": r"$F$", "strain_rate": r"$D$",
    "velocity_gradient": r"$L$",
}
CENTRED_AT_ZERO = ("velocity", "stress", "contact_stress", "kinetic_stress", "strain_rate", "velocity_gradient",
                   "wall_force")


def color_limits(values, weights=None, percentiles=(2.0, 98.0)):
    """Robust colour limits of a field: the given percentiles over the finite cells with enough
    samples (``weights``: a cell counts when its weight is at least half the median weight), so
    that a few sparse cells (at the free surface) do not set the scale. (lo, hi), or None."""
    v = np.asarray(values, float)
    ok = np.isfinite(v)
    if weights is not None:
        w = np.asarray(weights, float)
        good = ok & np.isfinite(w)
        if good.any():
            ok = good & (w >= 0.5 * np.median(w[good]))
    if not ok.any():
        return None
    lo, hi = np.percentile(v[ok], percentiles)
    return (float(lo), float(hi)) if hi > lo else (float(lo) - 0.5, float(hi) + 0.5)


def plot_field(ds, name, component=None, ax=None, band=None, surface=None, **kw):
    """A field of an (r, z) Dataset as a colour map, optionally with the band's centre and
    centre +- width drawn on it.

    The colour scale is robust (`color_limits`: the 2nd to 98th percentile over cells with
    enough particles), cells above the free surface are masked, fields centred at zero (velocity
    and tensor components) take a diverging map centred there and omega its natural range [0, 1];
    ``vmin``, ``vmax`` and ``cmap`` in ``kw`` override these.

    Parameters
    ----------
    ds : xarray.Dataset
    name : str
        A field, e.g. "friction", "volume_fraction", "stress".
    component : tuple, optional
        For vectors ("phi",) and tensors ("r", "phi"), by component name.
    ax : matplotlib Axes, optional
    band : BandFit, optional
        Drawn where it is a band (``band.ok``, never above the surface).
    surface : float, optional
        The free surface's height [m] (default: the band's, else `surface_height` of ``ds``);
        cells above it are masked and it is drawn as a line.

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(5, 3.6))
    v = ds[name]
    if component is not None:
        sel = dict(zip(("i", "j"), component))
        v = v.sel(**sel)
    if v.ndim != 2:
        raise ValueError(f"{name} has dims {v.dims}: give component= to pick a scalar")
    coord = ds.attrs.get("coordinates", "rz")[0]
    x, y = ds[coord].values, ds["z"].values
    if surface is None:
        surface = band.surface if band is not None and np.isfinite(band.surface) else (
            surface_height(ds) if "volume_fraction" in ds else np.inf)
    values = np.array(v.values, float)
    values[:, y > surface] = np.nan  # above the free surface: no material
    weights = ds["samples"].values if "samples" in ds else None
    opts = dict(kw)
    if name == "omega":
        opts.setdefault("vmin", 0.0), opts.setdefault("vmax", 1.0)
    else:
        lim = color_limits(values, weights)
        if lim is not None:
            if name in CENTRED_AT_ZERO or (component is not None and name != "fabric"):
                m = max(abs(lim[0]), abs(lim[1]))
                opts.setdefault("vmin", -m), opts.setdefault("vmax", m)
                opts.setdefault("cmap", "RdBu_r")
            else:
                opts.setdefault("vmin", lim[0]), opts.setdefault("vmax", lim[1])
    m = ax.pcolormesh(x * 1e3, y * 1e3, values.T, shading="nearest", **opts)
    label = FIELD_LABELS.get(name, name) + (f"$_{{{''.join(component)}}}$" if component else "")
    unit = v.attrs.get("units", "")
    plt.colorbar(m, ax=ax, label=label + (f" [{unit}]" if unit and unit != "1" else ""))
    if np.isfinite(surface):
        ax.axhline(surface * 1e3, color="0.4", lw=0.8, ls=":", label="free surface")
    if band is not None:
        ok = band.ok & (band.z <= surface)
        ax.plot(band.centre[ok] * 1e3, band.z[ok] * 1e3, "w-", lw=1.2, label=r"band centre $R_c$ (eq. 2.1)")
        ax.plot((band.centre[ok] - band.width[ok]) * 1e3, band.z[ok] * 1e3, "w--", lw=0.8,
                label=r"$R_c \pm W$ (band width)")
        ax.plot((band.centre[ok] + band.width[ok]) * 1e3, band.z[ok] * 1e3, "w--", lw=0.8)
    if np.isfinite(surface) or band is not None:
        ax.legend(fontsize=6, loc="upper left", facecolor="0.85")
    ax.set_xlabel(f"${coord}$ [mm]")
    ax.set_ylabel("$z$ [mm]")
    return ax


def _scalar_columns(ds):
    cols = {}
    for k, v in ds.data_vars.items():
        a = np.asarray(v.values)
        grid_dims = [d for d in v.dims if d not in ("i", "j", "k")]
        if len(grid_dims) != len(v.dims):
            comps = [d for d in v.dims if d in ("i", "j", "k")]
            labels = [ds[d].values for d in comps]
            for idx in np.ndindex(*[len(lab) for lab in labels]):
                cols[k + "_" + "".join(str(labels[m][i]) for m, i in enumerate(idx))] = a[(...,) + idx]
        else:
            cols[k] = a
    return cols


def write_csv(ds, path):
    """Every field of a time-averaged Dataset as one CSV row per grid point (tensors by component)."""
    names = [d for d in ("x", "y", "r", "z") if d in ds.dims]
    grids = np.meshgrid(*[ds[d].values for d in names], indexing="ij")
    cols = _scalar_columns(ds)
    header = names + list(cols)
    data = np.column_stack([g.ravel() for g in grids] + [np.asarray(c).ravel() for c in cols.values()])
    with _files.written(path, "w") as f:
        np.savetxt(f, data, delimiter=",", header=",".join(header), comments="", fmt="%.9g")
    return path


def write_vtk(ds, path):
    """A time-averaged Dataset as a VTK structured grid (legacy ASCII .vtk) for ParaView: in (r, z)
    the points lie in the x-z plane at phi = 0; scalars, vectors and tensors as point data."""
    names = [d for d in ("x", "y", "r", "z") if d in ds.dims]
    axes = [ds[d].values for d in names]
    shape = [len(a) for a in axes]
    g = np.meshgrid(*axes, indexing="ij")
    pts = np.zeros((int(np.prod(shape)), 3))
    if names == ["r", "z"]:
        pts[:, 0], pts[:, 2] = g[0].ravel(order="F"), g[1].ravel(order="F")
        dims = (shape[0], 1, shape[1])
    elif names == ["z"]:
        pts[:, 2] = g[0].ravel(order="F")
        dims = (1, 1, shape[0])
    else:
        for k in range(3):
            pts[:, k] = g[k].ravel(order="F")
        dims = tuple(shape)
    with _files.written(path, "w") as f:
        f.write("# vtk DataFile Version 3.0\nmesocontact coarse-grained fields\nASCII\nDATASET STRUCTURED_GRID\n")
        f.write(f"DIMENSIONS {dims[0]} {dims[1]} {dims[2]}\nPOINTS {len(pts)} double\n")
        np.savetxt(f, pts, fmt="%.9g")
        f.write(f"POINT_DATA {len(pts)}\n")
        for k, v in ds.data_vars.items():
            a = np.asarray(v.values, float)
            extra = a.shape[len(names):]
            flat = a.reshape(tuple(shape) + extra)
            flat = np.moveaxis(flat, range(len(names)), range(len(names))[::-1]).reshape((len(pts),) + extra)
            if extra == ():
                f.write(f"SCALARS {k} double 1\nLOOKUP_TABLE default\n")
                np.savetxt(f, flat, fmt="%.9g")
            elif extra == (3,) and not k.endswith("eigenvalues"):
                f.write(f"VECTORS {k} double\n")
                np.savetxt(f, flat, fmt="%.9g")
            elif extra == (3, 3):
                f.write(f"TENSORS {k} double\n")
                np.savetxt(f, flat.reshape(len(pts), 9), fmt="%.9g")
            else:
                f.write(f"SCALARS {k} double {extra[0]}\nLOOKUP_TABLE default\n")
                np.savetxt(f, flat, fmt="%.9g")
    return path
