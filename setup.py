"""Builds the compiled core with the project's CMake (see pyproject.toml): the version comes from
project(VERSION) in CMakeLists.txt, the one place it is set. MESOCONTACT_BUILD_DIR reuses a
configured build tree instead of a fresh one."""
import os
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))
VERSION = re.search(r"project\(mesocontact VERSION ([0-9.]+)", open(os.path.join(HERE, "CMakeLists.txt")).read()).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.environ.get("MESOCONTACT_BUILD_DIR") or os.path.join(os.path.abspath(self.build_temp), "cmake")
        if not os.path.isfile(os.path.join(build, "CMakeCache.txt")):
            subprocess.check_call(["cmake", "-S", HERE, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                                   "-DMESOCONTACT_TESTS=OFF", f"-DPython3_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", build, "--target", "mesocontact_python", "-j",
                               str(os.cpu_count() or 2)])
        built = [f for f in os.listdir(os.path.join(build, "python", "mesocontact")) if f.startswith("_core.")]
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copy(os.path.join(build, "python", "mesocontact", built[0]), target)


setup(version=VERSION, ext_modules=[Extension("mesocontact._core", sources=[])], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": "build-pip"}, "egg_info": {"egg_base": "build-pip"}})
