"""Type stubs of mlsd._mlsd, the binding of cv::mlsd (python/src/mlsd_python.cpp)."""
import os
from typing import ClassVar, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

Size = Tuple[int, int]
Image = npt.NDArray[Union[np.uint8, np.uint16, np.float32, np.float64]]
Lines = npt.NDArray[np.float32]
Values = npt.NDArray[np.float32]
LsdValues = npt.NDArray[np.float64]  # (N, 1), as cv2's LSD
Points = npt.NDArray[np.int32]

class error(Exception): ...

class SquareParams:
    scoreThreshold: float
    topK: int
    outsideRatio: float
    insideRatio: float
    wOverlap: float
    wDegree: float
    wLength: float
    wArea: float
    wCenter: float
    distinctSquares: bool
    def __init__(self) -> None: ...
    @staticmethod
    def official() -> "SquareParams": ...

class LineSegmentDetector:
    PRECISION_FP32: ClassVar[int]
    PRECISION_INT16: ClassVar[int]

    class Params:
        scoreThreshold: float
        lengthThreshold: float
        topK: int
        refineEndpoints: bool
        validateSegments: bool
        validationAngle: float
        nfaThreshold: float
        fitToImage: bool
        mergeAngle: float
        mergeDistance: float
        mergeOverlap: float
        refineInImage: bool
        orientByGradient: bool
        clipToImage: bool
        inputSize: Size
        keepAspectRatio: bool
        backend: int
        target: int
        fastConvolution: bool
        fastConvolutionKernel: str
        precision: int
        def __init__(self) -> None: ...
        @staticmethod
        def official() -> "LineSegmentDetector.Params": ...
        @staticmethod
        def forEvaluation() -> "LineSegmentDetector.Params": ...
        @staticmethod
        def forControlNet() -> "LineSegmentDetector.Params": ...

    def detect(self, image: Image) -> Tuple[Lines, LsdValues, LsdValues, LsdValues]: ...
    def detectWithScores(self, image: Image) -> Tuple[Lines, Values]: ...
    def detectSquares(self, image: Image, params: SquareParams = ...) -> Tuple[Points, Values, Lines, Points]: ...
    def drawSegments(self, image: Image, lines: npt.ArrayLike) -> npt.NDArray[np.uint8]: ...
    def compareSegments(self, size: Size, lines1: npt.ArrayLike, lines2: npt.ArrayLike) -> Tuple[int, npt.NDArray[np.uint8]]: ...
    def getParams(self) -> "LineSegmentDetector.Params": ...
    def setParams(self, params: "LineSegmentDetector.Params") -> None: ...
    def getInputSize(self) -> Size: ...
    def getModelVariant(self) -> str: ...

def createLineSegmentDetector(model: Union[str, "os.PathLike[str]"],
                              params: LineSegmentDetector.Params = ...) -> LineSegmentDetector: ...
def getFastConvolutionKernels() -> List[str]: ...
def decodeSegments(maps: npt.ArrayLike, inputSize: Size, imageSize: Size, params: LineSegmentDetector.Params,
                   image: Optional[Image] = None) -> Tuple[Lines, Values]: ...
def decodeSquares(maps: npt.ArrayLike, inputSize: Size, imageSize: Size,
                  params: SquareParams = ...) -> Tuple[Points, Values, Lines, Points]: ...
def drawLineMap(size: Size, lines: npt.ArrayLike, thickness: int = 1) -> npt.NDArray[np.uint8]: ...
def controlNetInputSize(imageSize: Size, resolution: int = 512) -> Size: ...
def _controlNetLineMap(detector: LineSegmentDetector, input_image: Image, thr_v: float, thr_d: float,
                       detect_resolution: int, image_resolution: int) -> npt.NDArray[np.uint8]: ...
