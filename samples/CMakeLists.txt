# Teaching samples, each readable in one screen and using only the public API and
# cv::CommandLineParser (OpenCV's --key=value form). The tools users run are in apps/.
add_executable(lsd_side_by_side lsd_side_by_side.cpp)
target_link_libraries(lsd_side_by_side PRIVATE mlsd::mlsd opencv_imgcodecs opencv_imgproc)

if(MLSD_USE_videoio)
  add_executable(mlsd_video mlsd_video.cpp)
  target_link_libraries(mlsd_video PRIVATE mlsd::mlsd opencv_videoio)
endif()
