// Soak run (issue 6, docs/hardening.md): simulated driving, faster than real
// time, along a long procedurally varying tree row that never repeats, through
// the whole perception pipeline (LiDAR simulator -> EdgeTracker: OctoMap
// window, segmentation, edge fit). Every simulated minute it prints the
// memory (RSS, peak RSS, the OctoMap window's leaves and voxels), the distance
// driven, and the tracking error and valid fraction of that minute.
//
//   build/bin/soak [--minutes 60] [--seed 1] [--out soak.csv]
//                  [--check-growth-mb M --warmup-minutes W]
//
// With --check-growth-mb the exit code is 1 when the RSS at the end exceeds
// the RSS at the end of the warm-up by more than M MB, or the map holds more
// than 1.5x the leaves it held at most during the warm-up (the short ctest).
#include <CLI/CLI.hpp>
#include <pcl/console/print.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "edgetrack/control/laws.hpp"
#include "edgetrack/data/scenario.hpp"
#include "edgetrack/perception/edge_tracker.hpp"

namespace {

using namespace edgetrack;

constexpr double kTwoPi = 6.283185307179586;

struct Options {
  double minutes = 60.0;  // simulated
  unsigned seed = 1;
  std::string out;
  double check_growth_mb = -1.0;  // < 0: no check
  double warmup_minutes = 1.0;
  double recentre_distance = fusion_default_recentre();
  static double fusion_default_recentre() { return edgetrack::fusion::LocalMapConfig{}.recentre_distance; }
};

// Resident and peak resident memory of this process, MB (/proc/self/status).
struct Memory {
  double rss = 0.0, peak = 0.0;
};
Memory memory_now() {
  Memory m;
  std::ifstream is("/proc/self/status");
  std::string key;
  double kb = 0.0;
  std::string unit;
  while (is >> key) {
    if (key == "VmRSS:" && is >> kb >> unit) m.rss = kb / 1024.0;
    else if (key == "VmHWM:" && is >> kb >> unit) m.peak = kb / 1024.0;
    else is.ignore(1 << 12, '\n');
  }
  return m;
}

// The row line: a heading that is a sum of three sinusoids with
// incommensurate wavelengths (173 m, 61 m, 1130 m) and random phases, so the
// curvature never repeats; |c| <= 0.036 1/m (R >= 28 m) and the heading stays
// within +-0.65 rad of x (the world's bounding box, hence the ray caster's
// grid, stays a long thin strip). Sampled as 5 m clothoids.
std::vector<data::PathSegment> soak_shape(double length, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, kTwoPi);
  const double a[3] = {0.30, 0.15, 0.20}, wl[3] = {173.0, 61.0, 1130.0};
  const double ph[3] = {phase(rng), phase(rng), phase(rng)};
  const auto curvature = [&](double s) {  // d heading / ds
    double c = 0.0;
    for (int i = 0; i < 3; ++i) c += a[i] * kTwoPi / wl[i] * std::cos(kTwoPi * s / wl[i] + ph[i]);
    return c;
  };
  std::vector<data::PathSegment> shape;
  const double step = 5.0;
  // Start straight, then blend in over the first 20 m (the tracker acquires).
  for (double s = 0.0; s < length; s += step) {
    const double w0 = std::min(1.0, s / 20.0), w1 = std::min(1.0, (s + step) / 20.0);
    shape.push_back({step, w0 * curvature(s), w1 * curvature(s + step)});
  }
  return shape;
}

data::Scenario soak_scenario(double minutes, unsigned seed) {
  data::Scenario sc = data::make_scenario("rows-straight", seed, data::SensorKind::Lidar2D);
  sc.world = "rows-soak";
  sc.description = "soak: procedurally curving orchard row that never repeats, row on the left";
  // Mean speed 1.25 m/s (0.5..2.0): the row must outlast the run.
  const double length = 1.25 * minutes * 60.0 + 60.0;
  sc.length = length;
  sc.rows.shape = soak_shape(length, seed);
  sc.rows.missing_prob = 0.08;
  return sc;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}
double p95(std::vector<double> v) {
  if (v.empty()) return NAN;
  const auto k = static_cast<long>(0.95 * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

int run(const Options& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  const auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  std::fprintf(stderr, "soak: building a %.0f m world...\n", 1.25 * o.minutes * 60.0 + 60.0);
  const data::Scenario sc = soak_scenario(o.minutes, o.seed);
  data::SequenceGenerator gen(sc);
  perception::TrackerConfig config;
  config.map.recentre_distance = o.recentre_distance;
  perception::EdgeTracker tracker(config, sc.sensor_pose, false);
  const Memory at_start = memory_now();
  std::fprintf(stderr, "soak: world ready after %.1f s, %zu frames available, RSS %.1f MB\n", wall(),
               gen.size(), at_start.rss);

  std::ofstream csv;
  if (!o.out.empty()) {
    csv.open(o.out);
    if (!csv) {
      std::fprintf(stderr, "soak: cannot write %s\n", o.out.c_str());
      return 2;
    }
    csv << "sim_min,wall_s,distance_m,rss_mb,peak_rss_mb,map_leaves,map_voxels,map_mb,frames,"
           "truth_frames,valid_fraction,median_abs_e_y,p95_abs_e_y,median_abs_e_theta\n";
  }
  std::printf("%7s %8s %9s %8s %8s %9s %8s %7s %6s %9s %9s %9s\n", "sim_min", "wall_s", "dist_m",
              "rss_MB", "peak_MB", "leaves", "voxels", "map_MB", "valid", "|e_y|50", "|e_y|95",
              "|e_th|50");

  const double end_stamp = o.minutes * 60.0;
  double distance = 0.0;
  data::Pose3 prev{};
  bool has_prev = false;
  double last_stamp = 0.0;
  std::size_t frames = 0, truth_frames = 0, valid = 0;
  std::vector<double> ey, eth;
  double next_report = 60.0;
  double warm_rss = -1.0;
  std::size_t warm_leaves = 0;
  Memory last{};
  std::size_t last_leaves = 0;
  while (!gen.done()) {
    const data::Frame f = gen.next();
    if (f.stamp > end_stamp) break;
    last_stamp = f.stamp;
    if (has_prev) distance += std::hypot(f.truth.x - prev.x, f.truth.y - prev.y);
    prev = f.truth;
    has_prev = true;
    const perception::ScanInput in{f.stamp, &f.points, f.odom, control::Side::Left, sc.rows.y_d};
    const perception::EdgeEstimate e = tracker.process(in);
    ++frames;
    if (f.frenet) {
      ++truth_frames;
      if (e.valid) {
        ++valid;
        ey.push_back(std::abs(e.state.y - f.frenet->y));
        eth.push_back(std::abs(control::wrap_angle(e.state.theta - f.frenet->theta)));
      }
    }
    if (f.stamp <= o.warmup_minutes * 60.0) {
      warm_leaves = std::max(warm_leaves, tracker.map().leaf_count());
    } else if (warm_rss < 0.0) {
      warm_rss = memory_now().rss;
    }
    if (f.stamp + 1e-9 >= next_report || f.stamp + 1.0 / sc.lidar.rate_hz > end_stamp) {
      last = memory_now();
      last_leaves = tracker.map().leaf_count();
      const double vf = truth_frames ? static_cast<double>(valid) / static_cast<double>(truth_frames) : NAN;
      const double map_mb = static_cast<double>(tracker.map().memory_bytes()) / (1024.0 * 1024.0);
      std::printf("%7.1f %8.1f %9.1f %8.1f %8.1f %9zu %8zu %7.2f %6.3f %9.3f %9.3f %9.4f\n",
                  f.stamp / 60.0, wall(), distance, last.rss, last.peak, last_leaves,
                  tracker.map().point_voxels(), map_mb, vf, median(ey), p95(ey), median(eth));
      std::fflush(stdout);
      if (csv) {
        csv << f.stamp / 60.0 << ',' << wall() << ',' << distance << ',' << last.rss << ','
            << last.peak << ',' << last_leaves << ',' << tracker.map().point_voxels() << ','
            << map_mb << ',' << frames << ',' << truth_frames << ',' << vf << ',' << median(ey)
            << ',' << p95(ey) << ',' << median(eth) << '\n';
      }
      frames = truth_frames = valid = 0;
      ey.clear();
      eth.clear();
      next_report += 60.0;
    }
  }
  std::printf("soak: %.1f simulated min in %.1f s wall (%.1fx real time), %.1f m driven\n",
              last_stamp / 60.0, wall(), last_stamp / std::max(1e-9, wall()), distance);
  if (o.check_growth_mb >= 0.0) {
    if (warm_rss < 0.0) {
      std::fprintf(stderr, "soak: the run is shorter than the warm-up\n");
      return 2;
    }
    const bool rss_ok = last.rss <= warm_rss + o.check_growth_mb;
    const bool map_ok = static_cast<double>(last_leaves) <= 1.5 * static_cast<double>(warm_leaves);
    std::printf("soak: RSS %.1f MB after warm-up, %.1f MB at the end (margin %.1f MB): %s; "
                "map leaves %zu at most during warm-up, %zu at the end: %s\n",
                warm_rss, last.rss, o.check_growth_mb, rss_ok ? "ok" : "GREW", warm_leaves,
                last_leaves, map_ok ? "ok" : "GREW");
    return rss_ok && map_ok ? 0 : 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Soak run: simulated driving (faster than real time) along a procedurally curving\n"
      "orchard row that never repeats, through the LiDAR simulator and the EdgeTracker.\n"
      "Prints memory (RSS, peak, OctoMap window), distance and tracking error per simulated\n"
      "minute (docs/hardening.md)."};
  Options o;
  app.add_option("--minutes", o.minutes, "simulated minutes to drive (mean speed 1.25 m/s)")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--seed", o.seed, "world and sensor noise seed");
  app.add_option("--out", o.out, "also write the per-minute table as CSV");
  app.add_option("--check-growth-mb", o.check_growth_mb,
                 "exit 1 if RSS grows by more than this after the warm-up, or the map's leaves "
                 "exceed 1.5x their warm-up maximum");
  app.add_option("--warmup-minutes", o.warmup_minutes, "simulated minutes of warm-up for the check")
      ->check(CLI::Range(0.05, 600.0));
  app.add_option("--recentre-distance", o.recentre_distance,
                 "m, LocalMapConfig::recentre_distance (1e9: never re-anchor the OctoMap, as before "
                 "the fix: the map goes blind 3.3 km from the start)");
  CLI11_PARSE(app, argc, argv);
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // as the CLI: no per-scan warnings
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "soak: %s\n", e.what());
    return 2;
  }
}
