# edgetrack::data — shared types, curves with Frenet projection, robot
# kinematic simulation and presets. Public API: Eigen and edgetrack::control only.
edgetrack_add_library(data
  src/path.cpp
  src/robot_sim.cpp
  src/robot_presets.cpp
  src/closed_loop.cpp)
target_include_directories(edgetrack_data PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(edgetrack_data PUBLIC edgetrack::control Eigen3::Eigen)
