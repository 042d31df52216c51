# edgetrack_import — recordings (ROS 1 bags, PCD, JSON range/bearing scans) ->
# the public dataset format. The ROS headers and libraries (Debian's
# rosbag_storage, see ../shared/data/real/README.md) are PRIVATE and reach only
# src/bag_source.cpp; the public headers carry Eigen and edgetrack types only.
# Not exported: find_package(edgetrack) consumers do not need ROS.
set(EDGETRACK_ROS_INCLUDE_DIRS
  /usr/include/pluginlib /usr/include/class_loader /usr/include/rcpputils
  /usr/include/rcutils /usr/include/ament_index_cpp)
set(EDGETRACK_ROS_LIBS
  rosbag_storage rostime roscpp_serialization cpp_common console_bridge
  class_loader rcpputils rcutils ament_index_cpp roslz4 bz2)

# A missing package fails here, naming the fix, not at link time.
foreach(lib ${EDGETRACK_ROS_LIBS})
  find_library(EDGETRACK_ROS_LIB_${lib} ${lib})
  if(NOT EDGETRACK_ROS_LIB_${lib})
    message(FATAL_ERROR "lib${lib} not found: run scripts/setup.sh (Debian 12 ROS 1 bag storage packages, docs/real_data.md)")
  endif()
endforeach()
find_path(EDGETRACK_ROSBAG_INCLUDE rosbag/bag.h)
if(NOT EDGETRACK_ROSBAG_INCLUDE)
  message(FATAL_ERROR "rosbag/bag.h not found: run scripts/setup.sh (librosbag-storage-dev)")
endif()

# ROS 1 bag storage as one interface target (SYSTEM: ROS's warnings are not
# ours); linked by the bag reader and by tests/test_import.cpp, which writes bags.
add_library(edgetrack_ros INTERFACE)
target_include_directories(edgetrack_ros SYSTEM INTERFACE ${EDGETRACK_ROS_INCLUDE_DIRS})
target_link_libraries(edgetrack_ros INTERFACE ${EDGETRACK_ROS_LIBS})

# The bag reader, alone with the ROS headers.
# bag_check.cpp (the structural check rosbag lacks) decompresses bz2/lz4
# chunks with the libraries rosbag itself uses.
add_library(edgetrack_import_rosbag OBJECT src/bag_source.cpp src/bag_check.cpp src/message_check.cpp)
target_include_directories(edgetrack_import_rosbag PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(edgetrack_import_rosbag PRIVATE edgetrack::dataset edgetrack_ros)
edgetrack_set_warnings(edgetrack_import_rosbag)

add_library(edgetrack_import STATIC
  src/laserscan.cpp
  src/pointcloud2.cpp
  src/json_scan.cpp
  src/pose_track.cpp
  src/file_sources.cpp
  src/importer.cpp
  $<TARGET_OBJECTS:edgetrack_import_rosbag>)
add_library(edgetrack::import ALIAS edgetrack_import)
target_include_directories(edgetrack_import PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(edgetrack_import
  PUBLIC edgetrack::dataset
  PRIVATE nlohmann_json::nlohmann_json edgetrack_ros)
edgetrack_set_warnings(edgetrack_import)
