#!/usr/bin/env python3
"""cv2.mlsd from the contrib build: detect lines on a shared image and match the C++ results
(the parity reference the C++ tests hold the module to, with the same 1 px criterion).

    PYTHONPATH=<build>/lib/python3 MLSD_MODELS_DIR=models python3 modules/mlsd/misc/python/test/test_mlsd.py
"""
import json
import os
import sys
import unittest

import cv2
import numpy as np

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", "..", ".."))
MODELS = os.environ.get("MLSD_MODELS_DIR") or os.path.join(REPO, "models")
DATA = os.environ.get("MLSD_TEST_DATA_PATH") or os.path.join(REPO, "..", "shared", "testdata")


def unmatched(a, b, tol=1.0):
    n = 0
    for s in a:
        d1 = np.maximum(np.hypot(*(b[:, :2] - s[:2]).T), np.hypot(*(b[:, 2:] - s[2:]).T))
        d2 = np.maximum(np.hypot(*(b[:, :2] - s[2:]).T), np.hypot(*(b[:, 2:] - s[:2]).T))
        n += int(len(b) == 0 or np.minimum(d1, d2).min() > tol)
    return n


def official_params():
    # Params::official() field by field: OpenCV's Python generator cannot wrap a static method of
    # a nested struct (the generated code names the struct unqualified).
    p = cv2.mlsd_LineSegmentDetector_Params()
    p.lengthThreshold = 40
    p.validateSegments = False
    p.fitToImage = False
    p.mergeDistance = 0
    p.refineInImage = False
    p.orientByGradient = False
    p.clipToImage = False
    return p


class MlsdTest(unittest.TestCase):
    def test_detect_matches_the_cpp_reference(self):
        # The official preset: the official pipeline's output.
        params = official_params()
        self.assertFalse(params.validateSegments)
        self.assertEqual(params.mergeDistance, 0)
        lsd = cv2.mlsd.createLineSegmentDetector(os.path.join(MODELS, "mlsd_320x320_tiny.onnx"), params)
        self.assertEqual(lsd.getModelVariant(), "tiny")
        img = cv2.imread(os.path.join(DATA, "images", "building.jpg"))
        lines = lsd.detect(img)[0].reshape(-1, 4)
        ref = json.load(open(os.path.join(DATA, "reference", "mlsd_official_reference.json")))
        expected = np.array([e["line"] for e in ref["images"]["building.jpg"]["models"]["320x320_tiny"]], np.float32)
        print("cv2.mlsd: %d segments, reference %d" % (len(lines), len(expected)))
        self.assertLessEqual(unmatched(expected, lines), 1)
        self.assertLessEqual(unmatched(lines, expected), 1)

    def test_default_decode_measures_width_prec_nfa(self):
        # Nested structs are exposed as cv2.<namespace>_<Class>_<Struct> by the 4.6 generator.
        params = cv2.mlsd_LineSegmentDetector_Params()
        self.assertTrue(params.validateSegments)
        self.assertGreater(params.mergeDistance, 0)
        lsd = cv2.mlsd.createLineSegmentDetector(os.path.join(MODELS, "mlsd_512x512_large.onnx"), params)
        img = cv2.imread(os.path.join(DATA, "images", "building.jpg"))
        lines, width, prec, nfa = lsd.detect(img)
        n = len(lines.reshape(-1, 4))
        self.assertGreater(n, 20)
        self.assertEqual(width.size, n)
        self.assertTrue((width >= 1).all())
        self.assertTrue(np.allclose(prec, 0.25))
        self.assertTrue((nfa > 0).all())
        official = cv2.mlsd.createLineSegmentDetector(os.path.join(MODELS, "mlsd_512x512_large.onnx"), official_params())
        print("cv2.mlsd: default %d segments, official %d" % (n, len(official.detect(img)[0])))

    def test_squares_match_the_official_best_and_line_maps_draw(self):
        lsd = cv2.mlsd.createLineSegmentDetector(os.path.join(MODELS, "mlsd_512x512_large.onnx"))
        img = cv2.imread(os.path.join(DATA, "images", "sudoku.png"))
        squares, scores, merged, corners = lsd.detectSquares(img)
        ref = json.load(open(os.path.join(DATA, "reference", "mlsd_official_squares.json")))
        official = np.array(ref["images"]["sudoku.png"]["models"]["512x512_large"]["squares"][0])
        best = np.array(squares[0]).reshape(4, 2)
        print("cv2.mlsd: %d squares, best %s, official %s" % (len(squares), best.tolist(), official.tolist()))
        self.assertLessEqual(np.abs(best - official).max(), 3)
        lines = lsd.detect(img)[0]
        m = cv2.mlsd.drawLineMap((img.shape[1], img.shape[0]), lines)
        self.assertEqual(m.shape, img.shape[:2])
        self.assertTrue(set(np.unique(m).tolist()) <= {0, 255})
        self.assertEqual(cv2.mlsd.controlNetInputSize((868, 600)), (768, 512))

    def test_each_fast_convolution_kernel_gives_the_same_lines(self):
        kernels = cv2.mlsd.getFastConvolutionKernels()
        self.assertEqual(kernels[-1], "scalar")
        img = cv2.imread(os.path.join(DATA, "images", "building.jpg"))
        model = os.path.join(MODELS, "mlsd_320x320_tiny.onnx")
        results = {}
        for k in kernels:
            params = official_params()
            params.fastConvolutionKernel = k
            results[k] = cv2.mlsd.createLineSegmentDetector(model, params).detect(img)[0].reshape(-1, 4)
        for k in kernels:
            self.assertEqual(len(results[k]), len(results["scalar"]), k)
            self.assertLessEqual(float(np.abs(results[k] - results["scalar"]).max()), 0.01, k)
        params = cv2.mlsd_LineSegmentDetector_Params()
        params.fastConvolutionKernel = "no-such-kernel"
        with self.assertRaises(cv2.error):
            cv2.mlsd.createLineSegmentDetector(model, params)

    def test_int16_precision_finds_the_fp32_lines(self):
        # The class-scope enum, by the name the generator gives it (4.10: cv2.mlsd.LineSegmentDetector_PRECISION_INT16).
        int16 = getattr(cv2.mlsd, "LineSegmentDetector_PRECISION_INT16", None)
        if int16 is None:
            int16 = getattr(cv2, "mlsd_LineSegmentDetector").PRECISION_INT16
        self.assertEqual(int16, 1)
        img = cv2.imread(os.path.join(DATA, "images", "building.jpg"))
        model = os.path.join(MODELS, "mlsd_320x320_tiny.onnx")
        # On the official decode: validation's decisions at its threshold can flip for a segment
        # sitting on it, as the C++ parity test says.
        params = official_params()
        params.precision = int16
        try:
            lsd = cv2.mlsd.createLineSegmentDetector(model, params)
        except cv2.error as e:
            self.assertIn("VNNI", str(e))
            self.skipTest("PRECISION_INT16: no AVX-512 VNNI here")
        reduced = lsd.detect(img)[0].reshape(-1, 4)
        full = cv2.mlsd.createLineSegmentDetector(model, official_params()).detect(img)[0].reshape(-1, 4)
        print("cv2.mlsd: int16 %d segments, fp32 %d" % (len(reduced), len(full)))
        self.assertLessEqual(unmatched(full, reduced), max(1, len(full) // 33))
        self.assertLessEqual(unmatched(reduced, full), max(1, len(reduced) // 33))

    def test_bad_model_raises_cv2_error(self):
        with self.assertRaises(cv2.error):
            cv2.mlsd.createLineSegmentDetector("/nonexistent.onnx")


if __name__ == "__main__":
    sys.exit(0 if unittest.main(exit=False).result.wasSuccessful() else 1)
