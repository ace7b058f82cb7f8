"""The Python readers against damaged input (bounded, deterministic): bulk.read_snapshot with
truncated, bit-flipped, random and re-sealed (valid CRC-32) files, and the sweep config loader
with damaged TOML/JSON text and random config structures. Each either reads a valid result or
raises ValueError naming what is wrong; never another exception, a crash or a hang."""
import json
import math
import os
import zlib

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402

from mesocontact import bulk  # noqa: E402
from mesocontact.cli import _load_config, run_sweep  # noqa: E402

SETTINGS = settings(max_examples=120, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


class _Bytes(bytes):
    def __repr__(self):  # hypothesis prints the fixtures of a failing example
        return f"<{len(self)} bytes of a ci snapshot>"


@pytest.fixture(scope="module")
def snapshot_bytes(tmp_path_factory):
    sim = bulk.Simulation.from_preset(bulk.preset("ci"), 1)
    sim.step(2000)
    path = str(tmp_path_factory.mktemp("fuzz") / "s.bin")
    sim.write_snapshot(path)
    with open(path, "rb") as f:
        return _Bytes(f.read())


def _read(tmp_path, data):
    path = str(tmp_path / "damaged.bin")
    with open(path, "wb") as f:
        f.write(data)
    return bulk.read_snapshot(path)


def _reseal(b):
    b = bytearray(b)
    b[-4:] = np.array([zlib.crc32(bytes(b[:-4]))], "<u4").tobytes()
    return bytes(b)


def _valid(s):
    p, c = s["particles"], s["contacts"]
    n = len(p)
    return (np.all(np.isfinite(p["position"])) and np.all(p["radius"] > 0) and np.all(np.isfinite(p["radius"]))
            and np.all(p["density"] > 0) and np.all(p["kind"] <= 2) and np.all((c["first"] >= 0) & (c["first"] < n))
            and np.all((c["second"] >= -3) & (c["second"] < n)) and np.all(np.isfinite(c["force"])))


def test_the_undamaged_snapshot_reads(tmp_path, snapshot_bytes):
    s = _read(tmp_path, snapshot_bytes)
    assert len(s["contacts"]) > 10 and _valid(s)


@SETTINGS
@given(data=st.data())
def test_damaged_snapshots_are_refused(tmp_path, snapshot_bytes, data):
    good = snapshot_bytes
    kind = data.draw(st.sampled_from(["truncate", "flip", "random"]))
    if kind == "truncate":
        bad = good[:data.draw(st.integers(0, len(good) - 1))]
    elif kind == "flip":
        b = bytearray(good)
        for _ in range(data.draw(st.integers(1, 3))):
            b[data.draw(st.integers(0, len(b) - 1))] ^= 1 << data.draw(st.integers(0, 7))
        if bytes(b) == good:
            return
        bad = bytes(b)
    else:
        bad = data.draw(st.binary(min_size=0, max_size=2 * len(good)))
        if data.draw(st.booleans()):
            bad = good[:12] + bad  # a valid magic and version
    with pytest.raises(ValueError):
        _read(tmp_path, bad)


@SETTINGS
@given(data=st.data())
def test_resealed_snapshots_are_refused_or_valid(tmp_path, snapshot_bytes, data):
    # behind the checksum: 8 bytes anywhere (or in a header field) set to an extreme or random value
    b = bytearray(snapshot_bytes)
    at = data.draw(st.one_of(st.sampled_from([12, 20, 28, 36, 44, 116, 124]), st.integers(0, len(b) - 12)))
    v = data.draw(st.one_of(st.sampled_from([0, 1, 2**32 - 1, 2**40, 2**64 - 1, 0x7FF8000000000000,
                                             0x7FF0000000000000, 0xBFF0000000000000]),
                            st.integers(0, 2**64 - 1)))
    b[at:at + 8] = v.to_bytes(8, "little")
    bad = _reseal(bytes(b[:len(snapshot_bytes)]))
    try:
        s = _read(tmp_path, bad)
    except ValueError:
        return
    assert _valid(s)


# ---- sweep configs ----

GOOD = {"law": {"type": "Luding", "k1": 100.0, "kp": 500.0, "kc": 20.0, "phi_f": 0.05},
        "pair": {"radius": 1.1e-3, "density": 2000.0},
        "sweep": {"chi": {"min": 0.1, "max": 10.0, "points": 3}, "spacing": "log", "method": "exact"}}

values = st.one_of(st.none(), st.booleans(), st.integers(-10**12, 10**12), st.floats(allow_nan=True),
                   st.text(max_size=8), st.lists(st.floats(0, 1), max_size=3))


def _mutations(draw):
    cfg = json.loads(json.dumps(GOOD))
    for _ in range(draw(st.integers(1, 3))):
        section = draw(st.sampled_from(["law", "pair", "sweep", "extra"]))
        if section == "extra" or draw(st.integers(0, 5)) == 0:
            cfg[section] = draw(values)
            continue
        if not isinstance(cfg.get(section), dict):
            cfg[section] = {}
        key = draw(st.sampled_from(sorted(set(GOOD.get(section, {})) | {"chi", "v", "points", "dt", "threads",
                                                                           "reduced_mass", "x"})))
        cfg[section][key] = draw(st.one_of(values, st.fixed_dictionaries(
            {"min": values, "max": values, "points": values})))
    return cfg


@settings(max_examples=250, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_damaged_sweep_configs_give_value_errors(tmp_path, data):
    cfg = _mutations(data.draw)
    out = str(tmp_path / "sweep.csv")
    try:
        r = run_sweep(cfg, out=out, quiet=True)
    except ValueError as e:
        assert len(str(e)) > 10
        return
    d = r.as_dict()
    assert np.all(np.isfinite(d["e"])) and os.path.getsize(out) > 0


@SETTINGS
@given(data=st.data())
def test_damaged_config_text_gives_value_errors(tmp_path, data):
    import tomllib  # noqa: F401  (Python >= 3.11)

    text = ('[law]\ntype = "Luding"\nk1 = 100.0\nkp = 500.0\nkc = 20.0\nphi_f = 0.05\n'
            '[sweep]\nchi = { min = 0.1, max = 10.0, points = 3 }\nmethod = "exact"\n')
    ext = data.draw(st.sampled_from([".toml", ".json"]))
    if ext == ".json":
        text = json.dumps(GOOD)
    cut = data.draw(st.integers(0, len(text)))
    junk = data.draw(st.text(max_size=6))
    bad = text[:cut] + junk + text[cut + data.draw(st.integers(0, 4)):]
    path = str(tmp_path / ("c" + ext))
    with open(path, "w") as f:
        f.write(bad)
    try:
        run_sweep(_load_config(path), out=str(tmp_path / "o.csv"), quiet=True)
    except ValueError:
        pass


# ---- ring-shear configs ----

RING_KEYS = ["fill_height", "time_step", "run_time", "seed", "gravity", "mean_radius", "threads", "vtk", "why",
             "solid_fraction", "geometry", "law", "extra", "preset"]
SUB_KEYS = {"geometry": ["inner_radius", "wedge_angle", "rotation_rate", "x"],
            "law": ["type", "k", "gamma", "k1", "kp", "kc", "phi_f", "kt", "mu", "G_star_t", "E_star", "x",
                    "tangential", "rolling", "torsion"]}


@settings(max_examples=120, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_damaged_ring_shear_configs_give_value_errors(data):
    from mesocontact import config

    cfg = {"preset": "ci"}
    for _ in range(data.draw(st.integers(1, 3))):
        key = data.draw(st.sampled_from(RING_KEYS))
        if key in SUB_KEYS and data.draw(st.booleans()):
            sub = cfg.setdefault(key, {})
            if isinstance(sub, dict):
                sub[data.draw(st.sampled_from(SUB_KEYS[key]))] = data.draw(
                    st.one_of(values, st.sampled_from(["Luding", "Hertz", "WaltonBraun", "LinearSpringDashpot"])))
        else:
            cfg[key] = data.draw(values)
    try:
        rc = config.resolve(cfg)
    except ValueError as e:  # the key or the rule is named
        assert len(str(e)) > 10
        return
    # accepted: the resolved set-up reads back into itself
    assert config.resolve(rc.as_dict()).as_dict() == rc.as_dict()
