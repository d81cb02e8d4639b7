# Samples link the module and imgcodecs only (no highgui: they write files, never open windows).
add_executable(mlsd_detect mlsd_detect.cpp)
target_link_libraries(mlsd_detect PRIVATE opencv_mlsd opencv_imgcodecs)

add_executable(mlsd_eval mlsd_eval.cpp)
target_link_libraries(mlsd_eval PRIVATE opencv_mlsd opencv_imgcodecs)
if(TARGET opencv_ximgproc)
  target_link_libraries(mlsd_eval PRIVATE opencv_ximgproc)
  target_compile_definitions(mlsd_eval PRIVATE HAVE_OPENCV_XIMGPROC)
endif()
