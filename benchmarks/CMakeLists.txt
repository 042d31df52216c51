# Speed benchmarks (Google Benchmark). Run: build/bin/bench_<name>
# Timings are reported in the README, never asserted in tests.
add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE edgetrack::data benchmark::benchmark)
edgetrack_set_warnings(bench_control)
# LiDAR simulator speed (2D and 3D scans): build-data/bin/bench_lidar
add_executable(bench_lidar bench_lidar.cpp)
target_link_libraries(bench_lidar PRIVATE edgetrack::world benchmark::benchmark)
edgetrack_set_warnings(bench_lidar)
# Edge fitting (edgetrack spline, poly2, RANSAC line) on 50/100/400 points.
add_executable(bench_edge_fit bench_edge_fit.cpp)
target_link_libraries(bench_edge_fit PRIVATE edgetrack::perception benchmark::benchmark)
edgetrack_set_warnings(bench_edge_fit)
# Perception: tuned pipeline vs the naive one, per stage (2D and 3D rows-arc).
add_executable(bench_perception bench_perception.cpp)
target_link_libraries(bench_perception PRIVATE edgetrack::perception edgetrack::world benchmark::benchmark)
edgetrack_set_warnings(bench_perception)
target_link_libraries(bench_perception PRIVATE pcl_common)
target_include_directories(bench_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
# Soak run (docs/hardening.md): build/bin/soak --minutes 60. Not a benchmark of
# speed; a long run that reports memory and tracking along a row that never repeats.
add_executable(soak soak.cpp)
target_link_libraries(soak PRIVATE edgetrack::perception edgetrack::world CLI11::CLI11 pcl_common)
target_include_directories(soak SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
edgetrack_set_warnings(soak)
