"""Runs and studies never report what did not run: a changed study never reuses its points, a
run folder holds one run, the recorded configuration is what ran (every flag through the same
checks), files are written whole, and what a run records beside its snapshots (the time series,
the ParaView collection, the log) says what happened."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import mesocontact as mc
from mesocontact import _files, bulk, cg, config, study
from mesocontact.cli import main
from mesocontact.cli.study import main as study_main

STUDY = """
[study]
name = "changing"
analysis = "friction"
output = "{out}"
threads = 1
why = "two ci points for the tests"
[base]
preset = "ci"
run_time = {run_time}
output_interval = 0.05
[sweep]
"law.mu" = {mu}
"""


def _study_file(tmp_path, mu="[0.01, 0.3]", run_time=0.1):
    p = tmp_path / "s.toml"
    p.write_text(STUDY.format(out=str(tmp_path / "out"), mu=mu, run_time=run_time))
    return str(p)


def _table(tmp_path):
    return study.read_table(str(tmp_path / "out" / "table.csv"))


def test_a_changed_study_never_reuses_its_points(tmp_path, capsys):
    path = _study_file(tmp_path)
    assert study_main([path, "--quiet"]) == 0
    assert list(_table(tmp_path)["swept:law.mu"]) == [0.01, 0.3]
    # the swept value changed: refused before anything runs, naming the key and both values
    path = _study_file(tmp_path, mu="[0.01, 0.5]")
    with pytest.raises(ValueError, match=r"points/01/config.toml differs from the study's point 1: law.tangential.mu = 0.3 there, "
                                         r"0.5 in the study"):
        study_main([path, "--quiet"])
    assert list(_table(tmp_path)["swept:law.mu"]) == [0.01, 0.3]  # nothing was run or rewritten
    assert main(["study", path, "--quiet"]) == 2  # the command line: a usage error
    # --force clears and reruns the changed point only; every record then says 0.5
    assert study_main([path, "--force"]) == 0
    log = capsys.readouterr().out
    assert "[1/2] law.mu = 0.01: done before with this configuration, skipped" in log
    assert "[2/2] law.mu = 0.5: running" in log
    t = _table(tmp_path)
    assert list(t["swept:law.mu"]) == [0.01, 0.5]
    assert config.resolve(str(tmp_path / "out" / "points" / "01" / "config.toml")).setup.law.mu == 0.5
    assert json.load(open(tmp_path / "out" / "points" / "01" / "measured.json"))["swept:law.mu"] == 0.5
    assert json.load(open(tmp_path / "out" / "study.json"))["points"][1] == {"law.mu": 0.5}
    # a shorter base run_time makes every point stale
    path = _study_file(tmp_path, mu="[0.01, 0.5]", run_time=0.05)
    st = study.Study(path)
    assert [st.state(i)[0] for i in range(2)] == ["stale", "stale"]
    assert st.state(0)[1] == [("run_time", 0.1, 0.05)]
    with pytest.raises(ValueError, match="run_time = 0.1 there, 0.05 in the study"):
        study.run_study(st, quiet=True, extend=True)
    # nor are stale points measured again or analysed
    with pytest.raises(ValueError, match="differs"):
        study.run_study(st, quiet=True, remeasure=True)
    assert study.table(st) == []
    # a longer one is refused too unless the points are to be continued (test_a_longer_run_time_...)
    st = study.Study(_study_file(tmp_path, mu="[0.01, 0.5]", run_time=0.15))
    assert [st.state(i) for i in range(2)] == [("shorter", [("run_time", 0.1, 0.15)])] * 2
    with pytest.raises(ValueError, match=r"2 point\(s\) ran with a shorter run_time .*point 0: run_time = 0.1 there, "
                                         r"0.15 in the study.*--extend continues them"):
        study.run_study(st, quiet=True)
    assert study.table(st) == []


def test_a_longer_run_time_continues_a_point_to_the_bits_of_the_longer_run(tmp_path, capsys):
    # one point run 0.1 s, then continued to 0.15 s (--extend), against the same point run 0.15 s at once; the
    # longer run's second half (from 0.075 s) holds a snapshot of the first run's (0.1 s): its profile adds it again
    short = tmp_path / "short"
    short.mkdir()
    assert study_main([_study_file(short, mu="[0.3]", run_time=0.1), "--quiet"]) == 0
    longer = _study_file(short, mu="[0.3]", run_time=0.15)
    assert main(["study", longer, "--quiet"]) == 2  # refused without --extend, naming it
    assert "--extend continues them" in capsys.readouterr().err
    assert study_main([longer, "--extend"]) == 0
    assert "[1/1] law.mu = 0.3: continuing to the longer run_time" in capsys.readouterr().out
    whole = tmp_path / "whole"
    whole.mkdir()
    assert study_main([_study_file(whole, mu="[0.3]", run_time=0.15), "--quiet"]) == 0
    a, b = (str(x / "out" / "points" / "00") for x in (short, whole))
    names = sorted(os.listdir(os.path.join(b, "snapshots")))
    assert sorted(os.listdir(os.path.join(a, "snapshots"))) == names and len(names) == 3
    for name in names:  # the continued run is the longer run, to the bit
        assert open(os.path.join(a, "snapshots", name), "rb").read() == open(os.path.join(b, "snapshots", name), "rb").read(), name
    for name in ("profile.csv", "timeseries.csv", "checkpoint.bin"):  # the second half's profile included
        assert open(os.path.join(a, name), "rb").read() == open(os.path.join(b, name), "rb").read(), name
    assert config.resolve(os.path.join(a, "config.toml")).setup.run_time == 0.15
    ta, tb = study.read_table(str(short / "out" / "table.csv")), study.read_table(str(whole / "out" / "table.csv"))
    for k in ta:
        if k not in ("wall_seconds", "command", "notes"):
            np.testing.assert_array_equal(ta[k], tb[k], err_msg=k)  # measured over the whole longer run


def test_a_run_folder_holds_one_run(tmp_path):
    out = str(tmp_path / "run")
    assert main(["ringshear", "--preset", "ci", "--time", "0.15", "--out", out, "--quiet", "--no-vtk"]) == 0
    late = sorted(os.listdir(os.path.join(out, "snapshots")))
    assert len(late) == 3
    # a second run into the same folder is refused, and the folder is left as it was
    assert main(["ringshear", "--preset", "ci", "--time", "0.05", "--out", out, "--quiet", "--no-vtk"]) == 2
    assert sorted(os.listdir(os.path.join(out, "snapshots"))) == late
    # --overwrite clears it: no snapshot of the longer run survives to be coarse-grained with the new one
    assert main(["ringshear", "--preset", "ci", "--time", "0.05", "--out", out, "--quiet", "--no-vtk",
                 "--overwrite"]) == 0
    assert os.listdir(os.path.join(out, "snapshots")) == ["snap_000001.bin"]
    assert [round(t, 6) for t in map(cg.snapshot_time, cg.snapshots_of(out))] == [0.35]
    # resuming continues the same set-up only
    assert main(["ringshear", "--resume", "--out", out, "--set", "law.mu=0.3", "--quiet"]) == 2
    with pytest.raises(ValueError, match="checkpoint holds another set-up's run: its tangential part's mu is 0.01, this set-up's 0.3"):
        bulk.run(config.resolve({"preset": "ci", "run_time": 0.1, "law": {"mu": 0.3}}).setup, str(tmp_path / "new"),
                 resume=os.path.join(out, "checkpoint.bin"), quiet=True)
    assert not os.path.exists(tmp_path / "new")  # a refused run writes nothing
    # nor does the checkpoint of this set-up continue into a folder that holds another set-up's run
    other = str(tmp_path / "other")
    assert main(["ringshear", "--preset", "ci", "--time", "0.05", "--set", "law.mu=0.3", "--out", other, "--quiet",
                 "--no-vtk"]) == 0
    with pytest.raises(ValueError, match="the run folder .*other holds a run of another set-up.*0.29999"):
        bulk.run(config.resolve({"preset": "ci", "run_time": 0.1}).setup, other,
                 resume=os.path.join(out, "checkpoint.bin"), quiet=True)
    # a set-up the engine refuses leaves an existing run as it was, even with overwrite
    with pytest.raises(ValueError, match="time step"):
        bulk.run(_too_coarse_step(), out, overwrite=True, quiet=True)
    assert os.listdir(os.path.join(out, "snapshots")) == ["snap_000001.bin"]
    # a snapshot the killed attempt wrote after its last checkpoint goes: the continuation writes it again
    stray = os.path.join(out, "snapshots", "snap_000009.bin")
    open(stray, "wb").write(b"from an attempt after the checkpoint")
    assert main(["ringshear", "--resume", "--time", "0.1", "--out", out, "--quiet", "--no-vtk"]) == 0
    assert sorted(os.listdir(os.path.join(out, "snapshots"))) == ["snap_000001.bin", "snap_000002.bin"]
    assert config.resolve(os.path.join(out, "config.toml")).setup.run_time == 0.1
    assert main(["ringshear", "--resume", "--overwrite", "--out", out]) == 2  # they exclude each other


def _too_coarse_step():
    s = bulk.preset("ci")
    s.time_step = 1e-3  # above t_c/10: the engine refuses it
    return s


def test_the_recorded_configuration_is_what_ran(tmp_path):
    out = str(tmp_path / "run")
    assert main(["ringshear", "--preset", "ci", "--time", "0.05", "--threads", "1", "--no-vtk", "--out", out,
                 "--quiet"]) == 0
    rc = config.resolve(os.path.join(out, "config.toml"))
    assert rc.setup.run_time == 0.05 and rc.threads == 1 and rc.vtk is False
    assert json.load(open(os.path.join(out, "setup.json")))["run_time"] == 0.05
    assert "--out NEW_FOLDER" in open(os.path.join(out, "config.toml")).readline()
    # the recorded file runs the same set-up again
    again = str(tmp_path / "again")
    assert main(["ringshear", os.path.join(out, "config.toml"), "--out", again, "--quiet"]) == 0
    a, b = (json.load(open(os.path.join(d, "setup.json"))) for d in (out, again))
    assert a == b
    assert not os.path.exists(os.path.join(again, "vtk"))  # vtk = false was recorded too


@pytest.mark.parametrize("flags, match", [
    (["--time", "-1"], r"run_time \[s\] must be finite and >= 0"),
    (["--time", "nan"], "run_time"),
    (["--threads", "-3"], "config key threads must be a non-negative integer"),
    (["--threads", "100000"], r"threads must be in \[0, 4096\]"),
    (["--set", "geometry.wedge_angle=20furlong"], "the unit 'furlong' of '20furlong' is not one of its units"),
    (["--set", "gravity=-9.81"], r"gravity \[m/s\^2\] must be finite and >= 0"),
    (["--set", "solid_fraction=0.9"], r"solid_fraction must be finite and in \(0.1, 0.74\)"),
    (["--set", "law.type=Luding", "--set", "law.k1=100", "--set", "law.kp=500", "--set", "law.kc=0",
      "--set", "law.phi_f=5"], r"phi_f \[1\] must be finite and in \(0, 1\]"),
])
def test_flags_and_keys_go_through_the_same_checks(tmp_path, capsys, flags, match):
    import re

    assert main(["ringshear", "--preset", "ci", "--out", str(tmp_path / "x"), "--quiet"] + flags) == 2
    err = capsys.readouterr().err
    assert re.search(match, err), err
    assert not os.path.exists(tmp_path / "x")  # nothing ran


def test_angles_take_units_and_law_types_either_spelling():
    rc = config.resolve({"preset": "ci"}, ["geometry.wedge_angle=25deg", "geometry.rotation_rate=0.1rev/s",
                                           "fill_height=21mm"])
    assert rc.setup.geometry.wedge_angle == pytest.approx(np.radians(25), rel=1e-15)
    assert rc.setup.geometry.rotation_rate == pytest.approx(2 * np.pi * 0.1, rel=1e-15)
    assert rc.setup.fill_height == pytest.approx(0.021, rel=1e-15)
    for name in ("Luding", "luding"):
        rc = config.resolve({"preset": "ci", "law": {"type": name, "k1": 500, "kp": 2500, "kc": 0, "phi_f": 0.05}})
        assert type(rc.setup.law.normal) is mc.Luding
    assert mc.law_class("spring_dashpot") is mc.LinearSpringDashpot
    with pytest.raises(ValueError, match=r"Luding \(luding\)"):
        mc.law_class("hooke")


def test_keys_and_the_printed_config_state_units_and_ranges(capsys):
    assert main(["ringshear", "--keys"]) == 0
    keys = capsys.readouterr().out
    for line in ("geometry.wedge_angle", "[rad]", "in (0, 6.28319]", "law.phi_f", "in (0, 1]", "fill_height",
                 "[m] H, the settled height aimed at; > 0", "law.mu", "deg"):
        assert line in keys, line
    # every key a config takes is listed
    for k in list(config.SETUP_KEYS) + [f"geometry.{g}" for g in config.GEOMETRY_KEYS]:
        assert f"  {k} " in keys, k
    assert main(["ringshear", "--preset", "ci", "--print-config"]) == 0
    text = capsys.readouterr().out
    assert "fill_height = 0.02" in text and "# [m] H, the settled height aimed at; > 0" in text
    import tomllib
    assert config.resolve(tomllib.loads(text)).as_dict() == config.resolve({"preset": "ci"}).as_dict()


def test_an_interrupted_write_leaves_no_partial_file(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    target = tmp_path / "profile.png"

    def interrupted(self, fname, **kw):  # Ctrl-C while the PNG is half written
        with open(fname, "wb") as f:
            f.write(b"\x89PNG half")
        raise KeyboardInterrupt

    real = type(fig).savefig
    type(fig).savefig = interrupted
    try:
        with pytest.raises(KeyboardInterrupt):
            _files.save_figure(fig, str(target))
    finally:
        type(fig).savefig = real
    assert os.listdir(tmp_path) == []  # neither a truncated profile.png nor its temporary
    target.write_bytes(b"the old picture")
    with pytest.raises(KeyboardInterrupt):
        with _files.written(str(target), "wb") as f:
            f.write(b"half of the new")
            raise KeyboardInterrupt
    assert target.read_bytes() == b"the old picture" and os.listdir(tmp_path) == ["profile.png"]
    _files.save_figure(fig, str(target))
    assert target.read_bytes()[:4] == b"\x89PNG"
    plt.close(fig)


def test_the_package_writes_every_file_whole():
    # no output file of the package is opened for writing or saved except through mesocontact._files
    import re

    pkg = os.path.dirname(mc.__file__)
    bad = []
    for name in sorted(os.listdir(pkg)):
        if not name.endswith(".py") or name == "_files.py":
            continue
        for n, line in enumerate(open(os.path.join(pkg, name)), 1):
            if re.search(r"""open\([^#]*["'][wa]b?["']""", line) or re.search(r"\.savefig\((?!tmp)|\.to_netcdf\((?!tmp)|savetxt\((?!f)", line):
                bad.append(f"{name}:{n}: {line.strip()}")
    assert bad == []


def test_sigint_during_a_run_leaves_whole_files(tmp_path):
    out = str(tmp_path / "run")
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.Popen([sys.executable, "-m", "mesocontact", "ringshear", "--preset", "ci", "--out", out, "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    t0 = time.time()
    while not os.path.exists(os.path.join(out, "snapshots", "snap_000003.bin")) and time.time() - t0 < 60:
        time.sleep(0.01)
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=60)
    assert p.returncode == 130
    for root, _, files in os.walk(out):
        assert not [f for f in files if ".part" in f], files
    for f in cg.snapshots_of(out):
        bulk.read_snapshot(f)  # every snapshot whole (its CRC-32 checks)
    assert "stopped at t =" in open(os.path.join(out, "run.log")).read()


def test_the_time_series_pvd_and_log_of_a_run(tmp_path):
    out = str(tmp_path / "run")
    assert main(["ringshear", "--preset", "ci", "--time", "0.1", "--out", out, "--quiet"]) == 0
    lines = open(os.path.join(out, "timeseries.csv")).readlines()  # plain CSV: the header, then the rows
    head = lines[0].strip().split(",")
    assert head[:3] == ["time", "kinetic_energy", "elastic_energy"] and "torque_z_rotating" in head
    rows = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    col = {k: rows[:, i] for i, k in enumerate(head)}
    setup = bulk.preset("ci")
    # one row per output interval from t = 0, the settling included, then one per snapshot
    np.testing.assert_allclose(col["time"], np.round(np.arange(0, 0.40001, 0.05), 6), atol=1e-9)
    assert np.all(np.isfinite(col["kinetic_energy"])) and np.all(col["elastic_energy"] >= 0)
    # the band's surface centre is found while shearing, not while settling
    assert np.all(np.isnan(col["band_surface_centre"][col["time"] < setup.settle_time]))
    assert np.all(np.isfinite(col["band_surface_centre"][col["time"] > setup.settle_time]))
    pvd = open(os.path.join(out, "vtk", "snapshots.pvd")).read()
    assert pvd.count("<DataSet") == 2 and 'file="snap_000002.vtu"' in pvd
    log = open(os.path.join(out, "run.log")).read()
    assert "fresh fill" in log and "done at t = 0.4000 s" in log


def test_the_walls_carry_the_weight_of_a_packing_at_rest(tmp_path):
    # an independent truth for the time series' forces: once the packing rests (its kinetic energy
    # 1e-10 of the first second's), the floor, walls and glued particles carry its weight
    out = str(tmp_path / "rest")
    assert main(["ringshear", "--preset", "ci", "--set", "settle_time=2.5", "--set", "output_interval=0.25",
                 "--time", "0", "--no-vtk", "--out", out, "--quiet"]) == 0
    d = np.genfromtxt(os.path.join(out, "timeseries.csv"), delimiter=",", names=True)
    sim = bulk.Simulation.load(os.path.join(out, "checkpoint.bin"))
    mobile = sim.kinds == 0
    weight = float(np.sum(4 / 3 * np.pi * sim.radii[mobile] ** 3 * 2000.0)) * 9.81
    carried = -(d["force_z_standing"] + d["force_z_rotating"])
    assert d["kinetic_energy"][-1] < 1e-6 * d["kinetic_energy"].max()
    assert carried[-1] == pytest.approx(weight, rel=1e-3)
    assert 4 < d["coordination"][-1] < 7  # a packing at rest: each sphere touches 4-7 others or a wall
    # at rest nothing turns: the parts' torques about the axis cancel (each may hold a frictional prestress of
    # 1e-3 weight x R_o); what is left is within 1e-3 of the weight's torque at the outer radius
    total = d["torque_z_standing"][-1] + d["torque_z_rotating"][-1]
    assert abs(total) < 1e-3 * weight * bulk.preset("ci").geometry.outer_radius, d[-1]


# ---- the band, the steady window, the command line and the API ----

@pytest.fixture(scope="module")
def demo_first_second(tmp_path_factory):
    """A demo run's first 2 s of shearing (snapshots every 0.1 s from t = 0.5 s), one thread (the
    same bits on every machine): its band forms at the split within the first 0.2 s, widest at the
    top at first."""
    out = str(tmp_path_factory.mktemp("demo") / "run")
    rc = config.resolve({"preset": "demo", "run_time": 2.0, "vtk": False})
    bulk.run(rc.setup, out, threads=1, vtk=False, quiet=True)  # one thread: no OpenMP barriers under ctest -j2
    return out


def test_the_steady_window_tells_a_moving_band_from_a_steady_one(demo_first_second):
    files = cg.snapshots_of(demo_first_second)
    opts = cg.options(os.path.join(demo_first_second, "setup.json"), width="1d")
    t = [cg.snapshot_time(f) for f in files]
    first = files[:10]  # the first second of shearing
    # an independent look at the transient: in single snapshots, the band near the top (0.9 H) is wider at
    # first than over the rest of that second
    top = []
    for f in first:
        b = cg.fit_band(cg.coarse_grain([f], opts, quiet=True))
        top.append(b.width[np.argmin(abs(b.z - 0.9 * b.surface))])
    assert np.mean(top[:2]) > 1.3 * np.median(top[2:]), top
    moving = cg.steady_window(first, opts)
    assert moving.window[0] >= t[2] - 1e-9, moving  # its first snapshots are not called steady
    assert moving.heights.size == 3 and np.all(moving.heights < moving.surface)
    # the second second: the band stays where it is, steady from its first snapshot
    steady = cg.steady_window(files[10:], opts)
    assert steady.steady and steady.window[0] == pytest.approx(t[10]), steady


def test_no_band_is_fitted_above_the_free_surface(demo_first_second):
    ds = cg.coarse_grain(demo_first_second, kernel="gauss", width="1d", z=(0.0, 0.04, 40), quiet=True)
    band = cg.fit_band(ds)
    H = cg.surface_height(ds)
    assert band.surface == H and 0.015 < H < 0.03  # the demo's packing: H = 24 mm aimed at
    assert band.ok.any() and np.all(band.z[band.ok] <= H)
    a1, a2 = band.a1[band.ok], band.a2[band.ok]
    lo, hi = cg.PLATEAU_RANGE
    assert np.all((a1 - a2 >= lo) & (a1 + a2 <= hi))
    assert f"surface at {H:.4g} m" in repr(band)
    # the fit of the report: A1 = -6.6, A2 = 8.7 is no band, whatever its errors
    assert not cg.band_is_resolved((-6.6, 8.7, 0.08, 0.01), (0.1, 0.1, 1e-4, 1e-4), 0.015, 0.11)
    assert cg.band_is_resolved((0.5, 0.5, 0.08, 0.01), (0.01, 0.01, 1e-4, 1e-4), 0.015, 0.11)


def test_the_cg_command_line_checks_before_it_works(demo_first_second, tmp_path, capsys, monkeypatch):
    assert main(["cg", str(tmp_path / "nowhere")]) == 2
    assert "no such run folder or snapshot file" in capsys.readouterr().err
    calls = []
    real = cg.sums
    for layer in (cg.window, cg.steady):  # the modules that sum snapshots
        monkeypatch.setattr(layer, "sums", lambda *a, **k: calls.append(1) or real(*a, **k))
    assert main(["cg", demo_first_second, "--window", "5,6", "--out", str(tmp_path / "cg")]) == 2
    assert calls == [] and "no snapshot lies in it; the snapshots span 0.5-2.4 s" in capsys.readouterr().err
    assert main(["cg", demo_first_second, "--window", "6,5"]) == 2
    monkeypatch.undo()
    # z coordinates take the wedge's floor as their x-y area
    assert main(["cg", demo_first_second, "--coordinates", "z", "--window", "all", "--out", str(tmp_path / "z"),
                 "--quiet"]) == 0
    z = np.genfromtxt(tmp_path / "z" / "fields.csv", delimiter=",", names=True)
    nu = z["volume_fraction"][(z["z"] > 0.005) & (z["z"] < 0.015)]
    assert np.all((nu > 0.5) & (nu < 0.7)), nu  # a dense packing's volume fraction, as in (r, z)


def test_the_command_line_help_is_complete(capsys):
    import argparse

    assert main(["--help"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("usage: mesocontact [-h] [--version] COMMAND")
    import re

    for cmd in ("figures", "sweep", "ringshear", "cg", "study"):
        assert len(re.findall(rf"^ +{cmd}\b", text, re.M)) == 1, cmd  # each subcommand listed once
    assert "Command line: python3 -m mesocontact {figures,sweep}" not in text  # the stale usage line
    # every flag of every parser says what it does and, where it has one, its default
    from mesocontact.cli import agglomerate as a, cg as c, ringshear as b, study as s

    missing = []
    for name, mod in (("ringshear", b), ("cg", c), ("study", s), ("agglomerate", a)):
        captured = {}

        def grab(self, *a, **k):
            captured["parser"] = self
            raise SystemExit(0)

        real = argparse.ArgumentParser.parse_args
        argparse.ArgumentParser.parse_args = grab
        try:
            with pytest.raises(SystemExit):
                mod.main([])
        finally:
            argparse.ArgumentParser.parse_args = real
        for act in captured["parser"]._actions:
            if act.option_strings and act.dest != "help" and not act.help:
                missing.append(f"{name} {act.option_strings[0]}")
    assert missing == []


def test_the_sweep_command_takes_either_spelling_and_the_best_method(tmp_path):
    out = str(tmp_path / "s.csv")
    assert main(["sweep", "--law", "luding", "-p", "k1=100", "-p", "kp=500", "-p", "kc=50", "-p", "phi_f=0.05",
                 "--chi", "0.1", "10", "--points", "5", "-o", out, "--quiet"]) == 0
    assert "method=exact" in open(out).readline()  # auto: the piecewise-linear law's exact method
    assert main(["sweep", "--law", "Hertz", "-p", "E_star=1e7", "--v", "0.1", "1", "--points", "3", "-o", out,
                 "--quiet"]) == 0
    assert "method=cvode" in open(out).readline()  # Hertz: CVODE, without --method


def test_small_api_defects(pair, law37):
    r = mc.sweep(law37, pair, [0.1, 0.2])
    assert repr(r).startswith("SweepResult(2 impact velocities 0.1-0.2 m/s, e in [")
    assert "anonymous" not in mc.sweep.__doc__ and "-> mesocontact._core.SweepResult" in mc.sweep.__doc__
    assert mc.collide(law37, pair, 0.1).e == mc.collide(law37, pair, 0.1, method="exact").e  # auto: exact
    import pydoc

    doc = pydoc.render_doc(mc.Luding, renderer=pydoc.plaintext)
    assert doc.count("Luding(k1, kp, kc, phi_f") == 1  # the signature once
    assert "Valid: in (0, 1]" in doc
    c = mc.Contact(law37, mc.Coulomb(kt=200 / 7, gamma_t=5e-4, mu=0.5))
    assert repr(c).startswith("Contact(normal=Luding(") and repr(eval(repr(c), vars(mc))) == repr(c)
    with pytest.raises(ValueError, match="atol must be finite and > 0"):
        mc.collide(law37, pair, 0.1, atol=-1.0)


def test_a_run_folder_of_an_earlier_build_resumes(tmp_path):
    # setup.json as builds before the contact model had parts wrote its law (the tangential part
    # as flat kt, gamma_t, mu, G_star_t): the same set-up, so --resume continues it; a changed mu
    # in that form is still another set-up
    import re

    out = str(tmp_path / "run")
    assert main(["ringshear", "--preset", "ci", "--time", "0.05", "--out", out, "--quiet", "--no-vtk"]) == 0
    path = os.path.join(out, "setup.json")
    text = open(path).read()
    law = json.loads(text)["law"]
    t = law["tangential"]["parameters"]
    parts = re.search(r', "tangential": .*"torsion": \{"part": "none", "parameters": \{\}\}\}', text).group(0)
    old = text.replace(parts, f', "kt": {t["kt"]!r}, "gamma_t": {t["gamma_t"]!r}, "mu": {t["mu"]!r}, "G_star_t": 0}}')
    assert '"G_star_t": 0}' in old and '"tangential"' not in old
    open(path, "w").write(old)
    assert main(["ringshear", "--resume", "--out", out, "--time", "0.1", "--quiet"]) == 0
    open(path, "w").write(old.replace(f'"mu": {t["mu"]!r}', '"mu": 0.3'))
    assert main(["ringshear", "--resume", "--out", out, "--time", "0.15", "--quiet"]) == 2
