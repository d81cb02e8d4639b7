// Python bindings glue (read by OpenCV's binding generator in a contrib build): the generated
// code names the namespaced structs by their scope joined with '_' (mlsd_SquareParams,
// mlsd_LineSegmentDetector_Params) where it declares default arguments.
#ifdef HAVE_OPENCV_MLSD
typedef cv::mlsd::LineSegmentDetector::Params mlsd_LineSegmentDetector_Params;
typedef cv::mlsd::SquareParams mlsd_SquareParams;
#endif
