# Standalone build of the mlsd module against an installed OpenCV 4.
# Inside an OpenCV source tree the module is picked up through OPENCV_EXTRA_MODULES_PATH
# instead, and only modules/mlsd/CMakeLists.txt is read.
cmake_minimum_required(VERSION 3.16)
project(mlsd VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 11)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MLSD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MLSD_BUILD_SAMPLES "Build the samples (mlsd_detect)" ON)
set(MLSD_MODELS_DIR "${CMAKE_SOURCE_DIR}/models" CACHE PATH
    "Folder holding mlsd_{320x320,512x512}_{tiny,large}.onnx (filled by scripts/fetch_models.sh)")
set(MLSD_TEST_DATA_PATH "${CMAKE_SOURCE_DIR}/../shared/testdata" CACHE PATH
    "Default test data folder (overridden at run time by the MLSD_TEST_DATA_PATH environment variable)")

# ximgproc (libopencv-contrib-dev) is optional: the samples compare against its FastLineDetector.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs dnn OPTIONAL_COMPONENTS ximgproc)
# OpenCV's ONNX importer is fed a graph we rewrite in memory; the rewrite uses ONNX's own
# protobuf classes (Debian: libonnx-dev), which need protobuf first.
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)

add_subdirectory(modules/mlsd)

if(MLSD_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()

if(MLSD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(modules/mlsd/test)
endif()
