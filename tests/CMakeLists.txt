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
