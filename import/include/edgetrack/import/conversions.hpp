#pragma once
// Pure conversions from recorded messages to points in the sensor frame. No
// ROS, PCL or JSON type appears here: the bag reader fills these plain views,
// so the conversions are testable (and fuzzable) from in-memory buffers.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace edgetrack::importer {

// Every reader of a recording throws this; what() names the file or topic,
// the message index and the field, e.g.
//   "scans_demo.bag: topic /front_scan, message 12: field 'ranges': ...".
class ImportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Which beams/points were kept and why the others were not.
struct BeamStats {
  std::size_t kept = 0;
  std::size_t non_finite = 0;    // NaN / inf range or coordinate
  std::size_t out_of_range = 0;  // outside [range_min, range_max] (or the user's limits)
  BeamStats& operator+=(const BeamStats& o) {
    kept += o.kept;
    non_finite += o.non_finite;
    out_of_range += o.out_of_range;
    return *this;
  }
};

// The fields of a sensor_msgs/LaserScan that matter here (rad, m).
struct LaserScanFields {
  float angle_min = 0.0f;
  float angle_max = 0.0f;
  float angle_increment = 0.0f;
  float range_min = 0.0f;
  float range_max = 0.0f;
  std::vector<float> ranges;
};

// Optional user limits on top of the message's own (m; 0 / inf: none).
struct RangeLimits {
  double min = 0.0;
  double max = 0.0;  // 0: no limit
};

// Beam k at bearing angle_min + k·angle_increment, range r -> (r cos, r sin, 0).
// Beams with a NaN/inf range or outside [range_min, range_max] are dropped (the
// LaserScan convention for "no return"). Throws ImportError (prefixed with
// `where`) when the header fields are non-finite, range_min > range_max,
// angle_increment is 0 or disagrees with angle_max by more than one beam.
std::vector<Eigen::Vector3f> laserscan_to_points(const LaserScanFields& scan,
                                                 const std::string& where,
                                                 const RangeLimits& limits = {},
                                                 BeamStats* stats = nullptr);

// A sensor_msgs/PointCloud2 as raw bytes.
struct PointFieldView {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype =
      0;  // sensor_msgs/PointField: 7 FLOAT32, 8 FLOAT64 (others rejected for x y z)
  std::uint32_t count = 1;
};
struct PointCloud2View {
  std::uint32_t height = 0, width = 0, point_step = 0, row_step = 0;
  bool is_bigendian = false;
  std::vector<PointFieldView> fields;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;  // bytes at data
};

// x y z of every point (FLOAT32 or FLOAT64, either byte order). Non-finite
// points and points at exactly (0,0,0) (the "no return" of Ouster/Velodyne
// drivers in unorganised clouds) are dropped. Throws ImportError naming the
// field when x/y/z is missing, has another type, or lies outside point_step,
// or when data is shorter than height·row_step.
std::vector<Eigen::Vector3f> pointcloud2_to_points(const PointCloud2View& cloud,
                                                   const std::string& where,
                                                   const RangeLimits& limits = {},
                                                   BeamStats* stats = nullptr);

// A range/bearing scan as JSON: {"ranges": [...], "bearings": [...]} (m, rad;
// the format of kam3k/laser_line_extraction's test data). Optional keys
// "range_min", "range_max" (m) and "stamp" (s). null or non-finite ranges
// are "no return" and dropped; a non-finite bearing, arrays of different
// lengths, a missing key or a non-number throw ImportError naming `name` and
// the field (and index).
struct JsonScan {
  std::vector<Eigen::Vector3f> points;
  bool has_stamp = false;
  double stamp = 0.0;
  BeamStats stats;
};
JsonScan parse_json_scan(std::string_view text, const std::string& name,
                         const RangeLimits& limits = {});

}  // namespace edgetrack::importer
