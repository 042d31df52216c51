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

# edgetrack::world — synthetic worlds (tree rows, indoor course), ray caster,
# LiDAR and odometry simulators, named scenarios and the benchmark suite.
# Public API: Eigen and edgetrack::data only.
edgetrack_add_library(world
  src/world/world.cpp
  src/world/shapes.cpp
  src/world/raycaster.cpp
  src/world/rows.cpp
  src/world/indoor.cpp
  src/world/lidar.cpp
  src/world/odometry.cpp
  src/world/presets.cpp
  src/world/sequence.cpp
  src/world/truth.cpp)
target_link_libraries(edgetrack_world PUBLIC edgetrack::data)

# edgetrack::dataset — the public dataset format (ARCHITECTURE.md): writer and
# validating reader. PCL and yaml-cpp stay private (only in the .cpp files).
edgetrack_add_library(dataset
  src/dataset/csv.cpp
  src/dataset/meta.cpp
  src/dataset/pcd.cpp
  src/dataset/reader.cpp
  src/dataset/writer.cpp)
target_link_libraries(edgetrack_dataset PUBLIC edgetrack::world PRIVATE yaml-cpp pcl_io pcl_common)
target_include_directories(edgetrack_dataset SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
