// edgetrack bench: the whole suite in one command — accuracy of every
// perception method on every scenario of `generate --suite`, per-stage
// timing, and the closed-loop results of issue 5 — written as DIR/report.md
// with PNG plots (and CSV). --quick is a short version for CI.
#include <chrono>
#include <ctime>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "common/bench_report.hpp"
#include "common/bench_suite.hpp"
#include "common/progress.hpp"
#include "common/robot_config.hpp"
#include "common/tracker_config.hpp"
#include "edgetrack/control/config.hpp"

namespace edgetrack::apps {
namespace {

struct BenchOptions {
  bool quick = false;
  std::string config;  // perception YAML
  std::string out;
};

constexpr double kQuickLength = 12.0;  // m of row in --quick

std::vector<data::SuiteEntry> accuracy_plan(bool quick) {
  std::vector<data::SuiteEntry> suite = data::benchmark_suite();
  if (!quick) return suite;
  std::vector<data::SuiteEntry> out;
  for (auto& e : suite) {
    if (e.name != "straight-2d" && e.name != "arc-2d") continue;
    e.scenario = data::make_scenario(e.scenario.world, e.scenario.seed, e.scenario.lidar.kind, kQuickLength);
    out.push_back(e);
  }
  return out;
}

std::vector<LoopCase> loop_plan(bool quick) {
  using control::RobotKind;
  const std::vector<std::pair<RobotKind, const char*>> robots = {
      {RobotKind::SkidSteer, "skid"}, {RobotKind::CarLike, "car"}, {RobotKind::FourWheelSteering, "4ws"}};
  std::vector<LoopCase> out;
  const std::vector<unsigned> seeds = quick ? std::vector<unsigned>{3} : std::vector<unsigned>{1, 2, 3};
  for (const auto& [world, label] : {std::pair{"rows-straight", "straight"}, std::pair{"rows-arc", "arc"}}) {
    for (const auto& [kind, robot] : robots) {
      if (quick && std::string(label) == "arc" && kind != RobotKind::FourWheelSteering) continue;
      for (unsigned seed : seeds) {
        LoopCase c;
        c.name = std::string(label) + "-" + robot + "-s" + std::to_string(seed);
        c.world = world;
        c.kind = kind;
        c.seed = seed;
        if (quick) c.length = kQuickLength;
        out.push_back(c);
      }
    }
  }
  LoopCase indoor;
  indoor.name = "indoor-skid";
  indoor.world = "indoor";
  indoor.kind = RobotKind::SkidSteer;
  indoor.y_d = 1.0;
  indoor.indoor_profile = true;  // as a user would run it (docs/perception.md)
  out.push_back(indoor);
  // The same course with the true Frenet state fed to the controller:
  // separates what control does at the corners from what perception sees.
  indoor.name = "indoor-skid-truestate";
  indoor.true_state = true;
  out.push_back(indoor);
  return out;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

void run(const BenchOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const perception::TrackerConfig tracker =
      o.config.empty() ? perception::TrackerConfig{} : load_tracker_config(o.config);
  std::filesystem::create_directories(o.out);
  BenchRun run;
  run.quick = o.quick;
  run.date = utc_now();
  run.machine = machine_description();
  const auto scenarios = accuracy_plan(o.quick);
  const auto loops = loop_plan(o.quick);
  spdlog::info("bench{}: {} scenarios x 3 methods, {} closed-loop runs; machine: {}", o.quick ? " --quick" : "",
               scenarios.size(), loops.size(), run.machine);
  const std::vector<perception::Method> methods = {perception::Method::EdgeTrack, perception::Method::Poly2,
                                                   perception::Method::Line};
  std::size_t k = 0;
  for (const auto& e : scenarios) {
    const std::string what = fmt::format("[{}/{}] accuracy {}", ++k, scenarios.size(), e.name);
    std::unique_ptr<Progress> progress;
    run.accuracy.push_back(run_accuracy(e, methods, tracker, 2.0, [&](std::size_t done, std::size_t total) {
      if (!progress) progress = std::make_unique<Progress>(what, total);
      progress->update(done);
    }));
    progress.reset();
    for (const auto& m : run.accuracy.back().methods) {
      spdlog::info("{:>28} {:9}: valid {:6.2f} %  y RMS {:6.2f} cm  theta RMS {:5.2f} deg  median {:.2f} ms", e.name,
                   to_string(m.method), 100 * m.score.valid_fraction, 100 * m.score.rms_y,
                   control::rad2deg(m.score.rms_theta), percentiles(m.times.total).median);
    }
  }
  k = 0;
  for (const auto& c : loops) {
    const std::string what = fmt::format("[{}/{}] closed loop {}", ++k, loops.size(), c.name);
    std::unique_ptr<Progress> progress;
    try {
      run.loops.push_back(run_loop(c, tracker, [&](std::size_t done, std::size_t total) {
        if (!progress) progress = std::make_unique<Progress>(what, total);
        progress->update(done);
      }));
    } catch (const std::invalid_argument& e) {
      throw ConfigError("bench: closed-loop run " + c.name + ": " + e.what());
    }
    progress.reset();
    const LoopResult& r = run.loops.back();
    spdlog::info("{:>28}: |e_y| RMS {:6.2f} cm (max {:6.2f}, {} scored)  |theta| RMS {:5.2f} deg  valid {:5.1f} %  "
                 "min clearance {:.2f} m  final {}",
                 c.name, 100 * r.summary.rms_ey, 100 * r.summary.max_ey, r.summary.scored,
                 control::rad2deg(r.summary.rms_theta), 100 * r.summary.valid_fraction, r.min_clearance,
                 to_string(r.summary.final_status));
  }
  // The bound needs the structure within T + a + L1 of the reference point:
  // the skid preset at 1 m never comes that close on a continuous edge, so
  // both presets are shown on control-sim's inside corner.
  run.corners.push_back(run_corner(control::RobotKind::SkidSteer, 1.0, 2.0));
  run.corners.push_back(run_corner(control::RobotKind::FourWheelSteering, -0.9, 5.0));
  for (const auto& c : run.corners) {
    spdlog::info("{:>28}: collision bound active on {} steps ({:.1f} m), min footprint clearance {:.2f} m", c.name,
                 c.clamp_steps, c.clamp_distance, c.min_clearance);
  }
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_bench_report(o.out, run);
  std::size_t met = 0, targets = 0;
  for (const auto& r : run.loops) {
    for (const auto& t : loop_targets(r)) {
      ++targets;
      met += t.met;
    }
  }
  spdlog::info("bench: {} of {} closed-loop targets met; {:.1f} s; wrote {}/report.md (plots, accuracy.csv, "
               "timing.csv, closed_loop.csv)",
               met, targets, run.wall_seconds, o.out);
}

}  // namespace

void register_bench(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Run the whole benchmark: accuracy of every perception method (edgetrack, poly2, line) on\n"
      "every scenario of `edgetrack generate --suite`, per-stage timing (median, p95, p99), and\n"
      "the closed-loop results (straight and curved rows for each robot, the indoor course with\n"
      "the skid-steer at y_d = 1 m). Writes DIR/report.md with PNG plots, accuracy.csv,\n"
      "timing.csv and closed_loop.csv. The full run takes several minutes; --quick well under one.");
  cmd->add_flag("--quick", o->quick, "Short version for CI: 2 scenarios and 12 m rows, one seed");
  cmd->add_option("--config", o->config, "Perception YAML (see config/perception.yaml)")->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Output directory")->required();
  cmd->callback([o]() { run(*o); });
}

}  // namespace edgetrack::apps
