"""Builds the mlsd Python package: the pybind11 extension mlsd._mlsd against the system OpenCV
(pkg-config opencv4) and this repository's libopencv_mlsd, which is bundled beside it.

    pip install --no-build-isolation --no-index ./python

The library comes from MLSD_LIBRARY (the libopencv_mlsd.so.0 of a CMake build of this repository,
as scripts/setup.sh passes it; relative to the repository root), or else from a CMake build of the library target alone, made here:
its vector kernels are compiled from sources that CMake generates per instruction set
(modules/mlsd/cmake/mlsd_dispatch.cmake), so CMake, not setuptools, builds it. MLSD_BUILD_JOBS
sets that build's parallelism (default: all cores). MLSD_PYTHON_BUILD_DIR moves setuptools' build
folder and egg-info out of python/ (default python/build; relative to the repository root).
"""
import os
import re
import shutil
import subprocess
from pathlib import Path

from pybind11.setup_helpers import Pybind11Extension
from setuptools import setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
# The file name the extension asks the loader for (the library's SONAME).
SONAME = "libopencv_mlsd.so.0"


def project_version():
    text = (REPO / "CMakeLists.txt").read_text()
    return re.search(r"project\(mlsd VERSION ([0-9.]+)", text).group(1)


def opencv_include_dirs():
    try:
        flags = subprocess.run(["pkg-config", "--cflags-only-I", "opencv4"], check=True,
                               capture_output=True, text=True).stdout.split()
    except (OSError, subprocess.CalledProcessError) as e:
        raise SystemExit("mlsd: pkg-config opencv4 failed (%s): install libopencv-dev and pkg-config" % e)
    return [f[2:] for f in flags]


class BuildExt(build_ext):
    def mlsd_library(self):
        given = os.environ.get("MLSD_LIBRARY")
        if given:
            # pip runs this in python/, wherever it was started: a relative path is the repository's.
            lib = (REPO / given).resolve()
            if not lib.is_file():
                raise SystemExit("mlsd: MLSD_LIBRARY=%s is not a file (relative paths start at %s)" % (given, REPO))
            return lib
        build = Path(self.build_temp).resolve() / "cmake"
        jobs = os.environ.get("MLSD_BUILD_JOBS") or str(os.cpu_count() or 1)
        subprocess.run(["cmake", "-S", str(REPO), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                        "-DMLSD_BUILD_TESTS=OFF", "-DMLSD_BUILD_APPS=OFF", "-DMLSD_BUILD_SAMPLES=OFF", "-DMLSD_BUILD_PERF=OFF"], check=True)
        subprocess.run(["cmake", "--build", str(build), "--target", "mlsd", "-j", jobs], check=True)
        return (build / "modules" / "mlsd" / SONAME).resolve()

    def run(self):
        lib = self.mlsd_library()
        # The linker finds -lopencv_mlsd as libopencv_mlsd.so; the extension records the SONAME.
        stage = Path(self.build_temp).resolve() / "mlsd-lib"
        stage.mkdir(parents=True, exist_ok=True)
        shutil.copy2(lib, stage / SONAME)
        link = stage / "libopencv_mlsd.so"
        if link.is_symlink() or link.exists():
            link.unlink()
        link.symlink_to(SONAME)
        for ext in self.extensions:
            ext.library_dirs.append(str(stage))
        super().run()
        # Bundled beside the extension, found through its RUNPATH ($ORIGIN): the installed package
        # does not depend on the build folder.
        dest = Path(self.get_ext_fullpath("mlsd._mlsd")).parent
        shutil.copy2(stage / SONAME, dest / SONAME)


build_dir = (REPO / os.environ["MLSD_PYTHON_BUILD_DIR"]) if os.environ.get("MLSD_PYTHON_BUILD_DIR") else HERE / "build"
build_dir.mkdir(parents=True, exist_ok=True)

setup(
    version=project_version(),
    options={"build": {"build_base": str(build_dir)}, "egg_info": {"egg_base": str(build_dir)}},
    ext_modules=[
        Pybind11Extension(
            "mlsd._mlsd",
            ["src/mlsd_python.cpp"],
            include_dirs=[str(REPO / "modules" / "mlsd" / "include")] + opencv_include_dirs(),
            libraries=["opencv_mlsd", "opencv_dnn", "opencv_imgproc", "opencv_core"],
            extra_link_args=["-Wl,-rpath,$ORIGIN"],
            cxx_std=17,
        )
    ],
    cmdclass={"build_ext": BuildExt},
)
