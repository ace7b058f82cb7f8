"""Ring-shear set-ups from config files (TOML or JSON) and ``--set key=value``.

A config names a preset to start from and changes any field of it; what is not given keeps the
preset's value. TOML shown (JSON with the same structure works too)::

    preset = "demo"              # ci, demo, thesis, quarter (bulk.preset_names())
    fill_height = 0.03           # H [m]
    run_time = 6.0               # [s] of shearing
    threads = 2                  # run option (0: all cores); vtk = false skips the VTK files
    [geometry]
    wedge_angle = 0.2617993877991494   # [rad]
    rotation_rate = 0.3141592653589793 # Omega [rad/s]
    [law]
    type = "Luding"              # the normal law's class: LinearSpringDashpot, WaltonBraun, Luding, Hertz
    k1 = 100.0                   # its constructor arguments (mc.Luding(k1=..., ...)) [SI units]
    kp = 500.0
    kc = 50.0
    phi_f = 0.05
    gamma = 0.002
    kt = 28.57                   # the Coulomb spring: kt [N/m], gamma_t [kg/s], mu [-];
    mu = 0.01                    # G_star_t [Pa] > 0 instead of kt: Mindlin's 8 G* sqrt(R* d)

Keys on the command line are dotted: ``--set law.mu=0.3 --set fill_height=0.03``; the value is
read as a TOML value (``--set law.type=Luding`` reads a bare word as a string). A law type other
than the preset's starts from that law's own defaults, so give its required parameters.

`resolve` returns a `RunConfig`: the `bulk.RingShear` to run, the run options, and ``as_dict()``,
the complete resolved configuration, which reads back into the identical set-up (a run directory
records it as config.toml). Unknown keys and bad values raise ValueError naming the key.
"""
import difflib
import json
import math
import os
from dataclasses import dataclass

# The set-up's fields (bulk.RingShear, bulk/include/mesocontact/bulk/ring_shear.hpp), as config keys:
# key -> (type, unit, meaning). tests/python/test_config.py checks this against the binding.
SETUP_KEYS = {
    "name": (str, "", "the set-up's name (the preset's by default)"),
    "why": (str, "", "the reasons for the set-up's numbers, printed with the run"),
    "mean_radius": (float, "m", "a; radii uniform in [a/sqrt 2, sqrt 2 a]"),
    "density": (float, "kg/m^3", "particle density"),
    "fill_height": (float, "m", "H, the settled height aimed at"),
    "solid_fraction": (float, "", "of the settled packing; sets the particle count for H"),
    "glued_coverage": (float, "", "area fraction of the walls covered by glued particles"),
    "time_step": (float, "s", "dt"),
    "settle_time": (float, "s", "settling under gravity before the rotation starts"),
    "run_time": (float, "s", "shearing"),
    "output_interval": (float, "s", "between snapshots (and VTK files)"),
    "checkpoint_interval": (float, "s", "of wall-clock time between checkpoints"),
    "gravity": (float, "m/s^2", "g"),
    "seed": (int, "", "of the filling's random numbers"),
    "max_impact_speed": (float, "m/s", "the fastest impact expected, for a Hertz law's time-step check (0: none)"),
}
GEOMETRY_KEYS = {
    "inner_radius": (float, "m", "R_i"),
    "outer_radius": (float, "m", "R_o"),
    "split_radius": (float, "m", "R_s, where the bottom is split"),
    "wedge_angle": (float, "rad", "of the periodic wedge simulated"),
    "rotation_rate": (float, "rad/s", "Omega of the outer cylinder and bottom ring while shearing"),
}
def _tangential_keys():
    from ._core.bulk import tangential_fields  # the C++ field table of contact/tangential.hpp

    return {f["name"]: (float, f["unit"], f["meaning"]) for f in tangential_fields()}


TANGENTIAL_KEYS = _tangential_keys()
RUN_KEYS = {
    "preset": (str, "", "the preset the config starts from"),
    "threads": (int, "", "threads of the run (0: all cores)"),
    "vtk": (bool, "", "write VTK files beside the snapshots"),
}
from . import LAWS as LAW_TYPES  # noqa: E402  (the C++ registry's classes, contact/normal_law.hpp)


@dataclass
class RunConfig:
    """A resolved ring-shear configuration.

    Attributes
    ----------
    setup : mesocontact.bulk.RingShear
        The set-up to run.
    preset : str
        The preset it started from.
    threads : int
        Threads of the run (0: all cores).
    vtk : bool
        Whether the run writes VTK files.
    """
    setup: object
    preset: str
    threads: int = 0
    vtk: bool = True

    def as_dict(self):
        """The complete configuration (every key), which `resolve` reads back into this set-up."""
        s = self.setup
        d = {"preset": self.preset, "threads": self.threads, "vtk": self.vtk}
        for k, (t, _, _) in SETUP_KEYS.items():
            d[k] = t(getattr(s, k))
        d["geometry"] = {k: float(getattr(s.geometry, k)) for k in GEOMETRY_KEYS}
        normal = s.law.normal
        law = {"type": type(normal).__name__}
        law.update(normal.parameters)
        law.update({k: float(getattr(s.law, k)) for k in TANGENTIAL_KEYS})
        d["law"] = law
        return d

    def to_toml(self):
        """`as_dict` as TOML text (exact: floats in their shortest round-tripping form)."""
        return dumps_toml(self.as_dict())

    def __repr__(self):
        return f"RunConfig(preset={self.preset!r}, {self.setup!r}, threads={self.threads})"


def load(path):
    """A config file as a dict: TOML, or JSON when the name ends in .json (ValueError naming the
    file when it does not parse)."""
    import tomllib

    try:
        if str(path).endswith(".json"):
            with open(path) as f:
                cfg = json.load(f)
        else:
            with open(path, "rb") as f:
                cfg = tomllib.load(f)
    except (json.JSONDecodeError, tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise ValueError(f"{path}: not valid {'JSON' if str(path).endswith('.json') else 'TOML'}: {e}") from None
    if not isinstance(cfg, dict):
        raise ValueError(f"{path}: a config is a table of keys, got {type(cfg).__name__}")
    return cfg


def parse_set(item):
    """'key.sub=value' -> (['key', 'sub'], value), the value read as a TOML value (a bare word
    as a string)."""
    import tomllib

    if not isinstance(item, str) or "=" not in item:
        raise ValueError(f"--set takes key=value (e.g. law.mu=0.3), got {item!r}")
    key, text = (x.strip() for x in item.split("=", 1))
    path = key.split(".")
    if not key or any(not p for p in path):
        raise ValueError(f"--set: {key!r} is not a key (dotted names such as law.mu or fill_height)")
    try:
        value = tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        value = text
    return path, value


def apply_sets(cfg, sets):
    """A copy of the config dict with each 'key=value' of ``sets`` applied (nested tables by dots)."""
    out = json.loads(json.dumps(cfg))  # a deep copy of plain data
    for item in sets or ():
        path, value = parse_set(item)
        t = out
        for p in path[:-1]:
            t = t.setdefault(p, {})
            if not isinstance(t, dict):
                raise ValueError(f"--set {item}: {p} is not a table")
        t[path[-1]] = value
    return out


def _unknown(keys, known, where):
    bad = sorted(set(keys) - set(known))
    if bad:
        hints = []
        for b in bad:
            close = difflib.get_close_matches(b, list(known), n=1)
            hints.append(f"{where}{b}" + (f" (did you mean {where}{close[0]}?)" if close else ""))
        raise ValueError(f"unknown config key(s) {', '.join(hints)}; known: {', '.join(sorted(known))}")


def _value(x, kind, key):
    """x as a finite float, an int, a bool or a str, naming the key when it is not one."""
    ok = True
    if kind is bool:
        ok = isinstance(x, bool)
    elif kind is str:
        ok = isinstance(x, str)
    elif kind is int:
        ok = isinstance(x, int) and not isinstance(x, bool) and x >= 0
        if ok and x >= 2 ** 64:
            ok = False
    else:
        ok = isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
    if not ok:
        what = {bool: "true or false", str: "a string", int: "a non-negative integer"}.get(kind, "a finite number")
        raise ValueError(f"config key {key} must be {what}, got {x!r}")
    return kind(x)


def resolve(config=None, sets=(), preset=None):
    """The set-up a config describes.

    Parameters
    ----------
    config : dict, str or path, optional
        A config dict or a TOML/JSON file (module docstring); default: the preset alone.
    sets : sequence of str, optional
        'key=value' changes applied on top (``--set``), dotted for tables: 'law.mu=0.3'.
    preset : str, optional
        The preset to start from when the config names none (default 'demo').

    Returns
    -------
    RunConfig

    Raises
    ------
    ValueError
        An unknown key (with the nearest known one), a value of the wrong type, or a set-up the
        engine refuses (bulk.check: the field and the rule).
    """
    import mesocontact as mc
    from . import bulk

    if config is None:
        cfg = {}
    elif isinstance(config, (str, os.PathLike)):
        cfg = load(config)
    elif isinstance(config, dict):
        cfg = config
    else:
        raise ValueError(f"config must be a dict or a file name, got {type(config).__name__}")
    cfg = apply_sets(cfg, sets)
    _unknown(cfg, list(SETUP_KEYS) + list(RUN_KEYS) + ["geometry", "law"], "")
    name = _value(cfg.get("preset", preset or "demo"), str, "preset")
    if name not in bulk.preset_names():
        raise ValueError(f"config key preset must be one of {', '.join(bulk.preset_names())}, got {name!r}")
    s = bulk.preset(name)
    changed = []
    for k, (kind, _, _) in SETUP_KEYS.items():
        if k in cfg:
            v = _value(cfg[k], kind, k)
            if k not in ("why", "name") and v != getattr(s, k):
                changed.append(f"{k} = {v:g}" if kind is float else f"{k} = {v}")
            setattr(s, k, v)
    for sec in ("geometry", "law"):
        if sec in cfg and not isinstance(cfg[sec], dict):
            raise ValueError(f"config key {sec} must be a table, got {cfg[sec]!r}")
    g = cfg.get("geometry", {})
    _unknown(g, GEOMETRY_KEYS, "geometry.")
    geom = s.geometry
    for k in GEOMETRY_KEYS:
        if k in g:
            v = _value(g[k], float, f"geometry.{k}")
            if v != getattr(geom, k):
                changed.append(f"geometry.{k} = {v:g}")
            setattr(geom, k, v)
    s.geometry = geom
    s.law = _law(cfg.get("law", {}), s.law, changed, mc)
    if "why" not in cfg and changed:
        s.why = s.why + f"; changed from the preset '{name}': " + ", ".join(changed)
    if "name" not in cfg and changed:
        s.name = name + "+"
    try:
        bulk.check(s)
    except ValueError as e:
        raise ValueError(f"config: {e}") from None
    return RunConfig(setup=s, preset=name, threads=_value(cfg.get("threads", 0), int, "threads"),
                     vtk=_value(cfg.get("vtk", True), bool, "vtk"))


def _law(t, base, changed, mc):
    """The bulk ContactLaw of a [law] table over the preset's law ``base``."""
    t = dict(t)
    old = base.normal
    kind = _value(t.pop("type", type(old).__name__), str, "law.type")
    if kind not in LAW_TYPES:
        raise ValueError(f"config key law.type must be one of {', '.join(LAW_TYPES)}, got {kind!r}")
    cls = getattr(mc, kind)
    params = dict(old.parameters) if kind == type(old).__name__ else {}
    if kind != type(old).__name__:
        changed.append(f"law.type = {kind}")
    names, required = _law_arguments(cls)  # the constructor's own arguments are the keys
    _unknown(t, ["type"] + names + list(TANGENTIAL_KEYS), "law.")
    for k in names:
        if k in t:
            v = t[k]
            if not isinstance(v, str) and v is not None:
                v = _value(v, float, f"law.{k}")
            if params.get(k) != v:
                changed.append(f"law.{k} = {v}")
            params[k] = v
    missing = [k for k in required if k not in params]
    if missing:
        raise ValueError(f"config [law] {kind} needs {', '.join('law.' + k for k in missing)} (its parameters: "
                         f"{', '.join(names)})")
    try:
        normal = cls(**params)
    except TypeError as e:
        raise ValueError(f"config [law] {kind}: {e} (its parameters: {', '.join(names)})") from None
    except ValueError as e:
        raise ValueError(f"config [law] {kind}: {e}") from None
    tang = {}
    for k in TANGENTIAL_KEYS:
        v = _value(t[k], float, f"law.{k}") if k in t else float(getattr(base, k))
        if k in t and v != getattr(base, k):
            changed.append(f"law.{k} = {v:g}")
        tang[k] = v
    from .bulk import ContactLaw

    try:
        return ContactLaw(normal, **tang)
    except ValueError as e:
        raise ValueError(f"config [law]: {e}") from None


def _law_arguments(cls):
    """The constructor's parameter names, and those without a default, from the signature the
    law's C++ table gives its class."""
    import inspect

    params = inspect.signature(cls).parameters.values()
    return [p.name for p in params], [p.name for p in params if p.default is inspect.Parameter.empty]


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"TOML has no finite form for {v}")
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string is a JSON string
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if v is None:
        raise ValueError("TOML has no null")
    raise ValueError(f"cannot write {v!r} as TOML")


def dumps_toml(d, _prefix=""):
    """A dict of scalars, lists and tables as TOML text (what tomllib reads back identically)."""
    lines, tables = [], []
    for k, v in d.items():
        key = k if k.replace("_", "").replace("-", "").isalnum() else json.dumps(k)
        if isinstance(v, dict):
            tables.append((key, v))
        else:
            lines.append(f"{key} = {_toml_value(v)}")
    for key, v in tables:
        name = f"{_prefix}{key}"
        lines.append("")
        lines.append(f"[{name}]")
        lines.append(dumps_toml(v, name + ".").rstrip("\n"))
    return "\n".join(x for x in lines) + "\n"
