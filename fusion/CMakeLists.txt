# edgetrack::fusion — scans into odom and the OctoMap local map. OctoMap stays
# in the .cpp files.
edgetrack_add_library(fusion
  src/scan_transform.cpp
  src/local_map.cpp)
target_include_directories(edgetrack_fusion PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(edgetrack_fusion PUBLIC edgetrack::data PRIVATE octomap octomath)
target_include_directories(edgetrack_fusion SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
