cmake_minimum_required(VERSION 3.22)
# C is needed: PCL's config pulls in VTK, whose MPI target enables the C language.
project(edgetrack VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(EDGETRACK_BUILD_TESTS "Build the GoogleTest suites" ON)
option(EDGETRACK_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(EDGETRACK_BUILD_APPS "Build the edgetrack command-line tool" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(EdgetrackWarnings)
include(EdgetrackSanitize)
include(EdgetrackDependencies)
include(GNUInstallDirs)

add_subdirectory(control)
add_subdirectory(data)
add_subdirectory(fusion)
add_subdirectory(perception)
add_subdirectory(import)  # recordings -> datasets (ROS bags: docs/real_data.md)
if(EDGETRACK_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(EDGETRACK_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(EDGETRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # Fuzz targets: corpus replay tests always, libFuzzer executables with EDGETRACK_FUZZ.
  add_subdirectory(fuzz)
endif()

include(EdgetrackExport)
