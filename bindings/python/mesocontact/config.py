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
    [law.tangential]             # the parts, each by its registry name and its parameters:
    type = "coulomb"             #   coulomb (kt, gamma_t, mu) or mindlin (G_star, gamma_t, mu)
    kt = 28.57
    mu = 0.01
    [law.rolling]                # none (the default), luding (kr, gamma_r, mu_r, length) or sds
    type = "luding"
    kr = 50.0
    mu_r = 0.1
    [law.torsion]                # none (the default), luding (ko, gamma_o, mu_o, length) or sds
    type = "none"

Configs written before the parts had tables give the tangential part's fields flat in [law]
(``kt``, ``gamma_t``, ``mu``; ``G_star_t`` > 0 for Mindlin's G*): they are read as
``law.tangential.*`` (`FLAT_TANGENTIAL`), so that recorded runs resolve to the same set-up.

Keys on the command line are dotted: ``--set law.tangential.mu=0.3 --set fill_height=0.03``; the value is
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

from . import bulk
from ._core.bulk import setup_fields

# The set-up's fields (bulk.RingShear, bulk/include/mesocontact/bulk/ring_shear.hpp), as config keys,
# from the C++ field table that also validates them: key -> (type, unit, meaning, valid range).
def _setup_keys():
    kinds = {"number": float, "integer": int, "text": str}
    top, geometry = {}, {}
    for f in setup_fields():
        entry = (kinds[f["type"]], f["unit"], f["meaning"], f["range"])
        if f["name"].startswith("geometry."):
            geometry[f["name"][len("geometry."):]] = entry
        else:
            top[f["name"]] = entry
    return top, geometry


SETUP_KEYS, GEOMETRY_KEYS = _setup_keys()
# The parts' slots in [law] (contact/tangential.hpp, contact/rolling_torsion.hpp): each a table
# with the part's registry name as `type` and its parameters (mesocontact.part_names).
PART_SLOTS = ("tangential", "rolling", "torsion")
# The tangential part's fields as earlier configs wrote them, flat in [law]: key -> its name in
# [law.tangential] (G_star_t > 0 selected Mindlin's part, whose G* is G_star).
FLAT_TANGENTIAL = {"kt": "kt", "gamma_t": "gamma_t", "mu": "mu", "G_star_t": "G_star"}
RUN_KEYS = {
    "preset": (str, "", "the preset the config starts from", "ci, demo, thesis or quarter (bulk.preset_names())"),
    "threads": (int, "", "threads of the run (0: all cores)", "in [0, 4096]"),
    "vtk": (bool, "", "write VTK files beside the snapshots", "true or false"),
}
MAX_THREADS = 4096
# A number may carry its unit, or another of the same dimension: "30deg", "2.2 mm", "0.01 rev/s".
UNITS = {
    "m": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6},
    "s": {"s": 1.0, "ms": 1e-3},
    "rad": {"rad": 1.0, "deg": math.pi / 180, "rev": 2 * math.pi},
    "rad/s": {"rad/s": 1.0, "deg/s": math.pi / 180, "rev/s": 2 * math.pi, "rpm": 2 * math.pi / 60},
}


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
        for k, (t, *_) in SETUP_KEYS.items():
            d[k] = t(getattr(s, k))
        d["geometry"] = {k: float(getattr(s.geometry, k)) for k in GEOMETRY_KEYS}
        normal = s.law.normal
        law = {"type": type(normal).__name__}
        law.update(normal.parameters)
        for slot in PART_SLOTS:
            part = getattr(s.law, slot)
            law[slot] = {"type": _part_name(slot, part), **part.parameters}
        d["law"] = law
        return d

    def differences(self, other):
        """[(key, this value, other's value)] of the dotted keys of `as_dict` in which two
        configurations differ, ignoring what does not change what runs: the run options
        (`IGNORED_BY_DIFFERENCES`: threads, vtk) and the labels name and why."""
        a, b = _flat(self.as_dict()), _flat(other.as_dict())
        return [(k, a.get(k), b.get(k)) for k in sorted(set(a) | set(b))
                if k not in IGNORED_BY_DIFFERENCES and a.get(k) != b.get(k)]

    def to_toml(self, units=False):
        """`as_dict` as TOML text (exact: floats in their shortest round-tripping form); with
        ``units``, each key's unit, meaning and valid range as a comment beside it."""
        d = self.as_dict()
        return dumps_toml(d, notes=key_notes(d["law"]["type"]) if units else None)

    def __repr__(self):
        return f"RunConfig(preset={self.preset!r}, {self.setup!r}, threads={self.threads})"


CHANGED_FROM = "; changed from the preset"  # how a set-up's why lists the keys changed from its preset

# Keys that do not change what a run computes: how it runs (threads, vtk files) and its labels.
IGNORED_BY_DIFFERENCES = ("threads", "vtk", "name", "why")


def _flat(d, prefix=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}."))
        else:
            out[prefix + k] = v
    return out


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


def _value(x, kind, key, unit=""):
    """x as a finite float, an int, a bool or a str, naming the key when it is not one. A float
    key with a ``unit`` also takes a string of a number and a unit of its dimension (`UNITS`:
    "30deg" for an angle in rad, "2.2 mm" for a length in m), converted to ``unit``."""
    if kind is float and isinstance(x, str):
        return _with_unit(x, unit, key)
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
        raise ValueError(f"config key {key} must be {what}" + (f" [{unit}]" if unit else "") + f", got {x!r}")
    return kind(x)


def _with_unit(text, unit, key):
    import re

    m = re.fullmatch(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(\S+)?\s*", text)
    known = UNITS.get(unit, {unit: 1.0} if unit else {})
    accepted = ", ".join(known) if known else "none: a bare number"
    if not m:
        raise ValueError(f"config key {key} must be a finite number" + (f" [{unit}]" if unit else "") +
                         f" or a number with a unit ({accepted}), got {text!r}")
    number, suffix = float(m.group(1)), m.group(2)
    if suffix is None:
        return number
    if suffix not in known:
        raise ValueError(f"config key {key} is in [{unit or '1'}]: the unit {suffix!r} of {text!r} is not one of its "
                         f"units ({accepted})")
    return number * known[suffix]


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
    for k, (kind, unit, *_) in SETUP_KEYS.items():
        if k in cfg:
            v = _value(cfg[k], kind, k, unit)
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
            v = _value(g[k], float, f"geometry.{k}", GEOMETRY_KEYS[k][1])
            if v != getattr(geom, k):
                changed.append(f"geometry.{k} = {v:g}")
            setattr(geom, k, v)
    s.geometry = geom
    s.law = _law(cfg.get("law", {}), s.law, changed, mc)
    # a why of the user's stays as given; a generated one (the preset's, or a recorded config's, which lists
    # the changes of its own resolve) lists the changes afresh
    if "why" not in cfg or CHANGED_FROM in cfg["why"]:
        s.why = s.why.split(CHANGED_FROM)[0] + (f"{CHANGED_FROM} '{name}': " + ", ".join(changed) if changed else "")
    if "name" not in cfg and changed:
        s.name = name + "+"
    try:
        bulk.check(s)
    except ValueError as e:
        raise ValueError(f"config: {e}") from None
    threads = _value(cfg.get("threads", 0), int, "threads")
    if threads > MAX_THREADS:
        raise ValueError(f"config key threads must be in [0, {MAX_THREADS}] (0: all cores), got {threads}")
    return RunConfig(setup=s, preset=name, threads=threads, vtk=_value(cfg.get("vtk", True), bool, "vtk"))


def _law(t, base, changed, mc):
    """The bulk ContactLaw of a [law] table over the preset's law ``base``."""
    t = _unflatten_tangential(dict(t))
    old = base.normal
    kind = _value(t.pop("type", type(old).__name__), str, "law.type")
    try:  # the class name (Luding) or the registry name (luding)
        cls = mc.law_class(kind)
    except ValueError as e:
        raise ValueError(f"config key law.type: {e}") from None
    kind = cls.__name__
    same = kind == type(old).__name__
    params = dict(old.parameters) if same else {}
    names, required = _law_arguments(cls)  # the constructor's own arguments are the keys
    _unknown(t, ["type"] + names + list(PART_SLOTS) + list(FLAT_TANGENTIAL), "law.")  # (the flat keys: for the hint)
    for k in names:
        if k in t:
            v = t[k]
            if not isinstance(v, str) and v is not None:
                v = _value(v, float, f"law.{k}")
            params[k] = v
    missing = [k for k in required if k not in params]
    if missing:
        raise ValueError(f"config [law] {kind} needs {', '.join('law.' + k for k in missing)} (its parameters: "
                         f"{', '.join(names)})")
    try:
        normal = cls(**params)
        # what changed: against the preset's law, or for another type against its defaults (its required
        # parameters are changes themselves)
        reference = old if same else cls(**{k: params[k] for k in required})
    except TypeError as e:
        raise ValueError(f"config [law] {kind}: {e} (its parameters: {', '.join(names)})") from None
    except ValueError as e:
        raise ValueError(f"config [law] {kind}: {e}") from None
    if not same:
        changed.append(f"law.type = {kind}")
    for k, v in normal.parameters.items():
        if (not same and k in required) or (k in t and reference.parameters.get(k) != v):
            changed.append(f"law.{k} = {v}")
    parts = {slot: _part(slot, t.get(slot, {}), getattr(base, slot), changed, mc) for slot in PART_SLOTS}

    try:
        return bulk.ContactLaw(normal, **parts)
    except ValueError as e:
        raise ValueError(f"config [law]: {e}") from None


def _unflatten_tangential(t):
    """An earlier config's flat tangential keys (`FLAT_TANGENTIAL`) moved into [law.tangential]."""
    flat = {k: t.pop(k) for k in list(t) if k in FLAT_TANGENTIAL}
    if not flat:
        return t
    if "tangential" in t:
        raise ValueError(f"config [law]: {', '.join('law.' + k for k in flat)} (the flat form of an earlier config) "
                         f"and [law.tangential] both given: give the tangential part once, in [law.tangential]")
    sub = {}
    g = flat.pop("G_star_t", 0.0)
    if not isinstance(g, (int, float)) or isinstance(g, bool) or g != 0:  # Mindlin's G* (a bad value: Mindlin's check)
        kt = flat.pop("kt", 0.0)
        if kt != 0:
            raise ValueError(f"config [law]: kt = {kt!r} and G_star_t = {g!r} both given: a tangential part is "
                             f"either the constant spring kt (coulomb) or Mindlin's G* (mindlin)")
        sub = {"type": "mindlin", "G_star": g}
    elif "kt" in flat:
        sub = {"type": "coulomb"}
    sub.update({FLAT_TANGENTIAL[k]: v for k, v in flat.items()})
    t["tangential"] = sub
    return t


def _part_name(slot, part):
    """The registry name of a part object (config and restart files: "coulomb", "luding")."""
    import mesocontact as mc

    for name, cls in mc.part_names[slot].items():
        if isinstance(part, cls):
            return name
    raise ValueError(f"{part!r} is not a {slot} part")


def _part(slot, t, base, changed, mc):
    """The part of a [law.<slot>] table over the preset's part ``base``."""
    where = f"law.{slot}"
    if not isinstance(t, dict):
        raise ValueError(f"config key {where} must be a table (type = one of {', '.join(mc.part_names[slot])}), got {t!r}")
    t = dict(t)
    registry = mc.part_names[slot]
    old = _part_name(slot, base)
    kind = _value(t.pop("type", old), str, f"{where}.type")
    by_class = {cls.__name__: name for name, cls in registry.items()}
    kind = by_class.get(kind, kind)
    if kind not in registry:
        raise ValueError(f"config key {where}.type must be one of " +
                         ", ".join(f"{n} ({c.__name__})" for n, c in registry.items()) + f", got {kind!r}")
    cls = registry[kind]
    same = kind == old
    params = dict(base.parameters) if same else {}
    names, required = _law_arguments(cls)
    _unknown(t, names, f"{where}.")
    fields = {f["name"]: f for f in cls.field_table}
    for k in names:
        if k in t:
            option = fields[k]["range"].startswith("one of")  # a named choice (length = "a*"), else a number
            params[k] = _value(t[k], str if option else float, f"{where}.{k}", "" if option else fields[k]["unit"])
    missing = [k for k in required if k not in params]
    if missing:
        raise ValueError(f"config [{where}] {kind} needs {', '.join(where + '.' + k for k in missing)} (its parameters: "
                         f"{', '.join(names)})")
    try:
        part = cls(**params)
        # what changed: against the preset's part, or for another type against its defaults
        reference = base if same else cls(**{k: params[k] for k in required})
    except (TypeError, ValueError) as e:
        raise ValueError(f"config [{where}] {kind}: {e}") from None
    if not same:
        changed.append(f"{where}.type = {kind}")
    for k, v in part.parameters.items():
        if (not same and k in required) or (k in t and reference.parameters.get(k) != v):
            changed.append(f"{where}.{k} = {v:g}" if isinstance(v, float) else f"{where}.{k} = {v}")
    return part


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


def dumps_toml(d, _prefix="", notes=None):
    """A dict of scalars, lists and tables as TOML text (what tomllib reads back identically);
    ``notes``: {dotted key: comment} written beside the keys."""
    lines, tables = [], []
    for k, v in d.items():
        key = k if k.replace("_", "").replace("-", "").isalnum() else json.dumps(k)
        if isinstance(v, dict):
            tables.append((key, v))
        else:
            line = f"{key} = {_toml_value(v)}"
            note = (notes or {}).get(_prefix + k)
            lines.append(f"{line:40s} # {note}" if note else line)
    for key, v in tables:
        name = f"{_prefix}{key}"
        lines.append("")
        lines.append(f"[{name}]")
        lines.append(dumps_toml(v, name + ".", notes).rstrip("\n"))
    return "\n".join(x for x in lines) + "\n"


def _note(unit, meaning, valid):
    u = f"[{unit}] " if unit and unit != "1" else ""
    return f"{u}{meaning}" + (f"; {valid}" if valid and valid not in ("finite", "text") else "")


def key_notes(law_type):
    """{dotted key: "[unit] meaning; valid range"} of every key of a config whose normal law is
    ``law_type`` (the tables of the set-up, the law and its parts)."""
    import mesocontact as mc

    notes = {k: _note(u, m, r) for k, (_, u, m, r) in {**SETUP_KEYS, **RUN_KEYS}.items()}
    notes.update({f"geometry.{k}": _note(u, m, r) for k, (_, u, m, r) in GEOMETRY_KEYS.items()})
    notes["law.type"] = "the normal law: " + ", ".join(f"{c.__name__} ({n})" for n, c in mc.law_names.items())
    for f in mc.law_fields[mc.law_class(law_type).__name__]:
        notes[f"law.{f['name']}"] = _note(f["unit"], f["meaning"], f["range"]) + f" ({f['equation']})"
    for slot in PART_SLOTS:
        notes[f"law.{slot}.type"] = f"the {slot} part: " + ", ".join(
            f"{n} ({c.__name__})" for n, c in mc.part_names[slot].items())
        for f in _part_fields(slot):
            notes.setdefault(f"law.{slot}.{f['name']}", _note(f["unit"], f["meaning"], f["range"]) + f" ({f['equation']})")
    return notes


def _part_fields(slot, name=None):
    """The field tables of a slot's parts (or of the part `name`), in registry order."""
    import mesocontact as mc

    out = []
    for n, cls in mc.part_names[slot].items():
        if name is None or n == name:
            out += list(cls.field_table)
    return out


def describe_keys():
    """Every config key with its unit, meaning and valid range, as text (``ringshear --keys``)."""
    import mesocontact as mc

    def rows(notes, keys):
        return [f"  {k:28s} {notes[k]}" for k in keys]

    base = key_notes(mc.LAWS[0])
    out = ["Ring-shear config keys (TOML/JSON, or --set KEY=VALUE). A bare number is in the unit shown; lengths, "
           "times, angles and rates also take a unit: " + "; ".join(f"[{u}] " + ", ".join(v) for u, v in UNITS.items()),
           "", "top level:"]
    out += rows(base, list(RUN_KEYS) + list(SETUP_KEYS))
    out += ["", "[geometry]:"] + rows(base, [f"geometry.{k}" for k in GEOMETRY_KEYS])
    out += ["", "[law]:"] + rows(base, ["law.type"])
    for cls in mc.law_classes:
        notes = key_notes(cls.__name__)
        out += [f"  law.type = {cls.__name__!r}: its parameters"] + ["  " + r for r in rows(
            notes, [f"law.{f['name']}" for f in mc.law_fields[cls.__name__]])]
    for slot in PART_SLOTS:
        out += ["", f"[law.{slot}]:"] + rows(base, [f"law.{slot}.type"])
        for name, cls in mc.part_names[slot].items():
            fields = _part_fields(slot, name)
            if fields:
                out += [f"  law.{slot}.type = {name!r} ({cls.__name__}): its parameters"]
                out += [f"    {f'law.{slot}.' + f['name']:28s} " + _note(f["unit"], f["meaning"], f["range"]) +
                        f" ({f['equation']})" for f in fields]
    out += ["", "Earlier configs' flat [law] keys " + ", ".join(f"law.{k}" for k in FLAT_TANGENTIAL) +
            " are read as law.tangential.* (G_star_t > 0: the mindlin part's G_star)."]
    return "\n".join(out) + "\n"
