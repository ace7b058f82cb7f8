"""Ring-shear configs (mesocontact.config): every key round-trips, errors name the key."""
import json
import math
import os
import pickle
import tomllib

import pytest

import mesocontact as mc
from mesocontact import bulk, config
from mesocontact._core import agglomerate as agg
from mesocontact._core.bulk import setup_fields
from mesocontact.cli import main

# a value for every key, each different from the ci preset's
EVERY_KEY = {
    "preset": "ci", "threads": 1, "vtk": False, "name": "every-key", "why": "a test of every key",
    "mean_radius": 2.4e-3, "density": 2100.0, "fill_height": 0.018, "solid_fraction": 0.58, "glued_coverage": 0.4,
    "time_step": 1.9e-5, "settle_time": 0.25, "settle_overlap": 0.3, "run_time": 1.5, "output_interval": 0.04, "checkpoint_interval": 30.0,
    "gravity": 9.0, "seed": 7, "max_impact_speed": 0.0,
    "geometry": {"inner_radius": 0.049, "outer_radius": 0.112, "split_radius": 0.086, "wedge_angle": 0.36,
                 "rotation_rate": 0.6},
    "law": {"type": "Luding", "k1": 450.0, "kp": 900.0, "kc": 30.0, "phi_f": 0.04, "gamma": 0.003,
            "interpolation": "sqrt", "fa": 0.0, "kc_adh": 30.0, "non_contact": "jump-in",
            "tangential": {"type": "coulomb", "kt": 120.0, "gamma_t": 0.0007, "mu": 0.4},
            "rolling": {"type": "luding", "kr": 90.0, "gamma_r": 1e-4, "mu_r": 0.2, "length": "2a*"},
            "torsion": {"type": "sds", "k_twist": 1e-6, "gamma_twist": 0.0, "mu_twist": 1e-4}},
}


def test_every_key_round_trips_through_the_set_up_toml_and_json(tmp_path):
    rc = config.resolve(EVERY_KEY)
    d = rc.as_dict()
    assert d == EVERY_KEY  # each key reached the set-up and reads back unchanged
    s = rc.setup
    assert (s.mean_radius, s.seed, s.geometry.wedge_angle, s.law.mu) == (2.4e-3, 7, 0.36, 0.4)
    assert s.law.normal.parameters["interpolation"] == "sqrt" and s.law.normal.k1 == 450.0
    assert tomllib.loads(rc.to_toml()) == d
    assert config.resolve(tomllib.loads(rc.to_toml())).as_dict() == d
    p = tmp_path / "c.json"
    p.write_text(json.dumps(d))
    assert config.resolve(str(p)).as_dict() == d


def test_the_key_table_is_the_binding_s_field_list():
    fields = {k for k in dir(bulk.RingShear)
              if not k.startswith("_") and isinstance(getattr(bulk.RingShear, k), property)} - {"geometry", "law"}
    assert set(config.SETUP_KEYS) == fields
    geometry = {"inner_radius", "outer_radius", "split_radius", "wedge_angle", "rotation_rate"}
    assert set(config.GEOMETRY_KEYS) == geometry


def test_a_preset_alone_is_the_preset():
    rc = config.resolve(preset="demo")
    p = bulk.preset("demo")
    assert rc.setup.name == "demo" and rc.setup.why == p.why
    assert rc.setup.fill_height == p.fill_height and rc.setup.law.mu == p.law.mu


def test_sets_change_fields_and_say_so_in_why():
    rc = config.resolve(sets=["law.mu=0.3", "fill_height=0.03", "geometry.rotation_rate=0.5"])
    assert (rc.setup.law.mu, rc.setup.fill_height, rc.setup.geometry.rotation_rate) == (0.3, 0.03, 0.5)
    assert "law.tangential.mu = 0.3" in rc.setup.why and "fill_height = 0.03" in rc.setup.why
    assert rc.setup.name == "demo+"
    # a bare word is a string; the law type switches to that law's own parameters
    rc = config.resolve(sets=["law.type=WaltonBraun", "law.k1=100", "law.k2=500"])
    assert isinstance(rc.setup.law.normal, mc.WaltonBraun)


@pytest.mark.parametrize("sets, key", [
    (["fill_heigth=0.03"], "fill_heigth"),
    (["law.muu=0.3"], "law.muu"),
    (["geometry.wedge=0.3"], "geometry.wedge"),
    (["fill_height=\"high\""], "fill_height"),
    (["seed=-1"], "seed"),
    (["vtk=3"], "vtk"),
    (["geometry.wedge_angle=nan"], "geometry.wedge_angle"),
    (["law.mu=\"x\""], "law.tangential.mu"),
    (["law.tangential.mu=\"x\""], "law.tangential.mu"),
    (["law.rolling.type=spinning"], "law.rolling.type"),
    (["law.rolling.type=luding"], "law.rolling.kr"),
    (["law.rolling.type=luding", "law.rolling.kr=1", "law.rolling.length=3a*"], "length"),
    (["law.torsion.k_twist=1"], "law.torsion.k_twist"),
    (["law.tangential=3"], "law.tangential"),
    (["law.type=Luding"], "law.k1"),
    (["law.type=Spring"], "law.type"),
    (["preset=nope"], "preset"),
    (["fill_height=-0.01"], "fill_height"),
    (["law.mu=-1"], "mu"),
    (["time_step=0.01"], "time step"),
    (["law=3"], "law"),
])
def test_bad_keys_and_values_are_refused_naming_the_key(sets, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        config.resolve(sets=sets)


def test_unknown_keys_suggest_the_nearest():
    with pytest.raises(ValueError, match="did you mean fill_height"):
        config.resolve({"fill_heigth": 0.03})


def test_set_syntax_errors():
    for bad in ("law.mu", "=3", "law..mu=3"):
        with pytest.raises(ValueError, match="--set"):
            config.resolve(sets=[bad])


def test_a_hertz_law_needs_its_impact_speed():
    sets = ["preset=ci", "law.type=Hertz", "law.E_star=1e7", "law.A=1e-5", "law.kt=200"]
    with pytest.raises(ValueError, match="max_impact_speed"):
        config.resolve(sets=sets)
    rc = config.resolve(sets=sets + ["max_impact_speed=1.0"])
    assert isinstance(rc.setup.law.normal, mc.Hertz)
    assert config.resolve(tomllib.loads(rc.to_toml())).as_dict() == rc.as_dict()
    # Hertz-Mindlin: the tangential part mindlin, its spring's stiffness from G* instead of kt
    mindlin = sets[:-1] + ["law.tangential.type=mindlin", "law.tangential.G_star=4e6", "max_impact_speed=1.0"]
    rc = config.resolve(sets=mindlin)
    assert rc.setup.law.tangential == mc.Mindlin(G_star=4e6, gamma_t=rc.setup.law.gamma_t, mu=rc.setup.law.mu)
    assert config.resolve(tomllib.loads(rc.to_toml())).as_dict() == rc.as_dict()
    # an earlier config's flat form (law.kt = 0, law.G_star_t) reads as the same set-up
    old = config.resolve(sets=sets[:-1] + ["law.kt=0", "law.G_star_t=4e6", "max_impact_speed=1.0"])
    assert old.as_dict() == rc.as_dict()
    with pytest.raises(ValueError, match="both given"):
        config.resolve(sets=sets + ["law.G_star_t=4e6", "max_impact_speed=1.0"])
    with pytest.raises(ValueError, match="both given"):
        config.resolve(sets=mindlin + ["law.mu=0.3"])


def test_the_command_line_takes_sets_and_records_the_resolved_config(tmp_path, capsys):
    assert main(["ringshear", "--preset", "ci", "--set", "law.mu=0.3", "--set", "fill_height=0.015",
                 "--print-config"]) == 0
    printed = tomllib.loads(capsys.readouterr().out)
    assert printed["law"]["tangential"]["mu"] == 0.3 and printed["fill_height"] == 0.015 and printed["preset"] == "ci"
    out = str(tmp_path / "run")
    cfg = tmp_path / "c.toml"
    cfg.write_text('preset = "ci"\nrun_time = 0.05\n[law.tangential]\nmu = 0.2\n')
    assert main(["ringshear", str(cfg), "--set", "law.tangential.mu=0.25", "--out", out, "--quiet", "--no-vtk"]) == 0
    with open(os.path.join(out, "config.toml"), "rb") as f:
        recorded = tomllib.load(f)
    assert recorded["law"]["tangential"]["mu"] == 0.25 and recorded["run_time"] == 0.05 and recorded["vtk"] is False
    with open(os.path.join(out, "setup.json")) as f:
        setup = json.load(f)
    assert setup["law"]["tangential"] == {"part": "coulomb", "parameters": {"kt": 142.85714285714286, "gamma_t": 0.0005,
                                                                             "mu": 0.25}}
    assert setup["law"]["rolling"] == {"part": "none", "parameters": {}} and "law.tangential.mu = 0.25" in setup["why"]
    assert config.resolve(recorded).as_dict() == recorded  # the run folder reproduces the run
    assert main(["ringshear", "--set", "law.tangential.mux=1"]) == 2
    assert "did you mean law.tangential.mu" in capsys.readouterr().err


def _changed(value, kind):
    if kind == "text":
        return value + " (changed)"
    if kind == "integer":
        return value + 3
    if kind == "numbers":
        return [v * 0.5 for v in value]
    return value * 0.75


@pytest.mark.parametrize("which", ["ring shear", "agglomerate"])
def test_the_set_up_field_table_drives_every_layer(which):
    # each row of the table is an attribute, a setup.json key (the ring shear's wall-clock
    # checkpoint_interval aside), a config key and survives pickling, each field changed alone
    if which == "ring shear":
        table, make, keys = setup_fields(), lambda: bulk.preset("demo"), dict(config.SETUP_KEYS)
        keys.update({"geometry." + k: v for k, v in config.GEOMETRY_KEYS.items()})
    else:
        table, make, keys = agg.fields(), lambda: agg.preset("small"), None
    assert len({f["name"] for f in table}) == len(table)
    for f in table:
        s = make()
        owner, attr = (s.geometry, f["name"][9:]) if f["name"].startswith("geometry.") else (s, f["name"])
        new = _changed(getattr(owner, attr), f["type"])
        setattr(owner, attr, new)
        if owner is not s:
            s.geometry = owner  # the geometry is a value
        recorded = json.loads(s.to_json())
        where = recorded["geometry"] if f["name"].startswith("geometry.") else recorded
        if f["name"] != "checkpoint_interval":
            assert where[attr] == pytest.approx(new) if f["type"] != "text" else where[attr] == new, f["name"]
        back = pickle.loads(pickle.dumps(s))
        assert back.to_json() == s.to_json(), f["name"]
        got = getattr(back.geometry if owner is not s else back, attr)
        assert got == pytest.approx(new) if f["type"] != "text" else got == new, f["name"]
        if keys is not None:
            assert f["name"] in keys, f["name"]
