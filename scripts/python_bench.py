#!/usr/bin/env python3
"""The binding's cost against the C++ library's, printed as the tables of doc/performance.md
("Python"). Rounds alternate between the C++ tool (mlsd_detect --repeat) and the same calls from
Python in this process, so that both see the same machine state.

    build/venv/bin/python scripts/python_bench.py [--rounds 9] [--repeat 20] [--threads 2] [--build build]

1. detect(): mlsd.LineSegmentDetector.detect on building.jpg, 320 tiny, default Params, against
   mlsd_detect --repeat's median of C++ detect() calls (both after warm-up calls).
2. The line map: mlsd.ControlNetAnnotator's call (resize, detect, drawLineMap, resize) against
   mlsd_detect --preset controlnet --aspect --repeat, the same detection in C++ (512 large).
"""
import argparse
import re
import statistics
import subprocess
import time
from pathlib import Path

import cv2

import mlsd

REPO = Path(__file__).resolve().parents[1]
IMAGE = "/usr/share/doc/opencv-doc/examples/data/building.jpg"


def cpp_median(cli, model, repeat, threads, extra=()):
    out = subprocess.run([str(cli), "--model", str(model), "--input", IMAGE, "--repeat", str(repeat),
                          "--threads", str(threads), *extra], check=True, capture_output=True, text=True).stdout
    return float(re.search(r"median_ms: ([0-9.]+)", out).group(1))


def py_median(call, repeat):
    for _ in range(3):
        call()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        call()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--build", default=str(REPO / "build"))
    ap.add_argument("--models", default=str(REPO / "models"))
    a = ap.parse_args()
    cli = Path(a.build) / "apps" / "mlsd_detect"
    models = Path(a.models)
    cv2.setNumThreads(a.threads)
    image = cv2.imread(IMAGE)
    rgb = image[..., ::-1].copy()
    tiny = mlsd.createLineSegmentDetector(str(models / "mlsd_320x320_tiny.onnx"))
    annotator = mlsd.ControlNetAnnotator(str(models / "mlsd_512x512_large.onnx"))
    rows = {"detect_cpp": [], "detect_py": [], "map_cpp": [], "map_py": []}
    for _ in range(a.rounds):
        rows["detect_cpp"].append(cpp_median(cli, models / "mlsd_320x320_tiny.onnx", a.repeat, a.threads))
        rows["detect_py"].append(py_median(lambda: tiny.detect(image), a.repeat))
        rows["map_cpp"].append(cpp_median(cli, models / "mlsd_512x512_large.onnx", max(a.repeat // 4, 1), a.threads,
                                          ("--preset", "controlnet", "--aspect")))
        rows["map_py"].append(py_median(lambda: annotator(rgb), max(a.repeat // 4, 1)))
    m = {k: statistics.median(v) for k, v in rows.items()}
    # Each round's pair ran back to back: the median of their ratios is what load changes least.
    ratio = {k: statistics.median(p / c for p, c in zip(rows[k + "_py"], rows[k + "_cpp"])) for k in ("detect", "map")}
    cpu = next((l.split(":", 1)[1].strip() for l in subprocess.run(["lscpu"], capture_output=True, text=True)
                .stdout.splitlines() if l.startswith("Model name")), "?")
    print("CPU: %s; %d threads; %d rounds of %d calls, medians of the round medians" % (cpu, a.threads, a.rounds, a.repeat))
    print()
    print("| call (building.jpg, 868 x 600) | C++ ms | Python ms | Python / C++ (median of the rounds' ratios) |")
    print("|---|---|---|---|")
    print("| detect(), 320 tiny, default Params | %.2f | %.2f | %.3f |" % (m["detect_cpp"], m["detect_py"], ratio["detect"]))
    print("| line map, 512 large at 768 x 512 (C++: mlsd_detect's detect(); Python: the ControlNetAnnotator call) | %.2f | %.2f | %.3f |"
          % (m["map_cpp"], m["map_py"], ratio["map"]))
    for k, v in rows.items():
        print("%s rounds: %s" % (k, " ".join("%.2f" % x for x in v)))


if __name__ == "__main__":
    main()
