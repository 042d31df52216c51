#pragma once
// Stamped odometry poses, interpolated to scan stamps (private to the importer).
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "edgetrack/data/pose3.hpp"

namespace edgetrack::importer {

class PoseTrack {
 public:
  // Stamps must increase; throws ImportError naming `where` otherwise.
  void add(double stamp, const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
           const std::string& where);
  bool empty() const { return stamps_.empty(); }
  std::size_t size() const { return stamps_.size(); }
  // Linear in position, slerp in orientation. Outside [first, last] the end
  // pose holds for up to `hold` seconds; beyond that, nullopt (no made-up pose).
  std::optional<data::Pose3> at(double stamp, double hold = 0.05) const;

 private:
  std::vector<double> stamps_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<Eigen::Quaterniond> orientations_;
};

// R = Rz(yaw)·Ry(pitch)·Rx(roll), as the dataset format composes them.
data::Pose3 to_pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q);

}  // namespace edgetrack::importer
