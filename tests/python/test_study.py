"""Studies (mesocontact.study): a tiny study of two ci points runs, resumes after a kill and
gives the table an uninterrupted study gives; and the band-centre reading of eq. 5.5."""
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from mesocontact import study, study_analysis
from mesocontact.cli.study import main as study_main

TINY = """
[study]
name = "tiny"
analysis = "friction"
output = "{out}"
threads = 1
why = "two ci points for the tests"
[base]
preset = "ci"
run_time = 0.4
output_interval = 0.05
checkpoint_interval = 0.1
[sweep]
"law.mu" = [0.01, 0.5]
"""


def _write(tmp_path, out):
    p = tmp_path / f"{out}.toml"
    p.write_text(TINY.format(out=out))
    return str(p)


def _run(path):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.Popen([sys.executable, "-m", "mesocontact", "study", path], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, env=env)


def _rows(folder):
    t = study.read_table(os.path.join(folder, "table.csv"))
    return {k: v for k, v in t.items() if k not in ("wall_seconds", "notes", "command")}  # the command names the file


def test_a_killed_study_resumes_and_gives_the_uninterrupted_table(tmp_path):
    killed = _write(tmp_path, "killed")
    folder = str(tmp_path / "killed")
    p = _run(killed)
    ckpt = os.path.join(folder, "points", "01", "checkpoint.bin")
    t0 = time.time()
    while not os.path.exists(ckpt) and p.poll() is None and time.time() - t0 < 120:
        time.sleep(0.02)
    assert p.poll() is None, "the study ended before its second point wrote a checkpoint:\n" + p.stdout.read()
    p.send_signal(signal.SIGKILL)  # no clean stop: the last checkpoint is all there is
    p.wait()
    assert os.path.exists(os.path.join(folder, "points", "00", "measured.json"))
    assert not os.path.exists(os.path.join(folder, "points", "01", "measured.json"))
    p = _run(killed)
    log = p.communicate(timeout=300)[0]
    assert p.returncode == 0, log
    assert "done before with this configuration, skipped" in log and "resuming" in log, log
    # the same study uninterrupted
    p = _run(_write(tmp_path, "whole"))
    assert p.communicate(timeout=300)[0] is not None and p.returncode == 0
    a, b = _rows(folder), _rows(str(tmp_path / "whole"))
    assert list(a) == list(b) and len(a["point"]) == 2
    for k in a:
        if isinstance(a[k], np.ndarray):
            np.testing.assert_array_equal(a[k], b[k], err_msg=k)  # a restart is exact
        else:
            assert a[k] == b[k], k
    for f in ("table.csv", "fits.csv", "summary.png", "study.json"):
        assert os.path.exists(os.path.join(folder, f)), f
    r = study_analysis.load(folder)
    assert list(r.swept("law.mu")) == [0.01, 0.5]
    assert r.point_csv(0, "band") and r.point_csv(0, "local")


def test_an_interrupted_study_stops_with_130_and_a_changed_study_is_refused(tmp_path):
    path = _write(tmp_path, "int")
    p = _run(path)
    ckpt = os.path.join(str(tmp_path / "int"), "points", "00", "checkpoint.bin")
    t0 = time.time()
    while not os.path.exists(ckpt) and time.time() - t0 < 120:
        time.sleep(0.02)
    p.send_signal(signal.SIGINT)
    log = p.communicate(timeout=120)[0]
    assert p.returncode == 130, log
    # the study file changed under the started point: refused, naming the point's file
    (tmp_path / "int.toml").write_text(TINY.format(out="int").replace("run_time = 0.4", "run_time = 0.3"))
    p = _run(path)
    log = p.communicate(timeout=120)[0]
    assert p.returncode == 2 and "differs from the study's point 0" in log, log
    # a longer run_time is refused too, unless --extend continues the point
    (tmp_path / "int.toml").write_text(TINY.format(out="int").replace("run_time = 0.4", "run_time = 0.5"))
    p = _run(path)
    log = p.communicate(timeout=120)[0]
    assert p.returncode == 2 and "--extend continues them" in log, log


@pytest.mark.parametrize("bad, match", [
    ("[sweep]\n", "at least one swept key"),
    ('[sweep]\n"law.mu" = [0.1, 0.2]\nfill_height = [0.02]\n', "equal lengths"),
    ('[sweep]\n"law.mux" = [0.1]\n', "did you mean law.mu"),
    ('[study]\nanalysis = "nope"\n[sweep]\n"law.mu" = [0.1]\n', "analysis must be one of"),
    ('[studdy]\n', "unknown study section"),
])
def test_bad_study_files_are_refused(tmp_path, bad, match):
    p = tmp_path / "bad.toml"
    p.write_text('[base]\npreset = "ci"\n' + bad if not bad.startswith("[studdy]") else bad)
    with pytest.raises(ValueError, match=match):
        study.Study(str(p))


def test_a_grid_sweep_takes_every_combination(tmp_path):
    p = tmp_path / "g.toml"
    p.write_text('[base]\npreset = "ci"\n[sweep]\ngrid = true\n"law.mu" = [0.1, 0.2]\nfill_height = [0.02, 0.03, 0.04]\n')
    s = study.Study(str(p))
    assert len(s.points) == 6 and s.swept[5] == {"law.mu": 0.2, "fill_height": 0.04}
    assert s.points[5].setup.fill_height == 0.04 and s.points[5].setup.law.mu == 0.2


def test_the_centre_profile_solves_its_defining_equation_and_its_fit_recovers_beta():
    H, rs, beta = 0.036, 0.085, 2.3
    z = np.linspace(0, 0.03, 13)
    rc = study.centre_profile(z, H, rs, beta)
    # the band above z is the surface band of a layer H - z over a split at r_c(z) (eq. 2.2)
    surface = rs * (1 - (H / rs) ** beta)
    np.testing.assert_allclose(rc * (1 - ((H - z) / rc) ** beta), surface, rtol=0, atol=1e-12)
    assert rc[0] == pytest.approx(rs, abs=1e-12) and np.all(np.diff(rc) < 0)
    b, e = study.fit_centre_profile(z, rc + 1e-5 * np.sin(40 * z), H, rs)
    assert abs(b - beta) < 0.05 and e < 0.05


def test_a_failed_point_is_recorded_and_the_study_goes_on(tmp_path, monkeypatch):
    from mesocontact import bulk

    real = bulk.run

    def blow_up_the_first(setup, out, **kw):
        if setup.name.endswith("[0]"):
            raise RuntimeError("bulk: the run blew up (a test)")
        return real(setup, out, **kw)

    monkeypatch.setattr(bulk, "run", blow_up_the_first)
    path = _write(tmp_path, "fail")
    assert study_main([path, "--quiet"]) == 1
    folder = str(tmp_path / "fail")
    assert open(os.path.join(folder, "points", "00", "failed.txt")).read().startswith("bulk: the run blew up")
    t = study.read_table(os.path.join(folder, "table.csv"))
    assert list(t["point"]) == [1.0]
    assert "blew up" in open(os.path.join(folder, "failures.csv")).read()
    assert study_main([path, "--quiet"]) == 1  # skipped, still reported
    monkeypatch.setattr(bulk, "run", real)
    assert study_main([path, "--quiet", "--retry-failed"]) == 0
    assert list(study.read_table(os.path.join(folder, "table.csv"))["point"]) == [0.0, 1.0]
