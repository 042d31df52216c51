// Perception speed, in memory, one thread: the tuned pipeline (EdgeTracker
// with its defaults) against the naive one (every point ray-cast into OctoMap
// at 0.10 m, Euclidean clustering on the raw points), on the same simulated
// scans of rows-arc (2D LMS1xx-like and 3D VLP-16-like), in one run so the
// ratio holds on a noisy machine. Per-stage means of the tuned pipeline are
// counters of BM_Tuned (ms); ground removal and clustering also run alone.
// Run: build/bin/bench_perception  (README "Perception speed" has the figures)
#include <benchmark/benchmark.h>
#include <pcl/console/print.h>

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include "edgetrack/data/scenario.hpp"
#include "edgetrack/fusion/local_map.hpp"
#include "edgetrack/perception/edge_tracker.hpp"
#include "edgetrack/perception/segmentation.hpp"

namespace {

using namespace edgetrack;

struct Recording {
  data::Pose3 sensor_pose;
  bool is_3d = false;
  control::Side side = control::Side::Left;
  double y_d = -1.5;
  std::vector<data::Frame> frames;
};

// Scans are simulated once per sensor kind and kept for every benchmark.
const Recording& recording(bool is_3d) {
  static std::map<bool, std::unique_ptr<Recording>> cache;
  auto& slot = cache[is_3d];
  if (!slot) {
    const auto kind = is_3d ? data::SensorKind::Lidar3D : data::SensorKind::Lidar2D;
    const data::Scenario sc = data::make_scenario("rows-arc", 1, kind, is_3d ? 12.0 : 30.0);
    data::SequenceGenerator gen(sc);
    slot = std::make_unique<Recording>();
    slot->sensor_pose = sc.sensor_pose;
    slot->is_3d = is_3d;
    slot->side = sc.rows.side;
    slot->y_d = sc.rows.y_d;
    while (!gen.done()) slot->frames.push_back(gen.next());
  }
  return *slot;
}

constexpr std::size_t kWarmUp = 30;  // scans before timing: the map fills up

perception::ScanInput input(const Recording& r, std::size_t i) {
  const auto& f = r.frames[i];
  return {f.stamp, &f.points, f.odom, r.side, r.y_d};
}

void tuned(benchmark::State& state, bool is_3d) {
  const Recording& r = recording(is_3d);
  std::unique_ptr<perception::EdgeTracker> tracker;
  std::size_t i = r.frames.size();
  perception::StageTimes sum;
  std::size_t valid = 0;
  for (auto _ : state) {
    if (i >= r.frames.size()) {  // (re)start: a fresh tracker, warmed up untimed
      state.PauseTiming();
      tracker = std::make_unique<perception::EdgeTracker>(perception::TrackerConfig{}, r.sensor_pose, is_3d);
      for (i = 0; i < kWarmUp; ++i) tracker->process(input(r, i));
      state.ResumeTiming();
    }
    const perception::EdgeEstimate e = tracker->process(input(r, i++));
    valid += e.valid ? 1 : 0;
    sum.ground += e.times.ground;
    sum.map += e.times.map;
    sum.cluster += e.times.cluster;
    sum.model += e.times.model;
    sum.select += e.times.select;
    sum.fit += e.times.fit;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["ground_ms"] = sum.ground / n;
  state.counters["map_ms"] = sum.map / n;
  state.counters["cluster_ms"] = sum.cluster / n;
  state.counters["model_ms"] = sum.model / n;
  state.counters["select_ms"] = sum.select / n;
  state.counters["fit_ms"] = sum.fit / n;
  state.counters["valid_%"] = 100.0 * static_cast<double>(valid) / n;
}

// The naive path the issue measures: no region of interest, a ray to every
// point, clustering on every raw point kept by the map (models and the fit
// are cheap either way and left out, which flatters the naive figure). It
// keeps its first definition: PCL's default search (the FLANN kd-tree) for
// the clustering and the ground RANSAC on every thinned point; with the
// tuned pipeline's grid search it would be several times cheaper
// (BM_NaiveGrid_*, reported beside it).
void naive(benchmark::State& state, bool is_3d, bool kd_tree = true) {
  const Recording& r = recording(is_3d);
  perception::GroundConfig ground;
  ground.max_points = 0;
  perception::ClusterConfig clusters;
  clusters.kd_tree = kd_tree;
  fusion::LocalMapConfig mc;
  mc.ray_angle = 0.0;
  std::unique_ptr<fusion::LocalMap> map;
  std::size_t i = r.frames.size();
  const Eigen::Isometry3d t_bs = r.sensor_pose.isometry();
  auto step = [&](std::size_t k) {
    const auto& f = r.frames[k];
    const Eigen::Isometry3d t_ob = f.odom.isometry();
    std::vector<Eigen::Vector3f> base;
    base.reserve(f.points.size());
    for (const auto& p : f.points) base.push_back((t_bs * p.cast<double>()).cast<float>());
    if (is_3d) base = perception::remove_ground(base, ground).kept;
    for (auto& p : base) p = (t_ob * p.cast<double>()).cast<float>();
    const Eigen::Vector3d origin = t_ob * t_bs.translation();
    map->insert(base, origin);
    const auto raw = map->occupied_points(Eigen::Vector3d(f.odom.x, f.odom.y, f.odom.z), 25.0,
                                          fusion::MapPoints::Raw);
    std::vector<Eigen::Vector2d> xy;
    xy.reserve(raw.size());
    for (const auto& p : raw) xy.emplace_back(p.x(), p.y());
    return perception::euclidean_clusters(xy, clusters).size();
  };
  for (auto _ : state) {
    if (i >= r.frames.size()) {
      state.PauseTiming();
      map = std::make_unique<fusion::LocalMap>(mc);
      for (i = 0; i < kWarmUp; ++i) step(i);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(step(i++));
  }
}

void ground(benchmark::State& state) {
  const Recording& r = recording(true);
  const Eigen::Isometry3d t_bs = r.sensor_pose.isometry();
  std::vector<std::vector<Eigen::Vector3f>> scans;
  for (std::size_t k = kWarmUp; k < r.frames.size(); ++k) {
    std::vector<Eigen::Vector3f> base;
    for (const auto& p : r.frames[k].points) base.push_back((t_bs * p.cast<double>()).cast<float>());
    scans.push_back(std::move(base));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(perception::remove_ground(scans[i]).kept.size());
    i = (i + 1) % scans.size();
  }
}

// Clustering alone, on what the tuned tracker clusters (its map points).
void cluster(benchmark::State& state, bool is_3d) {
  const Recording& r = recording(is_3d);
  perception::EdgeTracker tracker(perception::TrackerConfig{}, r.sensor_pose, is_3d);
  std::vector<std::vector<Eigen::Vector2d>> sets;
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    auto e = tracker.process(input(r, k));
    if (k >= kWarmUp) sets.push_back(std::move(e.map_points));
  }
  std::size_t i = 0, points = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(perception::euclidean_clusters(sets[i]).size());
    points += sets[i].size();
    i = (i + 1) % sets.size();
  }
  state.counters["points"] = static_cast<double>(points) / static_cast<double>(state.iterations());
}

void BM_Tuned_2D(benchmark::State& s) { tuned(s, false); }
void BM_Naive_2D(benchmark::State& s) { naive(s, false); }
void BM_Tuned_3D(benchmark::State& s) { tuned(s, true); }
void BM_Naive_3D(benchmark::State& s) { naive(s, true); }
void BM_NaiveGrid_2D(benchmark::State& s) { naive(s, false, false); }
void BM_NaiveGrid_3D(benchmark::State& s) { naive(s, true, false); }
void BM_Ground_3D(benchmark::State& s) { ground(s); }
void BM_Cluster_2D(benchmark::State& s) { cluster(s, false); }
void BM_Cluster_3D(benchmark::State& s) { cluster(s, true); }

double percentile(const std::vector<double>& v, double q) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  return s[static_cast<std::size_t>(q * static_cast<double>(s.size() - 1))];
}

// Each repetition is a mean over its iterations; the median, p95 and p99 are
// over repetitions (per-scan percentiles: scan2edge's own summary).
#define EDGETRACK_STATS                                                                            \
  Unit(benchmark::kMillisecond)                                                                    \
      ->UseRealTime()                                                                              \
      ->Repetitions(5)                                                                            \
      ->ComputeStatistics("p95", [](const std::vector<double>& v) { return percentile(v, 0.95); }) \
      ->ComputeStatistics("p99", [](const std::vector<double>& v) { return percentile(v, 0.99); }) \
      ->ReportAggregatesOnly(true)

BENCHMARK(BM_Tuned_2D)->EDGETRACK_STATS;
BENCHMARK(BM_Naive_2D)->EDGETRACK_STATS;
BENCHMARK(BM_Cluster_2D)->EDGETRACK_STATS;
BENCHMARK(BM_Tuned_3D)->EDGETRACK_STATS;
BENCHMARK(BM_Naive_3D)->EDGETRACK_STATS->Iterations(10);
BENCHMARK(BM_NaiveGrid_2D)->EDGETRACK_STATS;
BENCHMARK(BM_NaiveGrid_3D)->EDGETRACK_STATS->Iterations(10);
BENCHMARK(BM_Ground_3D)->EDGETRACK_STATS;
BENCHMARK(BM_Cluster_3D)->EDGETRACK_STATS;

}  // namespace

int main(int argc, char** argv) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // RANSAC's chatter on tiny clusters
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
