// edgetrack import: a recording (ROS 1 bag, PCD file or folder, JSON
// range/bearing scans) -> a dataset in the public format. The readers live in
// import/ (edgetrack_import); this file only fills ImportOptions and reports.
#include <spdlog/spdlog.h>

#include <cmath>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "common/progress.hpp"
#include "edgetrack/control/config.hpp"
#include "edgetrack/import/importer.hpp"

namespace edgetrack::apps {
namespace {

struct ImportCliOptions {
  std::string src, out, side = "left", sensor, sensor_pose, encoding = "binary";
  std::optional<double> y_d;
  bool no_tf = false;
  importer::ImportOptions lib;
};

// "x,y,z,roll,pitch,yaw" (m, rad) -> Pose3; throws std::invalid_argument.
data::Pose3 parse_pose(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(x)) {
      throw std::invalid_argument("--sensor-pose: '" + item + "' is not a finite number");
    }
    v.push_back(x);
  }
  if (v.size() != 6)
    throw std::invalid_argument("--sensor-pose needs 6 numbers x,y,z,roll,pitch,yaw (m, rad)");
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

void run(ImportCliOptions o) {
  importer::ImportOptions& lib = o.lib;
  lib.side = o.side == "right" ? control::Side::Right : control::Side::Left;
  lib.y_d = o.y_d;
  lib.use_tf = !o.no_tf;
  if (!o.sensor.empty()) lib.sensor = data::sensor_kind_from_string(o.sensor);
  if (!o.sensor_pose.empty()) lib.sensor_pose = parse_pose(o.sensor_pose);
  lib.encoding = o.encoding == "ascii"    ? data::PcdEncoding::Ascii
                 : o.encoding == "binary" ? data::PcdEncoding::Binary
                                          : data::PcdEncoding::BinaryCompressed;
  const importer::SourceFormat format = importer::detect_format(o.src);
  spdlog::info("import: {} ({}) -> {}", o.src, importer::to_string(format), o.out);
  std::unique_ptr<Progress> progress;
  const importer::ImportSummary s =
      importer::import_recording(o.src, o.out, lib, [&](std::size_t done, std::size_t total) {
        if (!progress) progress = std::make_unique<Progress>("importing scans", total);
        progress->update(done);
      });
  if (progress) progress->finish();
  spdlog::info("import: {} scans ({}) from {}; {}", s.scans_written, data::to_string(s.sensor),
               s.source_detail,
               s.odometry_source.empty() ? "no odometry: constant poses, odometry: false"
                                         : "poses from " + s.odometry_source);
  spdlog::info("import: beams/points kept {}, dropped {} non-finite, {} out of range", s.beams.kept,
               s.beams.non_finite, s.beams.out_of_range);
  spdlog::info("import: sensor pose in base from {}", s.sensor_pose_source);
  if (s.dropped_stamp)
    spdlog::warn("import: dropped {} scans whose stamp was not after the previous one",
                 s.dropped_stamp);
  if (s.dropped_no_odometry) {
    spdlog::warn("import: dropped {} scans outside the odometry's time span",
                 s.dropped_no_odometry);
  }
}

}  // namespace

void register_import(CLI::App& app) {
  auto o = std::make_shared<ImportCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "import",
      "Turn a recording into a dataset in the public format (../shared/ARCHITECTURE.md), ready\n"
      "for scan2edge and view. SRC is one of:\n"
      "  FILE.bag   ROS 1 bag: sensor_msgs/LaserScan (-> 2d) or PointCloud2 (-> 3d) on "
      "--scan-topic;\n"
      "             poses from nav_msgs/Odometry (--odom-topic) or /tf (--odom-frame -> "
      "--base-frame),\n"
      "             interpolated to each scan stamp. LaserScan beams that are NaN/inf or outside\n"
      "             [range_min, range_max] are dropped.\n"
      "  FILE.pcd   one scan (3d unless --sensor 2d); a FOLDER of .pcd files: one scan each, in "
      "name order\n"
      "  FILE.json  a range/bearing scan {\"ranges\": [...], \"bearings\": [...]} (m, rad; 2d); a "
      "FOLDER of them\n"
      "Without odometry the poses are constant and meta.yaml says odometry: false (scan2edge then\n"
      "works scan by scan). Points at exactly (0,0,0) (\"no return\") and non-finite points are "
      "dropped.\n"
      "Scans whose stamp is not after the previous one are dropped and counted. Errors name the\n"
      "file, topic, message index and field. See docs/real_data.md.");
  cmd->add_option("src", o->src, "Recording: .bag, .pcd, .json, or a folder of .pcd / .json files")
      ->required();
  cmd->add_option("--out", o->out, "Output dataset directory (new or empty)")->required();
  cmd->add_option("--scan-topic", o->lib.scan_topic,
                  "Bag: LaserScan / PointCloud2 topic (default: the only one)");
  cmd->add_option("--odom-topic", o->lib.odom_topic,
                  "Bag: nav_msgs/Odometry topic (default: the only one, if any)");
  cmd->add_option("--odom-frame", o->lib.odom_frame, "Bag, /tf fallback: fixed frame")
      ->capture_default_str();
  cmd->add_option("--base-frame", o->lib.base_frame, "Bag, /tf fallback: robot frame")
      ->capture_default_str();
  cmd->add_flag("--no-tf", o->no_tf,
                "Bag: ignore /tf (no odometry unless an Odometry topic is read)");
  cmd->add_option("--side", o->side, "Side of the followed structure")
      ->check(CLI::IsMember({"left", "right"}))
      ->capture_default_str();
  cmd->add_option("--y-d", o->y_d,
                  "Desired signed lateral distance, m (default 1.5 m towards --side; > 0: right)");
  cmd->add_option("--sensor-pose", o->sensor_pose,
                  "Sensor in base: x,y,z,roll,pitch,yaw (m, rad; default: a bag's /tf_static "
                  "--base-frame -> the scan's frame, else 0,0,0,0,0,0)");
  cmd->add_option("--sensor", o->sensor, "2d | 3d (default: from the message type / file kind)")
      ->check(CLI::IsMember({"2d", "3d"}));
  cmd->add_option("--min-range", o->lib.limits.min,
                  "Drop returns closer than this, m (on top of range_min)")
      ->capture_default_str();
  cmd->add_option("--max-range", o->lib.limits.max,
                  "Drop returns farther than this, m (0: no limit)")
      ->capture_default_str();
  cmd->add_option("--period", o->lib.period, "PCD/JSON without stamps: seconds between scans")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--encoding", o->encoding,
                  "PCD encoding written: ascii | binary | binary_compressed")
      ->check(CLI::IsMember({"ascii", "binary", "binary_compressed"}))
      ->capture_default_str();
  cmd->callback([o]() { run(*o); });
}

}  // namespace edgetrack::apps
