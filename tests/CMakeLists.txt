include(GoogleTest)
function(edgetrack_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE EDGETRACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  edgetrack_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

edgetrack_add_test(test_laws test_laws.cpp)
target_link_libraries(test_laws PRIVATE edgetrack::control)

edgetrack_add_test(test_controller test_controller.cpp)
target_link_libraries(test_controller PRIVATE edgetrack::control)

edgetrack_add_test(test_property test_property.cpp)
target_link_libraries(test_property PRIVATE edgetrack::control)

edgetrack_add_test(test_closed_loop test_closed_loop.cpp)
target_link_libraries(test_closed_loop PRIVATE edgetrack::data)

edgetrack_add_test(test_robot_config test_robot_config.cpp)
target_link_libraries(test_robot_config PRIVATE edgetrack_app_common)

edgetrack_add_test(test_path test_path.cpp)
target_link_libraries(test_path PRIVATE edgetrack::data)

if(TARGET edgetrack)
  edgetrack_add_test(test_cli test_cli.cpp)
  target_compile_definitions(test_cli PRIVATE EDGETRACK_BIN="$<TARGET_FILE:edgetrack>")
  add_dependencies(test_cli edgetrack)
endif()

# find_package(edgetrack) from the build tree, in a separate CMake project.
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND} -E env CMAKE_BUILD_PARALLEL_LEVEL=2
          sh -c "${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/consumer -B ${CMAKE_BINARY_DIR}/consumer -Dedgetrack_DIR=${CMAKE_BINARY_DIR} -DCMAKE_BUILD_TYPE=Release >/dev/null && ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR}/consumer >/dev/null && ${CMAKE_BINARY_DIR}/consumer/consumer")
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 300)

edgetrack_add_test(test_fusion test_fusion.cpp)
target_link_libraries(test_fusion PRIVATE edgetrack::fusion)

# Worlds, LiDAR simulator, ground truth and dataset I/O (issue 3).
edgetrack_add_test(test_raycaster test_raycaster.cpp)
target_link_libraries(test_raycaster PRIVATE edgetrack::world)
edgetrack_add_test(test_lidar test_lidar.cpp)
target_link_libraries(test_lidar PRIVATE edgetrack::world)
edgetrack_add_test(test_sequence test_sequence.cpp)
target_link_libraries(test_sequence PRIVATE edgetrack::world)
edgetrack_add_test(test_dataset test_dataset.cpp)
target_link_libraries(test_dataset PRIVATE edgetrack::dataset)

edgetrack_add_test(test_segmentation test_segmentation.cpp)
target_link_libraries(test_segmentation PRIVATE edgetrack::perception)

edgetrack_add_test(test_edge_fit test_edge_fit.cpp)
target_link_libraries(test_edge_fit PRIVATE edgetrack::perception)

edgetrack_add_test(test_tracker test_tracker.cpp)
target_link_libraries(test_tracker PRIVATE edgetrack::perception edgetrack::world)

# The closed loop of `edgetrack follow` (issue 5): short follows, row end.
edgetrack_add_test(test_follow test_follow.cpp)
target_link_libraries(test_follow PRIVATE edgetrack_app_common)
edgetrack_add_test(test_accuracy test_accuracy.cpp)
target_link_libraries(test_accuracy PRIVATE edgetrack_app_common)

edgetrack_add_test(test_tracker_config test_tracker_config.cpp)
target_link_libraries(test_tracker_config PRIVATE edgetrack_app_common)

# `edgetrack replay` (open loop over a dataset) and `edgetrack bench` (issue 5).
edgetrack_add_test(test_replay test_replay.cpp)
target_link_libraries(test_replay PRIVATE edgetrack_app_common edgetrack::world)
edgetrack_add_test(test_clearance test_clearance.cpp)
target_link_libraries(test_clearance PRIVATE edgetrack_app_common)
if(TARGET edgetrack)
  edgetrack_add_test(test_app_cli test_app_cli.cpp)
  target_compile_definitions(test_app_cli PRIVATE EDGETRACK_BIN="$<TARGET_FILE:edgetrack>")
  add_dependencies(test_app_cli edgetrack)
endif()

# Recorded data (issue 6): the importer (writes bags with rosbag_storage, so it
# links the ROS interface target), the golden comparison, and `edgetrack regress`
# over tests/data/regress.yaml (synthetic recordings + the real ones in place).
if(TARGET edgetrack)
  edgetrack_add_test(test_import test_import.cpp)
  target_link_libraries(test_import PRIVATE edgetrack::import edgetrack_ros)
  target_compile_definitions(test_import PRIVATE EDGETRACK_BIN="$<TARGET_FILE:edgetrack>")
  add_dependencies(test_import edgetrack)
  edgetrack_add_test(test_regress test_regress.cpp ${CMAKE_SOURCE_DIR}/apps/common/regress.cpp)
  target_include_directories(test_regress PRIVATE ${CMAKE_SOURCE_DIR}/apps)
  add_test(NAME regress_recorded COMMAND edgetrack regress WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(regress_recorded PROPERTIES TIMEOUT 600)
endif()

# Hardening (issue 6): findings of the sanitizers, fuzzers and soak run.
edgetrack_add_test(test_hardening test_hardening.cpp)
target_link_libraries(test_hardening PRIVATE edgetrack::fusion edgetrack::dataset)
target_include_directories(test_hardening PRIVATE ${CMAKE_SOURCE_DIR}/data/src/dataset)
# Short soak (docs/hardening.md): 1 simulated minute; fails if RSS grows by more
# than 8 MB after a 30 s warm-up or the OctoMap window's leaves exceed 1.5x their
# warm-up maximum. The hour-long run is build/bin/soak --minutes 60 (not in CI).
if(TARGET soak)
  add_test(NAME soak_short COMMAND soak --minutes 1 --warmup-minutes 0.5 --check-growth-mb 8)
  set_tests_properties(soak_short PROPERTIES TIMEOUT 300)
endif()
