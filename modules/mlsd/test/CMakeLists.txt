# Standalone test suite (plain GoogleTest). Inside an OpenCV tree ocv_define_module builds the
# same sources against opencv_ts instead.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB mlsd_test_srcs "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(opencv_test_mlsd ${mlsd_test_srcs})
target_link_libraries(opencv_test_mlsd PRIVATE mlsd::mlsd opencv_imgcodecs onnx_proto GTest::GTest)
target_compile_definitions(opencv_test_mlsd PRIVATE
  MLSD_TEST_DATA_DEFAULT="${MLSD_TEST_DATA_PATH}"
  MLSD_MODELS_DEFAULT="${MLSD_MODELS_DIR}")
# toKeyLines (opencv2/mlsd/keylines.hpp) against line_descriptor's LSDDetector, where it is found.
if(MLSD_USE_line_descriptor)
  target_link_libraries(opencv_test_mlsd PRIVATE opencv_line_descriptor)
  target_compile_definitions(opencv_test_mlsd PRIVATE MLSD_WITH_LINE_DESCRIPTOR)
endif()
# Label unit: `ctest -L unit` runs the module's own GoogleTest suite only; the other checks
# (checks/) carry labels of their own.
gtest_discover_tests(opencv_test_mlsd DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
