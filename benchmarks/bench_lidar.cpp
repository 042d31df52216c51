// Speed of the LiDAR simulator: one 2D (LMS1xx, 541 beams) and one 3D
// (VLP-16, 28 800 beams) scan in pinned worlds, single thread. Target: a 3D
// scan well under 50 ms. Reports mean, median, p95 and p99 over repetitions.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "edgetrack/data/lidar.hpp"
#include "edgetrack/data/scenario.hpp"

namespace {

using edgetrack::data::Scenario;

double percentile(const std::vector<double>& v, double q) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  return s[static_cast<std::size_t>(q * static_cast<double>(s.size() - 1))];
}

void scan(benchmark::State& state, const char* world, edgetrack::data::SensorKind kind) {
  const Scenario sc = edgetrack::data::make_scenario(world, 42, kind, 40.0);
  const edgetrack::data::World w = edgetrack::data::build_world(sc);
  const edgetrack::data::RayCaster caster(w);
  std::mt19937_64 rng(7);
  std::size_t points = 0;
  double d = w.route_start;
  for (auto _ : state) {
    // Walk along the route so scans see different parts of the world.
    const auto p = w.route.pose_at(d);
    edgetrack::data::Pose3 base{p.x, p.y, w.ground.height(p.x, p.y), 0.0, 0.0, p.yaw};
    const auto T = base.isometry() * sc.sensor_pose.isometry();
    const auto pts = edgetrack::data::simulate_scan(caster, T, sc.lidar, rng);
    points += pts.size();
    benchmark::DoNotOptimize(pts.data());
    d = d + 0.5 > w.route_end ? w.route_start : d + 0.5;
  }
  state.counters["points/scan"] =
      benchmark::Counter(static_cast<double>(points) / static_cast<double>(state.iterations()));
  state.counters["primitives"] = static_cast<double>(w.primitives.size());
}

void BM_Scan2D(benchmark::State& s) {
  scan(s, "rows-straight", edgetrack::data::SensorKind::Lidar2D);
}
void BM_Scan3D(benchmark::State& s) {
  scan(s, "rows-straight", edgetrack::data::SensorKind::Lidar3D);
}
void BM_Scan3D_Foliage(benchmark::State& s) {
  scan(s, "rows-foliage", edgetrack::data::SensorKind::Lidar3D);
}
void BM_Scan3D_Slope(benchmark::State& s) {
  scan(s, "rows-slope", edgetrack::data::SensorKind::Lidar3D);
}

#define EDGETRACK_STATS                                                                            \
  Unit(benchmark::kMillisecond)                                                                    \
      ->UseRealTime()                                                                              \
      ->Repetitions(15)                                                                            \
      ->ComputeStatistics("p95", [](const std::vector<double>& v) { return percentile(v, 0.95); }) \
      ->ComputeStatistics("p99", [](const std::vector<double>& v) { return percentile(v, 0.99); }) \
      ->ReportAggregatesOnly(true)

BENCHMARK(BM_Scan2D)->EDGETRACK_STATS;
BENCHMARK(BM_Scan3D)->EDGETRACK_STATS;
BENCHMARK(BM_Scan3D_Foliage)->EDGETRACK_STATS;
BENCHMARK(BM_Scan3D_Slope)->EDGETRACK_STATS;

}  // namespace

BENCHMARK_MAIN();
