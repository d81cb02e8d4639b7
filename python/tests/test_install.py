"""The installed package: imported from site-packages (not the source tree), beside cv2 in one
process with one OpenCV, and its libopencv_mlsd the copy bundled in the package (so the install
does not depend on the build folder it was made from)."""
import json
import subprocess
import sys

from conftest import REPO

PROBE = r"""
import json, os, cv2, mlsd
maps = [l.split()[-1] for l in open("/proc/self/maps") if l.rstrip().endswith(".so") or ".so." in l]
print(json.dumps({
    "package": os.path.dirname(os.path.realpath(mlsd.__file__)),
    "core": sorted({p for p in maps if "libopencv_core" in p}),
    "mlsd_lib": sorted({p for p in maps if "libopencv_mlsd" in p}),
    "cv2": os.path.realpath(cv2.__file__),
    "error": mlsd.error is cv2.error,
}))
"""


def probe():
    out = subprocess.run([sys.executable, "-c", PROBE], check=True, capture_output=True, text=True,
                         cwd="/").stdout
    return json.loads(out)


def test_one_opencv_beside_cv2():
    r = probe()
    print(r)
    assert len(r["core"]) == 1, r["core"]
    assert r["error"]


def test_installed_and_self_contained():
    r = probe()
    assert "site-packages" in r["package"] and not r["package"].startswith(str(REPO / "python"))
    assert r["mlsd_lib"] == [r["package"] + "/libopencv_mlsd.so.0"]
