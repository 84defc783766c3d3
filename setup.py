"""Builds the extension with the project's CMake build (target spatialpin_python) and packages it.

SPATIALPIN_BUILD_DIR names the CMake build folder (default: build); an existing one is reused.
"""

import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = pathlib.Path(os.environ.get("SPATIALPIN_BUILD_DIR", ROOT / "build")).resolve()
        configure = ["cmake", "-S", str(ROOT), "-B", str(build), "-DSPATIALPIN_BUILD_PYTHON=ON"]
        if not (build / "CMakeCache.txt").exists():
            configure += ["-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release", f"-DSPATIALPIN_PYTHON={sys.executable}"]
        subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", str(build), "--target", "spatialpin_python", "-j",
                        os.environ.get("JOBS", str(os.cpu_count() or 1))], check=True)
        built = next((build / "python" / "spatialpin").glob("_native*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


setup(ext_modules=[Extension("spatialpin._native", sources=[])], cmdclass={"build_ext": CMakeBuild})
