"""`pip install --no-build-isolation ./python` (docs/python.md): builds the extension with the
project's CMake (Debian's pybind11-dev and python3-numpy; no PyPI) and installs the package.
The interpreter running pip is the one the module is built for."""
import pathlib
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent.parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = pathlib.Path(self.build_temp) / "cmake"
        build.mkdir(parents=True, exist_ok=True)
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                        "-DBUILD_TESTING=OFF", "-DUAVNAV_BUILD_BENCHMARKS=OFF",
                        f"-DUAVNAV_PYTHON={sys.executable}"], check=True)
        subprocess.run(["cmake", "--build", str(build), "--target", "uavnav_python", "-j2"],
                       check=True)
        built = next((build / "python" / "uavnav").glob("_uavnav*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)


setup(
    name="uavnav",
    version=re.search(r"project\(uavnav VERSION ([0-9.]+)",
                      (ROOT / "CMakeLists.txt").read_text()).group(1),
    description="UAV relay environment, baselines and agents (arXiv 2003.04816) from Python",
    packages=["uavnav"],
    ext_modules=[Extension("uavnav._uavnav", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
)
