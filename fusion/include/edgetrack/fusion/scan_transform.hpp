#pragma once
// Scan points from the sensor frame to odom through the base pose (odometry)
// and the sensor's mounting pose in base.
#include <vector>

#include <Eigen/Geometry>

#include "edgetrack/data/pose3.hpp"

namespace edgetrack::fusion {

struct ScanInOdom {
  std::vector<Eigen::Vector3f> points;  // odom frame; non-finite input points dropped
  Eigen::Vector3d sensor_origin = Eigen::Vector3d::Zero();
  std::size_t dropped = 0;              // non-finite points removed
};

ScanInOdom scan_to_odom(const std::vector<Eigen::Vector3f>& points_sensor, const data::Pose3& base_in_odom,
                        const data::Pose3& sensor_in_base);

}  // namespace edgetrack::fusion
