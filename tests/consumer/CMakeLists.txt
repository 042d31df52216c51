# A separate project that uses edgetrack through find_package, as a user's would.
cmake_minimum_required(VERSION 3.22)
project(edgetrack_consumer LANGUAGES C CXX)
find_package(edgetrack REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE edgetrack::control edgetrack::data)
