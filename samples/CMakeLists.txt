# Teaching samples, each readable in one screen, using the public API and the command line the
# tools use (apps/common/command_line.hpp: cv::CommandLineParser, --key value or --key=value).
# The tools users run are in apps/.
add_executable(lsd_side_by_side lsd_side_by_side.cpp)
target_include_directories(lsd_side_by_side PRIVATE ${CMAKE_SOURCE_DIR}/apps/common)
target_link_libraries(lsd_side_by_side PRIVATE mlsd::mlsd opencv_imgcodecs opencv_imgproc)
mlsd_install_program(lsd_side_by_side)

if(MLSD_USE_videoio)
  add_executable(mlsd_video mlsd_video.cpp)
  target_include_directories(mlsd_video PRIVATE ${CMAKE_SOURCE_DIR}/apps/common)
  target_link_libraries(mlsd_video PRIVATE mlsd::mlsd opencv_videoio)
  mlsd_install_program(mlsd_video)
endif()

# LBD matching of M-LSD's segments beside LSDDetector's, where the OpenCV found has line_descriptor.
if(MLSD_USE_line_descriptor)
  add_executable(line_matching line_matching.cpp)
  target_include_directories(line_matching PRIVATE ${CMAKE_SOURCE_DIR}/apps/common)
  target_link_libraries(line_matching PRIVATE mlsd::mlsd opencv_line_descriptor opencv_imgcodecs opencv_imgproc)
  mlsd_install_program(line_matching)
endif()
