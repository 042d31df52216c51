# Speed benchmarks (Google Benchmark). Run: build/bin/bench_<name>
# Timings are reported in the README, never asserted in tests.
add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE edgetrack::data benchmark::benchmark)
edgetrack_set_warnings(bench_control)
