"""The Python module's build for pip (pyproject.toml): CMake builds the target resection_python
(python/CMakeLists.txt) with the precompiled library, for the interpreter running pip, and its
extension is copied into the wheel beside python/resection/."""
import pathlib
import re
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).parent.resolve()


def version():
    text = (ROOT / "include" / "resection" / "version.hpp").read_text()
    parts = [re.search(rf"#define RESECTION_VERSION_{p} (\d+)", text).group(1)
             for p in ("MAJOR", "MINOR", "PATCH")]
    return ".".join(parts)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        subprocess.check_call([
            "cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
            "-DRESECTION_PRECOMPILED=ON", "-DRESECTION_BUILD_PYTHON=ON",
            "-DRESECTION_BUILD_TESTS=OFF", "-DRESECTION_BUILD_CLI=OFF",
            "-DRESECTION_BUILD_BENCH=OFF", "-DRESECTION_INSTALL=OFF",
            f"-DPython3_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "resection_python",
                               "--parallel", "2"])
        built = next((build / "python" / "resection").glob("_resection*"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        self.copy_file(str(built), str(target))


setup(
    version=version(),
    packages=["resection"],
    package_dir={"": "python"},
    package_data={"resection": ["__init__.pyi", "py.typed"]},
    ext_modules=[Extension("resection._resection", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
)
