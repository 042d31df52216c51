#pragma once
// The public dataset format of ARCHITECTURE.md ("edgetrack-dataset-1"):
// meta.yaml, poses.csv, scans/NNNNNN.pcd, and the optional groundtruth.csv,
// truth_poses.csv, truth_edge.csv. The reader validates everything it loads
// and every error names the file and the line or field (DatasetError). No
// PCL or yaml-cpp type appears here: they stay in the .cpp files.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "edgetrack/control/types.hpp"
#include "edgetrack/data/lidar.hpp"
#include "edgetrack/data/pose3.hpp"

namespace edgetrack::data {

inline constexpr const char* kDatasetFormat = "edgetrack-dataset-1";

// Optional extension of meta.yaml (docs/data.md): the followed side changes
// along the sequence. Entry k holds from `stamp` until the next entry's
// stamp. `s` is informative (ground-truth s where the change happens).
struct SideChange {
  double stamp = 0.0;  // s, dataset time
  control::Side side = control::Side::Left;
  double y_d = -1.5;  // m, signed; must agree with side
  std::optional<double> s;
};

struct DatasetMeta {
  SensorKind sensor = SensorKind::Lidar2D;
  Pose3 sensor_pose;  // base -> sensor
  control::Side side = control::Side::Left;
  double y_d = -1.5;  // m
  bool odometry = true;
  std::string description;
  std::vector<SideChange> side_schedule;  // empty: side and y_d hold throughout
};

struct StampedPose {
  double stamp = 0.0;
  Pose3 pose;
};

struct GroundTruthRow {
  double stamp = 0.0;
  std::optional<control::FrenetState> state;  // empty: no structure here (past a row end)
};

struct Dataset {
  std::string dir;
  DatasetMeta meta;
  std::vector<StampedPose> poses;           // odometry, one per scan
  std::vector<GroundTruthRow> groundtruth;  // empty when the file is absent
  std::vector<StampedPose> truth_poses;     // empty when absent
  std::vector<Eigen::Vector2d> truth_edge;  // empty when absent
  std::size_t size() const { return poses.size(); }
  std::string scan_path(std::size_t i) const;  // dir/scans/NNNNNN.pcd
};

// The side and y_d in force at a stamp (meta.side/y_d, or the schedule).
SideChange side_at(const DatasetMeta& meta, double stamp);

class DatasetError : public std::runtime_error {
 public:
  // file relative to the dataset directory; line 0 when not line-specific.
  DatasetError(std::string file, std::size_t line, const std::string& what);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

struct ReadOptions {
  // Check every scan's PCD header (cheap: the header only). Scans themselves
  // are read on demand with read_scan().
  bool check_scan_headers = true;
};

// Loads and validates a dataset directory; throws DatasetError.
Dataset read_dataset(const std::string& dir, const ReadOptions& options = {});

// Reads one PCD file (ascii, binary or binary_compressed; x y z as float or
// double; other fields ignored; non-finite points dropped). The header is
// checked before PCL parses the body. Throws DatasetError naming `path`.
std::vector<Eigen::Vector3f> read_scan(const std::string& path);

enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

// Writes a dataset scan by scan. Creates dir (and dir/scans); throws
// std::runtime_error when a file cannot be written.
class DatasetWriter {
 public:
  DatasetWriter(std::string dir, const DatasetMeta& meta,
                PcdEncoding encoding = PcdEncoding::Binary);
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  // One scan: odometry pose, points in the sensor frame; ground truth is
  // written when given (then give it for every scan).
  void add(double stamp, const Pose3& odom, const std::vector<Eigen::Vector3f>& points,
           const std::optional<Pose3>& truth_pose = std::nullopt,
           const std::optional<GroundTruthRow>& groundtruth = std::nullopt);
  void write_truth_edge(const std::vector<Eigen::Vector2d>& polyline);
  std::size_t size() const { return count_; }
  void close();  // flushes; also called by the destructor

 private:
  struct Files;
  std::string dir_;
  PcdEncoding encoding_;
  std::size_t count_ = 0;
  std::unique_ptr<Files> files_;
};

// Writes one PCD file with fields x y z (float).
void write_scan(const std::string& path, const std::vector<Eigen::Vector3f>& points,
                PcdEncoding encoding);

}  // namespace edgetrack::data
