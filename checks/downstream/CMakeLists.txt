# A downstream project, as a user writes one against an installed mlsd.
cmake_minimum_required(VERSION 3.16)
project(mlsd_downstream CXX)
find_package(mlsd REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE mlsd::mlsd)
