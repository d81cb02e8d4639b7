"""detect() releases the GIL. Two checks: Python code runs in the main thread while another thread
is inside detect() (with the GIL held it could not run at all), and four threads with a detector
each take under 0.8 of the serial time on two cores (with the GIL held they would take all of it),
both giving the serial results."""
import os
import threading
import time

import cv2
import numpy as np
import pytest

import mlsd
from conftest import model

THREADS, CALLS = 4, 4


@pytest.fixture
def one_dnn_thread():
    # One cv::dnn thread per call, so that the serial run uses one core and the threads the rest.
    # cv2 and mlsd share one OpenCV, so cv2's setting is the detector's.
    before = cv2.getNumThreads()
    cv2.setNumThreads(1)
    yield
    cv2.setNumThreads(before)


def spin(seconds=None, until=None):
    """Python bytecode iterations in the calling thread, for a time or until an event is set."""
    n, end = 0, time.perf_counter() + (seconds or 0)
    while (until is not None and not until.is_set()) or (until is None and time.perf_counter() < end):
        n += 1
    return n


def test_python_runs_while_detecting(one_dnn_thread, building):
    lsd = mlsd.createLineSegmentDetector(model("320x320_tiny"))
    lsd.detect(building)
    done = threading.Event()

    def work():
        for _ in range(10):
            lsd.detect(building)
        done.set()

    t0 = time.perf_counter()
    worker = threading.Thread(target=work)
    worker.start()
    during = spin(until=done)
    elapsed = time.perf_counter() - t0
    worker.join()
    alone = spin(seconds=elapsed)
    print("main thread: %d iterations beside detect(), %d alone in %.3f s" % (during, alone, elapsed))
    assert during > 0.1 * alone


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores")
def test_threads_scale(one_dnn_thread, building):
    detectors = [mlsd.createLineSegmentDetector(model("320x320_tiny")) for _ in range(THREADS)]
    for d in detectors:
        d.detect(building)
    expected = detectors[0].detect(building)[0]

    def work(d, out):
        for _ in range(CALLS):
            out.append(d.detect(building)[0])

    tries = []
    # The best of three: another process can slow one try, a held GIL slows every one.
    for attempt in range(3):
        t0 = time.perf_counter()
        serial = []
        for d in detectors:
            work(d, serial)
        t_serial = time.perf_counter() - t0
        results = [[] for _ in detectors]
        threads = [threading.Thread(target=work, args=(d, r)) for d, r in zip(detectors, results)]
        t0, c0 = time.perf_counter(), time.process_time()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        t_threads = time.perf_counter() - t0
        cores = (time.process_time() - c0) / t_threads
        tries.append((t_threads / t_serial, cores))
        print("try %d: serial %.3f s, %d threads %.3f s (%.2f x), %.2f cores used"
              % (attempt, t_serial, THREADS, t_threads, tries[-1][0], cores))
        for r in results + [serial]:
            assert all(np.array_equal(lines, expected) for lines in r)
        if tries[-1][0] < 0.8:
            return
    # Slower than the bound: a failure where this process had the two cores (the GIL held), a skip
    # where other processes took them (the check above has shown the GIL released then).
    ratio, cores = min(tries)
    if cores < 1.6:
        pytest.skip("other processes held the cores: %.2f of 2 used by the threads (%.2f x serial)" % (cores, ratio))
    assert ratio < 0.8
