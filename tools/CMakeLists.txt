# mlsd_speed, the standalone build's timing tool: the C++ half of scripts/speed_compare.sh (our
# network beside ONNX Runtime's), the photograph records (scripts/photo_table.sh) and the decode
# records (doc/accuracy.md).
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

# onednn_layers: oneDNN as a measuring stick, per convolution (Debian's libdnnl-dev, where
# installed; nothing else links it).
find_path(MLSD_DNNL_INCLUDE_DIR oneapi/dnnl/dnnl.hpp)
find_library(MLSD_DNNL_LIBRARY dnnl)
if(MLSD_DNNL_INCLUDE_DIR AND MLSD_DNNL_LIBRARY AND NOT CMAKE_CROSSCOMPILING)
  add_executable(onednn_layers onednn_layers.cpp)
  target_include_directories(onednn_layers PRIVATE ${MLSD_DNNL_INCLUDE_DIR} ${CMAKE_SOURCE_DIR}/modules/mlsd/src
                             ${CMAKE_SOURCE_DIR}/apps/common)
  target_link_libraries(onednn_layers PRIVATE mlsd::mlsd opencv_imgcodecs ${MLSD_DNNL_LIBRARY})
endif()
