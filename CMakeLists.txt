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
option(MLSD_BUILD_SAMPLES "Build the teaching samples (samples/: lsd_side_by_side, mlsd_video, line_matching)" ON)
# The tools were samples once: MLSD_BUILD_SAMPLES=OFF alone still leaves them out.
option(MLSD_BUILD_APPS "Build the command-line tools (apps/: mlsd_detect, mlsd_eval, mlsd_scan, compare_lsd)" ${MLSD_BUILD_SAMPLES})
option(MLSD_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(MLSD_BUILD_FUZZERS "Build the libFuzzer targets (needs clang; instruments the library)" OFF)
set(MLSD_MODELS_DIR "${CMAKE_SOURCE_DIR}/models" CACHE PATH
    "Folder holding mlsd_{320x320,512x512}_{tiny,large}.onnx (filled by scripts/fetch_models.sh)")
set(MLSD_TEST_DATA_PATH "${CMAKE_SOURCE_DIR}/../shared/testdata" CACHE PATH
    "Default test data folder (overridden at run time by the MLSD_TEST_DATA_PATH environment variable)")

# Optional: ximgproc (libopencv-contrib-dev) for the FastLineDetector comparisons, videoio for
# mlsd_video, line_descriptor (libopencv-contrib-dev) for line_matching's LBD descriptors, used
# where the OpenCV found has them and this list names them (the aarch64 cross-build empties it:
# its sysroot carries only the modules the library needs).
set(MLSD_OPTIONAL_OPENCV_MODULES "ximgproc;videoio;line_descriptor" CACHE STRING "Optional OpenCV modules the samples and tools use where present")
# No version in find_package: OpenCV's version file accepts only its own major version, and
# the message below says more than CMake's "not compatible" would.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs dnn OPTIONAL_COMPONENTS ${MLSD_OPTIONAL_OPENCV_MODULES})
if(NOT OpenCV_VERSION_MAJOR EQUAL 4)
  message(FATAL_ERROR "mlsd needs OpenCV 4 (tested: 4.6 and 4.10); found OpenCV ${OpenCV_VERSION} in ${OpenCV_DIR}. "
          "What OpenCV 5 changes for this module, and the plan: doc/opencv5.md. Point OpenCV_DIR at an OpenCV 4.")
endif()
foreach(m ximgproc videoio line_descriptor)
  if(TARGET opencv_${m} AND m IN_LIST MLSD_OPTIONAL_OPENCV_MODULES)
    set(MLSD_USE_${m} ON)
  else()
    set(MLSD_USE_${m} OFF)
  endif()
endforeach()
# OpenCV's ONNX importer is fed a graph we rewrite in memory; the rewrite uses ONNX's own
# protobuf classes (Debian: libonnx-dev), which need protobuf first.
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)

if(MLSD_SANITIZE OR MLSD_BUILD_FUZZERS)
  # Sanitizers fail hard: a report is a test failure, never a warning that scrolls by.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MLSD_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MLSD_BUILD_FUZZERS needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
# An installed program finds the installed library beside it (RUNPATH relative to the binary, so
# that a prefix can be moved), and the OpenCV it was linked with where that is not a system folder.
function(mlsd_install_program target)
  set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}"
                        INSTALL_RPATH_USE_LINK_PATH TRUE)
  install(TARGETS ${target} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

add_subdirectory(modules/mlsd)
if(MLSD_BUILD_FUZZERS)
  add_subdirectory(modules/mlsd/fuzz)
endif()

if(MLSD_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(MLSD_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()
option(MLSD_BUILD_PERF "Build the timing tools (tools/: mlsd_speed; onednn_layers where libdnnl-dev is installed)" ON)
if(MLSD_BUILD_PERF)
  add_subdirectory(tools)
endif()

# API reference: cmake --build build --target doc (Debian's doxygen). Warnings are errors.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(MLSD_SOURCE_DIR "${CMAKE_SOURCE_DIR}")
  set(MLSD_DOC_OUTPUT "${CMAKE_BINARY_DIR}/doc")
  configure_file(doc/Doxyfile.in "${CMAKE_BINARY_DIR}/Doxyfile" @ONLY)
  add_custom_target(doc
    COMMAND ${CMAKE_COMMAND} -E make_directory "${MLSD_DOC_OUTPUT}"
    COMMAND ${DOXYGEN_EXECUTABLE} "${CMAKE_BINARY_DIR}/Doxyfile"
    WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}/doc"
    COMMENT "API reference -> ${MLSD_DOC_OUTPUT}/html/index.html"
    VERBATIM)
endif()

if(MLSD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(modules/mlsd/test)
  add_subdirectory(checks)
endif()
