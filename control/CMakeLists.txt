# edgetrack::control — the paper's laws. Standard C++ only: no PCL, OpenCV,
# CGAL or OctoMap may reach this target.
edgetrack_add_library(control
  src/config.cpp
  src/laws.cpp
  src/controller.cpp
  src/analysis.cpp)
target_include_directories(edgetrack_control PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(edgetrack_control PUBLIC cxx_std_17)
