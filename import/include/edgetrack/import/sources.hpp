#pragma once
// The readers behind `edgetrack import`, one per format. Each streams its
// scans into a ScanSink (so a long recording is never held in memory) and
// throws ImportError naming the file / topic, the message index and the field.
// These are also the entry points for fuzz targets: a sink that does nothing
// is enough (see NullSink).
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "edgetrack/data/lidar.hpp"
#include "edgetrack/data/pose3.hpp"
#include "edgetrack/import/conversions.hpp"
#include "edgetrack/import/importer.hpp"

namespace edgetrack::importer {

struct SourceInfo {
  data::SensorKind sensor = data::SensorKind::Lidar2D;
  bool odometry = false;        // scans come with poses
  std::string detail;           // what is read, for meta.yaml's description
  std::string odometry_source;  // e.g. "nav_msgs/Odometry on /odom"
  std::size_t expected = 0;     // number of scans, 0 when unknown
  std::optional<data::Pose3>
      sensor_pose;  // base -> sensor when the recording says (bag: /tf_static)
  std::string sensor_pose_source;
};

struct RecordedScan {
  double stamp = 0.0;               // s
  std::optional<data::Pose3> pose;  // odometry at the stamp; empty: none there (outside its span)
  std::vector<Eigen::Vector3f> points;  // sensor frame
  BeamStats stats;
};

class ScanSink {
 public:
  virtual ~ScanSink() = default;
  virtual void begin(const SourceInfo& info) = 0;  // once, before the first scan
  virtual void add(RecordedScan&& scan) = 0;
};

class NullSink : public ScanSink {
 public:
  void begin(const SourceInfo&) override {}
  void add(RecordedScan&&) override { ++count; }
  std::size_t count = 0;
};

// ROS 1 bag (rosbag_storage): sensor_msgs/LaserScan or PointCloud2 on
// options.scan_topic; poses from nav_msgs/Odometry (options.odom_topic) or
// /tf (odom_frame -> base_frame), linearly interpolated (slerp) to each scan
// stamp. Stamps: header.stamp, or the bag's receive time when it is zero.
void read_bag(const std::string& path, const ImportOptions& options, ScanSink& sink);

// PCD files in the given order (one scan each, stamps i·period).
void read_pcd_files(const std::vector<std::string>& files, const ImportOptions& options,
                    ScanSink& sink);

// JSON range/bearing files in the given order (stamps from "stamp" when every
// file has one, else i·period).
void read_json_files(const std::vector<std::string>& files, const ImportOptions& options,
                     ScanSink& sink);

}  // namespace edgetrack::importer
