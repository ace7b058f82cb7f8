"""The agglomerate test of the thesis's appendix 3.D: the mesoscopic force law of a sintered agglomerate.

A cubic sample of adhesive elasto-plastic primaries (Luding's law with rolling and torsion
resistance, Luding 2008) is pressure-sintered between six servo walls, released, and then pulled
(tension) or pushed (compression) between two adhesive loading walls in cycles 0 -> D0 -> 0. The
force-displacement loops are the agglomerate's own contact law (figs. 3.18 and 3.20): one elastic
re-loading branch of positive slope at small amplitudes, incomplete detachment, plastic
compression above D0 of about 0.1.

Units: D = (L0 - L)/d0 (> 0 compression, < 0 tension; L the distance of the loading walls, L0 after
the release, d0 the mean diameter); F = the loading walls' mean normal force / (k_p d0) (> 0
compression); sigma_xx = that force / the released cross-section, in k_p/d0.

Quick start::

    import mesocontact.agglomerate as ag
    result = ag.run("small", "agg-small")      # sinters, releases, runs the loops (minutes)
    ax = result.plot_loops("tension")          # F(D), one line per amplitude
    result.stages["released"].solid_fraction

The run folder's layout and the set-up's reasons: bulk/README.md, "Agglomerate". A config file
(``mesocontact agglomerate --config FILE``) names a preset and changes its fields::

    preset = "thesis"
    tension = [0.05, 0.2]           # |D0|
    compression = [0.1]
    cycles = 4
    [law.rolling]                   # the primaries' law: the [law] tables of a ring-shear config
    mu_r = 0.1
"""
import os
from dataclasses import dataclass, field

import numpy as np

from . import _files
from . import config as _config
from ._core import agglomerate as _core
from .io import read_vtu

Agglomerate = _core.Agglomerate
preset = _core.preset
preset_names = _core.preset_names
fields = _core.fields
check = _core.check

LOOP_COLUMNS = ("cycle", "leg", "time_s", "D", "F", "sigma_xx", "wall_contacts", "coordination")


@dataclass
class Stage:
    """The state a stress-controlled stage ended in (a row of stages.csv).

    Attributes
    ----------
    stage : str
        "sintered" or "released".
    time, stage_time : float
        Seconds since the run began; the stage's duration in contact times t_c.
    converged : bool
        The stage's criteria (every wall's stress within stress_tolerance of its target, kinetic
        energy per primary below kinetic_tolerance k_p d0^2) held for hold_time t_c.
    solid_fraction, coordination : float
        The primaries' volume / the walls' box; 2 (primary-primary contacts with overlap) / N.
    length : ndarray, shape (3,)
        The walls' box [d0].
    stress : ndarray, shape (6,)
        Each wall's normal stress (x_lo, x_hi, y_lo, y_hi, z_lo, z_hi) [k_p/d0].
    kinetic_per_particle : float
        [k_p d0^2].
    """
    stage: str
    time: float
    stage_time: float
    converged: bool
    solid_fraction: float
    coordination: float
    length: np.ndarray
    stress: np.ndarray
    kinetic_per_particle: float


@dataclass
class Loop:
    """One test's force-displacement record (loops/<name>.csv).

    Attributes
    ----------
    name, kind : str
        The test's file name; "tension", "compression" or "monotonic".
    amplitude, rate : float
        D0 (signed: < 0 tension); the loading walls' largest relative speed [d0/t_c].
    cycles : int
    cycle, leg : ndarray of int
        Each row's cycle (1..) and leg (1: 0 -> D0, 2: D0 -> 0).
    time : ndarray
        [s] since the test began.
    D, F, sigma_xx : ndarray
        Displacement, force and stress, averaged over each row's interval (module docstring).
    wall_contacts : ndarray of int
        Primaries touching the loading walls.
    coordination : ndarray
        2 (primary-primary contacts) / N.
    scales : dict
        L0 [m], A0 [m^2], d0 [m], kp [N/m], t_c [s], dt [s] from the file's header.
    """
    name: str
    kind: str
    amplitude: float
    rate: float
    cycles: int
    cycle: np.ndarray
    leg: np.ndarray
    time: np.ndarray
    D: np.ndarray
    F: np.ndarray
    sigma_xx: np.ndarray
    wall_contacts: np.ndarray
    coordination: np.ndarray
    scales: dict = field(default_factory=dict)

    def plot(self, ax=None, **kwargs):
        """F(D) of this test on ax (a new one if None); returns ax."""
        ax = _axes(ax)
        ax.plot(self.D, self.F, **kwargs)
        _label(ax)
        return ax


@dataclass
class AgglomerateResult:
    """What an agglomerate run folder holds: its stages and its loops.

    Attributes
    ----------
    folder : str
    stages : dict
        "sintered", "released" -> Stage.
    loops : list of Loop
        In the order run (setup.tests).
    pending : list of str
        The set-up's tests without a loop in the folder (not run, or interrupted).
    """
    folder: str
    stages: dict
    loops: list
    pending: list

    def loop(self, name):
        """The Loop of test `name` (ValueError listing those present if absent)."""
        for lp in self.loops:
            if lp.name == name:
                return lp
        raise ValueError(f"no loop {name!r} in {self.folder} (present: {', '.join(l.name for l in self.loops) or 'none'})")

    def plot_loops(self, kind="tension", ax=None, rate=None):
        """The loops of one kind ("tension", "compression", "monotonic"), one colour per amplitude
        as in figs. 3.18 and 3.20: thin lines at the set-up's rate, thick ones for the slower
        repeats (the rate check); the released state is the black circle at (0, 0). rate: only
        the loops at this rate [d0/t_c]. Returns ax."""
        if kind not in ("tension", "compression", "monotonic"):
            raise ValueError(f"kind must be 'tension', 'compression' or 'monotonic', got {kind!r}")
        ax = _axes(ax)
        chosen = [lp for lp in self.loops if lp.kind == kind and (rate is None or np.isclose(lp.rate, rate))]
        if not chosen:
            raise ValueError(f"no {kind} loop in {self.folder}")
        fastest = max(lp.rate for lp in chosen)
        amplitudes = sorted({abs(lp.amplitude) for lp in chosen})
        import matplotlib.pyplot as plt

        colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(amplitudes)))
        for lp in chosen:
            c = colours[amplitudes.index(abs(lp.amplitude))]
            slow = lp.rate < fastest
            ax.plot(lp.D, lp.F, color=c, lw=2.4 if slow else 0.9,
                    label=f"$D_0$ = {lp.amplitude:g}" + (f" ({fastest / lp.rate:g}x slower)" if slow else ""))
        ax.plot([0], [0], "o", mfc="none", mec="k", ms=8)
        ax.axhline(0, color="0.6", lw=0.5)
        ax.legend(fontsize=7)
        _label(ax)
        return ax


@dataclass
class CycleMeasures:
    """What one cycle of a loop shows (measures(loop)).

    Attributes
    ----------
    cycle : int
    slope : float
        Of the least-squares line F(D) through the cycle's return leg D0 -> 0 [k_p]: the re-loading
        branch in tension, the unloading branch in compression.
    peak : float
        The largest |F| of the cycle, signed (F/(k_p d0)).
    at_return : float
        F at the end of the cycle (D back at 0).
    contacts_at_return : int
        Primaries touching the loading walls then.
    """
    cycle: int
    slope: float
    peak: float
    at_return: float
    contacts_at_return: int


@dataclass
class LoopMeasures:
    """A test's loops in numbers: per cycle (CycleMeasures) and, for a monotonic test, where the
    sample lets go.

    Attributes
    ----------
    name : str
    cycles : list of CycleMeasures
    strength : float
        The most tensile (tension, monotonic) or largest compressive F of the test.
    at_strength : float
        D there.
    detached_at : float
        Monotonic: the D after which the loading walls carry no force (|F| < 1e-3 of the
        strength to the end); NaN if it never lets go or for a cyclic test.
    """
    name: str
    cycles: list
    strength: float
    at_strength: float
    detached_at: float


def measures(loop):
    """The LoopMeasures of a Loop."""
    cycles = []
    for c in range(1, loop.cycles + 1):
        in_cycle = loop.cycle == c
        back = in_cycle & (loop.leg == 2)
        if back.sum() >= 2:
            slope = float(np.polyfit(loop.D[back], loop.F[back], 1)[0])
            last = np.flatnonzero(back)[-1]
        else:
            slope, last = float("nan"), np.flatnonzero(in_cycle)[-1]
        k = np.flatnonzero(in_cycle)[np.argmax(np.abs(loop.F[in_cycle]))]
        cycles.append(CycleMeasures(c, slope, float(loop.F[k]), float(loop.F[last]), int(loop.wall_contacts[last])))
    k = int(np.argmin(loop.F)) if loop.amplitude < 0 else int(np.argmax(loop.F))
    detached = float("nan")
    if loop.kind == "monotonic":
        holding = np.flatnonzero(np.abs(loop.F) >= 1e-3 * abs(loop.F[k]))
        if holding.size and holding[-1] < len(loop.F) - 1:
            detached = float(loop.D[holding[-1] + 1])
    return LoopMeasures(loop.name, cycles, float(loop.F[k]), float(loop.D[k]), detached)


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        ax = plt.figure(figsize=(5.5, 4)).add_subplot()
    return ax


def _label(ax):
    ax.set_xlabel("$D = (L_0 - L)/d_0$")
    ax.set_ylabel("$F/(k_p d_0)$")


def _pairs(line):
    """The key=value words of a header line ('# test: name=... kind=...')."""
    return dict(w.split("=", 1) for w in line.split(":", 1)[1].split() if "=" in w)


def read_loop(path):
    """A Loop from a loops/<name>.csv file (module docstring)."""
    path = os.fspath(path)
    with open(path) as f:
        text = f.read().splitlines()
    test = next((l for l in text if l.startswith("# test:")), None)
    scales = next((l for l in text if l.startswith("# scales:")), None)
    if not text or not text[0].startswith("# agglomerate test") or test is None or scales is None:
        raise ValueError(f"{path} is not an agglomerate loop file (its header names the test and its scales)")
    t = _pairs(test)
    rows = [l for l in text if l and not l.startswith("#") and not l.startswith("cycle,")]
    data = np.array([[float(x) for x in l.split(",")] for l in rows]).reshape(-1, len(LOOP_COLUMNS))
    c = {k: data[:, i] for i, k in enumerate(LOOP_COLUMNS)}
    return Loop(name=t["name"], kind=t["kind"], amplitude=float(t["amplitude"]), rate=float(t["rate"]),
                cycles=int(t["cycles"]), cycle=c["cycle"].astype(int), leg=c["leg"].astype(int), time=c["time_s"],
                D=c["D"], F=c["F"], sigma_xx=c["sigma_xx"], wall_contacts=c["wall_contacts"].astype(int),
                coordination=c["coordination"], scales={k: float(v) for k, v in _pairs(scales).items()})


def read_stages(path):
    """The Stage rows of a stages.csv, by stage name."""
    out = {}
    with open(path) as f:
        lines = f.read().splitlines()
    for line in lines[1:]:
        v = line.split(",")
        if len(v) != 16:
            raise ValueError(f"{path}: a row has {len(v)} fields, not 16")
        x = [float(s) for s in v[1:]]
        out[v[0]] = Stage(stage=v[0], time=x[0], stage_time=x[1], converged=bool(x[2]), solid_fraction=x[3],
                          coordination=x[4], length=np.array(x[5:8]), stress=np.array(x[8:14]),
                          kinetic_per_particle=x[14])
    return out


def read(folder):
    """An AgglomerateResult from a run folder: the stages and every loop in it, in test order."""
    folder = os.fspath(folder)
    stages_csv = os.path.join(folder, "stages.csv")
    if not os.path.exists(stages_csv):
        raise ValueError(f"{folder} holds no stages.csv: not an agglomerate run folder, or its sintering has not finished")
    stages = read_stages(stages_csv)
    loops_dir = os.path.join(folder, "loops")
    names = sorted(f[:-4] for f in os.listdir(loops_dir) if f.endswith(".csv")) if os.path.isdir(loops_dir) else []
    order = _test_order(folder)
    names.sort(key=lambda n: order.index(n) if n in order else len(order))
    loops = [read_loop(os.path.join(loops_dir, n + ".csv")) for n in names]
    pending = [n for n in order if n not in names]
    return AgglomerateResult(folder=folder, stages=stages, loops=loops, pending=pending)


def _test_order(folder):
    """The tests of the folder's set-up, in the order run (from its setup.json)."""
    import json

    with open(os.path.join(folder, "setup.json")) as f:
        j = json.load(f)
    s = Agglomerate()
    for key in ("tension", "compression", "cycles", "monotonic", "rate", "slow_factor"):
        setattr(s, key, type(getattr(s, key))(j[key]) if not isinstance(j[key], list) else j[key])
    return list(s.tests)


def resolve(config=None, sets=(), preset_name=None):
    """The Agglomerate a config describes: a preset (config key ``preset``, default 'thesis')
    with the fields given changed; the primaries' law from ``[law]`` tables as in a ring-shear
    config (mesocontact.config). Unknown keys and bad values raise ValueError naming the key."""
    import mesocontact as mc

    if config is None:
        cfg = {}
    elif isinstance(config, (str, os.PathLike)):
        cfg = _config.load(config)
    elif isinstance(config, dict):
        cfg = config
    else:
        raise ValueError(f"config must be a dict or a file name, got {type(config).__name__}")
    cfg = _config.apply_sets(cfg, sets)
    table = {f["name"]: f for f in fields()}
    _config._unknown(cfg, ["preset", "law"] + list(table), "")
    name = _config._value(cfg.get("preset", preset_name or "thesis"), str, "preset")
    if name not in preset_names():
        raise ValueError(f"config key preset must be one of {', '.join(preset_names())}, got {name!r}")
    s = preset(name)
    kinds = {"number": float, "integer": int, "text": str}
    changed = []
    for key, f in table.items():
        if key not in cfg:
            continue
        if f["type"] == "numbers":
            v = cfg[key]
            if not isinstance(v, (list, tuple)):
                raise ValueError(f"config key {key} must be a list of numbers, got {v!r}")
            v = [_config._value(x, float, f"{key}[{i}]") for i, x in enumerate(v)]
        else:
            v = _config._value(cfg[key], kinds[f["type"]], key)
        if key not in ("name", "why") and v != getattr(s, key):
            changed.append(f"{key} = {v}")
        setattr(s, key, v)
    if "law" in cfg:
        if not isinstance(cfg["law"], dict):
            raise ValueError(f"config key law must be a table, got {cfg['law']!r}")
        s.law = _config._law(cfg["law"], s.law, changed, mc)
    if changed and "name" not in cfg:
        s.name = name + "+"
    if changed and "why" not in cfg:
        s.why += f" Changed from '{name}': " + ", ".join(changed) + "."
    try:
        check(s)
    except ValueError as e:
        raise ValueError(f"config: {e}") from None
    return s


def run(setup="small", output_dir=None, *, threads=1, vtk=True, quiet=True, overwrite=False, only=(),
        checkpoint_interval=300.0):
    """Run (or resume) an agglomerate test into its folder and read it back.

    Parameters
    ----------
    setup : Agglomerate or str
        A set-up, or a preset's name ('thesis', 'luding2008', 'small').
    output_dir : str, optional
        The run folder (default 'agglomerate-<name>'); the same set-up's folder resumes.
    threads : int
        >= 0 (0: all cores).
    vtk, quiet, overwrite : bool
        VTK files; no progress on stderr; clear a folder of another set-up.
    only : sequence of str
        Run just these tests (names from ``setup.tests``).
    checkpoint_interval : float
        Seconds of wall-clock time between checkpoints of a running test.

    Returns
    -------
    AgglomerateResult
    """
    s = preset(setup) if isinstance(setup, str) else setup
    out = output_dir or f"agglomerate-{s.name}"
    _core.run(s, os.fspath(out), threads=threads, vtk=vtk, quiet=quiet, overwrite=overwrite, only=list(only),
              checkpoint_interval=checkpoint_interval)
    return read(out)


def write_figures(result, folder=None):
    """loops_tension.png, loops_compression.png, monotonic.png (those with loops) and
    monotonic_snapshots.png (fig. 3.19, from the monotonic test's VTK files) into folder (default
    the run folder); returns the paths written."""
    import matplotlib.pyplot as plt

    folder = folder or result.folder
    paths = []
    for kind, title in (("tension", "unconfined tension cycles (fig. 3.18)"),
                        ("compression", "unconfined compression cycles (fig. 3.20)"),
                        ("monotonic", "monotonic tension (fig. 3.19's test)")):
        if not any(lp.kind == kind for lp in result.loops):
            continue
        ax = result.plot_loops(kind)
        ax.set_title(title, fontsize=9)
        path = os.path.join(folder, f"loops_{kind}.png" if kind != "monotonic" else "monotonic.png")
        ax.figure.tight_layout()
        _files.save_figure(ax.figure, path, dpi=130)
        plt.close(ax.figure)
        paths.append(path)
    # fig. 3.19: the monotonic test's snapshots, |D| = 0 and the set-up's snapshot displacements
    import glob

    shots = sorted(glob.glob(os.path.join(result.folder, "vtk", "monotonic_*_D*.vtu")),
                   key=lambda p: float(p.rsplit("_D", 1)[1][:-4]))
    if shots:
        fig, axes = plt.subplots(1, len(shots), figsize=(2.2 * len(shots), 3.2), squeeze=False)
        for ax, shot in zip(axes[0], shots):
            plot_sample(shot, ax=ax)
            ax.set_title(f"$(L-L_0)/d_0$ = {float(shot.rsplit('_D', 1)[1][:-4]):g}", fontsize=8)
            ax.tick_params(labelsize=6)
        fig.tight_layout()
        path = os.path.join(folder, "monotonic_snapshots.png")
        _files.save_figure(fig, path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


def plot_sample(vtu, ax=None, d0=None, axis=1):
    """A snapshot of the sample as fig. 3.19 draws it: the primaries projected on the plane
    normal to ``axis`` (default y: the x-z plane, the loading direction horizontal), coloured by
    their distance from the viewer (red near, blue far). vtu: a file of the run folder's vtk/;
    d0 [m] scales the axes (default: twice the mean radius). Returns ax."""
    from matplotlib.collections import EllipseCollection


    v = read_vtu(vtu)
    x, a = v["position"], v["radius"]
    d0 = d0 or 2.0 * float(np.mean(a))
    h, w = [k for k in range(3) if k != axis]
    ax = _axes(ax)
    order = np.argsort(-x[:, axis])  # far ones first, the near ones drawn over them
    depth = (x[:, axis] - x[:, axis].min()) / max(np.ptp(x[:, axis]), 1e-300)
    import matplotlib.pyplot as plt

    ec = EllipseCollection(2 * a[order] / d0, 2 * a[order] / d0, 0.0, units="xy",
                           offsets=np.column_stack([x[order, h], x[order, w]]) / d0, offset_transform=ax.transData,
                           facecolors=plt.cm.jet_r(depth[order]), edgecolors="none")
    ax.add_collection(ec)
    ax.set_xlim(x[:, h].min() / d0 - 1, x[:, h].max() / d0 + 1)
    ax.set_ylim(x[:, w].min() / d0 - 1, x[:, w].max() / d0 + 1)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{'xyz'[h]}/$d_0$")
    ax.set_ylabel(f"{'xyz'[w]}/$d_0$")
    return ax


def write_measures(result, path=None):
    """measures.csv: a row per test and cycle (measures(loop)) into path (default the run
    folder's measures.csv); returns the path."""
    path = path or os.path.join(result.folder, "measures.csv")
    lines = ["test,kind,amplitude,rate,cycle,slope,peak,at_return,contacts_at_return,strength,at_strength,detached_at"]
    for lp in result.loops:
        m = measures(lp)
        for c in m.cycles:
            lines.append(f"{lp.name},{lp.kind},{lp.amplitude:g},{lp.rate:g},{c.cycle},{c.slope:.6g},{c.peak:.6g},"
                         f"{c.at_return:.6g},{c.contacts_at_return},{m.strength:.6g},{m.at_strength:.6g},"
                         f"{m.detached_at:.6g}")
    with _files.written(path) as f:
        f.write("\n".join(lines) + "\n")
    return path
