# Shared app code: plots, robot configuration files.
add_library(edgetrack_app_common STATIC
  common/plot.cpp
  common/robot_config.cpp)
target_include_directories(edgetrack_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(edgetrack_app_common
  PUBLIC edgetrack::data
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp)
edgetrack_set_warnings(edgetrack_app_common)

add_executable(edgetrack
  main.cpp
  cmd_control_sim.cpp
  cmd_robot_config.cpp)
target_link_libraries(edgetrack PRIVATE edgetrack_app_common CLI11::CLI11 spdlog::spdlog)
edgetrack_set_warnings(edgetrack)
install(TARGETS edgetrack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
