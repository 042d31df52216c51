// edgetrack generate: simulate a robot driving through a synthetic world and
// write a dataset (ARCHITECTURE.md format) with ground truth; or the whole
// benchmark suite (docs/data.md).
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "common/progress.hpp"
#include "edgetrack/data/dataset.hpp"
#include "edgetrack/data/scenario.hpp"

namespace edgetrack::apps {
namespace {

struct GenerateOptions {
  std::string world = "rows-straight";
  std::optional<std::string> sensor;
  unsigned seed = 1;
  std::optional<double> length;
  bool suite = false;
  bool gyro = false;
  bool list = false;
  std::string encoding;
  std::optional<double> rate_hz;
  std::optional<double> azimuth_step_deg;
  std::optional<double> range_noise_mm;
  std::string out;
};

data::PcdEncoding encoding_for(const std::string& name, data::SensorKind kind) {
  if (name == "ascii") return data::PcdEncoding::Ascii;
  if (name == "binary") return data::PcdEncoding::Binary;
  if (name == "binary_compressed") return data::PcdEncoding::BinaryCompressed;
  // Default: 3D scans are ~350 kB raw each; LZF roughly halves them.
  return kind == data::SensorKind::Lidar3D ? data::PcdEncoding::BinaryCompressed
                                           : data::PcdEncoding::Binary;
}

// Dry run without scans: the side schedule must be in meta.yaml, which is
// written first.
std::vector<data::SideChange> side_schedule(const data::Scenario& sc) {
  data::SequenceGenerator gen(sc);
  std::vector<data::SideChange> out;
  const data::EdgePiece* last = nullptr;
  while (!gen.done()) {
    const data::Frame f = gen.next(false);
    if (f.piece == last) continue;
    if (last == nullptr || f.piece->side != last->side || f.piece->y_d != last->y_d) {
      data::SideChange c{f.stamp, f.piece->side, f.piece->y_d, std::nullopt};
      if (f.frenet) c.s = f.frenet->s;
      out.push_back(c);
    }
    last = f.piece;
  }
  return out;
}

void generate_one(const data::Scenario& sc, const std::string& dir, const std::string& encoding,
                  const std::string& label) {
  const auto schedule = side_schedule(sc);
  data::SequenceGenerator gen(sc);
  data::DatasetMeta meta;
  meta.sensor = sc.lidar.kind;
  meta.sensor_pose = sc.sensor_pose;
  meta.side = schedule.front().side;
  meta.y_d = schedule.front().y_d;
  if (schedule.size() > 1) meta.side_schedule = schedule;
  meta.odometry = true;
  char sensor[128];
  std::snprintf(sensor, sizeof sensor, "sensor=%s rate=%g Hz step=%g deg sigma=%g mm",
                data::to_string(sc.lidar.kind), sc.lidar.rate_hz, sc.lidar.azimuth_step_deg,
                1000.0 * sc.lidar.range_noise);
  meta.description =
      "synthetic: world=" + sc.world + " seed=" + std::to_string(sc.seed) + " " + sensor +
      (sc.world == "indoor" ? std::string()
                            : " length=" + std::to_string(static_cast<int>(sc.length)) + " m") +
      "; " + sc.description;
  spdlog::info("{}: {} ({} scans at {} Hz) -> {}", label, sc.description, gen.size(),
               sc.lidar.rate_hz, dir);
  data::DatasetWriter writer(dir, meta, encoding_for(encoding, sc.lidar.kind));
  std::vector<Eigen::Vector2d> edge;
  for (const auto& piece : gen.world().pieces) {
    for (double s = 0.0; s < piece.edge.length(); s += 0.1) edge.push_back(piece.edge.point(s));
    edge.push_back(piece.edge.point(piece.edge.length()));
  }
  writer.write_truth_edge(edge);
  Progress progress(label, gen.size());
  std::size_t points = 0;
  while (!gen.done()) {
    const data::Frame f = gen.next();
    points += f.points.size();
    writer.add(f.stamp, f.odom, f.points, f.truth, data::GroundTruthRow{f.stamp, f.frenet});
    progress.update(f.index + 1);
  }
  writer.close();
  progress.finish();
  spdlog::info(
      "{}: wrote {} scans, {:.0f} points per scan on average", label, writer.size(),
      static_cast<double>(points) / static_cast<double>(std::max<std::size_t>(1, writer.size())));
}

void run(const GenerateOptions& o) {
  if (o.list) {
    for (const auto& name : data::world_names()) {
      spdlog::info("world {:14s} {}", name, data::make_scenario(name).description);
    }
    for (const auto& e : data::benchmark_suite()) {
      spdlog::info("suite {:14s} world={} sensor={} seed={} length={} m", e.name, e.scenario.world,
                   data::to_string(e.scenario.lidar.kind), e.scenario.seed, e.scenario.length);
    }
    return;
  }
  if (o.out.empty()) throw std::runtime_error("generate: --out DIR is required");
  if (o.suite) {
    if (o.rate_hz || o.azimuth_step_deg || o.range_noise_mm || o.sensor || o.length) {
      throw std::runtime_error(
          "generate --suite: the suite's scenarios are pinned; sensor, rate, "
          "step, noise and length options do not apply");
    }
    for (const auto& e : data::benchmark_suite()) {
      data::Scenario sc = e.scenario;
      sc.odometry.use_gyro = sc.odometry.use_gyro || o.gyro;
      generate_one(sc, (std::filesystem::path(o.out) / e.name).string(), o.encoding, e.name);
    }
    return;
  }
  std::optional<data::SensorKind> kind;
  if (o.sensor) kind = data::sensor_kind_from_string(*o.sensor);
  data::Scenario sc = data::make_scenario(o.world, o.seed, kind, o.length);
  sc.odometry.use_gyro = o.gyro;
  if (o.rate_hz) sc.lidar.rate_hz = *o.rate_hz;
  if (o.azimuth_step_deg) sc.lidar.azimuth_step_deg = *o.azimuth_step_deg;
  if (o.range_noise_mm) sc.lidar.range_noise = *o.range_noise_mm / 1000.0;
  generate_one(sc, o.out, o.encoding, o.world);
}

}  // namespace

void register_generate(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "generate",
      "Simulate a robot driving along a synthetic world (tree rows or the paper's indoor\n"
      "course) with a 2D or 3D LiDAR and drifting odometry; write a dataset (meta.yaml,\n"
      "poses.csv, scans/*.pcd, groundtruth.csv, truth_poses.csv, truth_edge.csv).\n"
      "Worlds, sensors and the suite are documented in docs/data.md.");
  std::string worlds;
  for (const auto& n : data::world_names()) worlds += (worlds.empty() ? "" : " | ") + n;
  cmd->add_option("--world", o->world, "World: " + worlds)
      ->check(CLI::IsMember(data::world_names()))
      ->capture_default_str();
  cmd->add_option("--sensor", o->sensor,
                  "2d (SICK LMS1xx-like) | 3d (VLP-16-like); default: the world's")
      ->check(CLI::IsMember({"2d", "3d"}));
  cmd->add_option("--seed", o->seed, "Random seed: same seed, same dataset")->capture_default_str();
  cmd->add_option("--length", o->length,
                  "Row length, m, 10-1000 (default 40; indoor: fixed course)");
  cmd->add_option("--rate", o->rate_hz,
                  "LiDAR rate, Hz (default: 25 for 2D, 10 for 3D; LMS1xx: 25 or 50)");
  cmd->add_option("--azimuth-step-deg", o->azimuth_step_deg,
                  "LiDAR azimuth step, deg (default: 0.5 for 2D, 0.2 for 3D; LMS1xx: 0.25 or 0.5)");
  cmd->add_option("--range-noise-mm", o->range_noise_mm,
                  "LiDAR range noise sigma, mm (default: 15 for 2D, 30 for 3D)");
  cmd->add_flag("--gyro", o->gyro,
                "Odometry yaw rate from a gyro instead of the wheels (less drift)");
  cmd->add_option("--encoding", o->encoding,
                  "PCD encoding: ascii | binary | binary_compressed (default: binary for 2D,\n"
                  "binary_compressed for 3D)")
      ->check(CLI::IsMember({"ascii", "binary", "binary_compressed"}));
  cmd->add_flag("--suite", o->suite, "Write every benchmark-suite scenario into DIR/NAME");
  cmd->add_flag("--list", o->list, "List the worlds and the suite, then exit");
  cmd->add_option("--out", o->out, "Output directory (must not already hold scans)");
  cmd->footer(
      "Examples:\n  edgetrack generate --world rows-arc --out /tmp/d\n"
      "  edgetrack generate --world rows-slope --sensor 3d --seed 7 --length 30 --out /tmp/s\n"
      "  edgetrack generate --suite --out /tmp/suite");
  cmd->callback([o]() { run(*o); });
}

}  // namespace edgetrack::apps
