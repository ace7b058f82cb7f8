"""pip install --no-build-isolation . builds and installs the package with what Debian ships
(pyproject.toml + setup.py drive the same CMake project); here into a temporary folder, reusing
the test build's CMake tree (MESOCONTACT_BUILD_DIR) so that nothing is compiled twice."""
import os
import subprocess
import sys

import pytest

import mesocontact

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def test_pip_install_into_a_folder(tmp_path):
    pytest.importorskip("pip")
    build = os.path.dirname(os.path.dirname(os.path.dirname(mesocontact.__file__)))  # build/python/mesocontact
    env = dict(os.environ, MESOCONTACT_BUILD_DIR=build)
    target = tmp_path / "site"
    out = subprocess.run([sys.executable, "-m", "pip", "install", "--no-build-isolation", "--no-deps", "--no-index",
                          "--target", str(target), ROOT], capture_output=True, text=True, env=env, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(target)
    code = ("import mesocontact as mc; print(mc.__file__); "
            "law = mc.Luding(k1=1e2, kp=5e2, kc=1e2, phi_f=0.05); pair = mc.Pair(radius=1.1e-3, density=2000.0); "
            "print(mc.__version__, round(mc.collide(law, pair, 0.3 * law.v_p(pair), method='exact').e, 12))")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert run.returncode == 0, run.stderr
    path, rest = run.stdout.strip().split("\n")
    assert path.startswith(str(target))
    assert rest == f"{mesocontact.__version__} 0.5"
    assert (target / "bin" / "mesocontact").exists()
    # the subpackages too: the command line's own parsers live in mesocontact.cli
    assert (target / "mesocontact" / "cli" / "ringshear.py").exists()
