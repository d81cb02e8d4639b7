# mlsd_speed, the standalone build's timing tool: the C++ half of scripts/speed_compare.sh (our
# network beside ONNX Runtime's), and the photograph and decode records (scripts/photo_table.sh).
# The contrib build has the OpenCV perf tests (modules/mlsd/perf) besides. Nothing here asserts a
# time. It reaches the library through the public header and mlsd_stages.hpp, the stages'
# interface exported for tools, tests and fuzz targets.
add_executable(mlsd_speed mlsd_speed.cpp)
target_link_libraries(mlsd_speed PRIVATE mlsd::mlsd opencv_imgcodecs)
target_include_directories(mlsd_speed PRIVATE ${CMAKE_SOURCE_DIR}/modules/mlsd/src ${CMAKE_SOURCE_DIR}/apps/common)
target_compile_definitions(mlsd_speed PRIVATE MLSD_MODELS_DEFAULT="${MLSD_MODELS_DIR}")
if(MLSD_USE_ximgproc)
  target_link_libraries(mlsd_speed PRIVATE opencv_ximgproc)
  target_compile_definitions(mlsd_speed PRIVATE MLSD_WITH_XIMGPROC)
endif()
# The FMA peak needs the machine's own vector instructions (x86-64; elsewhere a scalar estimate).
if(NOT CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set_source_files_properties(mlsd_speed.cpp PROPERTIES COMPILE_OPTIONS "-march=native;-O3")
endif()
