// Cost of one edge fit (perception/edge_fit.hpp) on a trunk row of 50, 100
// and 400 points (an R = 30 m arc, σ 3 cm, spacing set by the count over
// 40 m), for edgetrack and the two baselines. Google Benchmark reports the
// median, p95 and p99 of 30 repetitions; the warm-up is dropped by Google
// Benchmark's own iteration estimate, and it prints the machine (CPU, caches,
// load) in its header. Run single-threaded: build-perc/bin/bench_edge_fit
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "edgetrack/data/path.hpp"
#include "edgetrack/perception/edge_fit.hpp"

namespace ed = edgetrack::data;
namespace ep = edgetrack::perception;

namespace {

std::vector<Eigen::Vector2d> row_points(int n) {
  const auto path = ed::Path2::from_segments({0, 0, 0}, {{60.0, 1.0 / 30, 1.0 / 30}});
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.03);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < n; ++i) {
    const double s = 5.0 + 40.0 * i / (n - 1);
    pts.push_back(path.point(s) + Eigen::Vector2d(noise(rng), noise(rng)));
  }
  std::shuffle(pts.begin(), pts.end(), rng);  // clusters come unordered
  return pts;
}

// Tails over the repetitions (each repetition is a mean over many
// iterations, so these are tails of that mean: the closest Google Benchmark
// 1.7 gets without per-iteration timers).
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}
double p95(const std::vector<double>& v) { return quantile(v, 0.95); }
double p99(const std::vector<double>& v) { return quantile(v, 0.99); }

}  // namespace

// 50 / 100 / 400 points, 30 repetitions, median and tails.
static void point_counts_with_tails(benchmark::internal::Benchmark* b) {
  b->Arg(50)
      ->Arg(100)
      ->Arg(400)
      ->Unit(benchmark::kMicrosecond)
      ->Repetitions(30)
      ->ReportAggregatesOnly(true)
      ->ComputeStatistics("p95", p95)
      ->ComputeStatistics("p99", p99);
}

static void BM_FitEdgeCurve(benchmark::State& state) {
  const auto pts = row_points(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto fit = ep::fit_edge_curve(pts, {1.0, 0.0});
    benchmark::DoNotOptimize(fit);
  }
}
BENCHMARK(BM_FitEdgeCurve)->Apply(point_counts_with_tails);

static void BM_FitPoly2(benchmark::State& state) {
  const auto pts = row_points(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto fit = ep::fit_poly2(pts, {0.0, -1.5, 0.0});
    benchmark::DoNotOptimize(fit);
  }
}
BENCHMARK(BM_FitPoly2)->Apply(point_counts_with_tails);

static void BM_FitLine(benchmark::State& state) {
  const auto pts = row_points(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto fit = ep::fit_line(pts, {0.0, -1.5, 0.0});
    benchmark::DoNotOptimize(fit);
  }
}
BENCHMARK(BM_FitLine)->Apply(point_counts_with_tails);

BENCHMARK_MAIN();
