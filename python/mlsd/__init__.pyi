"""Type stubs of the mlsd package (mlsd/__init__.py)."""
import os
from typing import Optional, Union

import numpy as np
import numpy.typing as npt

from ._mlsd import (
    LineSegmentDetector as LineSegmentDetector,
    SquareParams as SquareParams,
    controlNetInputSize as controlNetInputSize,
    createLineSegmentDetector as createLineSegmentDetector,
    decodeSegments as decodeSegments,
    decodeSquares as decodeSquares,
    drawLineMap as drawLineMap,
    error as error,
    getFastConvolutionKernels as getFastConvolutionKernels,
)

LineSegmentDetector_Params = LineSegmentDetector.Params
LineSegmentDetector_PRECISION_FP32: int
LineSegmentDetector_PRECISION_INT16: int

class ControlNetAnnotator:
    detector: LineSegmentDetector
    def __init__(self, model: Union[str, "os.PathLike[str]"],
                 params: Optional[LineSegmentDetector.Params] = None) -> None: ...
    def __call__(self, input_image: npt.ArrayLike, thr_v: float = 0.1, thr_d: float = 0.1,
                 detect_resolution: int = 512, image_resolution: int = 512) -> npt.NDArray[np.uint8]: ...
