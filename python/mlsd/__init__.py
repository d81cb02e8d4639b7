"""M-LSD line segment detection (Gu et al., AAAI 2022) through the system OpenCV's cv::dnn.

The API of ``cv2.mlsd`` in an OpenCV built with this module, for any cv2 (Debian's
python3-opencv included), with numpy arrays as cv2 shapes them::

    import cv2, mlsd
    lsd = mlsd.createLineSegmentDetector("models/mlsd_512x512_large.onnx")
    lines, scores = lsd.detectWithScores(cv2.imread("building.jpg"))   # (N, 1, 4), (N,) float32

OpenCV errors raise ``mlsd.error``, which is ``cv2.error`` when cv2 imports. Bad arguments raise
TypeError or ValueError. ``ControlNetAnnotator`` is ControlNet's "mlsd" annotator call.
"""
import threading

import numpy as np

from ._mlsd import (
    LineSegmentDetector,
    SquareParams,
    controlNetInputSize,
    createLineSegmentDetector,
    decodeSegments,
    decodeSquares,
    drawLineMap,
    error,
    getFastConvolutionKernels,
)
from . import _mlsd

# cv2's spelling of the nested names (cv2.mlsd.LineSegmentDetector_Params in OpenCV 4.10), so
# that code written for cv2.mlsd runs with the module name changed.
LineSegmentDetector_Params = LineSegmentDetector.Params
LineSegmentDetector_PRECISION_FP32 = LineSegmentDetector.PRECISION_FP32
LineSegmentDetector_PRECISION_INT16 = LineSegmentDetector.PRECISION_INT16
LineSegmentDetector_PRECISION_BF16 = LineSegmentDetector.PRECISION_BF16
LineSegmentDetector_PRECISION_INT8 = LineSegmentDetector.PRECISION_INT8

__all__ = [
    "ControlNetAnnotator",
    "LineSegmentDetector",
    "LineSegmentDetector_PRECISION_FP32",
    "LineSegmentDetector_PRECISION_INT16",
    "LineSegmentDetector_PRECISION_BF16",
    "LineSegmentDetector_PRECISION_INT8",
    "LineSegmentDetector_Params",
    "SquareParams",
    "controlNetInputSize",
    "createLineSegmentDetector",
    "decodeSegments",
    "decodeSquares",
    "drawLineMap",
    "error",
    "getFastConvolutionKernels",
]


class ControlNetAnnotator:
    """ControlNet's "mlsd" annotator (lllyasviel/ControlNet ``annotator/mlsd``, controlnet_aux's
    ``MLSDdetector``) on this module's detector: the same call, the same resize rule, the same map.

    ``model`` is an M-LSD ONNX file; the annotator's network is the large 512 one
    (``models/mlsd_512x512_large.onnx``). The detector starts from
    ``LineSegmentDetector.Params.forControlNet()``; ``params`` replaces that (its thresholds and
    input size are then set by each call).

    What differs from the annotator: its weights are a PyTorch re-training of M-LSD large by the
    ControlNet authors (``mlsd_large_512_fp32.pth``), these are the released TFLite weights, so
    the maps differ in detail; errors raise instead of giving a black map; controlnet_aux
    resizes the map with bilinear interpolation (grey values), this with nearest neighbour as
    ControlNet's own gradio_hough2image.py does (values 0 and 255 only).

    One annotator serialises its calls (each sets its detector's thresholds and input size);
    give each thread its own for parallel throughput.
    """

    def __init__(self, model, params=None):
        self.detector = createLineSegmentDetector(
            model, LineSegmentDetector.Params.forControlNet() if params is None else params)
        self._lock = threading.Lock()

    def __call__(self, input_image, thr_v=0.1, thr_d=0.1, detect_resolution=512, image_resolution=512):
        """The line map of ``input_image``, as the annotator computes it.

        input_image: RGB uint8 H x W x 3 (as the annotator takes it: a PIL image or numpy
            array; from cv2.imread pass ``image[..., ::-1]``), gray H x W or H x W x 1, or RGBA
            (composited over white, as the annotator's HWC3 does).
        thr_v: centre score threshold (segments scoring more are kept; the annotator's
            "value threshold", default 0.1).
        thr_d: length threshold in the annotator's unit, output-map px (half the detection
            size's px; segments longer are kept; its "distance threshold", default 0.1).
        detect_resolution: the image is resized so that its short side is this, both sides
            rounded to multiples of 64, and the network runs at that size (default 512).
        image_resolution: the map's size by the same rule (default 512).

        Returns the map: (H, W) uint8, white (255) 1-px segments on black (0).
        """
        image = _hwc3(input_image)
        # Scores lie in (0, 1) and lengths are >= 0: the annotator's wider slider ranges select
        # the same segments as these bounds.
        thr_v = min(max(float(thr_v), 0.0), 1.0)
        thr_d = max(float(thr_d), 0.0)
        with self._lock:
            return _mlsd._controlNetLineMap(self.detector, image, thr_v, thr_d,
                                            int(detect_resolution), int(image_resolution))


def _hwc3(image):
    """The annotator's HWC3: uint8, 1 or 3 channels kept, 4 composited over white."""
    if image is None:
        raise TypeError("input_image: expected an RGB uint8 image, got None")
    if not isinstance(image, np.ndarray):
        image = np.asarray(image)
    if image.dtype != np.uint8:
        raise TypeError("input_image: expected dtype uint8 (as the annotator), got %s" % image.dtype)
    if image.ndim == 3 and image.shape[2] == 4:
        alpha = image[:, :, 3:4].astype(np.float32) / 255.0
        image = (image[:, :, :3].astype(np.float32) * alpha + 255.0 * (1.0 - alpha)).clip(0, 255).astype(np.uint8)
    return image
