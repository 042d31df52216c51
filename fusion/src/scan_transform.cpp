#include "edgetrack/fusion/scan_transform.hpp"

namespace edgetrack::fusion {

ScanInOdom scan_to_odom(const std::vector<Eigen::Vector3f>& points, const data::Pose3& base,
                        const data::Pose3& sensor) {
  const Eigen::Isometry3d t = base.isometry() * sensor.isometry();
  const Eigen::Matrix3f r = t.linear().cast<float>();
  const Eigen::Vector3f o = t.translation().cast<float>();
  ScanInOdom out;
  out.sensor_origin = t.translation();
  out.points.reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) {
      ++out.dropped;
      continue;
    }
    out.points.push_back(r * p + o);
  }
  return out;
}

}  // namespace edgetrack::fusion
