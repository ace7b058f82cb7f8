"""The command line on a small config, and its errors."""
import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import mesocontact as mc
from mesocontact.cli import main


def _rows(path):
    with open(path) as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    return list(csv.DictReader(lines))


def test_sweep_from_toml(tmp_path, law37, pair):
    cfg = tmp_path / "c.toml"
    cfg.write_text("""
[law]
type = "Luding"
k1 = 100.0
kp = 500.0
kc = 100.0
phi_f = 0.05
[pair]
radius = 1.1e-3
density = 2000.0
[sweep]
chi = { min = 0.1, max = 10.0, points = 9 }
method = "exact"
output = "%s"
plot = "%s"
""" % (tmp_path / "out.csv", tmp_path / "out.png"))
    assert main(["sweep", str(cfg)]) == 0
    rows = _rows(tmp_path / "out.csv")
    assert len(rows) == 9
    chi = np.array([float(r["chi"]) for r in rows])
    np.testing.assert_allclose(chi, np.geomspace(0.1, 10, 9), rtol=1e-12)
    e = np.array([float(r["e"]) for r in rows])
    ref = mc.sweep(law37, pair, chi * law37.v_p(pair), method="exact").e
    np.testing.assert_allclose(e, ref, rtol=1e-12, atol=1e-15)
    assert os.path.getsize(tmp_path / "out.png") > 1000


def test_sweep_from_json_and_flags(tmp_path):
    cfg = {"law": {"type": "WaltonBraun", "k1": 100.0, "k2": 400.0},
           "sweep": {"v": {"min": 0.01, "max": 1.0, "points": 4}, "method": "cvode"}}
    p = tmp_path / "c.json"
    p.write_text(json.dumps(cfg))
    assert main(["sweep", str(p), "-o", str(tmp_path / "a.csv")]) == 0
    assert all(abs(float(r["e"]) - 0.5) < 1e-9 for r in _rows(tmp_path / "a.csv"))
    assert main(["sweep", "--law", "LinearSpringDashpot", "-p", "k=100", "-p", "gamma=0.001",
                 "--v", "0.01", "1", "--points", "3", "-o", str(tmp_path / "b.csv")]) == 0
    assert len(_rows(tmp_path / "b.csv")) == 3


def test_cli_errors(tmp_path, capsys):
    p = tmp_path / "bad.json"
    p.write_text(json.dumps({"law": {"type": "Luding", "k1": 100, "kp": 50, "kc": 0, "phi_f": 0.05},
                             "sweep": {"chi": {"min": 0.1, "max": 1, "points": 3}}}))
    assert main(["sweep", str(p)]) == 2
    assert "limit_stiffness" in capsys.readouterr().err
    p.write_text(json.dumps({"law": {"type": "JKR"}, "sweep": {"v": {"min": 0.1, "max": 1, "points": 3}}}))
    assert main(["sweep", str(p)]) == 2
    assert "law type" in capsys.readouterr().err


def test_module_help():
    out = subprocess.run([sys.executable, "-m", "mesocontact", "--help"], capture_output=True, text=True, env=os.environ)
    assert out.returncode == 0 and "figures" in out.stdout and "sweep" in out.stdout


def test_figures_subset(tmp_path):
    assert main(["figures", "--out", str(tmp_path), "--only", "3.7,3.10"]) == 0
    for n in ("3.7", "3.10"):
        assert os.path.getsize(tmp_path / f"fig{n}.png") > 10000
        assert len(_rows(tmp_path / f"fig{n}.csv")) > 50
    diffs = _rows(tmp_path / "differences.csv")
    assert max(float(d["max_abs_difference"]) for d in diffs if d["method"] == "exact") < 1e-12
    assert max(float(d["max_abs_difference"]) for d in diffs if d["method"] == "cvode") < 1e-9


def test_one_version_everywhere(capsys):
    import re
    import subprocess

    import mesocontact

    assert main(["--version"]) == 0 and capsys.readouterr().out.strip() == f"mesocontact {mesocontact.__version__}"
    build = os.path.dirname(os.path.dirname(os.path.dirname(mesocontact.__file__)))
    cxx = subprocess.run([os.path.join(build, "mesocontact-ringshear"), "--version"], capture_output=True, text=True)
    assert cxx.returncode == 0 and cxx.stdout.strip() == f"mesocontact {mesocontact.__version__}"
    top = open(os.path.join(os.path.dirname(__file__), "..", "..", "CMakeLists.txt")).read()
    assert re.search(r"project\(mesocontact VERSION ([0-9.]+)", top).group(1) == mesocontact.__version__


def test_exit_status_says_what_went_wrong(tmp_path, capsys, monkeypatch):
    # 2: usage (bad flags, bad values, missing inputs; nothing ran); 1: a run that failed; 130: Ctrl-C
    from mesocontact import cli

    assert main(["sweep", str(tmp_path / "missing.toml")]) == 2
    assert main(["sweep", "--bogus"]) == 2
    assert main(["cg", str(tmp_path / "missing")]) == 2
    assert main(["measure", str(tmp_path / "missing")]) == 2
    assert main(["measure", str(tmp_path)]) == 2  # a folder that is no run
    assert "not a ring-shear run folder" in capsys.readouterr().err
    p = tmp_path / "ok.json"
    p.write_text(json.dumps({"law": {"type": "Luding", "k1": 100, "kp": 500, "kc": 0, "phi_f": 0.05},
                             "sweep": {"chi": {"min": 0.1, "max": 1, "points": 3}}}))
    capsys.readouterr()

    def failing(*a, **k):
        raise RuntimeError("the integrator gave up")

    monkeypatch.setattr(cli, "run_sweep", failing)
    assert main(["sweep", str(p)]) == 1
    assert "run failed: the integrator gave up" in capsys.readouterr().err

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "run_sweep", interrupted)
    assert main(["sweep", str(p)]) == 130


def test_sweep_of_a_hertz_law(tmp_path):
    p = tmp_path / "hertz.toml"
    p.write_text('[law]\ntype = "Hertz"\nE_star = 1e8\nA = 2e-6\n[pair]\nradius = 1e-3\ndensity = 2500.0\n'
                 '[sweep]\nv = { min = 0.1, max = 10.0, points = 4 }\nmethod = "cvode"\n')
    assert main(["sweep", str(p), "-o", str(tmp_path / "h.csv")]) == 0
    e = [float(r["e"]) for r in _rows(tmp_path / "h.csv")]
    assert len(e) == 4 and all(0 < x < 1 for x in e) and e == sorted(e, reverse=True)  # e falls with v


def test_long_commands_show_progress_unless_quiet(tmp_path, capsys):
    args = ["sweep", "--law", "Luding", "-p", "k1=100", "-p", "kp=500", "-p", "kc=100", "-p", "phi_f=0.05",
            "--chi", "0.01", "10", "--points", "60"]
    assert main(args + ["-o", str(tmp_path / "a.csv")]) == 0
    err = capsys.readouterr().err
    assert "sweep: 60/60 after " in err and " s left" in err  # captured: not a terminal, so lines
    assert main(args + ["-o", str(tmp_path / "b.csv"), "--quiet"]) == 0
    out = capsys.readouterr()
    assert out.err == "" and out.out == ""
    assert open(tmp_path / "a.csv").read() == open(tmp_path / "b.csv").read()  # chunks change nothing


def test_progress_writes_lines_not_carriage_returns_into_a_log():
    # a log file (not a terminal): a plain line per tenth of the work, no '\r'; quiet: nothing
    import io

    from mesocontact.progress import Progress

    log = io.StringIO()
    p = Progress(40, "coarse-graining", stream=log)
    for _ in range(40):
        p.step()
    lines = log.getvalue().splitlines()
    assert "\r" not in log.getvalue() and len(lines) == 10
    assert lines[0].startswith("coarse-graining: 4/40 after ") and lines[-1].startswith("coarse-graining: 40/40 ")
    quiet = io.StringIO()
    q = Progress(40, "x", quiet=True, stream=quiet)
    for _ in range(40):
        q.step()
    assert quiet.getvalue() == ""


def test_a_ring_shear_run_writes_no_carriage_returns_into_a_log(tmp_path):
    # the engine's progress: a bar on a terminal (every 2 s), a plain line a minute into a pipe or file;
    # a ci run of 2 s of shearing takes more than the bar's 2 s here
    import subprocess

    import mesocontact

    build = os.path.dirname(os.path.dirname(os.path.dirname(mesocontact.__file__)))
    run = subprocess.run([os.path.join(build, "mesocontact-ringshear"), "--preset", "ci", "--time", "2", "--no-vtk",
                          "--threads", "1", "--out", str(tmp_path / "run")], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "\r" not in run.stderr and "done at t = " in run.stderr
