// Python bindings glue (read by OpenCV's binding generator in a contrib build): the generated
// code names the nested, namespaced Params struct mlsd_LineSegmentDetector_Params.
#ifdef HAVE_OPENCV_MLSD
typedef cv::mlsd::LineSegmentDetector::Params mlsd_LineSegmentDetector_Params;
#endif
