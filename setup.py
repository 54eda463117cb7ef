"""The monosl Python package for pip: the extension is built by CMake.

`pip install --no-build-isolation .` configures monosl in build-pip/ (beside
build/, so that ccache's objects of a build there are used) with static
libraries and none of the optional parts but Python, builds the target
_monosl, and installs it with the package's Python files and stubs from
python/monosl/. MONOSL_PIP_BUILD_DIR chooses another folder;
CMAKE_BUILD_PARALLEL_LEVEL the number of compile jobs.
"""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
BUILD = Path(os.environ.get("MONOSL_PIP_BUILD_DIR", ROOT / "build-pip"))


def project_version():
    """The version in CMakeLists.txt's project(), the one place it is kept."""
    match = re.search(r"project\(monosl VERSION ([0-9.]+)", (ROOT / "CMakeLists.txt").read_text())
    return match.group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        configure = [
            "cmake", "-S", str(ROOT), "-B", str(BUILD), "-DCMAKE_BUILD_TYPE=Release", "-DBUILD_SHARED_LIBS=OFF",
            "-DMONOSL_TESTS=OFF", "-DMONOSL_BENCH=OFF", "-DMONOSL_WITH_PYTHON=ON", "-DMONOSL_WITH_STATION=OFF",
            "-DMONOSL_WITH_ARAVIS=OFF", "-DMONOSL_WITH_POSTGRES=OFF", "-DMONOSL_WITH_MQTT=OFF",
            f"-DPython3_EXECUTABLE={sys.executable}",
        ]
        subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.run(["cmake", "--build", str(BUILD), "--target", "_monosl", "-j", jobs], check=True)
        built = sorted((BUILD / "python" / "monosl").glob("_monosl*.so"))
        if not built:
            raise RuntimeError(f"CMake built no _monosl module under {BUILD / 'python' / 'monosl'}")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built[-1], target)


BUILD.mkdir(parents=True, exist_ok=True)
setup(
    version=project_version(),
    packages=["monosl"],
    package_dir={"monosl": "python/monosl"},
    package_data={"monosl": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("monosl._monosl", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": str(BUILD / "setuptools")}, "egg_info": {"egg_base": str(BUILD)}},
    zip_safe=False,
)
