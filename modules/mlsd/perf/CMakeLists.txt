# Benchmarks (Debian's libbenchmark-dev) and the speed-comparison helper. Nothing here is a test:
# speed is printed, never asserted.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(perf_mlsd perf_mlsd.cpp)
  target_link_libraries(perf_mlsd PRIVATE opencv_mlsd opencv_imgcodecs benchmark::benchmark)
  target_compile_definitions(perf_mlsd PRIVATE MLSD_MODELS_DEFAULT="${MLSD_MODELS_DIR}")
endif()

add_executable(mlsd_speed speed_compare.cpp)
target_link_libraries(mlsd_speed PRIVATE opencv_mlsd opencv_imgcodecs)
target_compile_definitions(mlsd_speed PRIVATE MLSD_MODELS_DEFAULT="${MLSD_MODELS_DIR}")
if(TARGET opencv_ximgproc)
  target_link_libraries(mlsd_speed PRIVATE opencv_ximgproc)
  target_compile_definitions(mlsd_speed PRIVATE HAVE_OPENCV_XIMGPROC)
endif()
# The FMA peak needs the machine's own vector instructions.
set_source_files_properties(speed_compare.cpp PROPERTIES COMPILE_OPTIONS "-march=native;-O3")
