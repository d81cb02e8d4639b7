# The command-line tools users run: mlsd_detect (one image, or a folder tree with shards and
# resume), mlsd_eval (sAP on an L-CNN-style dataset; repeatability under random homographies),
# mlsd_scan (document scanning on the squares mode), compare_lsd (M-LSD beside LSD and FLD over
# images, with a summary table). They link the module through its public headers and share
# apps/common (one-line failures, the command line, JSON). No highgui: they write files, never
# open windows.
find_package(Threads REQUIRED)

function(mlsd_add_app name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
  target_link_libraries(${name} PRIVATE mlsd::mlsd opencv_imgcodecs)
  mlsd_install_program(${name})
endfunction()

mlsd_add_app(mlsd_detect mlsd_detect/mlsd_detect.cpp mlsd_detect/detect_folder.cpp)
target_link_libraries(mlsd_detect PRIVATE Threads::Threads)
mlsd_add_app(mlsd_scan mlsd_scan/mlsd_scan.cpp)
mlsd_add_app(mlsd_eval mlsd_eval/mlsd_eval.cpp mlsd_eval/repeatability.cpp)
mlsd_add_app(compare_lsd compare_lsd/compare_lsd.cpp)
# FastLineDetector beside LSD where the OpenCV found has ximgproc.
if(MLSD_USE_ximgproc)
  foreach(app mlsd_eval compare_lsd)
    target_link_libraries(${app} PRIVATE opencv_ximgproc)
    target_compile_definitions(${app} PRIVATE MLSD_WITH_XIMGPROC)
  endforeach()
endif()
