"""setup.py: the extension taut._taut for `pip install .`, built by the project's own CMake.

pyproject.toml holds the metadata; this only adds the extension: CMake configures the
repository with the tests, benchmarks and examples off, for the Python that runs pip
(-DPython_EXECUTABLE), and builds the one target taut_python. TAUT_CMAKE_ARGS adds arguments
(split on spaces); TAUT_BUILD_JOBS sets the parallel jobs (default: all cores).
"""
import glob
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.path.join(os.path.abspath(self.build_temp), "cmake")
        configure = ["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                     "-DPython_EXECUTABLE=" + sys.executable, "-DTAUT_BUILD_PYTHON=ON",
                     "-DTAUT_BUILD_TESTS=OFF", "-DTAUT_BUILD_BENCH=OFF",
                     "-DTAUT_BUILD_EXAMPLES=OFF"]
        if shutil.which("ninja") and not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            configure += ["-G", "Ninja"]
        configure += os.environ.get("TAUT_CMAKE_ARGS", "").split()
        jobs = os.environ.get("TAUT_BUILD_JOBS") or str(os.cpu_count() or 1)
        subprocess.check_call(configure)
        subprocess.check_call(["cmake", "--build", build_dir, "--target", "taut_python",
                               "-j", jobs])
        built = glob.glob(os.path.join(build_dir, "python", "taut", "_taut*.so"))
        if len(built) != 1:
            raise RuntimeError("the CMake build made no single taut/_taut*.so: %r" % built)
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(built[0], target)


setup(ext_modules=[Extension("taut._taut", sources=[])],
      cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": "build-pip"}})
