# Samples link the module and imgcodecs only (no highgui: they write files, never open windows).
add_executable(mlsd_detect mlsd_detect.cpp)
target_link_libraries(mlsd_detect PRIVATE opencv_mlsd opencv_imgcodecs)
