#pragma once
// `edgetrack import`: a recording (ROS 1 bag, PCD file or folder, JSON
// range/bearing scan file or folder) -> a dataset in the public format
// (../shared/ARCHITECTURE.md), written with edgetrack::dataset's writer.
// The ROS headers stay inside src/bag_source.cpp. Nothing here prints: progress
// goes through a callback, problems are ImportError.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "edgetrack/data/dataset.hpp"
#include "edgetrack/import/conversions.hpp"

namespace edgetrack::importer {

enum class SourceFormat { Bag, PcdFile, PcdFolder, JsonFile, JsonFolder };
const char* to_string(SourceFormat f);
// From the path: *.bag, *.pcd, *.json, or a folder of *.pcd / *.json files.
SourceFormat detect_format(const std::string& src);  // throws ImportError

struct ImportOptions {
  std::string scan_topic;                // bag: empty = the only LaserScan / PointCloud2 topic
  std::string odom_topic;                // bag: empty = the only nav_msgs/Odometry topic, if any
  std::string odom_frame = "odom";       // bag, tf fallback: parent frame of the base pose
  std::string base_frame = "base_link";  // bag, tf fallback: child frame
  bool use_tf = true;                    // bag: without an Odometry topic, take odom->base from /tf
  std::optional<data::SensorKind> sensor;  // default: 2d for LaserScan/JSON, 3d for PointCloud2/PCD
  // base -> sensor; empty: a bag's /tf_static chain base_frame -> the scan's
  // header.frame_id when there is one, else identity.
  std::optional<data::Pose3> sensor_pose;
  control::Side side = control::Side::Left;
  std::optional<double> y_d;  // default: 1.5 m towards `side` (signed as ARCHITECTURE.md)
  RangeLimits limits{};       // on top of each message's own limits
  double period = 0.1;        // s between scans when the source has no stamps (PCD, JSON)
  data::PcdEncoding encoding = data::PcdEncoding::Binary;
};

struct ImportSummary {
  SourceFormat format = SourceFormat::Bag;
  std::string source_detail;       // e.g. "topic /front_scan (sensor_msgs/LaserScan)"
  std::string odometry_source;     // "" when none
  std::string sensor_pose_source;  // "--sensor-pose", "/tf_static base_link -> laser" or "identity"
  data::SensorKind sensor = data::SensorKind::Lidar2D;
  std::size_t scans_written = 0;
  std::size_t dropped_stamp = 0;        // stamp not after the previous scan's
  std::size_t dropped_no_odometry = 0;  // scan outside the odometry's time span
  BeamStats beams;
};

// done, total (total 0 when unknown).
using ProgressFn = std::function<void(std::size_t, std::size_t)>;

// Imports src into the (empty or new) directory out. Throws ImportError for
// bad recordings, std::runtime_error when out cannot be written.
ImportSummary import_recording(const std::string& src, const std::string& out,
                               const ImportOptions& options, const ProgressFn& progress = {});

}  // namespace edgetrack::importer
