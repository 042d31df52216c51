# Shared app code: plots, robot configuration files.
add_library(edgetrack_app_common STATIC
  common/plot.cpp
  common/paper_plots.cpp
  common/robot_config.cpp
  common/birdseye.cpp
  common/tracker_config.cpp
  common/accuracy.cpp
  common/follow_loop.cpp
  common/footprint.cpp
  common/edge_view.cpp
  common/replay.cpp
  common/clearance.cpp
  common/bench_suite.cpp
  common/bench_report.cpp
  common/controller_slot.cpp)
target_include_directories(edgetrack_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edgetrack_app_common
  PUBLIC edgetrack::data edgetrack::perception edgetrack::dataset
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_highgui yaml-cpp)
edgetrack_set_warnings(edgetrack_app_common)

add_executable(edgetrack
  main.cpp
  cmd_control_sim.cpp
  cmd_robot_config.cpp
  cmd_generate.cpp
  cmd_view.cpp
  cmd_scan2edge.cpp
  cmd_follow.cpp
  cmd_replay.cpp
  cmd_bench.cpp
  run_options.cpp)
target_link_libraries(edgetrack PRIVATE edgetrack_app_common CLI11::CLI11 spdlog::spdlog pcl_common)
target_include_directories(edgetrack SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(edgetrack PRIVATE edgetrack::world edgetrack::dataset opencv_core opencv_imgproc opencv_videoio opencv_highgui opencv_imgcodecs)
edgetrack_set_warnings(edgetrack)
# Recorded data (issue 6): import and regress.
target_sources(edgetrack PRIVATE cmd_import.cpp cmd_regress.cpp common/regress.cpp)
target_link_libraries(edgetrack PRIVATE edgetrack::import yaml-cpp)
install(TARGETS edgetrack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
