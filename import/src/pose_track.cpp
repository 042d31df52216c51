#include "pose_track.hpp"

#include <algorithm>
#include <cmath>

#include "edgetrack/import/conversions.hpp"

namespace edgetrack::importer {

data::Pose3 to_pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  data::Pose3 out;
  out.x = p.x();
  out.y = p.y();
  out.z = p.z();
  out.yaw = std::atan2(R(1, 0), R(0, 0));
  out.pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  out.roll = std::atan2(R(2, 1), R(2, 2));
  return out;
}

void PoseTrack::add(double stamp, const Eigen::Vector3d& position,
                    const Eigen::Quaterniond& orientation, const std::string& where) {
  if (!std::isfinite(stamp)) throw ImportError(where + ": field 'header.stamp' is not finite");
  if (!stamps_.empty() && !(stamp > stamps_.back())) {
    if (stamp == stamps_.back()) return;  // a repeated pose (same stamp) adds nothing
    throw ImportError(where + ": field 'header.stamp' goes back in time (" + std::to_string(stamp) +
                      " after " + std::to_string(stamps_.back()) + ")");
  }
  stamps_.push_back(stamp);
  positions_.push_back(position);
  orientations_.push_back(orientation);
}

std::optional<data::Pose3> PoseTrack::at(double stamp, double hold) const {
  if (stamps_.empty()) return std::nullopt;
  if (stamp <= stamps_.front()) {
    if (stamps_.front() - stamp > hold) return std::nullopt;
    return to_pose(positions_.front(), orientations_.front());
  }
  if (stamp >= stamps_.back()) {
    if (stamp - stamps_.back() > hold) return std::nullopt;
    return to_pose(positions_.back(), orientations_.back());
  }
  const auto hi = static_cast<std::size_t>(std::upper_bound(stamps_.begin(), stamps_.end(), stamp) -
                                           stamps_.begin());
  const std::size_t lo = hi - 1;
  const double t = (stamp - stamps_[lo]) / (stamps_[hi] - stamps_[lo]);
  return to_pose(positions_[lo] + t * (positions_[hi] - positions_[lo]),
                 orientations_[lo].slerp(t, orientations_[hi]));
}

}  // namespace edgetrack::importer
