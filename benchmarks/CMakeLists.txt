# Speed benchmarks (Google Benchmark). Run: build/bin/bench_<name>
# Timings are reported in the README, never asserted in tests.
add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE edgetrack::data benchmark::benchmark)
edgetrack_set_warnings(bench_control)
# LiDAR simulator speed (2D and 3D scans): build/bin/bench_lidar
add_executable(bench_lidar bench_lidar.cpp)
target_link_libraries(bench_lidar PRIVATE edgetrack::world benchmark::benchmark)
edgetrack_set_warnings(bench_lidar)
