"""Installs the inklearn Python module with pip: `pip install --no-build-isolation .` from this
folder (docs/python.md). Builds the CMake target inklearn_python of the repository (the module
and every plugin) into $INKLEARN_BUILD_DIR (default: the repository's build/, reused when it is
already there), then packages the module, its pure-Python files, the core library and the image
codecs (inklearn/_lib) and the plugins (inklearn/plugins). Nothing is downloaded: build isolation
would need the network."""
import os
import shutil
import subprocess
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = Path(__file__).resolve().parent
REPO = HERE.parent


def version():
    for line in (REPO / "CMakeLists.txt").read_text().splitlines():
        if line.startswith("project(inklearn VERSION"):
            return line.split("VERSION")[1].split()[0]
    raise RuntimeError("no project version in CMakeLists.txt")


class BuildWithCMake(build_py):
    """build_py that first builds the module with CMake and copies it and its libraries in."""

    def run(self):
        build = Path(os.environ.get("INKLEARN_BUILD_DIR", REPO / "build")).resolve()
        subprocess.run(["cmake", "-S", str(REPO), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                        "-DINKLEARN_BUILD_PYTHON=ON", "-DPython3_EXECUTABLE=" + os.environ.get("PYTHON", "/usr/bin/python3")],
                       check=True, stdout=subprocess.DEVNULL)
        subprocess.run(["cmake", "--build", str(build), "--target", "inklearn_python", "-j", str(os.cpu_count() or 2)],
                       check=True)
        super().run()
        package = Path(self.build_lib) / "inklearn"
        package.mkdir(parents=True, exist_ok=True)
        for f in (build / "python" / "inklearn").glob("_inklearn*.so"):
            shutil.copy2(f, package / f.name)
        (package / "_lib").mkdir(exist_ok=True)
        for f in [*(build / "lib").glob("libinklearn_core.so*"), build / "lib" / "libinklearn_codecs.so"]:
            shutil.copy2(f, package / "_lib" / f.name, follow_symlinks=True)
        shutil.copytree(build / "lib" / "inklearn" / "plugins", package / "plugins", dirs_exist_ok=True)


class BinaryDistribution(Distribution):
    def has_ext_modules(self):
        return True  # a compiled module: the wheel is for this platform and Python


setup(
    name="inklearn",
    version=version(),
    description="inklearn's plugins (mixture models, GMR, DMP, metrics) from numpy, and its pipelines",
    packages=["inklearn"],
    package_dir={"inklearn": "inklearn"},
    python_requires=">=3.8",
    install_requires=["numpy"],
    cmdclass={"build_py": BuildWithCMake},
    distclass=BinaryDistribution,
    zip_safe=False,
)
